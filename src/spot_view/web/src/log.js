// The run's data as the C++ writer (spot_view/replay.h) inlines it: the 100 Hz log as float32
// values (base64, little endian, column after column) with named columns, and the derived
// series the plots and the scene share (support polygon, CoM margin).

import { convexHull, signedDistanceToPolygon } from './geometry.js';

export const LEGS = ['front_left', 'front_right', 'rear_left', 'rear_right'];

function decodeFloat32(base64, count) {
  let bytes;
  if (typeof Uint8Array.fromBase64 === 'function') {
    bytes = Uint8Array.fromBase64(base64);
  } else {
    const bin = atob(base64);
    bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  }
  if (bytes.length !== count * 4) {
    throw new Error(`log: expected ${count * 4} bytes, got ${bytes.length}`);
  }
  return new Float32Array(bytes.buffer, bytes.byteOffset, count);
}

/** The log: columns of rows values; column(name) is a view (no copy). */
export class Log {
  /** spec: {rows, columns, layout: "column-major"}; base64: the float32 values. */
  constructor(spec, base64) {
    if (spec.layout !== 'column-major') throw new Error(`log: unknown layout ${spec.layout}`);
    this.columns = spec.columns;
    this.rows = spec.rows;
    this.width = spec.columns.length;
    this.data = decodeFloat32(base64, this.rows * this.width);
    this.index = new Map(this.columns.map((c, i) => [c, i]));
    this.t = this.column('t');
    this.t0 = this.rows > 0 ? this.t[0] : 0;
    this.t1 = this.rows > 0 ? this.t[this.rows - 1] : 0;
  }
  has(name) { return this.index.has(name); }
  column(name) {
    const c = this.index.get(name);
    if (c === undefined) throw new Error(`log: no column "${name}"`);
    return this.data.subarray(c * this.rows, (c + 1) * this.rows);
  }
  /** The value of column index c at row r. */
  at(r, c) { return this.data[c * this.rows + r]; }
  value(row, name) { return this.data[this.index.get(name) * this.rows + row]; }
  /** The last row with t <= time (clamped to the log). */
  rowAt(time) {
    const t = this.t;
    if (this.rows === 0 || time <= t[0]) return 0;
    if (time >= t[this.rows - 1]) return this.rows - 1;
    let lo = 0, hi = this.rows - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (t[mid] <= time) lo = mid; else hi = mid;
    }
    return lo;
  }
}

/**
 * Per row: the support polygon (convex hull of the feet in contact, xy) and the CoM's signed
 * horizontal distance to it (m; > 0 inside). Fewer than 3 feet in contact: the polygon is the
 * feet themselves and the margin is minus the distance to the segment or point (a CoM over a
 * two-foot line is on the boundary at best); no contact, or no CoM in the log: NaN.
 */
export function supportSeries(log) {
  const n = log.rows;
  const margin = new Float64Array(n).fill(NaN);
  const hasCom = log.has('com_x') && log.has('com_y');
  const cols = LEGS.map((l) => ({
    c: log.column(`contact_${l}`),
    x: log.column(`foot_${l}_x`),
    y: log.column(`foot_${l}_y`),
    z: log.column(`foot_${l}_z`),
  }));
  const cx = hasCom ? log.column('com_x') : null;
  const cy = hasCom ? log.column('com_y') : null;
  const polygons = new Array(n);
  const q = [0, 0];
  for (let r = 0; r < n; ++r) {
    const pts = [];
    for (const c of cols) {
      if (c.c[r] > 0.5) pts.push([c.x[r], c.y[r], c.z[r]]);
    }
    const hull = convexHull(pts);
    polygons[r] = hull;
    if (hasCom && hull.length > 0) {
      q[0] = cx[r]; q[1] = cy[r];
      margin[r] = signedDistanceToPolygon(q, hull);
    }
  }
  return { polygons, margin, polygonAt: (r) => polygons[r] };
}
