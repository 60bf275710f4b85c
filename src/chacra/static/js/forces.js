// What the motor must give and what the parts go through, shown in Build: the torque curve under the player
// (its cursor at the player's motor angle), and the parts coloured by their play or the bars by their load.
import { el } from "./scene.js";

/** The colour modes of the built parts: their building blocks, their play, their load. */
export const COLOURINGS = ["parts", "play", "load"];

// a sequential ramp, pale (little) to deep (much): readable on the paper background and in grey print
const RAMP = [[0, [255, 240, 178]], [0.3, [253, 178, 76]], [0.6, [232, 86, 48]], [0.82, [166, 22, 64]], [1, [84, 14, 70]]];
/** The fill of a body the mode says nothing about (in the load view: a part that is not a bar). */
export const NO_VALUE_FILL = "#e9e3d9";

/** The ramp's colour at t in [0, 1] (clamped), as #rrggbb. */
export function rampColour(t) {
  const x = Math.max(0, Math.min(1, Number.isFinite(t) ? t : 0));
  let i = 1;
  while (i < RAMP.length - 1 && RAMP[i][0] < x) i += 1;
  const [t0, c0] = RAMP[i - 1], [t1, c1] = RAMP[i];
  const f = t1 > t0 ? (x - t0) / (t1 - t0) : 0;
  return `#${c0.map((v, k) => Math.round(v + (c1[k] - v) * f).toString(16).padStart(2, "0")).join("")}`;
}

const GRADIENT = `linear-gradient(to right, ${RAMP.map(([t, c]) => `rgb(${c.join(",")}) ${t * 100}%`).join(", ")})`;

function fixed(value, digits) { return Number(value).toFixed(digits); }

/** Digits that show a scale's values apart (0.54 N, 5.5 mm, 12 N). */
function digitsFor(largest) { return largest >= 10 ? 0 : largest >= 1 ? 1 : 2; }

/** A body's value in a colour mode (play in mm, load in N), or null when the mode says nothing of it. */
export function valueOf(motor, mode, id) {
  if (!motor || motor.locked) return null;
  if (mode === "play") return motor.parts?.[id]?.play_mm ?? null;
  if (mode === "load") return motor.bars?.[id]?.load_n ?? null;
  return null;
}

/** The end of a mode's scale (never 0, so that a mechanism without play still gets a scale). */
export function scaleEnd(motor, mode) {
  const end = mode === "play" ? motor?.largest_play_mm : motor?.largest_load_n;
  return end > 0 ? end : 1;
}

/** What hovering a part tells in a colour mode, after its name (``play 1.22 mm``, ``load 0.54 N ...``). */
export function describeForces(motor, mode, id) {
  if (!motor || motor.locked || mode === "parts") return "";
  if (mode === "play") {
    const part = motor.parts?.[id];
    return part ? `play ${fixed(part.play_mm, 2)} mm · ${fixed(part.mass_g, 1)} g` : "";
  }
  const bar = motor.bars?.[id];
  if (!bar) return "not a bar: its load is not shown";
  const safety = bar.buckling_safety == null ? "never in compression" : `buckling safety ${fixed(bar.buckling_safety, 0)}×`;
  return `pulled ${fixed(bar.max_tension_n, 2)} N, pushed ${fixed(bar.max_compression_n, 2)} N · ${safety}`;
}

/** The torque curve under the player: motor torque with friction and against gravity alone, N*mm per motor angle. */
export class TorqueChart {
  constructor(root, peakLabel = null) {
    this.root = root;
    this.peakLabel = peakLabel;
    this.motor = null;
  }

  /** Draw the curves of ``motor`` (the build report's motor figures); hidden when the motor cannot turn it. */
  load(motor) {
    this.motor = motor;
    const root = this.root;
    root.replaceChildren();
    const curve = motor && !motor.locked && Array.isArray(motor.torque_nmm) && motor.torque_nmm.length > 1;
    root.hidden = !curve;
    root.dataset.peak = curve ? String(motor.peak_torque_nmm) : "";
    if (this.peakLabel) this.peakLabel.textContent = "";
    if (!curve) return;
    const torque = motor.torque_nmm, gravity = motor.gravity_torque_nmm, degrees = motor.motor_deg;
    const high = Math.max(0, ...torque, ...gravity), low = Math.min(0, ...torque, ...gravity);
    const span = high - low || 1;
    this.top = high + span * 0.08; this.bottom = low - span * 0.04;
    const height = 100, y = (v) => ((this.top - v) / (this.top - this.bottom)) * height;
    this.y = y;
    // x in motor degrees (0..360): the chart spans the same width as the scrub slider above it
    const svg = el("svg", { class: "torque-plot", viewBox: `0 0 360 ${height}`, preserveAspectRatio: "none",
      "aria-label": "Motor torque over one turn" }, root);
    el("line", { class: "torque-zero", x1: 0, x2: 360, y1: y(0), y2: y(0) }, svg);
    const line = (values) => values.map((v, i) => `${i ? "L" : "M"}${fixed(degrees[i], 2)} ${fixed(y(v), 2)}`).join("");
    el("path", { class: "torque-gravity", d: line(gravity), "data-curve": "gravity" }, svg);
    el("path", { class: "torque-friction", d: line(torque), "data-curve": "torque" }, svg);
    this.cursor = el("line", { class: "torque-cursor", x1: 0, x2: 0, y1: 0, y2: height, "data-cursor": "" }, svg);
    // labels and the moving dot are HTML, so that they keep their shape however wide the chart is
    // the peak is marked on the curve and named beside the chart (a label on the curve would hide the cursor)
    const peakStep = torque.indexOf(Math.max(...torque));
    const mark = document.createElement("i");
    mark.className = "torque-peak-mark";
    mark.title = `peak ${fixed(motor.peak_torque_nmm, 1)} N·mm at ${fixed(motor.peak_motor_deg, 0)}°`;
    mark.style.left = `${(degrees[peakStep] / 360) * 100}%`;
    mark.style.top = `${(y(torque[peakStep]) / height) * 100}%`;
    root.appendChild(mark);
    if (this.peakLabel) this.peakLabel.textContent = mark.title;
    // the zero line is labelled: below it gravity drives the motor (it brakes rather than pushes)
    const zero = document.createElement("span");
    zero.className = "torque-scale";
    zero.textContent = "0";
    zero.title = "below this line gravity turns the mechanism: the motor holds it back";
    zero.style.top = `${(y(0) / height) * 100}%`;
    root.appendChild(zero);
    this.dot = document.createElement("i");
    this.dot.className = "torque-dot";
    root.appendChild(this.dot);
    this.heightUnits = height;
  }

  /** Put the cursor at ``step`` (the player's): returns the torque there, N*mm (null without a curve). */
  show(step) {
    const motor = this.motor;
    if (!motor || this.root.hidden || !this.cursor) return null;
    const i = Math.max(0, Math.min(motor.torque_nmm.length - 1, step));
    const x = motor.motor_deg[i];
    this.cursor.setAttribute("x1", x); this.cursor.setAttribute("x2", x);
    this.root.dataset.cursorDeg = String(x);
    this.dot.style.left = `${(x / 360) * 100}%`;
    this.dot.style.top = `${(this.y(motor.torque_nmm[i]) / this.heightUnits) * 100}%`;
    return { torque: motor.torque_nmm[i], gravity: motor.gravity_torque_nmm[i] };
  }
}

/** The colour legend over the canvas: the scale of play (mm) or load (N) with its ends, or nothing. */
export function renderLegend(node, motor, mode) {
  node.replaceChildren();
  node.dataset.mode = mode;
  if (mode === "parts" || !motor || motor.locked) { node.hidden = true; return; }
  node.hidden = false;
  const end = scaleEnd(motor, mode), digits = digitsFor(end), unit = mode === "play" ? "mm" : "N";
  const title = document.createElement("div");
  title.className = "legend-title";
  title.textContent = mode === "play" ? "Play: how far each part can wander from its pose through the pin clearance"
    : "Load: the largest pull or push along each bar";
  const bar = document.createElement("div");
  bar.className = "legend-ramp"; bar.style.background = GRADIENT;
  const ticks = document.createElement("div");
  ticks.className = "legend-ticks";
  for (const t of [0, 0.5, 1]) {
    const tick = document.createElement("span");
    tick.textContent = `${fixed(end * t, digits)}${t === 1 ? ` ${unit}` : ""}`;
    tick.style.left = `${t * 100}%`;
    tick.dataset.tick = String(t);
    ticks.appendChild(tick);
  }
  node.append(title, bar, ticks);
  const note = document.createElement("div");
  note.className = "legend-note";
  if (mode === "play") {
    const worst = motor.worst_play;
    note.textContent = worst ? `most: ${worst.body}, ${fixed(worst.play_mm, 2)} mm` : "";
  } else {
    const [id, bar0] = Object.entries(motor.bars || {}).sort((a, b) => b[1].load_n - a[1].load_n)[0] || [];
    const swatch = document.createElement("i");
    swatch.style.background = NO_VALUE_FILL;
    note.append(swatch, document.createTextNode(` not a bar${id ? ` · most: ${id}, ${fixed(bar0.load_n, digits + 1)} N` : ""}`));
  }
  node.appendChild(note);
}

/** The fill of a body in a colour mode: its ramp colour, or null (keep its own) in the parts mode. */
export function fillOf(motor, mode, id) {
  if (mode === "parts" || !motor || motor.locked) return null;
  const value = valueOf(motor, mode, id);
  return value == null ? NO_VALUE_FILL : rampColour(value / scaleEnd(motor, mode));
}
