// The page's document is a character in the chacra-character format (a draft: its tree may not reach
// every part yet). Every edit here is a pure function: a copy of the document in, the edited copy out.
// The server checks each result with the command line's reader before it is kept.
import * as g from "./geometry.js";

export const PALETTE = ["#f2b36b", "#8cc5e8", "#f1dd6a", "#7fcfb0", "#e3a3c6", "#8fb0de", "#ef9a6c", "#c3b1e1", "#b5d88a"];

export function clone(doc) { return structuredClone(doc); }

export function emptyDocument(name = "Untitled") {
  return { format: "chacra-character", version: 1, name, units: "mm", root: null, components: [], connections: [],
    poses: { a: {}, b: {} } };
}

export function component(doc, id) { return doc.components.find((c) => c.id === id) || null; }

export function pose(doc, id, which) {
  const t = doc.poses?.[which]?.[id];
  return t ? { rotation_deg: t.rotation_deg, translation: [t.translation[0], t.translation[1]] } : g.identity();
}

export function setPose(doc, id, which, t) {
  doc.poses[which] = doc.poses[which] || {};
  if (g.isIdentity(t, 1e-9)) delete doc.poses[which][id];
  else doc.poses[which][id] = g.roundTransform(t);
}

export function worldOutline(doc, id, which) {
  const c = component(doc, id);
  return c ? g.applyAll(pose(doc, id, which), c.outline) : [];
}

export function parentConnection(doc, id) { return doc.connections.find((c) => c.child === id) || null; }

export function children(doc, id) { return doc.connections.filter((c) => c.parent === id).map((c) => c.child); }

/** The part and everything hanging from it. */
export function subtree(doc, id) {
  const out = [], seen = new Set(), stack = [id];
  while (stack.length) {
    const next = stack.pop();
    if (seen.has(next)) continue;
    seen.add(next); out.push(next);
    for (const child of children(doc, next)) stack.push(child);
  }
  return out;
}

export function ancestors(doc, id) {
  const out = [], seen = new Set([id]);
  let connection = parentConnection(doc, id);
  while (connection && !seen.has(connection.parent)) {
    out.push(connection.parent); seen.add(connection.parent);
    connection = parentConnection(doc, connection.parent);
  }
  return out;
}

export function depth(doc, id) { return ancestors(doc, id).length; }

/** Parts in tree order (root first, children under their parent), loose parts after. */
export function treeOrder(doc) {
  const out = [], seen = new Set();
  const visit = (id, level) => {
    if (seen.has(id) || !component(doc, id)) return;
    seen.add(id); out.push({ id, level });
    for (const child of children(doc, id)) visit(child, level + 1);
  };
  if (doc.root) visit(doc.root, 0);
  for (const c of doc.components) if (!seen.has(c.id) && !parentConnection(doc, c.id)) visit(c.id, 0);
  for (const c of doc.components) if (!seen.has(c.id)) visit(c.id, 0);
  return out;
}

export function reached(doc) {
  return doc.root ? new Set(subtree(doc, doc.root)) : new Set();
}

/** A new part's name: the next number after every part so far (a renamed part-1 is not drawn again as part-1). */
export function newId(doc, base = "part") {
  const used = new Set(doc.components.map((c) => c.id));
  const numbers = doc.components.map((c) => new RegExp(`^${base}-(\\d+)$`).exec(c.id)).filter(Boolean).map((m) => Number(m[1]));
  for (let i = Math.max(doc.components.length, ...numbers, 0) + 1; ; i++) { const id = `${base}-${i}`; if (!used.has(id)) return id; }
}

export function nextColor(doc) {
  const used = new Set(doc.components.map((c) => (c.color || "").toLowerCase()));
  return PALETTE.find((c) => !used.has(c)) || PALETTE[doc.components.length % PALETTE.length];
}

// ------------------------------------------------------------------ sketch

/** Add a part drawn in pose a at `outline` (world = its sketch frame). The first part becomes the root. */
export function addPart(doc, outline, extra = {}) {
  const id = extra.id && !component(doc, extra.id) ? extra.id : newId(doc);
  const part = { id, outline: outline.map((p) => g.roundPoint(p)) };
  part.color = extra.color || nextColor(doc);
  doc.components.push(part);
  if (!doc.root) doc.root = id;
  return id;
}

/**
 * Move a part's sketch by the world motion `d` (in pose a). Its outline and its regions change in its own
 * frame; pose b moves along by the same motion, so the part keeps its motion between the poses.
 */
export function moveSketch(doc, id, d) {
  const c = component(doc, id);
  if (!c) return;
  const ta = pose(doc, id, "a");
  const s = g.compose(g.inverse(ta), g.compose(d, ta)); // the motion in the sketch frame
  c.outline = c.outline.map((p) => g.roundPoint(g.apply(s, p)));
  for (const connection of doc.connections) {
    if (connection.parent === id && connection.parent_region) connection.parent_region = connection.parent_region.map((p) => g.roundPoint(g.apply(s, p)));
    if (connection.child === id && connection.child_region) connection.child_region = connection.child_region.map((p) => g.roundPoint(g.apply(s, p)));
  }
  if (id !== doc.root) setPose(doc, id, "b", g.compose(d, g.compose(pose(doc, id, "b"), g.inverse(s))));
}

export function setVertex(doc, id, index, world) {
  const c = component(doc, id);
  c.outline[index] = g.roundPoint(g.apply(g.inverse(pose(doc, id, "a")), world));
}

export function insertVertex(doc, id, index, world) {
  const c = component(doc, id);
  c.outline.splice(index, 0, g.roundPoint(g.apply(g.inverse(pose(doc, id, "a")), world)));
}

export function removeVertex(doc, id, index) {
  const c = component(doc, id);
  if (c.outline.length <= 3) return false;
  c.outline.splice(index, 1);
  return true;
}

export function rename(doc, oldId, newId) {
  const c = component(doc, oldId);
  if (!c) return;
  c.id = newId;
  if (doc.root === oldId) doc.root = newId;
  for (const connection of doc.connections) {
    if (connection.parent === oldId) connection.parent = newId;
    if (connection.child === oldId) connection.child = newId;
  }
  for (const which of ["a", "b"]) {
    if (doc.poses[which] && oldId in doc.poses[which]) {
      doc.poses[which][newId] = doc.poses[which][oldId];
      delete doc.poses[which][oldId];
    }
  }
}

export function setColor(doc, id, color) { const c = component(doc, id); if (c) c.color = color; }

/** Move every part's pose b by the same motion so that the root stays where it is in pose a. */
function holdRoot(doc) {
  if (!doc.root) return;
  const ta = pose(doc, doc.root, "a"), tb = pose(doc, doc.root, "b");
  const d = g.compose(ta, g.inverse(tb));
  if (g.isIdentity(d, 1e-9)) return;
  for (const c of doc.components) setPose(doc, c.id, "b", g.compose(d, pose(doc, c.id, "b")));
}

function reverse(connection) {
  const { parent, child, parent_region, child_region } = connection;
  connection.parent = child; connection.child = parent;
  delete connection.parent_region; delete connection.child_region;
  if (child_region) connection.parent_region = child_region;
  if (parent_region) connection.child_region = parent_region;
}

/** Make `id` the root: the connections between it and the top of its tree turn round. */
export function setRoot(doc, id) {
  if (!component(doc, id) || doc.root === id) return;
  let connection = parentConnection(doc, id);
  const path = [];
  const seen = new Set([id]);
  while (connection && !seen.has(connection.parent)) {
    path.push(connection); seen.add(connection.parent);
    connection = parentConnection(doc, connection.parent);
  }
  for (const c of path) reverse(c);
  doc.root = id;
  holdRoot(doc);
}

/** Delete a part and its connections (its children become loose). A deleted root hands over to its first child. */
export function deletePart(doc, id) {
  const formerChildren = children(doc, id);
  doc.components = doc.components.filter((c) => c.id !== id);
  doc.connections = doc.connections.filter((c) => c.parent !== id && c.child !== id);
  for (const which of ["a", "b"]) if (doc.poses[which]) delete doc.poses[which][id];
  if (doc.root === id) {
    doc.root = null;
    const next = formerChildren[0] || doc.components[0]?.id;
    if (next) setRoot(doc, next);
  }
}

// ------------------------------------------------------------------ connect

/**
 * Join two parts; the first clicked is the parent unless the second is above it (the root, or an ancestor).
 * A child that had another parent is moved over. Returns [parent, child].
 */
export function connect(doc, first, second) {
  let parent = first, child = second;
  if (second === doc.root || ancestors(doc, first).includes(second)) { parent = second; child = first; }
  if (child === doc.root) return null;
  const existing = parentConnection(doc, child);
  if (existing && existing.parent === parent) return [parent, child];
  doc.connections = doc.connections.filter((c) => c.child !== child);
  doc.connections.push({ parent, child });
  return [parent, child];
}

export function findConnection(doc, parent, child) {
  return doc.connections.find((c) => c.parent === parent && c.child === child) || null;
}

export function disconnect(doc, parent, child) {
  doc.connections = doc.connections.filter((c) => !(c.parent === parent && c.child === child));
}

export function resetRegions(doc, parent, child) {
  const c = findConnection(doc, parent, child);
  if (c) { delete c.parent_region; delete c.child_region; }
}

// ------------------------------------------------------------------ pose

/** Move a part and everything hanging from it by the world motion `d`, in pose `which`. */
export function movePose(doc, id, which, d) {
  for (const part of subtree(doc, id)) setPose(doc, part, which, g.compose(d, pose(doc, part, which)));
}

/** Set a part's pose b (its children follow). */
export function setPoseB(doc, id, t) {
  movePose(doc, id, "b", g.compose(t, g.inverse(pose(doc, id, "b"))));
}

/**
 * Put a part back in its pose-a place relative to its parent: it stays attached where its parent is in pose b,
 * and its children follow it. The root (no parent) goes back to its pose a.
 */
export function resetPoseB(doc, id) {
  const up = parentConnection(doc, id);
  const target = up
    ? g.compose(pose(doc, up.parent, "b"), g.compose(g.inverse(pose(doc, up.parent, "a")), pose(doc, id, "a")))
    : pose(doc, id, "a");
  movePose(doc, id, "b", g.compose(target, g.inverse(pose(doc, id, "b"))));
}

/** A part's pose relative to its parent's (the world pose for the root or a loose part). */
export function relativePose(doc, id, which) {
  const up = parentConnection(doc, id);
  const own = pose(doc, id, which);
  return up ? g.compose(g.inverse(pose(doc, up.parent, which)), own) : own;
}

/** A part's pose-b turn relative to its parent, less that in pose a (0 when not posed), degrees. */
export function relativeTurn(doc, id) {
  const b = relativePose(doc, id, "b").rotation_deg, a = relativePose(doc, id, "a").rotation_deg;
  return g.wrapDegrees(b - a);
}

export function hasPoseB(doc) {
  return doc.components.some((c) => !g.isIdentity(g.compose(g.inverse(pose(doc, c.id, "a")), pose(doc, c.id, "b")), 1e-6));
}

/** Every outline in a pose, for fitting the view. */
export function allPoints(doc, which) {
  return doc.components.flatMap((c) => worldOutline(doc, c.id, which));
}

// ------------------------------------------------------------------ build options

/** The document's Build options (kept under designer.options), every option of `table` at its default if unset. */
export function options(doc, table) {
  const kept = doc?.designer?.options || {};
  const out = {};
  for (const option of table) out[option.key] = kept[option.key] ?? option.default;
  return out;
}

export function setOption(doc, key, value) {
  doc.designer = { ...(doc.designer || {}) };
  doc.designer.options = { ...(doc.designer.options || {}), [key]: value };
}

// ------------------------------------------------------------------ poses relative to the parent

/**
 * How a part moves from pose a to pose b as seen from its parent: R with Cb = Pb · R · Pa⁻¹ · Ca (identity when
 * not posed). R's turn is the angle the joint turns through; its translation is in the parent's pose-a frame.
 */
export function relativeMotion(doc, id) {
  const up = parentConnection(doc, id);
  const Pa = up ? pose(doc, up.parent, "a") : g.identity(), Pb = up ? pose(doc, up.parent, "b") : g.identity();
  return g.compose(g.inverse(Pb), g.compose(pose(doc, id, "b"), g.compose(g.inverse(pose(doc, id, "a")), Pa)));
}

/** Set a part's motion relative to its parent (see relativeMotion); its children follow it. */
export function setRelativeMotion(doc, id, motion) {
  const up = parentConnection(doc, id);
  const Pa = up ? pose(doc, up.parent, "a") : g.identity(), Pb = up ? pose(doc, up.parent, "b") : g.identity();
  const target = g.compose(Pb, g.compose(motion, g.compose(g.inverse(Pa), pose(doc, id, "a"))));
  movePose(doc, id, "b", g.compose(target, g.inverse(pose(doc, id, "b"))));
}
