// The built mechanism over the character, coloured by building block, and its motion: play, pause, scrub.
import { el } from "./scene.js";
import { pathData } from "./geometry.js";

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
    this.pins = [];
    this.onFirstFrame = null;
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
    this.groups = []; this.pins = [];
    for (const body of scene.bodies) {
      const group = el("g", { class: `mech ${body.role}`, "data-body": body.id, "data-role": body.role }, this.layer);
      el("path", { class: "mech-body", d: pathData(body.shape), fill: body.fill, stroke: body.edge, "fill-opacity": body.opacity }, group);
      for (const pin of body.pins) {
        this.pins.push(el("circle", { class: `mech-pin${pin.motor ? " motor" : ""}`, cx: pin.at[0], cy: pin.at[1], r: 2, "data-motor": pin.motor ? "1" : null }, group));
      }
      this.groups.push([group, this.poses[body.id]]);
    }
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
    this.resizePins();
    this.show(0);
    this.bar.hidden = false;
  }

  clear() {
    this.pause();
    this.layer.replaceChildren();
    this.groups = []; this.pins = [];
    this.loaded = false;
    this.bar.hidden = true;
  }

  resizePins() {
    const s = this.app.viewport.scale;
    const r = Math.min(Math.max(2, 3.5 / s), 9 / s);
    for (const pin of this.pins) pin.setAttribute("r", pin.dataset.motor ? r * 1.6 : r);
  }

  show(step, keepPosition = false) {
    if (!this.loaded) return;
    this.step = Math.max(0, Math.min(this.steps - 1, Math.round(step)));
    if (!keepPosition) this.position = this.step;
    for (const [group, rows] of this.groups) {
      const row = rows[this.step];
      group.setAttribute("transform", `translate(${row[1]} ${row[2]}) rotate(${row[0]})`);
    }
    this.slider.value = String(this.step);
    const angle = this.scene.motion.motor_deg[this.step];
    this.readout.textContent = `motor ${angle.toFixed(0)}°`;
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
