// Plane geometry of the support polygon (no three.js: tested by node's test runner alone).

/**
 * Convex hull of points [x, y, ...] (extra coordinates carried along), CCW, no collinear
 * points (Andrew's monotone chain). 0, 1 or 2 distinct points come back as they are.
 */
export function convexHull(points) {
  const n = points.length;
  // insertion sort by (x, y): the support polygon has at most four points
  const p = points.slice();
  for (let i = 1; i < n; ++i) {
    const q = p[i];
    let j = i - 1;
    while (j >= 0 && (p[j][0] > q[0] || (p[j][0] === q[0] && p[j][1] > q[1]))) { p[j + 1] = p[j]; --j; }
    p[j + 1] = q;
  }
  if (n <= 2) {
    if (n === 2 && p[0][0] === p[1][0] && p[0][1] === p[1][1]) return [p[0]];
    return p;
  }
  const h = new Array(2 * n);
  let k = 0;
  for (let i = 0; i < n; ++i) {  // lower chain
    const q = p[i];
    while (k >= 2 && turn(h[k - 2], h[k - 1], q) <= 0) --k;
    h[k++] = q;
  }
  for (let i = n - 2, lo = k + 1; i >= 0; --i) {  // upper chain
    const q = p[i];
    while (k >= lo && turn(h[k - 2], h[k - 1], q) <= 0) --k;
    h[k++] = q;
  }
  h.length = k - 1;
  return h;
}

function turn(o, a, b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

function distanceToSegment(q, a, b) {
  const ex = b[0] - a[0], ey = b[1] - a[1];
  const len2 = ex * ex + ey * ey;
  let s = len2 > 0 ? ((q[0] - a[0]) * ex + (q[1] - a[1]) * ey) / len2 : 0;
  s = Math.max(0, Math.min(1, s));
  return Math.hypot(q[0] - (a[0] + s * ex), q[1] - (a[1] + s * ey));
}

/**
 * Signed distance from q to a convex CCW polygon (> 0 inside: the distance to the nearest
 * edge; < 0 outside: minus the distance to the polygon). A polygon of 1 or 2 points is a point
 * or a segment: always <= 0.
 */
export function signedDistanceToPolygon(q, poly) {
  const n = poly.length;
  if (n === 0) return NaN;
  if (n === 1) return -Math.hypot(q[0] - poly[0][0], q[1] - poly[0][1]);
  if (n === 2) return -distanceToSegment(q, poly[0], poly[1]);
  let inside = true;
  let dmin = Infinity;
  for (let i = 0; i < n; ++i) {
    const a = poly[i], b = poly[(i + 1) % n];
    const cross = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]);
    if (cross < 0) inside = false;
    dmin = Math.min(dmin, distanceToSegment(q, a, b));
  }
  return inside ? dmin : -dmin;
}
