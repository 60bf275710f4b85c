// Mouse and pen on the canvas: drawing, moving, rotating, corners, connecting, brushing, posing, panning.
import * as g from "./geometry.js";
import * as D from "./doc.js";
import * as api from "./api.js";
import { pivotWorld } from "./scene.js";

const CLICK_PX = 4;
/**
 * Dragging this close to the canvas's edge (px) pans the view towards it, faster the closer, but only while the
 * pointer moves: slowly (at most EDGE_SPEED px/s), at most EDGE_MAX_PX in one drag, and not at all while it rests.
 */
const EDGE_PX = 36;
const EDGE_SPEED = 150; // px per second with the pointer at the very edge, moving
const EDGE_MOVE_MS = 40; // one pointer move counts for at most this long: a pointer at rest pans nothing
const EDGE_MAX_PX = 300; // the most the view pans in one drag
const AUTO_PAN = new Set(["move", "rotate", "vertex", "freehand", "brush"]);

/** How far to pan for a pointer move at `screen`, `ms` after the last, on a canvas of `size` (0, 0 away from the edges). */
export function edgePan(screen, size, ms = 16) {
  const push = (position, length) => {
    if (position < EDGE_PX) return Math.min(1, (EDGE_PX - position) / EDGE_PX);
    if (position > length - EDGE_PX) return -Math.min(1, (position - (length - EDGE_PX)) / EDGE_PX);
    return 0;
  };
  const step = EDGE_SPEED * Math.min(Math.max(ms, 0), EDGE_MOVE_MS) / 1000;
  return [push(screen[0], size.width) * step, push(screen[1], size.height) * step];
}

export function installPointer(app) {
  const svg = app.svg;
  const vp = app.viewport;
  const ui = app.ui;

  svg.addEventListener("contextmenu", (event) => event.preventDefault());
  svg.addEventListener("wheel", (event) => {
    event.preventDefault();
    const factor = Math.exp(-event.deltaY * (event.deltaMode === 1 ? 0.05 : 0.0018));
    vp.zoomAt(vp.eventPoint(event), factor);
  }, { passive: false });

  svg.addEventListener("pointerdown", (event) => {
    svg.focus({ preventScroll: true });
    if (ui.gesture) return;
    const screen = vp.eventPoint(event);
    const world = vp.toWorld(screen);
    if (event.button === 1 || event.button === 2) { begin(event, panGesture(app, screen)); return; }
    if (event.button !== 0) return;
    const gesture = pick(app, event, screen, world);
    if (gesture) begin(event, gesture);
  });

  svg.addEventListener("pointermove", (event) => {
    const screen = vp.eventPoint(event);
    ui.pointerWorld = vp.toWorld(screen);
    app.showCoordinates(ui.pointerWorld);
    if (ui.gesture) {
      // strokes keep every point the mouse went through; drags only need where it is now
      const events = ui.gesture.points && event.getCoalescedEvents ? event.getCoalescedEvents() : [event];
      for (const e of events.length ? events : [event]) ui.gesture.move?.(e, vp.eventPoint(e));
      if (ui.gesture?.live) ui.gesture.live(event);
      app.renderSoon();
      if (AUTO_PAN.has(ui.gesture.type)) autoPan(app, event, screen);
      return;
    }
    hover(app, event);
    if (ui.polygon || (ui.stage === "connect" && ui.tool === "brush")) app.renderOverlaySoon();
  });

  const finish = (event, cancelled) => {
    const gesture = ui.gesture;
    if (!gesture) return;
    ui.gesture = null;
    try { svg.releasePointerCapture(event.pointerId); } catch { /* already released */ }
    if (cancelled) gesture.cancel?.(); else gesture.up?.(event, vp.eventPoint(event));
    app.setCursor(null);
    app.render();
  };
  svg.addEventListener("pointerup", (event) => finish(event, false));
  svg.addEventListener("pointercancel", (event) => finish(event, true));
  svg.addEventListener("pointerleave", () => { ui.pointerWorld = ui.gesture ? ui.pointerWorld : null; app.renderOverlaySoon(); });

  svg.addEventListener("dblclick", (event) => {
    if (ui.stage === "sketch" && ui.tool === "polygon") { closePolygon(app); return; }
    const part = event.target.closest?.("[data-part]")?.dataset.part;
    if (ui.stage === "sketch" && part) { ui.selected = part; app.setTool("vertices"); }
  });

  function begin(event, gesture) {
    ui.gesture = gesture;
    try { svg.setPointerCapture(event.pointerId); } catch { /* synthetic events */ }
    if (gesture.cursor) app.setCursor(gesture.cursor);
    app.render();
  }
}

/**
 * A drag that moves near the canvas's edge pans the view a little towards it, and the dragged thing follows the
 * pointer (which stays where it is on the screen while the world moves under it). Only pointer moves pan: the
 * view never runs on by itself while the pointer is held still.
 */
function autoPan(app, event, screen) {
  const gesture = app.ui.gesture;
  if (!gesture) return;
  const now = event.timeStamp || performance.now();
  const since = gesture.edgeAt == null ? 16 : now - gesture.edgeAt;
  gesture.edgeAt = now;
  let [dx, dy] = edgePan(screen, app.viewport.size(), since);
  const length = Math.hypot(dx, dy);
  const left = EDGE_MAX_PX - (gesture.edgePanned || 0);
  if (!length || left <= 0) return;
  if (length > left) { dx *= left / length; dy *= left / length; }
  gesture.edgePanned = (gesture.edgePanned || 0) + Math.min(length, left);
  app.viewport.pan(dx, dy);
  gesture.panned?.(dx, dy);
  gesture.move?.(event, screen);
  if (gesture.live) gesture.live(event);
  app.renderSoon();
}

function hover(app, event) {
  const { ui } = app;
  const handle = event.target.closest?.("[data-handle]")?.dataset.handle;
  const part = event.target.closest?.("[data-part]")?.dataset.part;
  let cursor = "default";
  if (ui.stage === "sketch" && (ui.tool === "freehand" || ui.tool === "polygon")) cursor = "draw";
  else if (ui.stage === "connect" && ui.tool === "brush") cursor = "brush";
  else if (handle === "rotate") cursor = "rotate";
  else if (handle === "vertex" || handle === "midpoint") cursor = "move";
  else if (part) {
    if (ui.stage === "pose" && part === app.shownDoc().root) cursor = "not-allowed";
    else cursor = ui.stage === "connect" || ui.stage === "build" ? "pointer" : "move";
  } else cursor = "grab";
  app.svg.dataset.cursor = cursor;
}

/** What a press on the canvas starts, by step and tool. */
function pick(app, event, screen, world) {
  const { ui } = app;
  const doc = app.store.doc;
  const handle = event.target.closest?.("[data-handle]");
  const part = event.target.closest?.("[data-part]")?.dataset.part || null;

  if (ui.stage === "sketch") {
    if (ui.tool === "freehand") return freehandGesture(app, world, part);
    if (ui.tool === "polygon") { polygonClick(app, screen, world); return null; }
    if (ui.tool === "vertices") {
      if (handle?.dataset.handle === "vertex") return vertexGesture(app, ui.selected, Number(handle.dataset.index), false);
      if (handle?.dataset.handle === "midpoint") return vertexGesture(app, ui.selected, Number(handle.dataset.index) + 1, true, world);
      if (part) { app.select(part); return null; }
      app.select(null);
      return panGesture(app, screen);
    }
    if (handle?.dataset.handle === "rotate" && ui.selected) return rotateGesture(app, ui.selected, "sketch", world);
    if (part) { app.select(part); return moveGesture(app, part, "sketch", world, screen); }
    app.select(null);
    return panGesture(app, screen);
  }
  if (ui.stage === "connect") {
    if (ui.tool === "brush") return brushGesture(app, world, event.shiftKey || event.altKey || ui.brushErase);
    if (part) { connectClick(app, part); return null; }
    ui.connectFirst = null;
    app.selectConnection(null);
    return panGesture(app, screen);
  }
  if (ui.stage === "pose") {
    if (handle?.dataset.handle === "rotate" && ui.selected) return rotateGesture(app, ui.selected, ui.pose, world);
    if (part) {
      app.select(part);
      if (part === doc.root) { app.status(`${part} is the root: it stays fixed and carries the motor. Move the other parts.`); return panGesture(app, screen); }
      return moveGesture(app, part, ui.pose, world, screen);
    }
    app.select(null);
    return panGesture(app, screen);
  }
  if (part) app.select(part);
  return panGesture(app, screen);
}

// ------------------------------------------------------------------ gestures

function panGesture(app, screen) {
  let last = screen;
  return {
    type: "pan", cursor: "grabbing",
    move(event, point) { app.viewport.pan(point[0] - last[0], point[1] - last[1]); last = point; },
  };
}

/** Drag a part: in the sketch its outline moves; in a pose, the part and its children move. */
function moveGesture(app, id, mode, start, startScreen) {
  let delta = [0, 0], moved = false;
  const edit = (doc, d) => (mode === "sketch" ? D.moveSketch(doc, id, d) : D.movePose(doc, id, mode, d));
  return {
    type: "move", cursor: "move", live: mode === "b" || mode === "a" ? (event) => app.requestLive(event) : null,
    move(event, point) {
      if (!moved && g.distance(point, startScreen) < CLICK_PX) return;
      moved = true;
      const world = app.viewport.toWorld(point);
      delta = [world[0] - start[0], world[1] - start[1]];
      if (app.ui.snap) { const step = app.viewport.gridStep(); delta = delta.map((v) => Math.round(v / step) * step); }
      const preview = D.clone(app.store.doc);
      edit(preview, g.translation(delta[0], delta[1]));
      app.ui.preview = preview;
    },
    up() {
      if (!moved || (delta[0] === 0 && delta[1] === 0)) { app.ui.preview = null; return; }
      const d = g.translation(delta[0], delta[1]);
      app.commit(mode === "sketch" ? `move ${id}` : `pose ${id}`, (doc) => edit(doc, d)).then((ok) => ok && mode !== "sketch" && app.sayFeasibility(id));
    },
    cancel() { app.ui.preview = null; },
  };
}

/** Turn a part about its pivot: its centre in the sketch, its joint with its parent in a pose. */
function rotateGesture(app, id, mode, start) {
  const doc = app.store.doc;
  const pivot = mode === "sketch" ? g.centroid(D.worldOutline(doc, id, "a")) : pivotWorld(app, doc, id, mode);
  const angle0 = Math.atan2(start[1] - pivot[1], start[0] - pivot[0]);
  let angle = 0;
  const edit = (d, r) => (mode === "sketch" ? D.moveSketch(d, id, g.rotationAbout(pivot, r)) : D.movePose(d, id, mode, g.rotationAbout(pivot, r)));
  return {
    type: "rotate", cursor: "rotate", live: mode === "sketch" ? null : (event) => app.requestLive(event),
    move(event, point) {
      const world = app.viewport.toWorld(point);
      angle = g.wrapDegrees((Math.atan2(world[1] - pivot[1], world[0] - pivot[0]) - angle0) / g.DEG);
      const step = event.shiftKey ? 15 : app.ui.snap ? 5 : 0;
      if (step) angle = Math.round(angle / step) * step;
      const preview = D.clone(app.store.doc);
      edit(preview, angle);
      app.ui.preview = preview;
    },
    up() {
      if (Math.abs(angle) < 1e-6) { app.ui.preview = null; return; }
      const r = angle;
      app.commit(`turn ${id}`, (d) => edit(d, r)).then((ok) => ok && mode !== "sketch" && app.sayFeasibility(id));
    },
    cancel() { app.ui.preview = null; },
  };
}

function vertexGesture(app, id, index, insert, at) {
  if (!id) return null;
  app.ui.vertex = index;
  let moved = insert, point = at;
  const edit = (doc) => {
    if (insert) D.insertVertex(doc, id, index, point); else D.setVertex(doc, id, index, point);
  };
  if (insert) { const preview = D.clone(app.store.doc); edit(preview); app.ui.preview = preview; }
  return {
    type: "vertex", cursor: "move",
    move(event, screen) {
      moved = true;
      point = app.maybeSnap(app.viewport.toWorld(screen));
      const preview = D.clone(app.store.doc);
      edit(preview);
      app.ui.preview = preview;
    },
    up() {
      if (!moved || !point) { app.ui.preview = null; return; }
      app.commit(insert ? `add a corner to ${id}` : `move a corner of ${id}`, edit);
    },
    cancel() { app.ui.preview = null; app.ui.vertex = null; },
  };
}

function freehandGesture(app, start, partUnder) {
  const points = [start];
  const startScreen = app.viewport.toScreen(start);
  let far = 0;
  return {
    type: "freehand", cursor: "draw", points,
    move(event, screen) {
      const world = app.viewport.toWorld(screen);
      const last = app.viewport.toScreen(points[points.length - 1]);
      far = Math.max(far, g.distance(screen, startScreen));
      if (g.distance(screen, last) >= 1.5) points.push(world);
    },
    up() {
      if (far < CLICK_PX) { // a click, not a stroke: select what is under it
        if (partUnder) app.select(partUnder); else app.select(null);
        return;
      }
      const scale = app.viewport.scale;
      // a stroke that overshoots its start is cut where it comes back closest to it
      let end = points.length;
      let nearest = Infinity;
      for (let i = Math.floor(points.length * 0.7); i < points.length; i++) {
        const d = g.distance(points[i], points[0]) * scale;
        if (d < nearest) { nearest = d; end = i + 1; }
      }
      const loop = nearest < 15 ? points.slice(0, end) : points;
      const outline = g.simplifyLoop(loop, 2.2 / scale);
      const box = outline.length ? g.bounds(outline) : null;
      if (outline.length < 3 || Math.min(box.x1 - box.x0, box.y1 - box.y0) * scale < 6) {
        app.status("That stroke is too small to be a part: draw around the whole outline, back to where you started.", "error");
        return;
      }
      addPart(app, outline);
    },
  };
}

function addPart(app, outline) {
  let id = null;
  app.commit("draw a part", (doc) => { id = D.addPart(doc, outline); }).then((ok) => {
    if (ok) {
      app.select(id);
      const n = app.store.doc.components.length;
      app.status(n === 1 ? `Drew ${id}, the root: it stays fixed and holds the motor. Draw the next part.`
        : `Drew ${id} (${outline.length} corners). Next: draw more parts, or go to Connect.`);
    }
  });
}

// ------------------------------------------------------------------ polygon tool

function polygonClick(app, screen, world) {
  const { ui } = app;
  const point = app.maybeSnap(world);
  if (!ui.polygon) ui.polygon = [];
  const first = ui.polygon[0];
  if (first && ui.polygon.length >= 3 && g.distance(app.viewport.toScreen(first), screen) < 10) { closePolygon(app); return; }
  const last = ui.polygon[ui.polygon.length - 1];
  if (!last || g.distance(app.viewport.toScreen(last), app.viewport.toScreen(point)) > 2) ui.polygon.push(point);
  app.renderChrome(); // the hint for drawing; the empty-state text goes away as soon as the first corner is down
  app.renderOverlaySoon();
}

export function closePolygon(app) {
  const { ui } = app;
  const points = (ui.polygon || []).filter((p, i, all) => i === 0 || g.distance(p, all[i - 1]) > 1e-6);
  ui.polygon = null;
  if (points.length < 3) { app.status("A polygon needs at least three corners.", "error"); app.render(); return; }
  addPart(app, points);
  app.hint();
}

export function cancelPolygon(app) { app.ui.polygon = null; app.hint(); app.render(); }

export function undoPolygonPoint(app) {
  if (app.ui.polygon?.length) { app.ui.polygon.pop(); if (!app.ui.polygon.length) app.ui.polygon = null; app.render(); return true; }
  return false;
}

// ------------------------------------------------------------------ connect and brush

function connectClick(app, part) {
  const { ui } = app;
  if (!ui.connectFirst) {
    ui.connectFirst = part;
    app.select(part);
    app.status(`Now click the part to join to ${part}.`);
    app.render();
    return;
  }
  const first = ui.connectFirst;
  ui.connectFirst = null;
  if (first === part) { app.status("Connection cancelled."); app.render(); return; }
  const doc = app.store.doc;
  const up = D.parentConnection(doc, part);
  if (up && up.parent === first) { app.selectConnection({ parent: first, child: part }); return; }
  let made = null;
  app.commit(`connect ${first} and ${part}`, (d) => { made = D.connect(d, first, part); return made ? undefined : false; }).then((ok) => {
    if (!made) { app.status(`${part} is the root: connect it the other way round (click ${part} first).`, "error"); return; }
    if (ok) {
      app.selectConnection({ parent: made[0], child: made[1] });
      const moved = up && up.parent !== made[0] ? ` (${made[1]} was moved over from ${up.parent})` : "";
      app.status(`Connected ${made[0]} → ${made[1]}${moved}. The hatched areas are where the connector may attach; brush to change them.`);
    }
  });
}

function brushGesture(app, start, erase) {
  const { ui } = app;
  const doc = app.store.doc;
  let focus = app.focusConnection();
  const inside = (id) => D.component(doc, id) && g.pointInPolygon(start, D.worldOutline(doc, id, "a"));
  let side = null;
  if (focus) side = inside(focus.child) ? "child" : inside(focus.parent) ? "parent" : null;
  if (!side) {
    // brushing a part with a parent: its own connection
    const hit = [...doc.components].reverse().find((c) => inside(c.id));
    const up = hit && D.parentConnection(doc, hit.id);
    if (up) { focus = { parent: up.parent, child: up.child }; side = "child"; app.selectConnection(focus); }
  }
  if (!side) {
    app.status(focus ? `Brush on ${focus.parent} or ${focus.child}: the two parts of the selected connection.`
      : "Connect two parts first, then brush where they may be joined.", "error");
    return null;
  }
  const points = [start];
  return {
    type: "brush", cursor: "brush", points, side, erase,
    move(event, screen) {
      const world = app.viewport.toWorld(screen);
      if (g.distance(app.viewport.toScreen(points[points.length - 1]), screen) >= 2) points.push(world);
    },
    up() {
      const stroke = points.map((p) => g.roundPoint(p, 2));
      const part = side === "parent" ? focus.parent : focus.child;
      app.store.editRemote(`${erase ? "erase" : "brush"} a region of ${part}`, (base) => api.post("/api/brush", {
        document: base, parent: focus.parent, child: focus.child, side, stroke, radius: ui.brushRadius, erase, source: app.store.source,
      })).then((ok) => { if (ok) app.status(`${erase ? "Erased from" : "Brushed"} the region of ${part} for ${focus.parent} → ${focus.child}.`); });
    },
  };
}
