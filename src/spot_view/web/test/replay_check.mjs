// The browser test of one replay page (CTest runs it on a committed real fallen run and on a
// real pipeline run): node replay_check.mjs --chromium /usr/bin/chromium --run DIR [--shots DIR]
//
// Opens DIR/replay.html from file:// in headless Chromium and checks, against DIR/sim.csv and
// DIR/summary.json read here independently of the page:
//  1. it loads with no console error, no page error and no network request;
//  2. the page's log has the CSV's rows; every time plot has one sample per row;
//  3. scrubbing (the slider's input event and the page API) moves the robot to the logged pose
//     of that time (base position 1e-4 m, joints 1e-4 rad: float32), and the 3-D view at two
//     times differs while the same time twice renders the same picture;
//  4. playing advances the time;
//  5. the outcome marker: a fallen run shows its fall at the fall time (1 % of the track) with
//     the reason, an arrived run says so.
// Prints one line per check and "N passed, N failed"; exits 1 on any failure.

import fs from 'node:fs';
import path from 'node:path';
import { launch, openReplay } from './chromium.mjs';

function args() {
  const a = { chromium: '/usr/bin/chromium', run: null, shots: null };
  const v = process.argv.slice(2);
  for (let i = 0; i < v.length; ++i) {
    if (v[i] === '--chromium') a.chromium = v[++i];
    else if (v[i] === '--run') a.run = v[++i];
    else if (v[i] === '--shots') a.shots = v[++i];
    else throw new Error(`unknown argument ${v[i]}`);
  }
  if (!a.run) throw new Error('--run DIR is required');
  return a;
}

function readCsv(file) {
  const lines = fs.readFileSync(file, 'utf8').split('\n').filter((l) => l.length > 0);
  const header = lines[0].split(',');
  const rows = lines.slice(1).map((l) => l.split(',').map(Number));
  const col = (name) => {
    const i = header.indexOf(name);
    if (i < 0) throw new Error(`${file}: no column ${name}`);
    return rows.map((r) => r[i]);
  };
  return { header, rows, col };
}

let passed = 0, failed = 0;
function check(name, ok, detail = '') {
  if (ok) ++passed; else ++failed;
  console.log(`${ok ? 'PASS' : 'FAIL'}: ${name}${detail ? ` (${detail})` : ''}`);
}

function pixelDiff(a, b) {
  if (a.length !== b.length) return 1;
  let n = 0;
  for (let i = 0; i < a.length; ++i) if (Math.abs(a[i] - b[i]) > 8) ++n;
  return n / a.length;
}

async function main() {
  const a = args();
  const page_file = path.join(a.run, 'replay.html');
  const csv = readCsv(path.join(a.run, 'sim.csv'));
  const summary = JSON.parse(fs.readFileSync(path.join(a.run, 'summary.json'), 'utf8'));
  const t = csv.col('t');
  const joints = JSON.parse(fs.readFileSync(page_file, 'utf8').match(/"joint_names":(\[[^\]]*\])/)[1]);
  const { browser, context } = await launch(a.chromium);
  try {
    const { page, record } = await openReplay(context, page_file);
    check('page ready', record.ready, record.pageErrors.join('; '));
    check('no console error', record.consoleErrors.length === 0, record.consoleErrors.join(' | '));
    check('no page error', record.pageErrors.length === 0, record.pageErrors.join(' | '));
    check('no network request', record.requests.length === 0, record.requests.join(' '));
    if (!record.ready) return;

    // 2. samples
    const rows = await page.evaluate(() => window.spotReplay.rows);
    check('log rows = sim.csv rows', rows === t.length, `${rows} vs ${t.length}`);
    const samples = await page.evaluate(() => window.spotReplay.plotSamples());
    for (const [plot, series] of Object.entries(samples)) {
      for (const [name, s] of Object.entries(series)) {
        if (name === 'stems') {
          check(`plot ${plot}: one stem per measured foothold`, s === summary.footholds.length, `${s} vs ${summary.footholds.length}`);
        } else {
          check(`plot ${plot} / ${name}: samples = log rows`, s.samples === t.length && s.drawn <= s.samples && s.drawn > 0,
            `samples ${s.samples}, drawn ${s.drawn}, rows ${t.length}`);
        }
      }
    }

    // 3. scrubbing
    const dt = t[1] - t[0];
    const ia = Math.floor(t.length * 0.25), ib = Math.floor(t.length * 0.75);
    const poseAt = async (i, viaSlider) => {
      const tt = t[i] + dt / 2;
      if (viaSlider) {
        await page.evaluate((v) => {
          const s = document.getElementById('scrub');
          s.value = String(v);
          s.dispatchEvent(new Event('input', { bubbles: true }));
        }, tt);
      } else {
        await page.evaluate((v) => window.spotReplay.setTime(v), tt);
      }
      return page.evaluate(() => ({ pose: window.spotReplay.pose(), time: window.spotReplay.time(), px: window.spotReplay.snapshot() }));
    };
    // the logged row shown: the last one at or before the page's time
    const rowOf = (time) => { let i = 0; while (i + 1 < t.length && t[i + 1] <= time) ++i; return i; };
    const matches = (p, target) => {
      const i = rowOf(p.time);
      if (i !== target) return { ok: false, detail: `page time ${p.time} is row ${i}, expected row ${target}` };
      const base = ['x', 'y', 'z'].map((c) => csv.col(c)[i]);
      let e = 0;
      base.forEach((v, k) => { e = Math.max(e, Math.abs(v - p.pose.base[k])); });
      let ej = 0;
      for (const j of joints) ej = Math.max(ej, Math.abs(csv.col(j)[i] - p.pose.joints[j]));
      return { ok: e < 1e-4 && ej < 1e-4, detail: `base error ${e.toExponential(2)} m, joint error ${ej.toExponential(2)} rad` };
    };
    const pa = await poseAt(ia, true);
    const ma = matches(pa, ia);
    check(`slider to t = ${t[ia].toFixed(2)} s: the logged pose`, ma.ok, ma.detail);
    const pb = await poseAt(ib, false);
    const mb = matches(pb, ib);
    check(`setTime(${t[ib].toFixed(2)}): the logged pose`, mb.ok, mb.detail);
    const moved = Math.hypot(...pa.pose.base.map((v, k) => v - pb.pose.base[k]));
    const jmoved = Math.max(...joints.map((j) => Math.abs(pa.pose.joints[j] - pb.pose.joints[j])));
    check('the pose changes between the two times', moved > 1e-3 || jmoved > 1e-2, `base ${moved.toFixed(4)} m, joints ${jmoved.toFixed(3)} rad`);
    const diff = pixelDiff(pa.px, pb.px);
    check('the 3-D view at the two times differs', diff > 0.002, `${(100 * diff).toFixed(2)} % of pixels`);
    const pa2 = await poseAt(ia, false);
    const same = pixelDiff(pa.px, pa2.px);
    check('the same time renders the same view', same < 0.0005, `${(100 * same).toFixed(3)} % of pixels`);
    if (a.shots) {
      fs.mkdirSync(a.shots, { recursive: true });
      await poseAt(ia, false);
      const sa = await page.screenshot({ path: path.join(a.shots, 'replay_a.png') });
      await poseAt(ib, false);
      const sb = await page.screenshot({ path: path.join(a.shots, 'replay_b.png') });
      check('the screenshots at the two times differ', Buffer.compare(sa, sb) !== 0);
    }

    // 4. playing
    await page.evaluate(() => window.spotReplay.setTime(window.spotReplay.t0));
    await page.click('#play');
    await page.waitForTimeout(600);
    const tp = await page.evaluate(() => window.spotReplay.time());
    await page.click('#play');
    const playing = await page.evaluate(() => window.spotReplay.playing());
    check('play advances the time, pause stops it', tp > t[0] + 0.05 && !playing, `t = ${tp.toFixed(3)} s after 0.6 s`);

    // 5. outcome
    const marker = await page.$('#outcome-marker');
    const mbox = marker ? await marker.boundingBox() : null;
    const track = await (await page.$('#marks')).boundingBox();
    const status = await marker.getAttribute('data-status');
    const text = await page.textContent('#outcome-text');
    check('outcome marker shown with the run\'s status', mbox && mbox.width > 0 && mbox.height > 0 && status === summary.status,
      `status ${status}, summary ${summary.status}`);
    if (summary.status === 'fell') {
      const want = (summary.fall_time - t[0]) / (t[t.length - 1] - t[0]);
      const got = (mbox.x + mbox.width / 2 - track.x) / track.width;
      check('fall marker at the fall time', Math.abs(got - want) < 0.01, `at ${(100 * got).toFixed(1)} %, fall ${(100 * want).toFixed(1)} % of the track`);
      check('fall text gives time and reason', text.includes(`fell at t = ${summary.fall_time.toFixed(2)} s`) && text.includes(summary.failure_reason), text);
    } else if (summary.status === 'arrived') {
      check('arrival text', text === 'arrived', text);
    }
  } finally {
    await browser.close();
  }
}

main().then(() => {
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed === 0 && passed > 0 ? 0 : 1);
}, (e) => {
  console.log(`FAIL: ${e && e.stack}`);
  console.log(`${passed} passed, ${failed + 1} failed`);
  process.exit(1);
});
