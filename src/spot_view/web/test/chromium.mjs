// Debian's Chromium driven by playwright-core (no browser download): the launch flags that
// keep it off the network, and a page opened from file:// with every request and console
// message recorded.

import { createRequire } from 'node:module';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

/** playwright-core from $SPOT_VIEW_NODE_MODULES (the build folder's) or beside this script. */
export function loadPlaywright() {
  const bases = [];
  if (process.env.SPOT_VIEW_NODE_MODULES) bases.push(path.join(path.dirname(path.resolve(process.env.SPOT_VIEW_NODE_MODULES)), 'x.js'));
  bases.push(import.meta.url);
  const errors = [];
  for (const b of bases) {
    try {
      return createRequire(b)('playwright-core');
    } catch (e) {
      errors.push(`${b}: ${e.message.split('\n')[0]}`);
    }
  }
  throw new Error(`playwright-core not found (${errors.join('; ')})`);
}

export const CHROMIUM_FLAGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--disable-dev-shm-usage',  // a chroot's /dev/shm may be no tmpfs
  // WebGL on the CPU (SwiftShader): there is no GPU here.
  '--enable-unsafe-swiftshader', '--use-angle=swiftshader',
];

/** Launches Chromium (a fresh temporary profile: playwright's default); extraArgs after the flags above. */
export async function launch(executablePath, viewport = { width: 1280, height: 720 }, extraArgs = []) {
  const { chromium } = loadPlaywright();
  const browser = await chromium.launch({ executablePath, headless: true, args: CHROMIUM_FLAGS.concat(extraArgs), timeout: 60000 });
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1, serviceWorkers: 'block' });
  return { browser, context };
}

/**
 * Opens file (a replay.html) and records: requests other than the page itself (aborted),
 * console errors and page errors. Resolves once window.spotReplay is ready (or failed).
 */
export async function openReplay(context, file, timeoutMs = 30000) {
  const url = pathToFileURL(path.resolve(file)).href;
  const record = { url, requests: [], consoleErrors: [], pageErrors: [], console: [] };
  await context.route('**/*', (route) => {
    const u = route.request().url();
    if (u === url) return route.continue();
    record.requests.push(u);
    return route.abort();
  });
  const page = await context.newPage();
  page.on('request', (r) => { if (r.url() !== url && !record.requests.includes(r.url())) record.requests.push(r.url()); });
  page.on('console', (m) => {
    record.console.push(`${m.type()}: ${m.text()}`);
    if (m.type() === 'error') record.consoleErrors.push(m.text());
  });
  page.on('pageerror', (e) => record.pageErrors.push(String(e && e.message)));
  const t0 = Date.now();
  await page.goto(url, { waitUntil: 'load', timeout: timeoutMs });
  await page.waitForFunction(() => window.spotReplay && ('ready' in window.spotReplay), null, { timeout: timeoutMs });
  record.loadMs = Date.now() - t0;
  record.ready = await page.evaluate(() => window.spotReplay.ready === true);
  if (!record.ready) record.pageErrors.push(await page.evaluate(() => window.spotReplay.error));
  return { page, record };
}
