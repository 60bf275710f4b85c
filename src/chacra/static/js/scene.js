// Drawing the document: parts in world millimetres (inside the y-up world group), and the overlay of
// labels, handles, regions and feedback in screen pixels (so that they keep their size when zooming).
import * as g from "./geometry.js";
import * as D from "./doc.js";

const NS = "http://www.w3.org/2000/svg";

export function el(name, attributes = {}, parent = null) {
  const node = document.createElementNS(NS, name);
  for (const [key, value] of Object.entries(attributes)) if (value !== undefined && value !== null) node.setAttribute(key, value);
  if (parent) parent.appendChild(node);
  return node;
}

function shade(hex, factor = 0.6) {
  const m = /^#?([0-9a-f]{6})$/i.exec(hex || "");
  if (!m) return "#5a4a3a";
  const n = parseInt(m[1], 16);
  const channel = (shift) => Math.round(((n >> shift) & 255) * factor).toString(16).padStart(2, "0");
  return `#${channel(16)}${channel(8)}${channel(0)}`;
}

export function partColor(doc, part) {
  if (part.color && /^#[0-9a-f]{6}$/i.test(part.color)) return part.color;
  if (part.color) return part.color;
  const index = doc.components.indexOf(part);
  return D.PALETTE[index % D.PALETTE.length];
}

export function feedbackKey(parent, child) { return `${parent}->${child}`; }

/** The joint of a connection in the child's sketch frame: the middle of the child's region. */
export function jointLocal(app, parent, child) {
  const view = app.store.connectionView(parent, child);
  const rings = view?.regions?.child || [];
  if (rings.length) {
    const biggest = rings.reduce((a, b) => (Math.abs(g.signedArea(b)) > Math.abs(g.signedArea(a)) ? b : a));
    return g.centroid(biggest);
  }
  const doc = app.shownDoc();
  const part = D.component(doc, child);
  return part ? g.centroid(part.outline) : [0, 0];
}

/** Where a part turns about when its handle is dragged (world, in pose `which`). */
export function pivotWorld(app, doc, id, which) {
  const up = D.parentConnection(doc, id);
  const local = up ? jointLocal(app, up.parent, id) : g.centroid(D.component(doc, id).outline);
  return g.apply(D.pose(doc, id, which), local);
}

export function renderScene(app) {
  const { ui } = app;
  const doc = app.shownDoc();
  const which = app.shownPose();
  const layers = app.layers;
  const building = ui.stage === "build" && app.player.loaded;
  renderBackground(app);

  layers.ghost.replaceChildren();
  layers.parts.replaceChildren();
  layers.regions.replaceChildren();
  if (!doc) return;
  layers.mechanism.style.display = building ? "" : "none";

  const unconnected = new Set(app.store.view?.unconnected || []);
  const failed = ui.stage === "build" && !building && ui.buildError?.kind === "design" ? ui.buildError.body?.child : null;
  if ((ui.stage === "pose" || (ui.stage === "build" && !building)) && D.hasPoseB(doc)) {
    const other = which === "a" ? "b" : "a";
    for (const part of doc.components) el("path", { class: "part-ghost", d: g.pathData(D.worldOutline(doc, part.id, other)) }, layers.ghost);
  }
  if (!building) {
    const ordered = [...doc.components].sort((a, b) => (a.layer ?? 0) - (b.layer ?? 0));
    const focus = ui.stage === "connect" ? app.focusConnection() : null;
    for (const part of ordered) {
      const color = partColor(doc, part);
      const classes = ["part"];
      if (unconnected.has(part.id)) classes.push("loose");
      if (focus && part.id !== focus.parent && part.id !== focus.child) classes.push("dim");
      if (failed === part.id) classes.push("failed");
      el("path", { class: classes.join(" "), d: g.pathData(D.worldOutline(doc, part.id, which)), fill: color,
        "fill-opacity": 0.88, stroke: shade(color, 0.55), "data-part": part.id }, layers.parts);
    }
    if (ui.stage === "connect") renderRegions(app, doc);
  }
  renderOverlay(app);
}

function renderBackground(app) {
  const layer = app.layers.image;
  const image = app.ui.background;
  if (!image) { layer.replaceChildren(); return; }
  let node = layer.firstChild;
  if (!node || node.getAttribute("href") !== image.href) {
    layer.replaceChildren();
    node = el("image", { class: "bg-image", href: image.href, preserveAspectRatio: "none" }, layer);
  }
  // the world group is y-up: flip the image back upright about its own top edge
  node.setAttribute("x", image.x); node.setAttribute("y", -image.y);
  node.setAttribute("width", image.width); node.setAttribute("height", image.height);
  node.setAttribute("transform", "scale(1 -1)");
  node.setAttribute("opacity", image.opacity);
  app.layers.image.style.display = app.ui.stage === "build" ? "none" : "";
}

function renderRegions(app, doc) {
  const focus = app.focusConnection();
  if (!focus) return;
  const view = app.store.connectionView(focus.parent, focus.child);
  if (!view) return;
  for (const [side, part, isDefault] of [["parent", focus.parent, view.regions.default_parent], ["child", focus.child, view.regions.default_child]]) {
    const t = D.pose(doc, part, "a");
    for (const ring of view.regions[side]) {
      el("path", { class: `region ${side}${isDefault ? " default" : ""}`, d: g.pathData(g.applyAll(t, ring)) }, app.layers.regions);
    }
  }
}

// ------------------------------------------------------------------ overlay (screen space)

export function renderOverlay(app) {
  const { ui, viewport: vp } = app;
  const overlay = app.layers.overlay;
  overlay.replaceChildren();
  const doc = app.shownDoc();
  if (!doc) return;
  const which = app.shownPose();
  const building = ui.stage === "build" && app.player.loaded;
  const toScreen = (p) => vp.toScreen(p);
  const screenOutline = (id) => D.worldOutline(doc, id, which).map(toScreen);

  if (!building && (ui.stage === "connect" || ui.stage === "pose")) renderTree(app, doc, which, overlay);

  // labels
  if (!building) {
    for (const part of doc.components) {
      const outline = D.worldOutline(doc, part.id, which);
      if (!outline.length) continue;
      const [x, y] = toScreen(g.centroid(outline));
      const text = el("text", { class: "label", x, y }, overlay);
      text.textContent = (part.id === doc.root ? "★ " : "") + part.id;
    }
  }
  if (ui.stage === "pose" && !building) renderBadges(app, doc, which, overlay);
  // the selection and its handles above the labels and badges, so that a badge never hides a handle
  const selected = ui.selected && D.component(doc, ui.selected) && ui.stage !== "build" ? ui.selected : null;
  if (selected) {
    const outline = screenOutline(selected);
    el("path", { class: "sel-halo", d: g.pathData(outline) }, overlay);
    el("path", { class: "sel-outline", d: g.pathData(outline) }, overlay);
    if ((ui.stage === "sketch" && ui.tool === "select") || (ui.stage === "pose" && selected !== doc.root)) {
      renderRotateHandle(app, doc, selected, which, outline, overlay);
    }
    if (ui.stage === "sketch" && ui.tool === "vertices") renderVertices(app, outline, overlay);
  }
  if (ui.connectFirst && D.component(doc, ui.connectFirst)) {
    el("path", { class: "connect-first", d: g.pathData(screenOutline(ui.connectFirst)) }, overlay);
  }

  renderDrafts(app, overlay);
}

function renderTree(app, doc, which, overlay) {
  const focus = app.focusConnection();
  for (const connection of doc.connections) {
    if (!D.component(doc, connection.parent) || !D.component(doc, connection.child)) continue;
    const joint = app.viewport.toScreen(g.apply(D.pose(doc, connection.child, which), jointLocal(app, connection.parent, connection.child)));
    if (app.ui.stage === "connect") {
      const parentCentre = app.viewport.toScreen(g.centroid(D.worldOutline(doc, connection.parent, which)));
      const childCentre = app.viewport.toScreen(g.centroid(D.worldOutline(doc, connection.child, which)));
      const selected = focus && focus.parent === connection.parent && focus.child === connection.child;
      el("path", { class: `tree-line${selected ? " selected" : ""}`, d: `M${parentCentre[0]} ${parentCentre[1]}L${joint[0]} ${joint[1]}L${childCentre[0]} ${childCentre[1]}` }, overlay);
    }
    el("circle", { class: "joint-dot", cx: joint[0], cy: joint[1], r: 3.5 }, overlay);
  }
}

function renderRotateHandle(app, doc, id, which, outline, overlay) {
  let top, pivot;
  if (app.ui.stage === "pose") {
    // in a pose the part swings about its joint: the handle sits beyond its far end
    pivot = app.viewport.toScreen(pivotWorld(app, doc, id, which));
    const far = outline.reduce((a, b) => (g.distance(b, pivot) > g.distance(a, pivot) ? b : a));
    const length = Math.max(g.distance(far, pivot), 1);
    top = [far[0] + ((far[0] - pivot[0]) / length) * 26, far[1] + ((far[1] - pivot[1]) / length) * 26];
  } else {
    const b = g.bounds(outline);
    top = [(b.x0 + b.x1) / 2, b.y0 - 30];
    pivot = app.viewport.toScreen(g.centroid(D.worldOutline(doc, id, which)));
  }
  el("line", { class: "handle-line", x1: pivot[0], y1: pivot[1], x2: top[0], y2: top[1], "stroke-dasharray": "3 3" }, overlay);
  el("path", { class: "pivot", d: `M${pivot[0] - 6} ${pivot[1]}H${pivot[0] + 6}M${pivot[0]} ${pivot[1] - 6}V${pivot[1] + 6}` }, overlay);
  el("circle", { class: "rotate-handle", cx: top[0], cy: top[1], r: 9, "data-handle": "rotate" }, overlay);
  el("path", { class: "rotate-glyph", d: `M${top[0] + 4.5} ${top[1] - 2}A5 5 0 1 0 ${top[0] + 4} ${top[1] + 3}M${top[0] + 4.5} ${top[1] - 2}l0.3 -3.2M${top[0] + 4.5} ${top[1] - 2}l-3 -0.6` }, overlay);
}

function renderVertices(app, outline, overlay) {
  outline.forEach((p, i) => {
    const q = outline[(i + 1) % outline.length];
    el("circle", { class: "midpoint", cx: (p[0] + q[0]) / 2, cy: (p[1] + q[1]) / 2, r: 4, "data-handle": "midpoint", "data-index": i }, overlay);
  });
  outline.forEach((p, i) => {
    el("rect", { class: `vertex${app.ui.vertex === i ? " selected" : ""}`, x: p[0] - 5, y: p[1] - 5, width: 10, height: 10, rx: 2,
      "data-handle": "vertex", "data-index": i }, overlay);
  });
}

const BADGE_TEXT = {
  ok: (f) => `✓ ${f.connector}`,
  fail: () => "✕ cannot reach B",
  unposed: () => "not posed",
  pending: () => "…",
};

/** Redraw only the feedback badges (what changes when a live answer comes in). */
export function refreshBadges(app) {
  const old = app.layers.overlay.querySelector("#badges");
  const doc = app.shownDoc();
  if (!old || !doc) { renderOverlay(app); return; }
  const fresh = el("g", {});
  renderBadges(app, doc, app.shownPose(), fresh);
  old.replaceWith(fresh.firstChild);
}

function renderBadges(app, doc, which, overlay) {
  const group = el("g", { id: "badges" }, overlay);
  doc.connections.forEach((connection) => {
    if (!D.component(doc, connection.parent) || !D.component(doc, connection.child)) return;
    const feasibility = app.feedbackFor(connection.parent, connection.child);
    const state = feasibility?.state || "pending";
    const joint = app.viewport.toScreen(g.apply(D.pose(doc, connection.child, which), jointLocal(app, connection.parent, connection.child)));
    const up = D.depth(doc, connection.child) % 2 === 0 ? -1 : 1;
    const label = BADGE_TEXT[state](feasibility || {});
    const width = 14 + label.length * 7.1, height = 22;
    const x = joint[0] - width / 2, y = joint[1] + up * 26 - height / 2;
    const badge = el("g", { class: `badge ${state}`, "data-conn": feedbackKey(connection.parent, connection.child), "data-state": state }, group);
    el("line", { class: "badge-stem", x1: joint[0], y1: joint[1], x2: joint[0], y2: up < 0 ? y + height : y }, badge);
    el("rect", { x, y, width, height, rx: 11 }, badge);
    const text = el("text", { x: x + 8, y: y + height / 2 }, badge);
    text.textContent = label;
    const title = el("title", {}, badge);
    title.textContent = feasibility?.message || `${connection.parent} -> ${connection.child}`;
  });
}

function renderDrafts(app, overlay) {
  const { ui, viewport: vp } = app;
  const gesture = ui.gesture;
  if (gesture?.type === "freehand" && gesture.points.length > 1) {
    el("path", { class: "draft-line", d: g.pathData(gesture.points.map((p) => vp.toScreen(p)), false) }, overlay);
  }
  if (ui.polygon && ui.polygon.length) {
    const points = ui.polygon.map((p) => vp.toScreen(p));
    el("path", { class: "draft-line", d: g.pathData(points, false) }, overlay);
    if (ui.pointerWorld) {
      const last = points[points.length - 1], cursor = vp.toScreen(app.maybeSnap(ui.pointerWorld));
      el("path", { class: "draft-rubber", d: `M${last[0]} ${last[1]}L${cursor[0]} ${cursor[1]}` }, overlay);
    }
    points.forEach((p, i) => el("circle", { class: `draft-vertex${i === 0 ? " first" : ""}`, cx: p[0], cy: p[1], r: i === 0 ? 6 : 4 }, overlay));
  }
  if (gesture?.type === "brush" && gesture.points.length) {
    const color = gesture.erase ? "rgba(210,63,63,0.35)" : gesture.side === "parent" ? "rgba(53,102,214,0.35)" : "rgba(214,110,30,0.38)";
    el("path", { class: "brush-stroke", d: g.pathData(gesture.points.map((p) => vp.toScreen(p)), false), stroke: color,
      "stroke-width": Math.max(2, 2 * ui.brushRadius * vp.scale) }, overlay);
  }
  if (ui.stage === "connect" && ui.tool === "brush" && ui.pointerWorld && !ui.overModal) {
    const [x, y] = vp.toScreen(ui.pointerWorld);
    el("circle", { class: `brush-cursor${ui.brushErase ? " erase" : ""}`, cx: x, cy: y, r: Math.max(3, ui.brushRadius * vp.scale) }, overlay);
  }
}
