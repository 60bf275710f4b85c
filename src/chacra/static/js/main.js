// The chacra designer: sketch, connect, pose, build, watch and export, in the browser.
// The page holds one document, a character in the chacra-character format; every edit is checked by the
// server with the command line's reader. Everything else here is how it is shown.
import * as api from "./api.js";
import * as D from "./doc.js";
import * as g from "./geometry.js";
import { Store } from "./store.js";
import { Viewport } from "./viewport.js";
import { Live } from "./live.js";
import { Player, place } from "./player.js";
import { renderScene, renderOverlay, refreshBadges, feedbackKey, el } from "./scene.js";
import { installPointer, cancelPolygon } from "./tools.js";
import { panelHtml, updateChips } from "./panels.js";
import { installKeys } from "./keys.js";
import { Autosave } from "./projects.js";
import * as dialogs from "./dialogs.js";
import * as files from "./files.js";
import { FALLBACK, checkOption, checkTogether } from "./options.js";
import { Jobs } from "./jobs.js";

const $ = (selector) => document.querySelector(selector);
const SESSION_KEY = "chacra.tab";
/** The project last edited in this browser (local storage): a reload or a new tab reopens it. */
const LAST_KEY = "chacra.last";
const remember = (key, value) => { try { localStorage.setItem(key, JSON.stringify(value)); } catch { /* private mode */ } };
const forget = (key) => { try { localStorage.removeItem(key); } catch { /* private mode */ } };
/** JSON with the keys of every object in order: the same document, the same text. */
const stable = (value) => JSON.stringify(value, (key, v) => (v && typeof v === "object" && !Array.isArray(v)
  ? Object.fromEntries(Object.keys(v).sort().map((k) => [k, v[k]])) : v));

const HINTS = {
  "sketch:freehand": "<b>Freehand</b> — drag around the outline of a part and let go to close it. Right-drag pans, the wheel zooms.",
  "sketch:polygon": "<b>Polygon</b> — click the corners of a part; click the first corner (or press Enter) to close it.",
  "sketch:polygon:drawing": "Click to add corners · click the first corner or press <b>Enter</b> to finish · <b>Backspace</b> removes the last · <b>Esc</b> cancels.",
  "sketch:select": "<b>Select</b> — drag a part to move it, its round handle to turn it; double-click a part to edit its corners.",
  "sketch:vertices": "<b>Corners</b> — drag a corner to move it, drag a midpoint dot to add one; <b>Delete</b> removes the selected corner.",
  "connect:connect": "<b>Connect</b> — click a part, then the neighbour it is joined to. The root is always the parent.",
  "connect:connect:first": "Now click the part to join to <b>{first}</b> · <b>Esc</b> cancels.",
  "connect:brush": "<b>Brush</b> — paint where the connector may attach, on either part of the selected connection · Shift+drag erases.",
  "pose:b": "<b>Pose B</b> — drag a part to move it, its round handle to turn it about its joint; children follow.",
  "pose:a": "<b>Pose A</b> is your sketch; adjust it here if needed (children follow). Switch to <b>B</b> for the second pose.",
  "build": "<b>Build</b> — the mechanism that swings the character between its two poses on one motor · <b>Space</b> plays and pauses.",
};

const counted = (count, word) => `${count} ${word}${count === 1 ? "" : "s"}`;

/** The status line after a build: what was built and, as the report's headline, whether it can be cut. */
export function buildStatus(name, result) {
  const items = result.report.items || [];
  const problems = items.filter((i) => i.severity === "problem").length;
  const warnings = items.filter((i) => i.severity === "warning").length;
  const fabrication = result.report.fabrication || { ok: true };
  const built = `${result.report.connections.length} connections, ${result.scene.bodies.length} parts`;
  const listed = [problems && counted(problems, "problem"), warnings && counted(warnings, "warning")].filter(Boolean).join(" and ");
  if (!fabrication.ok && !fabrication.allowed) return [`Built ${name}: ${built}; it cannot be cut yet: ${listed} in the report.`, "error"];
  if (!fabrication.ok) return [`Built ${name} anyway: ${built}; ${listed} in the report.`, ""];
  return [`Built ${name}: ${built} to cut${listed ? `; ${listed} in the report.` : "."}`, listed ? "" : "ok"];
}

class App {
  constructor() {
    this.svg = $("#canvas");
    this.layers = {
      image: $("#layer-image"), ghost: $("#layer-ghost"), parts: $("#layer-parts"), regions: $("#layer-regions"),
      mechanism: $("#layer-mechanism"), overlay: $("#overlay"),
    };
    this.panel = $("#panel");
    this.viewport = new Viewport(this.svg, $("#world"), $("#grid"));
    this.store = new Store();
    this.ui = {
      stage: "sketch", tool: "freehand", pose: "b", selected: null, selectedConnection: null, vertex: null,
      connectFirst: null, preview: null, gesture: null, polygon: null, pointerWorld: null, feedback: new Map(),
      feedbackFloor: 0, snap: false, brushRadius: 6, brushErase: false, background: null, mechanism: null,
      buildError: null, building: false, optionErrors: {}, highlight: null,
    };
    this.optionTable = FALLBACK;
    this.project = null;
    this.metrics = { feedback: [], pending: [], build: [], serverMs: [], roundTrip: [], toSend: [], render: [] };
    this.player = new Player(this);
    this.live = new Live((reply) => this.onLive(reply));
    this.autosave = new Autosave(this);
    this.jobs = new Jobs(this);
    this.frame = null;
    this.overlayFrame = null;
    window.addEventListener("pagehide", () => { clearTimeout(this.rememberTimer); this.remember(); });
  }

  // ---------------------------------------------------------------- state shown

  shownDoc() { return this.ui.preview || this.store.doc; }
  shownPose() { return this.ui.stage === "pose" ? this.ui.pose : "a"; }
  maybeSnap(point) { return this.ui.snap ? this.viewport.snap(point) : point; }

  focusConnection() {
    const doc = this.store.doc;
    const c = this.ui.selectedConnection;
    if (c && D.findConnection(doc, c.parent, c.child)) return c;
    if (this.ui.selected) {
      const up = D.parentConnection(doc, this.ui.selected);
      if (up) return { parent: up.parent, child: up.child };
      const down = doc.connections.find((x) => x.parent === this.ui.selected);
      if (down) return { parent: down.parent, child: down.child };
    }
    return null;
  }

  feedbackFor(parent, child) {
    const refused = this.ui.buildError;
    if (refused && refused.kind === "design" && refused.version === this.store.version && refused.body
        && refused.body.parent === parent && refused.body.child === child) {
      return { parent, child, state: "fail", reason: refused.body.reason, hint: refused.body.hint, message: refused.message };
    }
    const key = feedbackKey(parent, child);
    if (this.ui.feedback.has(key)) return this.ui.feedback.get(key);
    return this.store.connectionView(parent, child)?.feasibility || null;
  }

  mechanismCurrent() { return Boolean(this.ui.mechanism && this.ui.mechanism.version === this.store.version); }

  // ---------------------------------------------------------------- rendering

  render() {
    cancelAnimationFrame(this.frame); this.frame = null;
    if (!this.store.doc) return;
    renderScene(this);
    this.renderPanel();
    this.renderChrome();
    this.placeBuildLabels();
  }

  renderSoon() {
    if (this.frame) return;
    this.frame = requestAnimationFrame(() => {
      this.frame = null;
      const started = performance.now();
      renderScene(this);
      if (this.ui.gesture && this.metrics.render.length < 5000) this.metrics.render.push(performance.now() - started);
    });
  }

  renderOverlaySoon() {
    if (this.overlayFrame) return;
    this.overlayFrame = requestAnimationFrame(() => { this.overlayFrame = null; renderOverlay(this); });
  }

  renderPanel(force = false) {
    const active = document.activeElement;
    if (!force && active && this.panel.contains(active) && active.matches("input[type=text], input[type=number]")) {
      this.panelStale = true;
      return;
    }
    this.panelStale = false;
    const top = this.panel.scrollTop;
    this.panel.innerHTML = panelHtml(this);
    this.panel.scrollTop = top;
  }

  renderChrome() {
    const { ui, store } = this;
    const app = $("#app");
    app.dataset.stage = ui.stage;
    document.querySelectorAll(".stage").forEach((b) => { b.classList.toggle("active", b.dataset.stage === ui.stage); b.setAttribute("aria-selected", String(b.dataset.stage === ui.stage)); });
    document.querySelectorAll(".tool[data-tool]").forEach((b) => b.classList.toggle("active", b.dataset.tool === ui.tool));
    document.querySelectorAll(".pose-toggle button").forEach((b) => b.classList.toggle("active", b.dataset.pose === ui.pose));
    $("#toggle-snap").classList.toggle("active", ui.snap);
    $("#undo").disabled = !store.canUndo();
    $("#redo").disabled = !store.canRedo();
    $("#build").classList.toggle("busy", ui.building);
    const name = $("#doc-name");
    if (document.activeElement !== name) name.value = store.doc?.name || "";
    $("#zoom-level").textContent = `${Math.round(this.viewport.scale * 100 / 2)}%`;
    $("#empty-state").hidden = !(store.doc && !store.doc.components.length && ui.stage === "sketch" && !ui.gesture && !ui.polygon);
    $("#player").hidden = !(ui.stage === "build" && this.player.loaded);
    $("#colouring").hidden = $("#player").hidden || !this.player.motor || Boolean(this.player.motor.locked);
    this.hint();
    this.autosave.show();
  }

  hint() {
    const { ui } = this;
    let key = ui.stage === "build" ? "build" : ui.stage === "pose" ? `pose:${ui.pose}` : `${ui.stage}:${ui.tool}`;
    if (key === "sketch:polygon" && ui.polygon) key = "sketch:polygon:drawing";
    if (key === "connect:connect" && ui.connectFirst) key = "connect:connect:first";
    const text = (HINTS[key] || "").replace("{first}", dialogs.escapeHtml(ui.connectFirst || ""));
    if (this.hintText !== text) { this.hintText = text; $("#hint").innerHTML = text; }
  }

  status(message, kind = "") {
    const node = $("#status");
    node.className = `status ${kind}`;
    node.innerHTML = `<span class="msg"></span>`;
    node.firstChild.textContent = message;
    node.title = message;
    node.dataset.kind = kind;
  }

  /** Take an error off the status bar (what is said since then stays). */
  clearError() {
    if ($("#status").dataset.kind === "error" && !this.autosave.conflict) this.status("");
  }

  conflict(message) {
    const node = $("#status");
    node.className = "status error";
    node.innerHTML = `<span class="msg"></span><button data-conflict="reload">Open the saved version</button><button data-conflict="copy">Save mine as a copy</button><button data-conflict="overwrite">Overwrite</button>`;
    node.firstChild.textContent = message;
    this.autosave.show();
  }

  showCoordinates(p) { $("#coords").textContent = p ? `x ${p[0].toFixed(1)}  y ${p[1].toFixed(1)} mm` : ""; }

  setCursor(cursor) { if (cursor) this.svg.dataset.cursor = cursor; }

  // ---------------------------------------------------------------- selection, steps, tools

  select(id) {
    if (this.ui.selected !== id) this.ui.vertex = null;
    this.ui.selected = id;
    if (id) this.ui.selectedConnection = null;
    this.render();
  }

  selectConnection(connection) {
    this.ui.selectedConnection = connection;
    if (connection) this.ui.selected = null;
    this.render();
  }

  setStage(stage) {
    const { ui } = this;
    if (ui.gesture) return;
    if (ui.polygon) cancelPolygon(this);
    const changed = ui.stage !== stage;
    if (changed) { this.clearError(); this.rememberSoon(); }
    ui.stage = stage;
    ui.connectFirst = null;
    if (changed) {
      if (stage === "sketch") ui.tool = this.store.doc.components.length ? "select" : "freehand";
      if (stage === "connect") ui.tool = "connect";
      if (stage === "pose") { ui.tool = "pose"; ui.pose = "b"; }
      if (stage === "build") ui.tool = null;
      if (stage !== "build") this.player.pause();
    }
    this.render();
    if (stage === "build" && changed && !this.mechanismCurrent() && !ui.building) {
      const doc = this.store.doc;
      // a joint the shared check refuses is named in the panel instead of sent to a build that would fail
      const refused = doc.connections.some((c) => ["fail", "unposed"].includes(this.feedbackFor(c.parent, c.child)?.state));
      if (doc.connections.length && !(this.store.view?.unconnected || []).length && !refused) this.build();
    } else if (stage === "build" && this.mechanismCurrent()) {
      this.player.play();
    }
  }

  setTool(tool) {
    if (this.ui.tool === tool) return;
    this.onToolChange?.();
    this.ui.tool = tool;
    this.ui.connectFirst = null;
    this.render();
  }

  setPose(which) { this.ui.pose = which; this.rememberSoon(); this.render(); }

  toggleSnap() { this.ui.snap = !this.ui.snap; this.status(this.ui.snap ? `Snapping to the grid (${this.viewport.gridStep()} mm)` : "Snapping off"); this.renderChrome(); }

  fit() {
    const doc = this.store.doc;
    let points = [];
    if (doc) points = this.ui.stage === "pose" ? [...D.allPoints(doc, "a"), ...D.allPoints(doc, "b")] : D.allPoints(doc, "a");
    if (this.ui.stage === "build" && this.ui.mechanism?.result) {
      const scene = this.ui.mechanism.result.scene;
      points = [];
      for (const body of scene.bodies) {
        const rows = scene.motion.poses[body.id];
        for (let i = 0; i < rows.length; i += 30) for (const p of body.shape) points.push(g.apply({ rotation_deg: rows[i][0], translation: [rows[i][1], rows[i][2]] }, p));
      }
    }
    if (!points.length && this.ui.background) {
      const b = this.ui.background;
      points = [[b.x, b.y], [b.x + b.width, b.y - b.height]];
    }
    // the margin holds the rotate handles (26 px beyond a part's far end, 9 px round) and the joint badges
    this.viewport.fit(points, this.ui.stage === "build" ? 50 : 80);
    this.player.resizePins();
  }

  escape() {
    const { ui } = this;
    if (ui.polygon) { cancelPolygon(this); return; }
    if (ui.connectFirst) { ui.connectFirst = null; this.status("Connection cancelled."); this.render(); return; }
    if (ui.vertex !== null) { ui.vertex = null; this.render(); return; }
    ui.selected = null; ui.selectedConnection = null; this.render();
  }

  // ---------------------------------------------------------------- edits

  commit(label, change) {
    this.ui.feedbackFloor = this.live.seq + 1;
    return this.store.edit(label, change).then((ok) => {
      if (!this.ui.gesture) this.ui.preview = null;
      this.render();
      return ok;
    });
  }

  async undo() {
    if (this.ui.polygon) { cancelPolygon(this); return; }
    const label = this.store.undoStack[this.store.undoStack.length - 1]?.label;
    if (await this.store.undo()) this.status(`Undid: ${label}`);
  }

  async redo() {
    const label = this.store.redoStack[this.store.redoStack.length - 1]?.label;
    if (await this.store.redo()) this.status(`Redid: ${label}`);
  }

  deleteSelection() {
    const { ui } = this;
    const doc = this.store.doc;
    if (ui.stage === "sketch" && ui.tool === "vertices" && ui.selected && ui.vertex !== null) {
      const id = ui.selected, index = ui.vertex;
      if (D.component(doc, id).outline.length <= 3) { this.status("A part needs at least three corners.", "error"); return; }
      ui.vertex = null;
      this.commit(`remove a corner of ${id}`, (d) => D.removeVertex(d, id, index));
      return;
    }
    const connection = ui.selectedConnection && D.findConnection(doc, ui.selectedConnection.parent, ui.selectedConnection.child);
    if (connection && ui.stage === "connect") {
      const { parent, child } = connection;
      ui.selectedConnection = null;
      this.commit(`disconnect ${parent} and ${child}`, (d) => D.disconnect(d, parent, child)).then((ok) => ok && this.status(`Disconnected ${parent} → ${child}; ${child} is loose now.`));
      return;
    }
    if (ui.selected && D.component(doc, ui.selected)) {
      const id = ui.selected;
      ui.selected = null;
      this.commit(`delete ${id}`, (d) => D.deletePart(d, id)).then((ok) => ok && this.status(`Deleted ${id}. Ctrl+Z brings it back.`));
    }
  }

  // ---------------------------------------------------------------- live feedback

  requestLive(event) {
    const preview = this.ui.preview;
    if (!preview) return;
    const seq = this.live.request(preview, this.store.source);
    this.metrics.pending.push({ seq, t0: event.timeStamp || performance.now(), sent: performance.now() });
  }

  onLive(reply) {
    if (reply.seq == null || reply.seq < this.ui.feedbackFloor) return;
    if (typeof reply.server_ms === "number") this.metrics.serverMs.push(reply.server_ms);
    if (reply.error) {
      this.status(reply.error, "error");
    } else {
      for (const f of reply.connections) this.ui.feedback.set(feedbackKey(f.parent, f.child), f);
      if (this.ui.stage === "pose") refreshBadges(this);
      updateChips(this, this.panel);
    }
    const arrived = performance.now();
    const own = this.metrics.pending.find((m) => m.seq === reply.seq);
    if (own) { this.metrics.roundTrip.push(arrived - this.live.sentAt); this.metrics.toSend.push(this.live.sentAt - own.t0); }
    const done = this.metrics.pending.filter((m) => m.seq <= reply.seq);
    this.metrics.pending = this.metrics.pending.filter((m) => m.seq > reply.seq);
    if (done.length) requestAnimationFrame(() => setTimeout(() => {
      const now = performance.now();
      for (const m of done) this.metrics.feedback.push(now - m.t0);
    }, 0));
  }

  /** Say in the status line how the connection of a part that was just posed stands. */
  sayFeasibility(id) {
    const up = D.parentConnection(this.store.doc, id);
    if (!up) return;
    const f = this.feedbackFor(up.parent, up.child);
    if (!f) return;
    if (f.state === "ok") this.status(`${up.parent} → ${up.child} can be built, with ${f.connector === "pin" ? "a pin" : `two ${f.connector} bars`}.`, "ok");
    else if (f.state === "fail") this.status(`${up.parent} → ${up.child}: ${f.reason}; ${f.hint}`, "error");
    else this.status(`${up.child} is back in pose A.`);
  }

  // ---------------------------------------------------------------- build and play

  /** Take a Build option from its field: refused (with its range) when out of range, else an edit of the document. */
  setOptionFromField(input) {
    const option = this.optionTable.find((o) => o.key === input.dataset.option);
    if (!option) return true;
    const checked = checkOption(option, option.kind === "boolean" ? input.checked : input.value);
    if (!checked.ok) {
      this.ui.optionErrors[option.key] = { text: input.value, message: checked.message };
      this.status(checked.message, "error");
      this.renderPanel(true);
      return false;
    }
    const had = this.ui.optionErrors[option.key] || Object.values(this.ui.optionErrors).some((e) => e.together);
    delete this.ui.optionErrors[option.key];
    // a clash of two options is looked at again by the next build, whichever of the two was changed
    for (const [key, error] of Object.entries(this.ui.optionErrors)) {
      if (!error.together) continue;
      delete this.ui.optionErrors[key];
      // taken off the field at once, without redrawing the panel under the field the user may be typing in
      this.panel.querySelector(`[data-option-error="${key}"]`)?.remove();
      const field = this.panel.querySelector(`#opt-${key}`);
      if (field) { field.setAttribute("aria-invalid", "false"); field.closest("label")?.classList.remove("invalid"); }
    }
    const current = D.options(this.store.doc, this.optionTable)[option.key];
    if (current !== checked.value) {
      const shown = option.kind === "boolean" ? (checked.value ? "on" : "off") : `${checked.value}${option.unit === "°" ? "°" : option.unit ? ` ${option.unit}` : ""}`;
      this.commit(`set ${option.label.toLowerCase()} to ${shown}`, (d) => D.setOption(d, option.key, checked.value))
        .then((ok) => ok && this.status(`${option.label}: ${shown}. The next build uses it.`));
    } else if (had) this.renderPanel(true);
    return true;
  }

  async build({ play = true } = {}) {
    const { ui, store } = this;
    if (ui.building) return false;
    const active = document.activeElement;
    if (active?.dataset?.option) this.setOptionFromField(active);
    for (const [key, error] of Object.entries(ui.optionErrors)) if (error.together) delete ui.optionErrors[key];
    if (!Object.keys(ui.optionErrors).length) {
      const values = D.options(store.doc, this.optionTable);
      const clash = checkTogether(values, this.optionTable);
      if (clash) {
        ui.optionErrors[clash.key] = { text: String(values[clash.key]), message: clash.message, together: true };
        this.renderPanel(true);
      }
    }
    const wrong = Object.values(ui.optionErrors)[0];
    if (wrong) {
      if (ui.stage !== "build") this.setStage("build");
      this.status(`${wrong.message}: correct it in Build options, then build.`, "error");
      return false;
    }
    await store.queue;
    if (ui.stage !== "build") { ui.stage = "build"; ui.tool = null; }
    ui.building = true;
    ui.buildError = null;
    this.player.clear();
    this.render();
    const started = performance.now();
    const version = store.version;
    const options = D.options(store.doc, this.optionTable);
    const result = await api.post("/api/build", { document: store.doc, options, source: store.source });
    ui.building = false;
    if (!result.ok) {
      ui.mechanism = null;
      ui.buildError = { message: result.error, kind: result.kind, body: result.body, version };
      if (result.kind === "design" && result.body?.child) ui.selected = result.body.child;
      this.status(result.error, "error");
      this.render();
      return false;
    }
    if (store.version !== version) {
      ui.mechanism = null;
      this.status("The character changed while it was being built: build again to see it move.");
      this.render();
      return false;
    }
    ui.mechanism = { result: result.data, version };
    ui.highlight = null;
    this.player.load(result.data.scene, result.data.report);
    this.render();
    this.fit();
    const shown = () => requestAnimationFrame(() => this.metrics.build.push(performance.now() - started));
    if (play) { this.player.onFirstFrame = shown; this.player.play(); } else shown();
    this.panel.scrollTop = 0; // the result and what to fix are at the top of the panel
    this.status(...buildStatus(store.doc.name, result.data));
    return true;
  }

  /** Show the parts and pins a report row concerns (null: show everything again). */
  highlight(what) {
    this.ui.highlight = what;
    this.player.highlight(what);
    this.player.resizePins();
    this.renderPanel(true);
    if (what) {
      const names = [...what.parts, ...what.pins.map((p) => `pin ${p}`)];
      this.status(names.length ? `Showing ${names.join(", ")}.` : "This line names no part.");
    }
  }

  /** Part labels over the built mechanism, following the parts as they move. */
  placeBuildLabels(step) {
    const group = document.getElementById("build-labels");
    const scene = this.player.loaded ? this.player.scene : null;
    if (!scene || this.ui.stage !== "build") { if (group.childNodes.length) group.replaceChildren(); this.buildLabels = null; return; }
    if (!this.buildLabels || this.buildLabels.scene !== scene) {
      group.replaceChildren();
      const labels = scene.bodies.filter((b) => b.role === "component").map((body) => {
        const text = el("text", { class: "label build-label", "data-label": body.id }, group);
        text.textContent = (body.id === this.store.doc?.root ? "★ " : "") + body.id;
        return { text, rows: scene.motion.poses[body.id], centre: g.centroid(body.shape) };
      });
      this.buildLabels = { scene, labels };
    }
    const at = step ?? this.player.step;
    for (const label of this.buildLabels.labels) {
      const [x, y] = this.viewport.toScreen(place(label.centre, label.rows[at]));
      label.text.setAttribute("x", x.toFixed(1)); label.text.setAttribute("y", y.toFixed(1));
    }
  }

  togglePlay() {
    if (this.ui.stage !== "build") { this.setStage("build"); return; }
    if (this.mechanismCurrent()) this.player.toggle();
    else this.build();
  }

  // ---------------------------------------------------------------- documents and projects

  openView(view, { project = null, source = null } = {}) {
    this.player.clear();
    Object.assign(this.ui, { selected: null, selectedConnection: null, vertex: null, connectFirst: null, preview: null,
      polygon: null, mechanism: null, buildError: null, feedback: new Map() });
    this.project = project;
    this.autosave.conflict = null;
    this.autosave.dirty = false;
    this.store.load(view, source || (project ? `${project.name}.chacra.json` : `${D.clone(view.document).name || "character"}`));
    this.ui.stage = "sketch";
    this.ui.tool = view.document.components.length ? "select" : "freehand";
    this.setHash();
    this.fit();
    this.render();
    this.rememberSoon(); // a reload opens this document again
  }

  // ---------------------------------------------------------------- the tab's session (survives a reload)

  /** Keep the step and the undo history in this tab's session storage, so that a reload finds them again. */
  rememberSoon() {
    clearTimeout(this.rememberTimer);
    this.rememberTimer = setTimeout(() => this.remember(), 250);
  }

  remember() {
    const { store, ui } = this;
    if (!store.doc) return;
    const entries = (stack) => stack.map((e) => ({ doc: e.doc, view: e.view, label: e.label }));
    let keep = 100;
    while (keep >= 0) {
      const state = { project: this.project?.name || null, stage: ui.stage, pose: ui.pose, doc: store.doc, view: store.view,
        source: store.source, undo: entries(store.undoStack.slice(-keep)), redo: entries(store.redoStack.slice(-keep)) };
      try { sessionStorage.setItem(SESSION_KEY, JSON.stringify(state)); return; } catch { keep = keep > 10 ? Math.floor(keep / 2) : keep - 5; }
    }
  }

  /** After a reload: the step and the history, when the tab still shows the document they belong to. */
  restore() {
    let state = null;
    try { state = JSON.parse(sessionStorage.getItem(SESSION_KEY) || "null"); } catch { state = null; }
    if (!state || (state.project || null) !== (this.project?.name || null)) return false;
    if (stable(state.doc) !== stable(this.store.doc)) return false;
    const { store, ui } = this;
    store.undoStack = state.undo || []; store.redoStack = state.redo || [];
    if (state.view) store.view = state.view;
    ui.pose = state.pose === "a" ? "a" : "b";
    if (state.stage && state.stage !== "sketch") this.setStage(state.stage);
    else this.render();
    return true;
  }

  bindProject(project) {
    this.project = project;
    remember(LAST_KEY, { project: project.name });
    this.store.source = project.file || `${project.name}.chacra.json`;
    this.setHash();
    this.remember(); // at once: a reload right after the first save must find the project
  }

  unbindProject() { this.project = null; forget(LAST_KEY); this.setHash(); this.autosave.show(); }

  /**
   * After a reload (or a new tab without a project in its address): what was being edited, not the start page.
   * This tab's last document (its project, or the document itself when it was not saved yet), else the project
   * last edited in this browser when the server opened no file of its own. Returns whether something was opened.
   */
  async reopenLast(initial) {
    let state = null, last = null;
    try { state = JSON.parse(sessionStorage.getItem(SESSION_KEY) || "null"); } catch { state = null; }
    try { last = JSON.parse(localStorage.getItem(LAST_KEY) || "null"); } catch { last = null; }
    if (state?.project && await this.openProject(state.project, { quiet: true })) return true;
    if (state?.doc && !state.project) {
      const checked = await api.post("/api/check", { document: state.doc, source: state.source });
      if (checked.ok) {
        this.openView(checked.data, { project: null, source: state.source });
        this.status(`Reopened ${state.doc.name || "your character"} as you left it (not saved yet: your next edit starts a project).`);
        return true;
      }
    }
    if (!state && last?.project && !initial?.project && await this.openProject(last.project, { quiet: true })) return true;
    return false;
  }

  setHash() {
    const hash = this.project ? `#project=${encodeURIComponent(this.project.name)}` : "";
    if (location.hash !== hash) history.replaceState(null, "", hash || location.pathname);
  }

  async openProject(name, { quiet = false } = {}) {
    const result = await api.get(`/api/projects/${encodeURIComponent(name)}`);
    if (!result.ok) { if (!quiet) this.status(result.error, "error"); return false; }
    this.openView(result.data, { project: result.data.project });
    this.status(`Opened ${result.data.project.file}.`);
    return true;
  }

  async openExample(name) {
    const result = await api.get(`/api/examples/${encodeURIComponent(name)}`);
    if (!result.ok) { this.status(result.error, "error"); return; }
    this.openView(result.data, { project: null, source: `${name}.chacra.json` });
    this.status(`Opened the example ${result.data.document.name}. Your edits are saved as a new project.`);
  }

  async newDocument() {
    const result = await api.post("/api/check", { document: D.emptyDocument() });
    if (!result.ok) { this.status(result.error, "error"); return; }
    this.openView(result.data, { project: null });
    this.status("A new character: draw its first part.");
  }

  async saveAs(name) {
    if (!this.store.doc.components.length) { this.status("Nothing to save yet: draw a part first.", "error"); return false; }
    const result = await api.post("/api/projects", { document: this.store.doc, name });
    if (!result.ok) { this.status(result.error, "error"); return false; }
    this.bindProject({ name: result.data.name, revision: result.data.revision, file: result.data.file });
    this.autosave.conflict = null; this.autosave.dirty = false;
    this.status(`Saved as ${result.data.file}.`, "ok");
    this.render();
    return true;
  }

  async saveNow() {
    if (!this.store.doc.components.length) { this.status("Nothing to save yet: draw a part first.", "error"); return; }
    this.autosave.dirty = true;
    if (await this.autosave.save()) this.status(`Saved ${this.project?.file || ""}.`, "ok");
  }

  openFile() { files.openCharacterFile(this); }

  async resolveConflict(choice) {
    const p = this.project;
    if (choice === "reload" && p) { await this.openProject(p.name); return; }
    if (choice === "copy") { await this.saveAs(`${p?.name || "copy"}-copy`); this.status("Saved your version as a copy.", "ok"); return; }
    if (choice === "overwrite") { this.autosave.dirty = true; if (await this.autosave.save({ force: true })) this.status(`Saved over ${p.file}.`, "ok"); }
  }
}

// ------------------------------------------------------------------ wiring

function wire(app) {
  const { ui, store } = app;
  store.on((type, detail) => {
    if (type === "error") { app.status(detail.message, "error"); app.render(); return; }
    if (type === "change") {
      app.clearError(); // an edit that went through: the last error is old news
      ui.feedback = new Map();
      ui.feedbackFloor = app.live.seq + 1;
      if (ui.selected && !D.component(store.doc, ui.selected)) ui.selected = null;
      if (!app.mechanismCurrent()) app.player.clear();
      app.autosave.changed();
      app.rememberSoon();
      if (detail.undo || detail.redo) ui.preview = null;
      app.render();
    }
    if (type === "load") { ui.feedback = new Map(); }
  });
  app.viewport.on(() => { renderOverlay(app); app.renderChrome(); app.placeBuildLabels(); });
  $("#traces").addEventListener("change", (event) => app.player.setTraces(event.target.checked));
  app.layers.mechanism.addEventListener("pointerover", (event) => {
    const group = event.target.closest?.("[data-body]");
    const body = group && app.player.scene?.bodies.find((b) => b.id === group.dataset.body);
    $("#hover-info").textContent = body ? app.player.describe(body) : "";
  });
  app.layers.mechanism.addEventListener("pointerout", () => { $("#hover-info").textContent = ""; });
  new ResizeObserver(() => app.viewport.apply()).observe(app.svg);

  document.querySelectorAll(".stage").forEach((b) => b.addEventListener("click", () => app.setStage(b.dataset.stage)));
  document.querySelectorAll(".tool[data-tool]").forEach((b) => b.addEventListener("click", () => app.setTool(b.dataset.tool)));
  document.querySelectorAll(".pose-toggle button").forEach((b) => b.addEventListener("click", () => app.setPose(b.dataset.pose)));
  $("#toggle-snap").addEventListener("click", () => app.toggleSnap());
  $("#fit-view").addEventListener("click", () => app.fit());
  $("#zoom-in").addEventListener("click", () => app.viewport.zoomCentre(1.25));
  $("#zoom-out").addEventListener("click", () => app.viewport.zoomCentre(0.8));
  $("#undo").addEventListener("click", () => app.undo());
  $("#redo").addEventListener("click", () => app.redo());
  $("#build").addEventListener("click", () => app.build());
  $("#open-gallery").addEventListener("click", () => dialogs.showGallery(app));
  $("#open-help").addEventListener("click", () => dialogs.showHelp(app));

  const name = $("#doc-name");
  const rename = () => {
    const value = name.value.trim();
    if (!value || value === store.doc.name) { name.value = store.doc.name; return; }
    app.commit(`rename the character`, (d) => { d.name = value; });
  };
  name.addEventListener("change", rename);
  name.addEventListener("keydown", (e) => { if (e.key === "Enter") name.blur(); });

  // menus
  document.querySelectorAll(".menu").forEach((menu) => {
    const button = menu.querySelector(".menu-button"), items = menu.querySelector(".menu-items");
    button.addEventListener("click", (event) => {
      event.stopPropagation();
      const open = items.hidden;
      document.querySelectorAll(".menu-items").forEach((m) => { m.hidden = true; });
      items.hidden = !open;
      button.setAttribute("aria-expanded", String(open));
    });
  });
  document.addEventListener("click", () => document.querySelectorAll(".menu-items").forEach((m) => { m.hidden = true; }));
  const actions = {
    new: () => app.newDocument(), projects: () => dialogs.showProjects(app), "open-file": () => files.openCharacterFile(app),
    download: () => files.downloadCharacter(app), "import-svg": () => files.importSvg(app), background: () => files.chooseBackground(app),
    gallery: () => dialogs.showGallery(app),
  };
  document.querySelectorAll("[data-action]").forEach((b) => { if (actions[b.dataset.action]) b.addEventListener("click", () => actions[b.dataset.action]()); });
  document.querySelectorAll(".menu-items [data-export]").forEach((b) => b.addEventListener("click", () => files.exportFile(app, b.dataset.export)));
  $("#status").addEventListener("click", (event) => { const c = event.target.closest("[data-conflict]"); if (c) app.resolveConflict(c.dataset.conflict); });

  // drag and drop: character files, SVG drawings, images
  const wrap = $("#canvas-wrap");
  wrap.addEventListener("dragover", (event) => event.preventDefault());
  wrap.addEventListener("drop", (event) => {
    event.preventDefault();
    const file = event.dataTransfer?.files?.[0];
    if (!file) return;
    if (file.name.endsWith(".svg") || file.type === "image/svg+xml") files.importSvg(app, file);
    else if (file.type.startsWith("image/")) files.chooseBackground(app, file);
    else files.openCharacterFile(app, file);
  });

  wirePanel(app);
}

function wirePanel(app) {
  const panel = app.panel;
  const { ui } = app;
  panel.addEventListener("click", (event) => {
    const stageGo = event.target.closest("[data-stage-go]");
    if (stageGo) { app.setStage(stageGo.dataset.stageGo); return; }
    const exportButton = event.target.closest("[data-export]");
    if (exportButton) { files.exportFile(app, exportButton.dataset.export); return; }
    const action = event.target.closest("[data-action]")?.dataset.action;
    const doc = app.store.doc;
    if (action) {
      const id = ui.selected;
      const focus = app.focusConnection();
      switch (action) {
        case "make-root": app.commit(`make ${id} the root`, (d) => D.setRoot(d, id)).then((ok) => ok && app.status(`${id} is the root now: it stays fixed and holds the motor.`)); return;
        case "edit-corners": app.setTool("vertices"); return;
        case "delete-part": app.deleteSelection(); return;
        case "reset-regions": if (focus) app.commit(`reset the regions of ${focus.parent} → ${focus.child}`, (d) => D.resetRegions(d, focus.parent, focus.child)); return;
        case "disconnect": if (focus) { ui.selectedConnection = focus; ui.selected = null; app.deleteSelection(); } return;
        case "brush-regions": app.setTool("brush"); return;
        case "reset-pose": if (id) app.commit(`put ${id} back in pose A`, (d) => D.resetPoseB(d, id)); return;
        case "build": app.build(); return;
        case "bg-fit": files.fitBackground(app); return;
        case "bg-remove": ui.background = null; app.render(); return;
        case "gallery": dialogs.showGallery(app); return;
        case "import-svg": files.importSvg(app); return;
        case "background": files.chooseBackground(app); return;
        default: return;
      }
    }
    const row = event.target.closest("li[data-item], li[data-report]");
    if (row && app.mechanismCurrent()) {
      const report = app.ui.mechanism.result.report;
      // the folded line of the bars outside the outline opens and closes (and shows them all); each of its lines shows its bar
      if (event.target.closest("summary")) { event.preventDefault(); ui.foldOpen = !ui.foldOpen; }
      const detail = row.dataset.detail;
      const source = row.dataset.item !== undefined ? `item-${row.dataset.item}${detail !== undefined ? `-${detail}` : ""}` : `conn-${row.dataset.report}`;
      let chosen = row.dataset.item !== undefined ? report.items[Number(row.dataset.item)]
        : report.connections.find((c) => `${c.parent}->${c.child}` === row.dataset.report);
      if (detail !== undefined) chosen = chosen.details[Number(detail)];
      app.highlight(ui.highlight?.source === source ? null : { source, parts: chosen.parts || [], pins: chosen.pins || [] });
      return;
    }
    const connection = event.target.closest("li[data-conn]");
    if (connection) { app.selectConnection({ parent: connection.dataset.parent, child: connection.dataset.child }); return; }
    const part = event.target.closest("li[data-part]");
    if (part && doc) app.select(part.dataset.part);
  });
  panel.addEventListener("change", (event) => {
    const target = event.target;
    const id = ui.selected;
    if (target.id === "part-name" && id) {
      const value = target.value.trim();
      if (!value || value === id) { target.value = id; return; }
      if (D.component(app.store.doc, value)) { app.status(`There is already a part named ${value}.`, "error"); target.value = id; return; }
      app.commit(`rename ${id} to ${value}`, (d) => D.rename(d, id, value)).then((ok) => { if (ok) { ui.selected = value; app.renderPanel(true); app.status(`Renamed ${id} to ${value}.`); } });
    } else if (target.id === "part-color" && id) {
      app.commit(`recolour ${id}`, (d) => D.setColor(d, id, target.value));
    } else if (target.dataset.poseField && id) {
      const inputs = [...panel.querySelectorAll("[data-pose-field]")].map((i) => Number(i.value));
      if (!inputs.every(Number.isFinite)) return;
      const t = { rotation_deg: inputs[0], translation: [inputs[1], inputs[2]] };
      const which = ui.pose;
      if (target.closest(".triple")?.querySelector("[data-frame=parent]")) {
        app.commit(`set pose B of ${id}`, (d) => D.setRelativeMotion(d, id, t));
      } else {
        app.commit(`set pose ${which.toUpperCase()} of ${id}`, (d) => D.movePose(d, id, which, g.compose(t, g.inverse(D.pose(d, id, which)))));
      }
    } else if (target.dataset.option) {
      app.setOptionFromField(target);
    } else if (target.id === "brush-erase") {
      ui.brushErase = target.checked;
    } else if (target.id === "bg-width") {
      files.setBackgroundWidth(app, Number(target.value));
    }
  });
  panel.addEventListener("input", (event) => {
    if (event.target.id === "brush-size") {
      ui.brushRadius = Number(event.target.value);
      const shown = panel.querySelector("#brush-size-value");
      if (shown) shown.textContent = `${ui.brushRadius * 2} mm`;
      app.renderOverlaySoon();
    }
    if (event.target.id === "bg-opacity" && ui.background) { ui.background.opacity = Number(event.target.value); app.renderSoon(); }
  });
  panel.addEventListener("keydown", (event) => { if (event.key === "Enter" && event.target.matches("input")) event.target.blur(); });
  panel.addEventListener("focusout", () => setTimeout(() => { if (app.panelStale) app.renderPanel(); }, 0));
}

async function boot() {
  const app = new App();
  window.chacra = app; // for the browser tests and the benchmark
  wire(app);
  installPointer(app);
  installKeys(app);
  app.viewport.apply();
  app.live.connect();
  const session = await api.get("/api/session");
  if (!session.ok) {
    app.status(session.error, "error");
    app.store.load({ document: D.emptyDocument(), unconnected: [], complete: false, connections: [] });
    app.render();
    return;
  }
  app.session = session.data;
  const table = await api.get("/api/options");
  if (table.ok) app.optionTable = table.data.options;
  const wanted = /#project=([^&]+)/.exec(location.hash);
  const initial = session.data.initial;
  const linked = Boolean(wanted && await app.openProject(decodeURIComponent(wanted[1])));
  const reopened = !linked && await app.reopenLast(initial);
  if (!linked && !reopened) {
    app.openView(initial, { project: initial.project, source: initial.project?.file || `${initial.document.name}` });
    app.status(initial.project ? `Opened ${initial.project.file} from the projects folder.` : `Opened ${initial.document.name}. Draw, connect, pose and build.`);
  }
  app.restore();
  document.body.dataset.ready = "true";
  let seen = false;
  try { seen = localStorage.getItem("chacra.help.seen") === "1"; } catch { seen = false; }
  if (!seen && !reopened) dialogs.showHelp(app, true); // a reload goes on where it was: no welcome again
}

boot();
