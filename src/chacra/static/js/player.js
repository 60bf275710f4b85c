// The built mechanism over the character, coloured by building block, and its motion: play, pause, scrub.
import { el } from "./scene.js";
import { pathData } from "./geometry.js";
import { COLOURINGS, TorqueChart, describeForces, fillOf, renderLegend } from "./forces.js";

/** A body-frame point placed by a pose row [rotation_deg, tx, ty]. */
export function place(point, row) {
  const a = (row[0] * Math.PI) / 180, c = Math.cos(a), s = Math.sin(a);
  return [c * point[0] - s * point[1] + row[1], s * point[0] + c * point[1] + row[2]];
}

/** What hovering a built part tells: its name, its building block and its plywood layer. */
export function describeBody(body) {
  const layer = body.layer === null || body.layer === undefined ? "no layer yet" : `layer ${body.layer}`;
  return `${body.id} · ${body.label} · ${layer}`;
}

/** What the cut sheets cut beyond a part's sketch: its tabs and bosses, and how the part is cut. */
export function describeCut(body) {
  const cut = body?.cut;
  if (!cut) return "";
  const tabs = cut.widened.filter((w) => w.outside).map((w) => w.pin);
  const bosses = cut.widened.filter((w) => !w.outside).map((w) => w.pin);
  const words = [];
  if (tabs.length) words.push(`cut with a tab carrying ${tabs.join(", ")} beyond the drawing`);
  if (bosses.length) words.push(`${words.length ? "a boss" : "cut with a boss"} around ${bosses.join(", ")}`);
  if (cut.slots.length) words.push(`${cut.slots.length} clearance slot${cut.slots.length > 1 ? "s" : ""}`);
  return words.join(", ");
}

/**
 * A character part as it is cut, over its sketch: what the cut adds (a lever's tab, a boss) filled in the
 * part's colour, the outline as cut dashed, and its clearance slots. In the body's group: it moves with the part.
 */
function drawCut(body, group) {
  const cut = el("g", { class: "mech-cut", "data-cut": body.id }, group);
  // the outline as cut less the sketch (even-odd): only what the cut adds is filled, the sketch is not covered twice
  el("path", { class: "mech-tab", d: `${pathData(body.cut.outline)} ${pathData(body.shape)}`, "fill-rule": "evenodd",
    fill: body.fill, stroke: "none", "fill-opacity": Math.max(body.opacity, 0.75), "data-fill": body.fill }, cut);
  el("path", { class: "mech-cut-edge", d: pathData(body.cut.outline), fill: "none", stroke: body.edge }, cut);
  for (const slot of body.cut.slots) el("path", { class: "mech-slot", d: pathData(slot), stroke: body.edge }, cut);
  const title = el("title", {}, cut);
  title.textContent = `${body.id} as cut: ${describeCut(body)}`;
}

export class Player {
  constructor(app) {
    this.app = app;
    this.layer = app.layers.mechanism;
    this.bar = document.getElementById("player");
    this.slider = document.getElementById("scrub");
    this.readout = document.getElementById("motor-angle");
    this.marks = document.getElementById("scrub-marks");
    this.speed = document.getElementById("speed");
    this.loaded = false;
    this.playing = false;
    this.step = 0;
    this.position = 0;
    this.groups = [];
    this.cutEdges = [];
    this.pins = [];
    this.onFirstFrame = null;
    this.motor = null;
    this.colouring = "parts";
    this.chart = new TorqueChart(document.getElementById("torque"), document.getElementById("torque-peak"));
    this.torqueValue = document.getElementById("torque-value");
    this.colourCard = document.getElementById("colouring");
    this.legend = document.getElementById("force-legend");
    this.colourCard.querySelectorAll("[data-colouring]").forEach((button) =>
      button.addEventListener("click", () => this.setColouring(button.dataset.colouring)));
    document.getElementById("play").addEventListener("click", () => this.toggle());
    this.slider.addEventListener("input", () => { this.pause(); this.show(Number(this.slider.value)); });
    app.viewport.on(() => this.resizePins());
  }

  load(scene, report) {
    this.scene = scene;
    this.report = report;
    this.steps = scene.motion.steps;
    this.poses = scene.motion.poses;
    this.layer.replaceChildren();
    this.groups = []; this.pins = []; this.labels = []; this.cutEdges = [];
    const outside = new Set((report?.items || []).filter((i) => i.kind === "outside").flatMap((i) => i.parts));
    this.traceGroup = el("g", { class: "mech-traces", "data-traces": "" }, this.layer);
    this.traceGroup.style.display = this.tracesOn() ? "" : "none";
    let motor = null;
    for (const body of scene.bodies) {
      const classes = ["mech", body.role];
      if (outside.has(body.id)) classes.push("outside");
      const group = el("g", { class: classes.join(" "), "data-body": body.id, "data-role": body.role,
        "data-layer": body.layer ?? "" }, this.layer);
      el("path", { class: "mech-body", d: pathData(body.shape), fill: body.fill, stroke: body.edge, "fill-opacity": body.opacity,
        "data-fill": body.fill, "data-opacity": body.opacity }, group);
      const title = el("title", {}, group);
      title.textContent = describeBody(body);
      if (body.cut) drawCut(body, group);
      for (const pin of body.pins) {
        this.pins.push(el("circle", { class: `mech-pin${pin.motor ? " motor" : ""}`, cx: pin.at[0], cy: pin.at[1], r: 2,
          "data-motor": pin.motor ? "1" : null, "data-joint": pin.joint }, group));
        if (pin.motor) motor = { body, pin };
      }
      this.groups.push([group, this.poses[body.id]]);
    }
    // the outlines as cut again above every part (thin, dashed): a lever's tab is seen where a bar covers it
    this.cutEdges = [];
    for (const body of scene.bodies.filter((b) => b.cut)) {
      const edge = el("path", { class: "mech-cut-over", d: pathData(body.cut.outline), stroke: body.edge, "data-cut-over": body.id }, this.layer);
      this.cutEdges.push([edge, this.poses[body.id]]);
    }
    // the motor, drawn above every part so that it is always seen: a ring in the motor's colour
    this.motorMark = null;
    if (motor) {
      const group = el("g", { class: "mech-motor", "data-motor-mark": "" }, this.layer);
      this.motorRings = [el("circle", { class: "motor-ring", cx: motor.pin.at[0], cy: motor.pin.at[1], r: 6, stroke: scene.motor_color }, group),
        el("circle", { class: "motor-dot", cx: motor.pin.at[0], cy: motor.pin.at[1], r: 3, fill: scene.motor_color }, group)];
      const title = el("title", {}, group);
      title.textContent = `the motor (pin ${motor.pin.joint}), on ${motor.body.id}`;
      this.motorMark = [group, this.poses[motor.body.id]];
    }
    this.tracesDrawn = false;
    if (this.tracesOn()) this.drawTraces();
    this.loaded = true;
    this.slider.max = String(this.steps - 1);
    this.marks.replaceChildren();
    const b = report?.motor_deg_at_pose_b;
    if (typeof b === "number") {
      const mark = document.createElement("span");
      mark.className = "scrub-mark"; mark.textContent = "B";
      mark.title = `pose B at motor angle ${b.toFixed(1)}°`;
      mark.style.left = `${(b / 360) * 100}%`;
      this.marks.appendChild(mark);
    }
    const a = document.createElement("span");
    a.className = "scrub-mark"; a.textContent = "A"; a.style.left = "0%"; a.title = "pose A";
    this.marks.appendChild(a);
    this.motor = report?.motor || null;
    this.chart.load(this.motor);
    this.torqueValue.textContent = this.motor?.locked ? "the motor cannot turn it: see the report" : "";
    this.colourCard.hidden = !this.motor || Boolean(this.motor.locked);
    this.setColouring(this.colouring);
    this.resizePins();
    this.show(0);
    this.highlight(this.app.ui.highlight);
    this.bar.hidden = false;
  }

  /** Colour the parts by building block (``parts``), by their play (``play``) or the bars by their load (``load``). */
  setColouring(mode) {
    this.colouring = COLOURINGS.includes(mode) ? mode : "parts";
    this.colourCard.querySelectorAll("[data-colouring]").forEach((button) => {
      const on = button.dataset.colouring === this.colouring;
      button.classList.toggle("active", on);
      button.setAttribute("aria-pressed", String(on));
    });
    this.layer.dataset.colouring = this.colouring;
    for (const [group] of this.groups) {
      const path = group.querySelector(".mech-body");
      const fill = fillOf(this.motor, this.colouring, group.dataset.body);
      path.setAttribute("fill", fill ?? path.dataset.fill);
      // coloured by a figure, every part is seen whole: the building blocks' see-through look would mix the colours
      path.setAttribute("fill-opacity", fill ? 0.92 : path.dataset.opacity);
      // a tab is of the part: coloured with it
      const tab = group.querySelector(".mech-tab");
      if (tab) tab.setAttribute("fill", fill ?? tab.dataset.fill);
      group.querySelector(":scope > title").textContent = this.describe(this.scene.bodies.find((b) => b.id === group.dataset.body));
    }
    renderLegend(this.legend, this.motor, this.colouring);
  }

  /** What hovering a built part tells: its name, block and layer, and in the play or load view its figure. */
  describe(body) {
    if (!body) return "";
    const forces = describeForces(this.motor, this.colouring, body.id);
    const cut = describeCut(body);
    return [describeBody(body), cut, forces].filter(Boolean).join(" · ");
  }

  tracesOn() { return Boolean(document.getElementById("traces")?.checked); }

  /** The paths of every pin that moves over one turn (faint, dashed), under the parts. */
  drawTraces() {
    this.tracesDrawn = true;
    this.traceGroup.replaceChildren();
    const seen = [];
    for (const body of this.scene.bodies) {
      const rows = this.poses[body.id];
      for (const pin of body.pins) {
        const path = rows.map((row) => place(pin.at, row));
        const xs = path.map((p) => p[0]), ys = path.map((p) => p[1]);
        if (Math.max(...xs) - Math.min(...xs) < 0.5 && Math.max(...ys) - Math.min(...ys) < 0.5) continue;
        if (seen.some((other) => other.every((p, i) => Math.abs(p[0] - path[i][0]) < 0.5 && Math.abs(p[1] - path[i][1]) < 0.5))) continue;
        seen.push(path);
        el("path", { class: "mech-trace", d: pathData(path.filter((_, i) => i % 2 === 0)), stroke: body.edge, "data-trace": pin.joint }, this.traceGroup);
      }
    }
  }

  setTraces(on) {
    if (!this.traceGroup) return;
    if (on && !this.tracesDrawn) this.drawTraces(); // drawn the first time they are asked for
    this.traceGroup.style.display = on ? "" : "none";
  }

  /** Highlight parts and pins (a report row clicked): everything else is dimmed. */
  highlight(what) {
    if (!this.loaded) return;
    const parts = new Set(what?.parts || []), pins = new Set(what?.pins || []);
    const any = parts.size || pins.size;
    this.layer.classList.toggle("highlighting", Boolean(any));
    for (const [group] of this.groups) {
      const hit = parts.has(group.dataset.body) || [...group.querySelectorAll("[data-joint]")].some((p) => pins.has(p.dataset.joint));
      group.classList.toggle("highlight", Boolean(any) && hit);
    }
    for (const pin of this.pins) pin.classList.toggle("highlight", pins.has(pin.dataset.joint));
    for (const [edge] of this.cutEdges || []) edge.classList.toggle("highlight", Boolean(any) && parts.has(edge.dataset.cutOver));
  }

  clear() {
    this.pause();
    this.layer.replaceChildren();
    this.groups = []; this.pins = []; this.cutEdges = []; this.motorMark = null; this.motorRings = null;
    this.loaded = false;
    this.bar.hidden = true;
    this.colourCard.hidden = true;
    this.motor = null;
    this.chart.load(null);
  }

  resizePins() {
    const s = this.app.viewport.scale;
    const r = Math.min(Math.max(2, 3.5 / s), 9 / s);
    for (const pin of this.pins) pin.setAttribute("r", pin.classList.contains("highlight") ? r * 2 : pin.dataset.motor ? r * 1.6 : r);
    if (this.motorRings) { this.motorRings[0].setAttribute("r", 11 / s); this.motorRings[1].setAttribute("r", 5 / s); }
  }

  show(step, keepPosition = false) {
    if (!this.loaded) return;
    this.step = Math.max(0, Math.min(this.steps - 1, Math.round(step)));
    if (!keepPosition) this.position = this.step;
    for (const [group, rows] of this.groups) {
      const row = rows[this.step];
      group.setAttribute("transform", `translate(${row[1]} ${row[2]}) rotate(${row[0]})`);
    }
    for (const [edge, rows] of this.cutEdges) {
      const row = rows[this.step];
      edge.setAttribute("transform", `translate(${row[1]} ${row[2]}) rotate(${row[0]})`);
    }
    if (this.motorMark) {
      const row = this.motorMark[1][this.step];
      this.motorMark[0].setAttribute("transform", `translate(${row[1]} ${row[2]}) rotate(${row[0]})`);
    }
    this.app.placeBuildLabels?.(this.step);
    this.slider.value = String(this.step);
    const angle = this.scene.motion.motor_deg[this.step];
    this.readout.textContent = `motor ${angle.toFixed(0)}°`;
    const torque = this.chart.show(this.step);
    if (torque) this.torqueValue.textContent = `torque ${torque.torque.toFixed(1)} N·mm (gravity only ${torque.gravity.toFixed(1)})`;
  }

  play() {
    if (!this.loaded || this.playing) return;
    this.playing = true;
    this.bar.classList.add("playing");
    this.app.svg.dataset.playing = "true";
    let last = performance.now();
    const tick = (now) => {
      if (!this.playing) return;
      const seconds = Number(this.speed.value) || 6;
      this.position = (this.position + ((now - last) / 1000 / seconds) * this.steps) % this.steps;
      last = now;
      this.show(Math.floor(this.position), true);
      if (this.onFirstFrame) { const done = this.onFirstFrame; this.onFirstFrame = null; done(); }
      this.frame = requestAnimationFrame(tick);
    };
    this.frame = requestAnimationFrame(tick);
  }

  pause() {
    this.playing = false;
    this.bar.classList.remove("playing");
    this.app.svg.dataset.playing = "false";
    if (this.frame) cancelAnimationFrame(this.frame);
  }

  toggle() { if (this.playing) this.pause(); else this.play(); }
}
