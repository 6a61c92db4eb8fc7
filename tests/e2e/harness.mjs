// Shared harness of the browser end-to-end tests: a static server for web/dist on a free port
// of 127.0.0.1, and the system Chromium driven by playwright-core (never a downloaded browser).
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { before, after } from 'node:test';
import { chromium } from 'playwright-core';

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
// VELOCURVE_DIST: another build (to see a test fail on the build before a fix).
export const DIST = process.env.VELOCURVE_DIST
  ? path.resolve(process.env.VELOCURVE_DIST)
  : path.join(ROOT, 'web/dist');
export const THREE_DIR = path.join(ROOT, 'node_modules/three');
export const E2E_DIR = path.join(ROOT, 'tests/e2e');
export const SHOTS = path.join(ROOT, 'tests/screenshots');

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.wasm': 'application/wasm',
  '.json': 'application/json',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.webmanifest': 'application/manifest+json',
};

/** Serve `dir` (default web/dist) on 127.0.0.1 at a free port. Optional `prefix` mounts it in a
 * sub-folder, to check relative asset paths. */
export async function startServer({ dir = DIST, prefix = '/', mounts = {} } = {}) {
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://x');
    let rel = decodeURIComponent(url.pathname);
    // Test-only mounts, e.g. {'/__three/': node_modules/three}: served before the site.
    for (const [at, root] of Object.entries(mounts)) {
      if (rel.startsWith(at)) {
        const file = path.join(root, rel.slice(at.length));
        if (!file.startsWith(root) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) break;
        res.writeHead(200, { 'content-type': TYPES[path.extname(file)] ?? 'application/octet-stream' });
        fs.createReadStream(file).pipe(res);
        return;
      }
    }
    if (!rel.startsWith(prefix)) {
      res.writeHead(404).end('not found');
      return;
    }
    rel = rel.slice(prefix.length);
    if (rel === '' || rel.endsWith('/')) rel += 'index.html';
    const file = path.join(dir, rel);
    if (!file.startsWith(dir) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) {
      res.writeHead(404).end('not found');
      return;
    }
    res.writeHead(200, { 'content-type': TYPES[path.extname(file)] ?? 'application/octet-stream' });
    fs.createReadStream(file).pipe(res);
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  const { port } = server.address();
  return {
    url: `http://127.0.0.1:${port}${prefix}`,
    close: () => new Promise((resolve) => server.close(resolve)),
  };
}

export const CHROME =
  process.env.CHROME_PATH ||
  ['/usr/bin/chromium', '/usr/bin/chromium-browser', '/usr/bin/google-chrome'].find((p) => fs.existsSync(p));

/** The two ways headless Chromium renders here, with no GPU (chrome://gpu, Chromium 156):
 * - `fallback`: what Chromium chooses by itself on a machine without a usable GPU (a virtual
 *   machine, a remote desktop, a blocklisted GPU): WebGL "Software only" through SwiftShader, the
 *   page composited in software ("Compositing: Software only").
 * - `forced`: `--use-angle=swiftshader` makes SwiftShader stand in for a GPU everywhere: WebGL,
 *   and the browser's compositing and rasterisation too ("Hardware accelerated"), each frame of
 *   the whole window then drawn by SwiftShader — a configuration of test rigs, not of a user's
 *   browser, and a harder one (bench/fluid.mjs measures both).
 * `--enable-unsafe-swiftshader` keeps SwiftShader's WebGL allowed in both (Chromium is
 * deprecating it as an automatic fallback). */
export const GL_CONFIGS = {
  fallback: ['--enable-unsafe-swiftshader'],
  forced: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
};

/** Headless Chromium with software WebGL (SwiftShader) in configuration `gl` (GL_CONFIGS; the
 * tests use `forced`, VELOCURVE_GL chooses another); VELOCURVE_CHROME_FLAGS adds flags (space
 * separated). */
export async function launch({ gl = process.env.VELOCURVE_GL || 'forced' } = {}) {
  if (!CHROME) throw new Error('no Chromium found: install chromium or set CHROME_PATH');
  if (!GL_CONFIGS[gl])
    throw new Error(`VELOCURVE_GL: '${gl}' is not one of ${Object.keys(GL_CONFIGS).join(', ')}`);
  return chromium.launch({
    executablePath: CHROME,
    headless: true,
    args: [
      '--no-sandbox',
      '--disable-dev-shm-usage',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
      '--no-first-run',
      ...GL_CONFIGS[gl],
      ...(process.env.VELOCURVE_CHROME_FLAGS ?? '').split(' ').filter(Boolean),
    ],
  });
}

/** Open the page, collecting console errors and page errors into `errors`. The page follows
 * prefers-color-scheme: the tests see the dark theme unless they ask for `colorScheme`. */
export async function openPage(browser, url, { width = 1280, height = 720, colorScheme = 'dark' } = {}) {
  const page = await browser.newPage({ viewport: { width, height }, colorScheme });
  const errors = [];
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  return { page, errors };
}

/** Wait until the canvas shows the current scene (views.js: a full frame reaches the canvas once
 * the GPU has drawn it, stats.shownCurrent). */
export function untilShown(page) {
  return page.waitForFunction(() => window.__velocurveRender?.stats.shownCurrent !== false, null, {
    timeout: 10000,
  });
}

/** Runs in the page (installed by evaluateCanvas as window.__canvasImage): the pixels canvas `id`
 * shows, copied into a 2D canvas, as the ImageData of the rectangle at (x, y) of w × h (default
 * the whole canvas). */
function canvasImage(id, x = 0, y = 0, w = undefined, h = undefined) {
  const src = document.getElementById(id);
  const c = document.createElement('canvas');
  c.width = src.width;
  c.height = src.height;
  const ctx = c.getContext('2d');
  ctx.drawImage(src, 0, 0);
  return ctx.getImageData(x, y, w ?? c.width, h ?? c.height);
}

/** page.evaluate(fn, arg), with window.__canvasImage(id, x, y, w, h) (canvasImage) defined in the
 * page first, for code there that reads what a canvas shows. */
export async function evaluateCanvas(page, fn, arg) {
  await page.evaluate(`window.__canvasImage = ${canvasImage}`);
  return page.evaluate(fn, arg);
}

/** Count pixels of each view's half of the canvas that differ from the clear colour, once it
 * shows the current scene. */
export async function nonBackgroundPixels(page) {
  await untilShown(page);
  return evaluateCanvas(page, () => {
    const { data, width, height } = window.__canvasImage('gl');
    // The theme's clear colour (theme.js CLEAR).
    const bg = document.documentElement.dataset.theme === 'light' ? [0xf6, 0xf7, 0xf9] : [0x15, 0x17, 0x1c];
    const half = Math.floor(width / 2);
    const counts = [0, 0];
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        const i = 4 * (y * width + x);
        // A pixel counts when it was drawn (opaque) and differs from the clear colour.
        const d = Math.abs(data[i] - bg[0]) + Math.abs(data[i + 1] - bg[1]) + Math.abs(data[i + 2] - bg[2]);
        if (data[i + 3] === 255 && d > 24) counts[x < half ? 0 : 1]++;
      }
    }
    return counts;
  });
}

export function shotPath(name) {
  fs.mkdirSync(SHOTS, { recursive: true });
  return path.join(SHOTS, name);
}

/** Import `file` (a path, or {name, mimeType, buffer}) through the page's "Import scene" button. */
export async function importFile(page, file) {
  const [chooser] = await Promise.all([
    page.waitForEvent('filechooser'),
    page.getByRole('button', { name: 'Import scene', exact: true }).click(),
  ]);
  await chooser.setFiles(file);
}

/** The page's URL once its share link is written (main.js writes it at most every LINK_MS while
 * edits come in quick succession): what a user copying it from the address bar gets. */
export async function shareUrl(page) {
  await page.waitForFunction(() => !window.__velocurve.summary.linkPending, null, { timeout: 10000 });
  return page.url();
}

/** The page's read-only state (window.__velocurve.state): scene, positions, frame, … */
export function pageState(page) {
  return page.evaluate(() => window.__velocurve.state);
}

/** From now on, record every frame the timeline shows with the time of the animation frame
 * that showed it, as [frame, ms] in window.__shown (the readout changes in the timeline's tick,
 * inside an animation frame: document.timeline.currentTime is that frame's time, the clock the
 * timeline keeps; the observer itself runs after the frame's drawing, which a slow frame of
 * software WebGL delays by a few hundred milliseconds now and then). */
export function recordShownFrames(page) {
  return page.evaluate(() => {
    window.__shown = [];
    const el = document.querySelector('[data-tl=readout]');
    new MutationObserver(() => {
      const m = /^frame\s+(\d+)/.exec(el.textContent);
      if (m) window.__shown.push([Number(m[1]), document.timeline.currentTime ?? performance.now()]);
    }).observe(el, { childList: true, characterData: true, subtree: true });
  });
}

/** The page's recompute counter (body[data-revision]). */
export async function revision(page) {
  return Number(await page.evaluate(() => document.body.dataset.revision));
}

/** Wait until a recompute newer than revision `after` has been handled and nothing is pending. */
export async function waitForRecompute(page, after, timeout = 30000) {
  await page.waitForFunction(
    (r) => Number(document.body.dataset.revision) > r && document.body.dataset.busy === 'false',
    after,
    { timeout },
  );
}

/** Do `action` (an edit), wait for the recompute it triggers, and return the page state. */
export async function editAndWait(page, action) {
  const r = await revision(page);
  await action();
  await waitForRecompute(page, r);
  return pageState(page);
}

/** Move the timeline's Frame slider to `frame`, as a drag of it does (an input event). */
export function scrubTo(page, frame) {
  return page.getByRole('slider', { name: 'Frame' }).evaluate((el, value) => {
    el.value = value;
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, String(frame));
}

/** Choose a preset scene in the page and wait until it is drawn. */
export async function choosePreset(page, name) {
  const before = await revision(page);
  await page.getByLabel('Preset', { exact: true }).selectOption(name);
  await waitForRecompute(page, before);
}

/** Open the page (openPage) and choose preset `name` in it (choosePreset): {page, errors}. */
export async function openPreset(browser, url, name, options) {
  const opened = await openPage(browser, url, options);
  await choosePreset(opened.page, name);
  return opened;
}

/** Press the button named `buttonName` and return the download it starts (a playwright
 * Download: suggestedFilename(), path()). */
export async function download(page, buttonName) {
  const [dl] = await Promise.all([
    page.waitForEvent('download'),
    page.getByRole('button', { name: buttonName, exact: true }).click(),
  ]);
  return dl;
}

/** The preset scene files shared by every test layer. */
export const PRESET_DIR = path.join(ROOT, 'tests/fixtures/presets');
export function presetNames() {
  return fs
    .readdirSync(PRESET_DIR)
    .filter((f) => f.endsWith('.json'))
    .map((f) => f.replace(/\.json$/, ''))
    .sort();
}

/** Register before/after hooks for one test file: a static server and a browser, and with
 * `open` a page already loaded, with `preset` chosen in it. `set` receives {server, browser,
 * page?, errors?}, then the optional async `ready(s)` runs (one hook, so the order is certain). */
export function useBrowser(set, { open = false, preset, ready, mounts = {} } = {}) {
  const s = {};
  before(async () => {
    s.server = await startServer({ mounts });
    s.browser = await launch();
    if (open) Object.assign(s, await openPage(s.browser, s.server.url));
    if (open && preset) await choosePreset(s.page, preset);
    set(s);
    if (ready) await ready(s);
  });
  after(async () => {
    await s.browser?.close();
    await s.server?.close();
  });
}
