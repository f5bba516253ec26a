// Time plots: the data drawn once on a canvas (and on resize); the cursor is a 1-px element
// moved by a CSS transform per frame (no canvas is redrawn while playing).

const PAD = { l: 46, r: 8, t: 16, b: 14 };

function niceRange(lo, hi) {
  if (!(hi > lo)) { const c = Number.isFinite(lo) ? lo : 0; return [c - 1, c + 1]; }
  const pad = 0.05 * (hi - lo);
  return [lo - pad, hi + pad];
}

export class Plot {
  /**
   * @param {HTMLElement} parent
   * @param {object} spec {id, title, unit, t0, t1, series: [{name, color, x, y}],
   *   hlines: [{y, color, label}], vlines: [{x, color}], stems: [{x, y, color}], onSeek(t)}
   */
  constructor(parent, spec) {
    this.spec = spec;
    this.box = document.createElement('div');
    this.box.className = 'plot';
    this.box.id = `plot-${spec.id}`;
    this.base = document.createElement('canvas');
    this.over = document.createElement('div');
    this.over.className = 'overlay';
    this.cursor = document.createElement('div');
    this.cursor.className = 'cursor';
    this.box.append(this.base, this.cursor, this.over);
    parent.append(this.box);
    this.cursorT = spec.t0;
    let lo = Infinity, hi = -Infinity;
    for (const s of spec.series) {
      for (let i = 0; i < s.y.length; ++i) {
        const v = s.y[i];
        if (Number.isFinite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
      }
    }
    for (const h of spec.hlines || []) { lo = Math.min(lo, h.y); hi = Math.max(hi, h.y); }
    for (const s of spec.stems || []) { lo = Math.min(lo, 0, s.y); hi = Math.max(hi, s.y); }
    [this.ylo, this.yhi] = niceRange(lo, hi);
    const seek = (ev) => {
      const r = this.over.getBoundingClientRect();
      const x = ev.clientX - r.left;
      const t = spec.t0 + (x - PAD.l) / Math.max(1, r.width - PAD.l - PAD.r) * (spec.t1 - spec.t0);
      spec.onSeek(Math.min(spec.t1, Math.max(spec.t0, t)));
    };
    this.over.addEventListener('pointerdown', (ev) => { this.dragging = true; seek(ev); });
    this.over.addEventListener('pointermove', (ev) => { if (this.dragging) seek(ev); });
    window.addEventListener('pointerup', () => { this.dragging = false; });
  }

  /** Samples drawn per series (the test compares them with the log's rows). */
  sampleCounts() {
    const out = {};
    for (const s of this.spec.series) out[s.name] = { samples: s.y.length, drawn: s.drawn || 0 };
    if (this.spec.stems) out.stems = this.spec.stems.length;
    return out;
  }

  xOf(t, w) { return PAD.l + (t - this.spec.t0) / ((this.spec.t1 - this.spec.t0) || 1) * (w - PAD.l - PAD.r); }
  yOf(v, h) { return PAD.t + (this.yhi - v) / (this.yhi - this.ylo) * (h - PAD.t - PAD.b); }

  resize() {
    const w = Math.max(50, this.box.clientWidth), h = Math.max(40, this.box.clientHeight);
    this.base.width = w;
    this.base.height = h;
    this.cursor.style.top = `${PAD.t}px`;
    this.cursor.style.height = `${h - PAD.t - PAD.b}px`;
    this.draw();
    this.drawCursor(this.cursorT);
  }

  draw() {
    const { spec } = this;
    const c = this.base.getContext('2d');
    const w = this.base.width, h = this.base.height;
    c.clearRect(0, 0, w, h);
    c.font = '10px sans-serif';
    c.fillStyle = '#222';
    const title = `${spec.title}${spec.unit ? ` (${spec.unit})` : ''}`;
    c.fillText(title, PAD.l, 11);
    let lx = PAD.l + c.measureText(title).width + 12;
    c.strokeStyle = '#ccc';
    c.lineWidth = 1;
    c.strokeRect(PAD.l, PAD.t, w - PAD.l - PAD.r, h - PAD.t - PAD.b);
    c.fillStyle = '#555';
    const digits = Math.max(0, Math.min(4, 1 - Math.floor(Math.log10(Math.max(1e-9, this.yhi - this.ylo)))));
    for (const v of [this.ylo, (this.ylo + this.yhi) / 2, this.yhi]) {
      c.fillText(v.toFixed(digits), 2, this.yOf(v, h) + 3);
    }
    if (this.ylo < 0 && this.yhi > 0) {
      c.strokeStyle = '#999';
      c.beginPath(); c.moveTo(PAD.l, this.yOf(0, h)); c.lineTo(w - PAD.r, this.yOf(0, h)); c.stroke();
    }
    for (const hl of spec.hlines || []) {
      c.strokeStyle = hl.color;
      c.setLineDash([4, 3]);
      c.beginPath(); c.moveTo(PAD.l, this.yOf(hl.y, h)); c.lineTo(w - PAD.r, this.yOf(hl.y, h)); c.stroke();
      c.setLineDash([]);
      if (hl.label) { c.fillStyle = hl.color; c.fillText(hl.label, w - PAD.r - 60, this.yOf(hl.y, h) - 2); }
    }
    for (const s of spec.series) {
      c.strokeStyle = s.color;
      c.lineWidth = 1;
      c.beginPath();
      const drawn = this.strokeSeries(c, s, w, h);
      c.stroke();
      s.drawn = drawn;
      if (s.label !== false && spec.series.length <= 6) {
        c.fillStyle = s.color;
        c.fillText(s.name, lx, 11);
        lx += c.measureText(s.name).width + 8;
      }
    }
    for (const vl of spec.vlines || []) {
      c.strokeStyle = vl.color;
      c.setLineDash([3, 3]);
      c.beginPath(); c.moveTo(this.xOf(vl.x, w), PAD.t); c.lineTo(this.xOf(vl.x, w), h - PAD.b); c.stroke();
      c.setLineDash([]);
    }
    for (const st of spec.stems || []) {
      const x = this.xOf(st.x, w);
      c.strokeStyle = st.color;
      c.lineWidth = 2;
      c.beginPath(); c.moveTo(x, this.yOf(0, h)); c.lineTo(x, this.yOf(st.y, h)); c.stroke();
    }
  }

  /**
   * The series as a path, one pixel column at a time (M4: each column's first, min, max and
   * last sample), the picture of drawing every sample at this width with a few hundred
   * segments instead of thousands. Returns the samples drawn (the finite ones).
   */
  strokeSeries(c, s, w, h) {
    const n = s.y.length;
    const k = (w - PAD.l - PAD.r) / ((this.spec.t1 - this.spec.t0) || 1);
    const t0 = this.spec.t0;
    let drawn = 0, col = NaN, first = 0, last = 0, lo = 0, hi = 0, pen = false;
    const flush = () => {
      const x = col + 0.5;
      if (pen) c.lineTo(x, this.yOf(first, h)); else c.moveTo(x, this.yOf(first, h));
      if (hi !== lo) { c.lineTo(x, this.yOf(lo, h)); c.lineTo(x, this.yOf(hi, h)); }
      c.lineTo(x, this.yOf(last, h));
      pen = true;
    };
    for (let i = 0; i < n; ++i) {
      const v = s.y[i];
      if (!Number.isFinite(v)) {  // a gap: the pen lifts
        if (col === col) flush();
        col = NaN;
        pen = false;
        continue;
      }
      ++drawn;
      const px = Math.floor(PAD.l + (s.x[i] - t0) * k);
      if (px !== col) {
        if (col === col) flush();
        col = px; first = last = lo = hi = v;
      } else {
        last = v;
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      }
    }
    if (col === col) flush();
    return drawn;
  }

  drawCursor(t) {
    this.cursorT = t;
    this.cursor.style.transform = `translateX(${this.xOf(t, this.base.width).toFixed(1)}px)`;
  }
}
