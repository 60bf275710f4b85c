// The side panel: what to do in this step, the parts, the selected part, the connections with their live
// feedback, and the build with its report.
import * as D from "./doc.js";
import * as g from "./geometry.js";
import { escapeHtml as h } from "./dialogs.js";
import { feedbackKey, partColor } from "./scene.js";
import { rangeText } from "./options.js";

const GUIDES = {
  sketch: ["1 · Sketch the parts", "Draw each rigid part of the character: drag around its outline, or click its corners with <b>Polygon</b>. Parts may overlap where they will be joined. The first part is the <b>root</b>: it stays fixed and holds the motor."],
  connect: ["2 · Connect neighbours", "Click a part, then the neighbour it hangs from (or that hangs from it). The hatched areas show where the connector may attach: by default where the two overlap. Use <b>Brush</b> to mark other areas."],
  pose: ["3 · Pose B", "Pose A is your sketch. Now drag the parts into the second extreme pose: drag a part to move it, its round handle to turn it about its joint; its children follow. Each joint says at once whether it can be built."],
  build: ["4 · Build and watch", "<b>Build</b> designs the connectors, cranks, rockers and propagators that swing the character between its two poses, driven by one motor on the root."],
};

const NEXT = { sketch: ["connect", "Next: connect →"], connect: ["pose", "Next: pose B →"], pose: ["build", "Next: build →"] };

function stateChip(f) {
  const state = f?.state || "pending";
  const text = state === "ok" ? `✓ ${h(f.connector)}` : state === "fail" ? "✕ cannot reach B" : state === "unposed" ? "⚠ not posed yet" : "checking…";
  return `<span class="chip ${state}" data-chip>${text}</span>`;
}

const CONNECTORS = { pin: "a pin at the joint", parallel: "two parallel bars", cross: "two crossed bars" };

function okText(f) {
  const how = CONNECTORS[f.connector] || f.connector;
  const angle = f.connector !== "pin" && f.margin_deg != null ? ` · transmission ≥ ${f.margin_deg}°` : "";
  const off = f.error_mm ? ` · within ${f.error_mm} mm` : "";
  return `buildable with ${how}${angle}${off}`;
}

function millimetres(value) { return value == null ? "–" : value < 0.01 ? "less than 0.01 mm" : `${value.toFixed(2)} mm`; }

function guide(app) {
  const [title, text] = GUIDES[app.ui.stage];
  const next = NEXT[app.ui.stage];
  const doc = app.store.doc;
  let extra = "";
  if (app.ui.stage === "sketch" && !doc.components.length) {
    extra = `<div class="buttons"><button class="btn" data-action="gallery">Open an example</button>
      <button class="btn" data-action="import-svg">Import an SVG</button><button class="btn" data-action="background">Trace an image</button></div>`;
  }
  if (app.ui.stage === "connect" && doc.components.length < 2) extra = `<p class="muted">Draw at least two parts first.</p>`;
  if (app.ui.stage === "pose" && !doc.connections.length) extra = `<p class="muted">Connect the parts first: only connected parts can be posed.</p>`;
  return `<div class="card guide"><div class="body"><h2>${title}</h2><p>${text}</p>${extra}
    ${next && doc.components.length ? `<div class="next"><button class="btn" data-stage-go="${next[0]}">${next[1]}</button></div>` : ""}</div></div>`;
}

function partsCard(app) {
  const doc = app.store.doc;
  const loose = new Set(app.store.view?.unconnected || []);
  const rows = D.treeOrder(doc).map(({ id, level }) => {
    const part = D.component(doc, id);
    const tags = (id === doc.root ? `<span class="tag root">★ root</span>` : "") + (loose.has(id) ? `<span class="tag loose">not connected</span>` : "");
    return `<li data-part="${h(id)}" class="${app.ui.selected === id ? "selected" : ""}"><span class="indent" style="width:${level * 14}px"></span>
      <span class="swatch" style="background:${h(partColor(doc, part))}"></span><span class="name">${h(id)}</span>${tags}</li>`;
  }).join("");
  return `<div class="card"><h3>Parts <span class="count">${doc.components.length}</span></h3>
    ${rows ? `<ul class="list" id="parts-list">${rows}</ul>` : `<div class="body muted small">No part yet.</div>`}</div>`;
}

function hexColor(color) { return /^#[0-9a-f]{6}$/i.test(color || "") ? color : "#cccccc"; }

function inspector(app) {
  const doc = app.store.doc;
  const id = app.ui.selected;
  const part = id && D.component(doc, id);
  if (!part) return "";
  const area = Math.abs(g.signedArea(part.outline)) / 100;
  return `<div class="card" id="inspector"><h3>Part</h3><div class="body">
    <div class="field"><label for="part-name">Name</label><input id="part-name" type="text" value="${h(id)}" spellcheck="false" maxlength="60"></div>
    <div class="field"><label for="part-color">Colour</label><input id="part-color" type="color" value="${h(hexColor(partColor(doc, part)))}"></div>
    <div class="muted small">${part.outline.length} corners · ${area.toFixed(1)} cm²${id === doc.root ? " · the root: fixed, holds the motor" : ""}</div>
    <div class="buttons">
      <button class="btn" data-action="make-root" ${id === doc.root ? "disabled" : ""} title="Make this the fixed part that holds the motor">Make root</button>
      <button class="btn" data-action="edit-corners">Edit corners</button>
      <button class="btn danger" data-action="delete-part" title="Delete (Del)">Delete</button>
    </div></div></div>`;
}

function backgroundCard(app) {
  const image = app.ui.background;
  if (!image || app.ui.stage !== "sketch") return "";
  return `<div class="card"><h3>Tracing image</h3><div class="body">
    <div class="field"><label for="bg-opacity">Opacity</label><input id="bg-opacity" type="range" min="0.1" max="1" step="0.05" value="${image.opacity}"></div>
    <div class="field"><label for="bg-width">Width (mm)</label><input id="bg-width" type="number" min="1" step="1" value="${Math.round(image.width)}"></div>
    <div class="buttons"><button class="btn" data-action="bg-fit">Fit to view</button><button class="btn danger" data-action="bg-remove">Remove</button></div>
    <p class="muted small" style="margin-bottom:0">The image only helps you trace: it is not saved in the character.</p></div></div>`;
}

function connectionsCard(app) {
  const doc = app.store.doc;
  const focus = app.focusConnection();
  const stage = app.ui.stage;
  const items = doc.connections.map((c) => {
    const key = feedbackKey(c.parent, c.child);
    const f = app.feedbackFor(c.parent, c.child);
    const selected = focus && focus.parent === c.parent && focus.child === c.child;
    const view = app.store.connectionView(c.parent, c.child);
    const regions = !c.parent_region && !c.child_region ? "default regions (where they overlap)"
      : c.parent_region && c.child_region ? "brushed regions on both parts"
        : `brushed region on ${h(c.parent_region ? c.parent : c.child)}, default on ${h(c.parent_region ? c.child : c.parent)}`;
    const empty = view && (!view.regions.parent.length || !view.regions.child.length) ? ` · <span class="conn-reason">a region is empty</span>` : "";
    const reason = f?.state === "fail" || f?.state === "unposed" ? `<div class="conn-reason" data-reason>${h(f.reason)}<span class="hint-text">→ ${h(f.hint)}</span></div>`
      : f?.state === "ok" ? `<div class="conn-meta" data-reason>${okText(f)}</div>`
        : `<div data-reason></div>`;
    const tools = selected && stage === "connect" ? `<div class="conn-tools"><button class="btn" data-action="brush-regions">Brush regions</button>
      <button class="btn" data-action="reset-regions" ${!c.parent_region && !c.child_region ? "disabled" : ""}>Use default</button>
      <button class="btn danger" data-action="disconnect">Disconnect</button></div>` : "";
    return `<li class="conn${selected ? " selected" : ""}" data-conn="${h(key)}" data-parent="${h(c.parent)}" data-child="${h(c.child)}">
      <div class="conn-head"><span class="name">${h(c.parent)} → ${h(c.child)}</span>${stateChip(f)}</div>
      ${stage === "connect" ? `<div class="conn-meta">${regions}${empty}</div>` : ""}${stage === "pose" ? reason : ""}${tools}</li>`;
  }).join("");
  const loose = app.store.view?.unconnected || [];
  const note = loose.length ? `<div class="body small" style="border-top:1px solid var(--line)"><span class="tag loose">not connected</span> ${loose.map(h).join(", ")}</div>` : "";
  return `<div class="card" id="connections"><h3>Connections <span class="count">${doc.connections.length}</span></h3>
    ${items ? `<ul class="list">${items}</ul>` : `<div class="body muted small">${stage === "connect" ? "Click a part, then its neighbour." : "No connection yet."}</div>`}${note}</div>`;
}

function brushCard(app) {
  if (app.ui.stage !== "connect" || app.ui.tool !== "brush") return "";
  return `<div class="card"><h3>Brush</h3><div class="body">
    <div class="field"><label for="brush-size">Size <output id="brush-size-value">${app.ui.brushRadius * 2} mm</output></label><input id="brush-size" type="range" min="1" max="40" step="1" value="${app.ui.brushRadius}"></div>
    <div class="field"><label for="brush-erase">Erase</label><input id="brush-erase" type="checkbox" ${app.ui.brushErase ? "checked" : ""}></div>
    <p class="muted small" style="margin-bottom:0"><span style="color:#3566d6">Blue</span>: the parent’s region, <span style="color:#d66e1e">orange</span>: the child’s. Hold Shift to erase.</p></div></div>`;
}

function poseCard(app) {
  const doc = app.store.doc;
  const id = app.ui.selected;
  if (!id || !D.component(doc, id)) return "";
  if (id === doc.root) return `<div class="card"><h3>${h(id)}</h3><div class="body small muted">The root stays fixed in both poses: it holds the motor. Move its children.</div></div>`;
  const world = D.pose(doc, id, app.ui.pose);
  const up = D.parentConnection(doc, id);
  const relative = app.ui.pose === "b" && up;
  const t = relative ? D.relativeMotion(doc, id) : world;
  const worldText = `in the world: turned ${g.round(g.wrapDegrees(world.rotation_deg), 1)}°, at x ${g.round(world.translation[0], 1)}, y ${g.round(world.translation[1], 1)} mm`;
  const caption = relative ? `relative to ${h(up.parent)}, from pose A` : "in the world";
  return `<div class="card" id="pose-inspector"><h3>Pose ${app.ui.pose.toUpperCase()} of ${h(id)}</h3><div class="body">
    <div class="muted small" id="pose-frame">${caption}</div>
    <div class="triple" title="${h(worldText)}">
      <label><span>turn (°)</span><input type="number" step="1" data-pose-field="r" data-frame="${relative ? "parent" : "world"}" value="${g.round(g.wrapDegrees(t.rotation_deg), 2)}"></label>
      <label><span>x (mm)</span><input type="number" step="1" data-pose-field="x" value="${g.round(t.translation[0], 2)}"></label>
      <label><span>y (mm)</span><input type="number" step="1" data-pose-field="y" value="${g.round(t.translation[1], 2)}"></label>
    </div>
    ${relative ? `<div class="world small" id="pose-world">${h(worldText)}</div>` : ""}
    ${app.ui.pose === "b" ? `<div class="buttons"><button class="btn" data-action="reset-pose" title="Put it back where it sits on ${h(up?.parent || "the root")} in pose A (its children follow)">Back to pose A</button></div>` : ""}</div></div>`;
}

function optionsHtml(app) {
  const values = D.options(app.store.doc, app.optionTable);
  const fields = app.optionTable.map((o) => {
    const error = app.ui.optionErrors[o.key];
    const tip = h(`${o.help ? `${o.help}. ` : ""}${o.kind === "boolean" ? "" : rangeText(o)}`);
    if (o.kind === "boolean") {
      return `<label class="option check" title="${tip}"><input type="checkbox" data-option="${h(o.key)}" ${values[o.key] ? "checked" : ""}>${h(o.label)}</label>`;
    }
    const step = o.kind === "integer" ? 1 : o.unit === "mm" ? 0.1 : 1;
    const shown = error ? error.text : values[o.key];
    return `<label class="option${error ? " invalid" : ""}" title="${tip}"><span>${h(o.label)}${o.unit ? ` (${h(o.unit)})` : ""}</span>
      <input type="number" id="opt-${h(o.key)}" data-option="${h(o.key)}" min="${o.minimum}" max="${o.maximum}" step="${step}" value="${h(shown)}"
        aria-invalid="${error ? "true" : "false"}">
      ${error ? `<span class="field-error" data-option-error="${h(o.key)}">${h(error.message)}</span>` : ""}</label>`;
  });
  // fields of one group sit together under its heading (design, safety angle range, hardware, then the choices)
  const groups = [];
  app.optionTable.forEach((o, index) => {
    const name = o.group ?? "Design";
    let group = groups.find((g) => g.name === name);
    if (!group) groups.push(group = { name, fields: [] });
    group.fields.push(fields[index]);
  });
  const body = groups.map((g) => `<div class="options-group${g.name ? "" : " untitled"}">${h(g.name)}</div>${g.fields.join("")}`).join("");
  return `<div class="options" id="build-options"><div class="options-title">Build options</div>${body}</div>`;
}

/** Before a build: the joints the shared check refuses (Build would refuse them too), named with the reason. */
function refusedJoints(app) {
  const doc = app.store.doc;
  const refused = doc.connections.map((c) => app.feedbackFor(c.parent, c.child)).filter((f) => f && (f.state === "fail" || f.state === "unposed"));
  if (!refused.length) return "";
  return `<div class="verdict fail" id="build-precheck"><span>⚠</span><span>Build will refuse ${refused.length === 1 ? "this joint" : "these joints"}:
    ${refused.map((f) => `<b>${h(f.parent)} → ${h(f.child)}</b>: ${h(f.reason)}<span class="hint-text">→ ${h(f.hint)}</span>`).join("")}</span></div>`;
}

function buildCard(app) {
  const ui = app.ui;
  const current = app.mechanismCurrent();
  let verdict = "";
  if (ui.building) verdict = `<div class="verdict busy">Designing the mechanism…</div>`;
  else if (ui.buildError && ui.buildError.version === app.store.version) {
    verdict = ""; // said at the top of the panel (resultCard), where it is seen without scrolling
  } else if (current) {
    verdict = ""; // the result is said at the top of the panel (resultCard), with its problems
  } else if (ui.mechanism) verdict = `<div class="verdict busy">The character changed since the last build: build again.</div>`;
  else verdict = refusedJoints(app);
  return `<div class="card guide"><div class="body"><h2>${GUIDES.build[0]}</h2><p>${GUIDES.build[1]}</p>${optionsHtml(app)}
    <button class="btn primary big" data-action="build" ${ui.building ? "disabled" : ""}>${current ? "Build again" : "Build the mechanism"}</button></div>
    ${verdict ? `<div class="body" style="padding-top:0">${verdict}</div>` : ""}</div>`;
}

function plural(count, word) { return `${count} ${word}${count === 1 ? "" : "s"}`; }

/**
 * The build's headline, as the command line decides its exit code: verified and nothing blocks cutting (green),
 * parts the fabrication check refuses (red), or those built anyway with 'Build anyway' (amber).
 */
export function buildHeadline(result) {
  const report = result.report;
  const v = report.verification;
  const fabrication = report.fabrication || { ok: true, count: 0, allowed: false };
  if (!v.ok) return { state: "fail", id: "build-failed", icon: "✕", title: "Does not verify", text: v.problems.join("; ") };
  const moves = `one degree of freedom, pose B reached at motor ${report.motor_deg_at_pose_b}° (off by ${millimetres(v.pose_b_error_mm)}), back in pose A after a full turn`;
  if (fabrication.ok) return { state: "ok", id: "build-ok", icon: "✓", title: "Built and verified", text: `${moves}.` };
  const problems = plural(fabrication.count, "problem");
  if (fabrication.allowed) {
    return { state: "anyway", id: "build-anyway", icon: "⚠", title: `Built with ${problems}`,
      text: "'Build anyway' is ticked: the parts below cannot be cut and assembled as laid out, and the cut sheets list these problems in their guide." };
  }
  return { state: "blocked", id: "build-blocked", icon: "✕", title: `Cannot be cut yet: ${problems}`,
    text: "It moves as designed, but its parts cannot be cut and assembled as laid out. Change what each problem below says (click it to see its parts), or tick 'Build anyway' to export with the problems listed." };
}

/** The top of the Build panel after a build: the headline, then what to fix, visible without scrolling. */
function resultCard(app) {
  const ui = app.ui;
  if (!ui.building && ui.buildError && ui.buildError.version === app.store.version) {
    const e = ui.buildError;
    const detail = e.kind === "design" && e.body ? `<b>${h(e.body.parent)} → ${h(e.body.child)}</b>: ${h(e.body.reason)}${e.body.hint ? `<span class="hint-text">→ ${h(e.body.hint)}</span>` : ""}` : h(e.message);
    return `<div class="card result blocked" id="build-result" data-state="fail"><div class="verdict fail" id="build-error" data-kind="${h(e.kind)}"><span class="verdict-icon">✕</span><span><b class="verdict-title">Cannot be built</b>${detail}</span></div></div>`;
  }
  if (!app.mechanismCurrent() || app.ui.building) return "";
  const head = buildHeadline(app.ui.mechanism.result);
  return `<div class="card result ${head.state}" id="build-result" data-state="${head.state}">
    <div class="verdict ${head.state === "ok" ? "ok" : head.state === "anyway" ? "anyway" : "fail"}" id="${head.id}"><span class="verdict-icon">${head.icon}</span>
      <span><b class="verdict-title">${h(head.title)}</b><span class="verdict-text">${h(head.text)}</span></span></div>
    ${itemsList(app)}</div>`;
}

const SEVERITY = { problem: ["✕", "problem"], warning: ["⚠", "warning"], note: ["ℹ", "note"] };

function itemRow(item, index, chosen, app) {
  const [icon, word] = SEVERITY[item.severity] || SEVERITY.warning;
  const selected = chosen?.source === `item-${index}` ? " selected" : "";
  if (item.details?.length) {
    // many bars outside the outline: one line, opened to list them (each shows its part)
    const open = app.ui.foldOpen ? " open" : "";
    const rows = item.details.map((detail, j) => `<li class="report-detail${chosen?.source === `item-${index}-${j}` ? " selected" : ""}" data-item="${index}" data-detail="${j}">${h(detail.text)}</li>`).join("");
    return `<li class="report-row ${h(item.severity)} folded${selected}" data-item="${index}" data-kind="${h(item.kind)}" title="Click to list them and show their parts">
      <span class="icon" aria-label="${word}">${icon}</span><details class="text"${open}><summary>${h(item.text)}</summary><ul class="report-details">${rows}</ul></details></li>`;
  }
  return `<li class="report-row ${h(item.severity)}${selected}" data-item="${index}" data-kind="${h(item.kind)}" title="Click to show the parts and pins concerned">
    <span class="icon" aria-label="${word}">${icon}</span><span class="text">${h(item.text)}</span></li>`;
}

function itemsList(app) {
  const items = app.ui.mechanism.result.report.items || [];
  const chosen = app.ui.highlight;
  const order = { problem: 0, warning: 1, note: 2 };
  const rows = items.map((item, index) => ({ item, index })).sort((a, b) => (order[a.item.severity] ?? 1) - (order[b.item.severity] ?? 1) || a.index - b.index)
    .map(({ item, index }) => itemRow(item, index, chosen, app)).join("");
  const counts = { problem: 0, warning: 0, note: 0 };
  for (const item of items) counts[item.severity in counts ? item.severity : "warning"] += 1;
  const count = [counts.problem && plural(counts.problem, "problem"), counts.warning && plural(counts.warning, "warning"),
    counts.note && plural(counts.note, "note")].filter(Boolean).join(", ") || "none";
  return `<div id="report-items"><h3>Problems and warnings <span class="count">${count}</span></h3>
    ${rows ? `<ul class="list report-rows">${rows}</ul>` : `<div class="body muted small">Nothing to warn about: every part can be cut and pinned as drawn.</div>`}</div>`;
}

/** What motor it needs: the assembly guide's sentences (torque with its margin, speeds), and the figures behind them. */
function motorCard(motor) {
  if (!motor) return "";
  if (motor.locked) {
    return `<div class="card" id="motor-card"><h3>Motor</h3><div class="body small"><div class="motor-need" id="motor-line"><p>${h(motor.locked)}</p></div></div></div>`;
  }
  const lines = (motor.requirement || "").split("\n").map((line) => `<p>${h(line)}</p>`).join("");
  const worst = motor.worst_play;
  const bar = Object.entries(motor.bars || {}).sort((a, b) => b[1].load_n - a[1].load_n)[0];
  return `<div class="card" id="motor-card"><h3>Motor</h3><div class="body small">
    <div class="motor-need" id="motor-line">${lines}</div>
    ${motor.play_warning ? `<p class="small" id="play-warning" style="color:var(--warn);margin:6px 0 0">${h(motor.play_warning)}</p>` : ""}
    <div class="report-figures" style="margin-top:8px"><span>peak <b>${h(motor.peak_torque_nmm)} N·mm</b> at ${h(motor.peak_motor_deg)}°</span>
      <span>RMS <b>${h(motor.rms_torque_nmm)} N·mm</b></span><span>parts weigh <b>${h(motor.mass_g)} g</b></span>
      ${worst ? `<span>most play <b>${h(worst.play_mm)} mm</b> (${h(worst.body)})</span>` : ""}
      ${bar ? `<span>most loaded bar <b>${h(bar[1].load_n)} N</b> (${h(bar[0])})</span>` : ""}</div>
    <p class="muted small" style="margin:6px 0 0">The curve under the player is this torque over one turn; colour the parts by their play or the bars by their load with <b>Colour by</b> on the canvas.</p>
    </div></div>`;
}

function reportCard(app) {
  if (!app.mechanismCurrent()) return "";
  const { report, scene } = app.ui.mechanism.result;
  const chosen = app.ui.highlight;
  const rows = report.connections.map((c) => {
    const key = `${c.parent}->${c.child}`;
    return `<li class="report-item${chosen?.source === `conn-${key}` ? " selected" : ""}" data-report="${h(key)}" title="Click to show its parts on the canvas">
      <div class="conn-head"><span class="name">${h(c.parent)} → ${h(c.child)}</span><span class="chip ok">${h(c.connector)}</span></div>
      <div class="report-figures"><span>moment arm <b>${c.moment_arm_mm == null ? "–" : `${c.moment_arm_mm} mm`}</b></span>
        <span>smallest transmission <b>${c.smallest_transmission_deg}°</b></span></div>
      ${c.warnings.map((w) => `<div class="report-warning">⚠ ${h(w)}</div>`).join("")}</li>`;
  }).join("");
  const findings = report.verification.findings.map((f) => `<li>${h(f)}</li>`).join("");
  const legend = scene.legend.map((e) => `<span><i class="${e.marker === "motor" ? "motor" : ""}" style="background:${h(e.fill)}"></i>${h(e.label)}</span>`).join("");
  return `${motorCard(report.motor)}<div class="card" id="report"><h3>Report <span class="count">${report.connections.length} connection${report.connections.length === 1 ? "" : "s"}</span></h3><div class="body">
    <ul class="report-list">${rows}</ul>
    ${findings ? `<ul class="small">${findings}</ul>` : ""}
    <p class="muted small" style="margin-bottom:0">The moment arm is the propagator’s lever on the child (none at the end of a chain); the transmission angle is the smallest over the whole cycle.</p>
    </div></div>
    <div class="card"><h3>Building blocks</h3><div class="body"><div class="legend">${legend}</div></div></div>
    <div class="card"><h3>Export</h3><div class="body"><div class="buttons">
      <button class="btn" data-export="mechanism">Mechanism</button><button class="btn" data-export="svg">SVG animation</button>
      <button class="btn" data-export="gif">GIF animation</button><button class="btn" data-export="cutsheets">Cut sheets</button></div></div></div>`;
}

export function panelHtml(app) {
  const stage = app.ui.stage;
  if (!app.store.doc) return "";
  if (stage === "sketch") return guide(app) + inspector(app) + partsCard(app) + backgroundCard(app);
  if (stage === "connect") return guide(app) + brushCard(app) + connectionsCard(app) + partsCard(app);
  if (stage === "pose") return guide(app) + connectionsCard(app) + poseCard(app);
  return resultCard(app) + buildCard(app) + reportCard(app);
}

/** Update the feedback chips and reasons in place (while dragging the panel is not redrawn). */
export function updateChips(app, panel) {
  panel.querySelectorAll("li[data-conn]").forEach((item) => {
    const f = app.feedbackFor(item.dataset.parent, item.dataset.child);
    const key = `${f?.state}|${f?.connector}|${f?.reason}`;
    if (item.dataset.shown === key) return;
    item.dataset.shown = key;
    const chip = item.querySelector("[data-chip]");
    if (chip) chip.outerHTML = stateChip(f);
    const reason = item.querySelector("[data-reason]");
    if (reason && app.ui.stage === "pose") {
      if (f?.state === "fail" || f?.state === "unposed") { reason.className = "conn-reason"; reason.innerHTML = `${h(f.reason)}<span class="hint-text">→ ${h(f.hint)}</span>`; }
      else if (f?.state === "ok") { reason.className = "conn-meta"; reason.textContent = okText(f); }
      else { reason.className = ""; reason.textContent = ""; }
    }
  });
}
