// The replay's speed in headless Chromium (a bench, not a test: docs/benchmarks_spot_view.md):
//   node replay_bench.mjs --run DIR [--cut S --spot-view BIN] [--loads 5] [--play 6]
//        [--flags "--disable-gpu-vsync --disable-frame-rate-limit"] [--chromium /usr/bin/chromium]
//        [--width 1280 --height 720] [--idle 3]
// DIR/replay.html, or with --cut S a run of S seconds made from DIR (its first S s of log, the
// footholds measured by then, its terrain and plan; summary status "failed" at S with the
// reason "cut") and written by BIN (spot_view, i.e. WriteReplay) into a temporary folder.
//
// Measures, in one browser (its start-up work left to settle for --idle s first):
//  - size: the file's bytes;
//  - load, over --loads fresh pages (median, min..max): navigation start to the first
//    contentful paint (the presentation of the first frame: the 3-D view with the robot posed,
//    the timeline and the outcome), to the animation frame after it, and to the page ready
//    (plots drawn, page API set); the page's script time; the first load of the browser (its
//    own start-up still running) apart;
//  - playback at 1x for --play s (>= 5), with the page's dynamic resolution turned on and at full
//    resolution: frames presented = requestAnimationFrame callbacks
//    (their timestamps, a loop of this bench's own), the frame-interval percentiles, the frames
//    in which the replay moved, and the CPU time of Chromium's processes per frame by process
//    type (from /proc; it depends much less on what else the machine runs);
//  - the floor of this machine's WebGL: the same playback with the scene replaced by an empty
//    one (clear only) and with no 3-D drawing at all;
//  - the load average (1 min) before and after each part.
// Prints a JSON object and one summary line.

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';

// chromium.mjs: beside this script where installed (share/spot_view/browser/), else ../test/
const here = path.dirname(fileURLToPath(import.meta.url));
const { launch, openReplay } = await import(fs.existsSync(path.join(here, 'chromium.mjs')) ? './chromium.mjs' : '../test/chromium.mjs');

const a = { chromium: '/usr/bin/chromium', run: null, cut: 0, 'spot-view': 'spot_view', loads: 5, play: 6, flags: '', width: 1280, height: 720, idle: 3 };
const v = process.argv.slice(2);
for (let i = 0; i < v.length; ++i) {
  const k = v[i].replace(/^--/, '');
  if (!(k in a)) throw new Error(`unknown argument ${v[i]}`);
  a[k] = typeof a[k] === 'number' ? Number(v[++i]) : v[++i];
}
if (!a.run) throw new Error('--run DIR is required');
if (!(a.play >= 5)) throw new Error('--play must be >= 5 s');
const loadavg = () => Number(fs.readFileSync('/proc/loadavg', 'utf8').split(' ')[0]);
const median = (x) => { const s = x.slice().sort((p, q) => p - q); return s.length ? s[Math.floor(s.length / 2)] : null; };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** A run folder of the first `seconds` of `dir`, replay written by spot_view (WriteReplay). */
function cutRun(dir, seconds) {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'spot_view_bench_'));
  const lines = fs.readFileSync(path.join(dir, 'sim.csv'), 'utf8').split('\n').filter((l) => l.length);
  const t0 = Number(lines[1].split(',')[0]);
  const kept = [lines[0]].concat(lines.slice(1).filter((l) => Number(l.split(',')[0]) <= t0 + seconds + 1e-9));
  fs.writeFileSync(path.join(out, 'sim.csv'), `${kept.join('\n')}\n`);
  const s = JSON.parse(fs.readFileSync(path.join(dir, 'summary.json'), 'utf8'));
  s.footholds = s.footholds.filter((f) => f.measured_time <= t0 + seconds);
  s.status = 'failed';
  s.fall_time = null;
  s.failure_time = t0 + seconds;
  s.failure_reason = `cut: the first ${seconds} s of ${path.resolve(dir)} (bench)`;
  fs.writeFileSync(path.join(out, 'summary.json'), JSON.stringify(s, null, 1));
  for (const f of ['terrain.json', 'plan.json']) {
    if (fs.existsSync(path.join(dir, f))) fs.copyFileSync(path.join(dir, f), path.join(out, f));
  }
  execFileSync(a['spot-view'], [out, '--quiet'], { stdio: 'inherit' });
  return out;
}

// CPU seconds (user + system) of this process's descendants (Chromium's processes), by type.
function chromiumCpu() {
  const procs = new Map();
  for (const d of fs.readdirSync('/proc')) {
    if (!/^[0-9]+$/.test(d)) continue;
    try {
      const st = fs.readFileSync(`/proc/${d}/stat`, 'utf8');
      const f = st.slice(st.lastIndexOf(')') + 2).split(' ');
      const cmd = fs.readFileSync(`/proc/${d}/cmdline`, 'utf8');
      const m = cmd.match(/--type=([a-z-]+)/);
      procs.set(Number(d), { ppid: Number(f[1]), type: m ? m[1] : 'browser', cpu: (Number(f[11]) + Number(f[12])) / 100 });
    } catch { /* gone */ }
  }
  const out = {};
  const stack = [process.pid];
  const seen = new Set();
  while (stack.length) {
    const p = stack.pop();
    for (const [pid, q] of procs) {
      if (q.ppid !== p || seen.has(pid)) continue;
      seen.add(pid);
      stack.push(pid);
      out[q.type] = (out[q.type] || 0) + q.cpu;
    }
  }
  return out;
}

const runDir = a.cut > 0 ? cutRun(a.run, a.cut) : a.run;
const file = path.join(runDir, 'replay.html');
const extra = a.flags.split(' ').filter(Boolean);
const { browser, context } = await launch(a.chromium, { width: a.width, height: a.height }, extra);
try {
  const loadOnce = async () => {
    const { page, record } = await openReplay(context, file);
    if (!record.ready || record.consoleErrors.length || record.pageErrors.length || record.requests.length) {
      throw new Error(`page not ready: ${record.pageErrors.concat(record.consoleErrors, record.requests).join('; ')}`);
    }
    // the browser's own first-contentful-paint entry (presentation time of the first frame)
    await page.waitForFunction(() => performance.getEntriesByName('first-contentful-paint').length > 0, null, { timeout: 30000 });
    const m = await page.evaluate(() => {
      const r = window.spotReplay;
      return {
        paint: performance.getEntriesByName('first-contentful-paint')[0].startTime,
        frame: r.firstFrameMs, ready: r.readyMs ?? r.loadMs, script: r.scriptMs ?? r.loadMs,
      };
    });
    return { page, m };
  };
  // the first page of a fresh browser (Chromium's own start-up still running beside it)
  const cold = await loadOnce();
  await cold.page.close();
  await sleep(a.idle * 1000);
  const loadAvgLoad0 = loadavg();
  const loads = [];
  let page = null;
  for (let i = 0; i < a.loads; ++i) {
    if (page) await page.close();
    const r = await loadOnce();
    page = r.page;
    loads.push(r.m);
  }
  const loadAvgLoad1 = loadavg();
  const info = await page.evaluate(() => ({ rows: window.spotReplay.rows, duration: window.spotReplay.duration() }));

  // playback: this bench's own requestAnimationFrame loop records every frame's timestamp
  const playback = async (variant, adaptive = true) => {
    const ok = await page.evaluate(([vv, on]) => {
      const r = window.spotReplay;
      if (!r.profileVariant) return vv === 'base' && on === false;  // an older page: as it is
      r.profileVariant(vv);
      r.setAdaptiveResolution(on);
      return true;
    }, [variant, adaptive]);
    if (!ok) return null;
    await page.evaluate(() => {
      const r = window.spotReplay;
      r.pause(); r.setTime(r.t0); r.setSpeed(1); r.resetFrameStats(); r.play();
    });
    await sleep(500);  // into steady playing
    const l0 = loadavg();
    await page.evaluate(() => {
      window.__benchFrames = [];
      const tick = (ts) => { if (window.__benchFrames) { window.__benchFrames.push(ts); requestAnimationFrame(tick); } };
      requestAnimationFrame(tick);
      window.spotReplay.resetFrameStats();
    });
    const c0 = chromiumCpu();
    await sleep(a.play * 1000);
    const c1 = chromiumCpu();
    const r = await page.evaluate(() => {
      const ts = window.__benchFrames;
      window.__benchFrames = null;
      const f = window.spotReplay.frameStats();
      const playing = window.spotReplay.playing();
      window.spotReplay.pause();
      return { ts, moved: f.frames, work: f.work_ms_per_frame, playing, scale: [f.render_scale_min ?? 1, f.render_scale ?? 1] };
    });
    const n = r.ts.length;
    const span = (r.ts[n - 1] - r.ts[0]) / 1000;
    const iv = [];
    for (let i = 1; i < n; ++i) iv.push(r.ts[i] - r.ts[i - 1]);
    iv.sort((p, q) => p - q);
    const pct = (q) => Number(iv[Math.min(iv.length - 1, Math.floor(q * iv.length))].toFixed(1));
    const cpu = {};
    for (const k of Object.keys(c1)) cpu[k] = Number((1000 * (c1[k] - (c0[k] || 0)) / Math.max(1, n - 1)).toFixed(1));
    return {
      fps: Number(((n - 1) / span).toFixed(1)), frames: n, seconds: Number(span.toFixed(2)),
      interval_ms: { p50: pct(0.5), p90: pct(0.9), p99: pct(0.99) }, frames_moved: r.moved,
      still_playing: r.playing, render_scale_min_last: r.scale, page_js_ms_per_frame: Number(r.work.toFixed(2)), cpu_ms_per_frame: cpu,
      load_avg: [l0, loadavg()],
    };
  };
  // 3 s of playing first, not measured: the page's per-frame code gets compiled (tiered up by
  // V8) before any of the measured intervals, whichever comes first
  await page.evaluate(() => { const r = window.spotReplay; r.setTime(r.t0); r.setSpeed(1); r.play(); });
  await sleep(3000);
  await page.evaluate(() => window.spotReplay.pause());
  const play = await playback('base');
  const playFull = await playback('base', false);
  const floorEmpty = await playback('empty', false);
  const floorNone = await playback('norender', false);
  await page.evaluate(() => window.spotReplay.profileVariant && window.spotReplay.profileVariant('base'));

  const stat = (k) => {
    const x = loads.map((l) => l[k]);
    return { median: Math.round(median(x)), min: Math.round(Math.min(...x)), max: Math.round(Math.max(...x)) };
  };
  const out = {
    file, bytes: fs.statSync(file).size, rows: info.rows, duration_s: Number(info.duration.toFixed(2)),
    viewport: `${a.width}x${a.height}`, extra_flags: extra, cpus: os.cpus().length,
    load_ms: { first_paint: stat('paint'), first_frame: stat('frame'), ready: stat('ready'), script: stat('script'), loads: a.loads, load_avg: [loadAvgLoad0, loadAvgLoad1] },
    cold_load_ms: { first_paint: Math.round(cold.m.paint), ready: Math.round(cold.m.ready) },
    playback_1x: play, playback_1x_full_resolution: playFull, floor_empty_scene: floorEmpty, floor_no_3d: floorNone,
  };
  console.log(JSON.stringify(out, null, 1));
  const L = out.load_ms;
  const fpsOf = (p) => (p ? `${p.fps} fps` : 'n/a');
  console.log(`spot_view bench: ${(out.bytes / 1e6).toFixed(2)} MB, ${out.rows} samples (${out.duration_s} s); `
    + `first paint ${L.first_paint.median} ms (${L.first_paint.min}..${L.first_paint.max}), ready ${L.ready.median} ms, median of ${a.loads}, load avg ${L.load_avg.join('->')}; `
    + `cold ${out.cold_load_ms.first_paint} ms; `
    + (play ? `playing ${play.fps} fps (render scale ${play.render_scale_min_last.join('/')}, p50 ${play.interval_ms.p50} ms, p90 ${play.interval_ms.p90} ms; gpu ${play.cpu_ms_per_frame['gpu-process']} + renderer ${play.cpu_ms_per_frame.renderer} ms CPU/frame; load avg ${play.load_avg.join('->')}), ` : '')
    + `at full resolution ${fpsOf(playFull)} (gpu ${playFull.cpu_ms_per_frame['gpu-process']} + renderer ${playFull.cpu_ms_per_frame.renderer} ms; load avg ${playFull.load_avg.join('->')}); `
    + `floor: empty scene ${fpsOf(floorEmpty)}, no 3-D ${fpsOf(floorNone)} (${out.viewport}${extra.length ? `, ${extra.join(' ')}` : ''})`);
} finally {
  await browser.close();
}
