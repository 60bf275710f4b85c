// Pan and zoom: world millimetres (y up) to screen pixels, and the grid.
import { bounds } from "./geometry.js";

const NS = "http://www.w3.org/2000/svg";
const STEPS = [1, 2, 5];

export class Viewport {
  constructor(svg, world, grid) {
    this.svg = svg; this.world = world; this.grid = grid;
    this.scale = 2; this.ox = 200; this.oy = 400;
    this.listeners = new Set();
  }

  on(listener) { this.listeners.add(listener); }

  size() { const r = this.svg.getBoundingClientRect(); return { width: r.width, height: r.height, left: r.left, top: r.top }; }

  toScreen(p) { return [this.ox + this.scale * p[0], this.oy - this.scale * p[1]]; }
  toWorld(s) { return [(s[0] - this.ox) / this.scale, (this.oy - s[1]) / this.scale]; }

  /** The screen point of a mouse event, relative to the canvas. */
  eventPoint(event) { const r = this.svg.getBoundingClientRect(); return [event.clientX - r.left, event.clientY - r.top]; }
  eventWorld(event) { return this.toWorld(this.eventPoint(event)); }

  /** Grid spacing in mm: the smallest 1-2-5 step at least 12 px apart. */
  gridStep() {
    for (let exponent = -1; exponent < 5; exponent++) {
      for (const step of STEPS) {
        const mm = step * 10 ** exponent;
        if (mm * this.scale >= 12) return mm;
      }
    }
    return 10000;
  }

  snap(p) { const step = this.gridStep(); return [Math.round(p[0] / step) * step, Math.round(p[1] / step) * step]; }

  zoomAt(screen, factor) {
    const before = this.toWorld(screen);
    this.scale = Math.min(60, Math.max(0.05, this.scale * factor));
    this.ox = screen[0] - this.scale * before[0];
    this.oy = screen[1] + this.scale * before[1];
    this.apply();
  }

  zoomCentre(factor) { const { width, height } = this.size(); this.zoomAt([width / 2, height / 2], factor); }

  pan(dx, dy) { this.ox += dx; this.oy += dy; this.apply(); }

  /** Fit world points in view with a margin (px). */
  fit(points, margin = 60) {
    const { width, height } = this.size();
    if (!points.length || width < 10 || height < 10) {
      this.scale = 2; this.ox = width / 2; this.oy = height / 2; this.apply(); return;
    }
    const b = bounds(points);
    const w = Math.max(b.x1 - b.x0, 20), h = Math.max(b.y1 - b.y0, 20);
    this.scale = Math.min(30, Math.max(0.05, Math.min((width - 2 * margin) / w, (height - 2 * margin) / h)));
    const cx = (b.x0 + b.x1) / 2, cy = (b.y0 + b.y1) / 2;
    this.ox = width / 2 - this.scale * cx;
    this.oy = height / 2 + this.scale * cy;
    this.apply();
  }

  apply() {
    const s = this.scale;
    this.world.setAttribute("transform", `matrix(${s} 0 0 ${-s} ${this.ox} ${this.oy})`);
    this.drawGrid();
    for (const listener of this.listeners) listener();
  }

  drawGrid() {
    const { width, height } = this.size();
    const step = this.gridStep();
    const major = step * 5;
    const [x0, y1] = this.toWorld([0, 0]);
    const [x1, y0] = this.toWorld([width, height]);
    let minor = "", majorPath = "";
    const lines = (spacing, skip) => {
      let d = "";
      for (let x = Math.ceil(x0 / spacing) * spacing; x <= x1; x += spacing) {
        if (skip && Math.abs(x / skip - Math.round(x / skip)) < 1e-6) continue;
        const sx = Math.round(this.toScreen([x, 0])[0]) + 0.5;
        d += `M${sx} 0V${height}`;
      }
      for (let y = Math.ceil(y0 / spacing) * spacing; y <= y1; y += spacing) {
        if (skip && Math.abs(y / skip - Math.round(y / skip)) < 1e-6) continue;
        const sy = Math.round(this.toScreen([0, y])[1]) + 0.5;
        d += `M0 ${sy}H${width}`;
      }
      return d;
    };
    minor = lines(step, major);
    majorPath = lines(major, 0);
    const [ax, ay] = this.toScreen([0, 0]);
    const axis = `M${Math.round(ax) + 0.5} 0V${height}M0 ${Math.round(ay) + 0.5}H${width}`;
    this.grid.innerHTML = "";
    for (const [cls, d] of [["grid-minor", minor], ["grid-major", majorPath], ["grid-axis", axis]]) {
      const path = document.createElementNS(NS, "path");
      path.setAttribute("class", cls); path.setAttribute("d", d);
      this.grid.appendChild(path);
    }
  }
}
