// The run's data as the C++ writer (spot_view/replay.h) inlines it: the 100 Hz log as float32
// values (column after column; encoding "u32-delta-planes-deflate": per column the row
// differences of the float32 bit patterns as 4 byte planes, zlib-deflated, base64; or the plain
// little-endian float32 in base64) with named columns, and the derived series the plots and
// the scene share (support polygon, CoM margin).

import { convexHull, signedDistanceToPolygon } from './geometry.js';

export const LEGS = ['front_left', 'front_right', 'rear_left', 'rear_right'];

function decodeBase64(base64) {
  if (typeof Uint8Array.fromBase64 === 'function') return Uint8Array.fromBase64(base64);
  const bin = atob(base64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return bytes;
}

function decodeFloat32(base64, count) {
  const bytes = decodeBase64(base64);
  if (bytes.length !== count * 4) {
    throw new Error(`log: expected ${count * 4} bytes, got ${bytes.length}`);
  }
  return new Float32Array(bytes.buffer, bytes.byteOffset, count);
}

/**
 * The float32 values of "u32-delta-planes-deflate" (a promise: the browser's
 * DecompressionStream inflates).
 */
async function inflateFloat32(base64, rows, width) {
  const z = decodeBase64(base64);
  // the bytes handed to the stream as one chunk (a Blob's stream would be read back through the
  // browser process, in many tasks), the output read chunk by chunk into one buffer
  const out = new Uint8Array(rows * width * 4);
  const reader = new ReadableStream({ start(c) { c.enqueue(z); c.close(); } })
    .pipeThrough(new DecompressionStream('deflate')).getReader();
  let n = 0;
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    if (n + value.length > out.length) throw new Error(`log: more than ${out.length} bytes`);
    out.set(value, n);
    n += value.length;
  }
  const p = out.subarray(0, n);
  if (p.length !== rows * width * 4) throw new Error(`log: expected ${rows * width * 4} bytes, got ${p.length}`);
  const u = new Uint32Array(rows * width);
  for (let k = 0; k < width; ++k) {
    const b0 = 4 * k * rows, b1 = b0 + rows, b2 = b1 + rows, b3 = b2 + rows, o = k * rows;
    let v = 0;
    for (let i = 0; i < rows; ++i) {
      v = (v + (p[b0 + i] | (p[b1 + i] << 8) | (p[b2 + i] << 16) | (p[b3 + i] << 24))) >>> 0;
      u[o + i] = v;
    }
  }
  return new Float32Array(u.buffer);
}

/** The log: columns of rows values; column(name) is a view (no copy). */
export class Log {
  /** The log of spec ({rows, columns, layout, encoding}) from the inlined text (a promise). */
  static async decode(spec, text) {
    if (spec.encoding === 'u32-delta-planes-deflate') {
      return new Log(spec, await inflateFloat32(text, spec.rows, spec.columns.length));
    }
    if (spec.encoding !== undefined) throw new Error(`log: unknown encoding ${spec.encoding}`);
    return new Log(spec, text);
  }

  /** spec: {rows, columns, layout: "column-major"}; values: float32 (a Float32Array, or base64). */
  constructor(spec, values) {
    if (spec.layout !== 'column-major') throw new Error(`log: unknown layout ${spec.layout}`);
    this.columns = spec.columns;
    this.rows = spec.rows;
    this.width = spec.columns.length;
    this.data = typeof values === 'string' ? decodeFloat32(values, this.rows * this.width) : values;
    if (this.data.length !== this.rows * this.width) throw new Error(`log: expected ${this.rows * this.width} values, got ${this.data.length}`);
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
