// Start-up (issue 15, the first frame): boot.js asks the worker for the first scene before the
// page builds its views, and the page uses that answer instead of asking again; the views make
// the first frame's programs before the first scene arrives, so that the first frame links none;
// the first frame leaves out the surfaces and arrows, the next animation frame draws everything.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { useBrowser, PRESET_DIR, pageState } from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

/** Installed before the page's scripts: the compute requests posted to the worker, the WebGL
 * contexts created and the programs linked, each with its time. */
function startupProbe() {
  const log = (window.__startup = []);
  const post = Worker.prototype.postMessage;
  Worker.prototype.postMessage = function (m, ...rest) {
    if (m?.type === 'compute') log.push(['compute', performance.now(), m.sceneJson]);
    return post.call(this, m, ...rest);
  };
  const getContext = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
    if (kind === 'webgl2') log.push(['webgl2', performance.now()]);
    return getContext.call(this, kind, ...rest);
  };
  const link = WebGL2RenderingContext.prototype.linkProgram;
  WebGL2RenderingContext.prototype.linkProgram = function (p) {
    log.push(['link', performance.now()]);
    return link.call(this, p);
  };
}

/** Installed before the page's scripts: after each animation frame in which the views drew
 * (views.js stats: frames by path), what they drew, whether the canvas shows the current scene
 * and how many of its pixels differ from the clear colour — for the first three such frames. */
function framesProbe() {
  const log = (window.__frames = []);
  const raf = window.requestAnimationFrame.bind(window);
  let n = 0; // animation frames (callbacks of one frame share its time)
  let frameTime = null;
  let last = '';
  window.requestAnimationFrame = (cb) =>
    raf((t) => {
      cb(t);
      if (t !== frameTime) [n, frameTime] = [n + 1, t];
      const stats = window.__velocurveRender?.stats;
      if (!stats || log.length >= 3) return;
      const drawn = { first: stats.first, fast: stats.fast, full: stats.full };
      if (JSON.stringify(drawn) === last || drawn.first + drawn.fast + drawn.full === 0) return;
      last = JSON.stringify(drawn);
      const src = document.getElementById('gl');
      const c = document.createElement('canvas');
      [c.width, c.height] = [src.width, src.height];
      const ctx = c.getContext('2d');
      ctx.drawImage(src, 0, 0);
      const { data } = ctx.getImageData(0, 0, c.width, c.height);
      let pixels = 0;
      for (let i = 0; i < data.length; i += 4) {
        const d = Math.abs(data[i] - 0x15) + Math.abs(data[i + 1] - 0x17) + Math.abs(data[i + 2] - 0x1c);
        if (d > 24) pixels++;
      }
      log.push({ n, ...drawn, current: stats.shownCurrent, pixels: pixels / (c.width * c.height) });
    });
}

async function start(hash = '') {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, colorScheme: 'dark' });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.addInitScript(startupProbe);
  await page.addInitScript(framesProbe);
  await page.goto(server.url + hash);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  await page.waitForFunction(() => performance.getEntriesByName('velocurve:first-frame').length > 0);
  await page.waitForFunction(() => window.__frames.length >= 2);
  const r = await page.evaluate(() => ({
    log: window.__startup,
    frames: window.__frames,
    marks: Object.fromEntries(performance.getEntriesByType('mark').map((m) => [m.name, m.startTime])),
  }));
  return { context, page, errors, ...r };
}

test('the first scene is asked for once, before the WebGL context is made', async () => {
  const { context, page, errors, log } = await start();
  const computes = log.filter((e) => e[0] === 'compute');
  const gl = log.find((e) => e[0] === 'webgl2');
  assert.equal(computes.length, 1, 'one compute at start-up: the answer asked for early is used');
  assert.ok(computes[0][1] < gl[1], 'asked before the views exist');
  const st = await pageState(page);
  const preset = JSON.parse(fs.readFileSync(path.join(PRESET_DIR, 'sphere-plane.json'), 'utf8'));
  assert.deepEqual(JSON.parse(computes[0][2]), preset, 'the scene computed is the default preset');
  assert.equal(st.preset, 'sphere-plane', 'which the page shows');
  assert.deepEqual(errors, []);
  await context.close();
});

test("a share link's scene is the one asked for first", async () => {
  const scene = JSON.parse(fs.readFileSync(path.join(PRESET_DIR, 'viviani.json'), 'utf8'));
  const hash = `#scene=${Buffer.from(JSON.stringify(scene)).toString('base64url')}`;
  const { context, page, errors, log } = await start(hash);
  const computes = log.filter((e) => e[0] === 'compute');
  assert.equal(computes.length, 1);
  assert.deepEqual(JSON.parse(computes[0][2]), scene);
  const { draft } = await pageState(page);
  for (const key of ['surfaces', 'params', 'speed', 'fps', 'duration', 'method'])
    assert.deepEqual(draft[key], scene[key], key);
  assert.deepEqual(errors, []);
  await context.close();
});

test('the first frame links no program: the views made them before the first scene came', async () => {
  const { context, errors, log, marks } = await start();
  const links = log.filter((e) => e[0] === 'link');
  assert.ok(links.length > 0);
  const warm = marks['velocurve:warm'];
  const first = marks['velocurve:first-frame'];
  assert.ok(warm < first);
  const late = links.filter((e) => e[1] > warm && e[1] <= first);
  assert.equal(late.length, 0, `${late.length} programs linked between the warm-up and the first frame`);
  assert.deepEqual(errors, []);
  await context.close();
});

test('the first frame draws the curve, markers and arms; the next animation frame everything', async () => {
  const { context, errors, frames } = await start();
  const [first, next] = frames;
  assert.deepEqual([first.first, first.fast, first.full], [1, 0, 0], 'the first frame is the partial one');
  assert.equal(first.current, false, 'which is not the current scene shown (tests wait for more)');
  assert.ok(first.pixels > 0.003, `the first frame drew the curve and markers (${first.pixels})`);
  assert.deepEqual([next.first, next.fast, next.full], [1, 1, 0], 'then a fast frame of everything');
  assert.equal(next.n, first.n + 1, 'in the next animation frame');
  assert.equal(next.current, true);
  // The default scene's surfaces (a sphere and a plane) cover much of the views.
  assert.ok(
    next.pixels > 2 * first.pixels,
    `the surfaces drawn: ${first.pixels} → ${next.pixels} of the pixels`,
  );
  assert.deepEqual(errors, []);
  await context.close();
});
