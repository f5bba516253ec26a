// The replay's speed in headless Chromium (not a test: docs/benchmarks_spot_view.md):
//   node replay_bench.mjs --run DIR [--chromium /usr/bin/chromium] [--loads 5] [--play 10]
//                         [--width 1280 --height 720]
// For DIR/replay.html: the file's size; the load time (navigation start until the page is
// ready, measured in the page, and goto..ready as node sees it), over --loads fresh pages; the
// frame rate while playing at 1x for --play s (requestAnimationFrame callbacks that advanced
// the replay, over wall time), and the same at 8x.

import fs from 'node:fs';
import path from 'node:path';
import { launch, openReplay } from '../test/chromium.mjs';

const a = { chromium: '/usr/bin/chromium', run: null, loads: 5, play: 10, width: 1280, height: 720 };
const v = process.argv.slice(2);
for (let i = 0; i < v.length; ++i) {
  const k = v[i].replace(/^--/, '');
  if (!(k in a)) throw new Error(`unknown argument ${v[i]}`);
  a[k] = k === 'chromium' || k === 'run' ? v[++i] : Number(v[++i]);
}
if (!a.run) throw new Error('--run DIR is required');
const file = path.join(a.run, 'replay.html');
// CPU seconds (user + system) of a process and all its descendants, from /proc: what the
// browser (its renderer, GPU and other processes) spent, whatever else the machine runs.
function cpuSeconds(rootPid) {
  const tick = 100;  // USER_HZ on Linux
  const procs = new Map();
  for (const d of fs.readdirSync('/proc')) {
    if (!/^[0-9]+$/.test(d)) continue;
    try {
      const st = fs.readFileSync(`/proc/${d}/stat`, 'utf8');
      const f = st.slice(st.lastIndexOf(')') + 2).split(' ');
      procs.set(Number(d), { ppid: Number(f[1]), cpu: (Number(f[11]) + Number(f[12])) / tick });
    } catch { /* gone */ }
  }
  let total = 0;
  const stack = [rootPid];
  while (stack.length) {
    const p = stack.pop();
    const e = procs.get(p);
    if (e) total += e.cpu;
    for (const [pid, q] of procs) if (q.ppid === p) stack.push(pid);
  }
  return total;
}
const median = (x) => { const s = x.slice().sort((p, q) => p - q); return s[Math.floor(s.length / 2)]; };

const { browser, context } = await launch(a.chromium, { width: a.width, height: a.height });
// Chromium's processes are this node process's descendants (node's own share is excluded).
const browserCpu = () => cpuSeconds(process.pid) - (process.cpuUsage().user + process.cpuUsage().system) / 1e6;
try {
  const pageMs = [], nodeMs = [], shownMs = [];
  let last = null;
  for (let i = 0; i < a.loads; ++i) {
    if (last) await last.close();
    const { page, record } = await openReplay(context, file);
    if (!record.ready || record.consoleErrors.length || record.pageErrors.length) {
      throw new Error(`page not ready: ${record.pageErrors.concat(record.consoleErrors).join('; ')}`);
    }
    await page.waitForFunction(() => window.spotReplay.firstFrameMs !== null, null, { timeout: 30000 });
    pageMs.push(await page.evaluate(() => window.spotReplay.loadMs));
    shownMs.push(await page.evaluate(() => window.spotReplay.firstFrameMs));
    nodeMs.push(record.loadMs);
    last = page;
  }
  const page = last;
  const info = await page.evaluate(() => ({ rows: window.spotReplay.rows, duration: window.spotReplay.duration() }));
  const fps = {};
  for (const speed of [1, 8]) {
    await page.evaluate((s) => { window.spotReplay.setTime(window.spotReplay.t0); window.spotReplay.setSpeed(s); window.spotReplay.resetFrameStats(); window.spotReplay.play(); }, speed);
    const cpu0 = browserCpu();
    await page.waitForTimeout(a.play * 1000 / (speed === 1 ? 1 : 2));
    const cpu1 = browserCpu();
    fps[speed] = await page.evaluate(() => { const f = window.spotReplay.frameStats(); window.spotReplay.pause(); return f; });
    fps[speed].cpu_ms_per_frame = fps[speed].frames ? 1000 * (cpu1 - cpu0) / fps[speed].frames : 0;
  }
  const out = {
    file, bytes: fs.statSync(file).size, rows: info.rows, duration_s: info.duration,
    viewport: `${a.width}x${a.height}`,
    load_ms_page: { median: median(pageMs), max: Math.max(...pageMs), all: pageMs.map(Math.round) },
    load_ms_shown: { median: median(shownMs), max: Math.max(...shownMs), all: shownMs.map(Math.round) },
    load_ms_node: { median: median(nodeMs), max: Math.max(...nodeMs), all: nodeMs },
    fps_1x: Number(fps[1].fps.toFixed(1)), frames_1x: fps[1].frames,
    work_ms_per_frame_1x: Number(fps[1].work_ms_per_frame.toFixed(2)),
    browser_cpu_ms_per_frame_1x: Number(fps[1].cpu_ms_per_frame.toFixed(2)),
    fps_8x: Number(fps[8].fps.toFixed(1)), frames_8x: fps[8].frames,
  };
  console.log(JSON.stringify(out, null, 1));
  console.log(`spot_view bench: ${(out.bytes / 1e6).toFixed(2)} MB, ${out.rows} samples (${out.duration_s.toFixed(1)} s); ready ${out.load_ms_page.median.toFixed(0)} ms, first frame shown ${out.load_ms_shown.median.toFixed(0)} ms after navigation (medians; max ${out.load_ms_shown.max.toFixed(0)}), ${out.load_ms_node.median} ms goto..ready in node; ${out.fps_1x} fps at 1x (${out.browser_cpu_ms_per_frame_1x} ms of browser CPU per frame), ${out.fps_8x} fps at 8x (${out.viewport}); load average ${fs.readFileSync('/proc/loadavg', 'utf8').split(' ')[0]}`);
} finally {
  await browser.close();
}
