// Plane geometry for the page: rigid transforms as the file format writes them, polygons, simplification.
// A transform {rotation_deg, translation: [tx, ty]} maps p to R(rotation_deg) p + translation.

export const DEG = Math.PI / 180;

export function identity() { return { rotation_deg: 0, translation: [0, 0] }; }

export function translation(dx, dy) { return { rotation_deg: 0, translation: [dx, dy] }; }

export function rotate(point, degrees) {
  const a = degrees * DEG, c = Math.cos(a), s = Math.sin(a);
  return [c * point[0] - s * point[1], s * point[0] + c * point[1]];
}

export function apply(t, p) {
  const r = rotate(p, t.rotation_deg);
  return [r[0] + t.translation[0], r[1] + t.translation[1]];
}

export function applyAll(t, points) { return points.map((p) => apply(t, p)); }

/** a ∘ b: first b, then a. */
export function compose(a, b) {
  return { rotation_deg: a.rotation_deg + b.rotation_deg, translation: apply(a, b.translation) };
}

export function inverse(t) {
  const back = rotate([-t.translation[0], -t.translation[1]], -t.rotation_deg);
  return { rotation_deg: -t.rotation_deg, translation: back };
}

/** The rotation by `degrees` about `pivot`. */
export function rotationAbout(pivot, degrees) {
  const r = rotate(pivot, degrees);
  return { rotation_deg: degrees, translation: [pivot[0] - r[0], pivot[1] - r[1]] };
}

export function isIdentity(t, tolerance = 1e-9) {
  const turn = ((t.rotation_deg % 360) + 540) % 360 - 180;
  return Math.abs(turn) <= tolerance && Math.abs(t.translation[0]) <= tolerance && Math.abs(t.translation[1]) <= tolerance;
}

export function wrapDegrees(a) { return ((a % 360) + 540) % 360 - 180; }

export function round(value, digits = 3) {
  const f = 10 ** digits;
  const r = Math.round(value * f) / f;
  return Object.is(r, -0) ? 0 : r;
}

export function roundPoint(p, digits = 3) { return [round(p[0], digits), round(p[1], digits)]; }

export function roundTransform(t) {
  return { rotation_deg: round(wrapDegrees(t.rotation_deg), 4), translation: roundPoint(t.translation, 4) };
}

export function signedArea(points) {
  let a = 0;
  for (let i = 0, n = points.length; i < n; i++) {
    const p = points[i], q = points[(i + 1) % n];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return a / 2;
}

export function centroid(points) {
  let a = 0, cx = 0, cy = 0;
  for (let i = 0, n = points.length; i < n; i++) {
    const p = points[i], q = points[(i + 1) % n];
    const cross = p[0] * q[1] - q[0] * p[1];
    a += cross; cx += (p[0] + q[0]) * cross; cy += (p[1] + q[1]) * cross;
  }
  if (Math.abs(a) < 1e-12) {
    const n = points.length || 1;
    return [points.reduce((s, p) => s + p[0], 0) / n, points.reduce((s, p) => s + p[1], 0) / n];
  }
  return [cx / (3 * a), cy / (3 * a)];
}

export function bounds(points) {
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (const p of points) {
    if (p[0] < x0) x0 = p[0]; if (p[0] > x1) x1 = p[0];
    if (p[1] < y0) y0 = p[1]; if (p[1] > y1) y1 = p[1];
  }
  return { x0, y0, x1, y1 };
}

export function pointInPolygon(point, polygon) {
  let inside = false;
  const [x, y] = point;
  for (let i = 0, j = polygon.length - 1; i < polygon.length; j = i++) {
    const [xi, yi] = polygon[i], [xj, yj] = polygon[j];
    if ((yi > y) !== (yj > y) && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

function distanceToSegment(p, a, b) {
  const dx = b[0] - a[0], dy = b[1] - a[1];
  const length2 = dx * dx + dy * dy;
  let t = length2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2 : 0;
  t = Math.max(0, Math.min(1, t));
  return Math.hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

/** Ramer–Douglas–Peucker simplification of an open polyline. */
export function rdp(points, epsilon) {
  if (points.length < 3) return points.slice();
  const keep = new Uint8Array(points.length);
  keep[0] = keep[points.length - 1] = 1;
  const stack = [[0, points.length - 1]];
  while (stack.length) {
    const [first, last] = stack.pop();
    let index = -1, farthest = 0;
    for (let i = first + 1; i < last; i++) {
      const d = distanceToSegment(points[i], points[first], points[last]);
      if (d > farthest) { farthest = d; index = i; }
    }
    if (index >= 0 && farthest > epsilon) {
      keep[index] = 1;
      stack.push([first, index], [index, last]);
    }
  }
  return points.filter((_, i) => keep[i]);
}

/** A closed stroke simplified to a polygon: RDP on the loop, split at its farthest point so both ends are kept well. */
export function simplifyLoop(points, epsilon) {
  if (points.length < 3) return points.slice();
  const start = points[0];
  let far = 0, best = -1;
  points.forEach((p, i) => { const d = Math.hypot(p[0] - start[0], p[1] - start[1]); if (d > best) { best = d; far = i; } });
  const a = rdp(points.slice(0, far + 1), epsilon);
  const b = rdp(points.slice(far).concat([start]), epsilon);
  const loop = a.concat(b.slice(1, -1));
  // drop vertices closer than epsilon to the previous one
  const out = [];
  for (const p of loop) {
    const q = out[out.length - 1];
    if (!q || Math.hypot(p[0] - q[0], p[1] - q[1]) > epsilon * 0.5) out.push(p);
  }
  if (out.length > 3) {
    const f = out[0], l = out[out.length - 1];
    if (Math.hypot(f[0] - l[0], f[1] - l[1]) <= epsilon * 0.5) out.pop();
  }
  return out;
}

function segmentsCross(a, b, c, d) {
  const orient = (p, q, r) => Math.sign((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]));
  const o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  return o1 * o2 < 0 && o3 * o4 < 0;
}

/** Whether a closed polygon crosses itself (proper crossings of non-adjacent edges). */
export function selfIntersects(points) {
  const n = points.length;
  for (let i = 0; i < n; i++) {
    const a = points[i], b = points[(i + 1) % n];
    for (let j = i + 2; j < n; j++) {
      if (i === 0 && j === n - 1) continue;
      if (segmentsCross(a, b, points[j], points[(j + 1) % n])) return true;
    }
  }
  return false;
}

export function distance(a, b) { return Math.hypot(a[0] - b[0], a[1] - b[1]); }

export function nearestOnSegment(p, a, b) {
  const dx = b[0] - a[0], dy = b[1] - a[1];
  const length2 = dx * dx + dy * dy || 1;
  const t = Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2));
  return [a[0] + t * dx, a[1] + t * dy];
}

export function pathData(points, close = true) {
  if (!points.length) return "";
  let d = `M${points[0][0].toFixed(3)} ${points[0][1].toFixed(3)}`;
  for (let i = 1; i < points.length; i++) d += `L${points[i][0].toFixed(3)} ${points[i][1].toFixed(3)}`;
  return close ? d + "Z" : d;
}
