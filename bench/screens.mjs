// Screenshots of every preset at rest, from two builds of the page, and their pixel difference:
// "nothing visibly lost" (issue 15). Also, on the new build, each playback frame drawn by the
// compositor (moving objects over the cached static layer) against the full render of the same
// frame, as drawn normally and as drawn while playback lags (the moving objects not
// multisampled). Headless Chromium with SwiftShader, 1400×850, device pixel ratio 1, dark theme.
//
//   node bench/screens.mjs --before DIR --after DIR [--out tests/screenshots/fluid] [--presets a,b]
//     [--after-query render=direct]
//
// Prints a Markdown table (max and mean per-channel difference over the views' canvas, share of
// pixels whose largest channel difference exceeds 2, 8 and 16 of 255) and writes
// before/after/diff PNGs (the diff: pixels over 8 in red on the dimmed "before").
// `--after-query Q` opens the after build at `?Q` (e.g. `render=direct`: the direct render
// pipeline against the composited one of the same build given as --before); a page drawn by the
// direct pipeline is drawn again and read in one task (its canvas is cleared once shown), and
// its playback paths are not compared (it has one path).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launch, startServer } from '../tests/e2e/harness.mjs';
import { presetHash, VIEWPORT } from './fluid.mjs';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const argv = process.argv.slice(2);
const opt = (n, d) => (argv.includes(n) ? argv[argv.indexOf(n) + 1] : d);
const OUT = path.resolve(opt('--out', path.join(ROOT, 'tests/screenshots/fluid')));
const PRESETS = opt(
  '--presets',
  fs
    .readdirSync(path.join(ROOT, 'tests/fixtures/presets'))
    .map((f) => f.replace(/\.json$/, ''))
    .join(','),
).split(',');

const AFTER_QUERY = opt('--after-query', '');

async function open(browser, url, preset) {
  const context = await browser.newContext({ viewport: VIEWPORT, deviceScaleFactor: 1, colorScheme: 'dark' });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url + presetHash(preset));
  await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  await page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: 30000 });
  await page.waitForTimeout(1500);
  return { context, page, errors };
}

/** The views' canvas as a PNG data URL (drawn first in the same task by the direct pipeline). */
const grab = (page) =>
  page.evaluate(() => {
    if (document.body.dataset.render === 'direct') window.__velocurveRender.drawAs('full');
    return document.getElementById('gl').toDataURL('image/png');
  });

/** Difference of two PNG data URLs, computed in `page`: figures and a diff PNG. */
function diff(page, a, b) {
  return page.evaluate(
    async ([a, b]) => {
      const load = async (src) => {
        const img = new Image();
        img.src = src;
        await img.decode();
        const c = document.createElement('canvas');
        c.width = img.width;
        c.height = img.height;
        const ctx = c.getContext('2d');
        ctx.drawImage(img, 0, 0);
        return ctx.getImageData(0, 0, c.width, c.height);
      };
      const [x, y] = [await load(a), await load(b)];
      if (x.width !== y.width || x.height !== y.height) return { error: 'sizes differ' };
      const out = new ImageData(x.width, x.height);
      let max = 0;
      let sum = 0;
      let over2 = 0;
      let over8 = 0;
      let over16 = 0;
      const n = x.width * x.height;
      for (let i = 0; i < 4 * n; i += 4) {
        let d = 0;
        for (let k = 0; k < 3; k++) {
          const e = Math.abs(x.data[i + k] - y.data[i + k]);
          sum += e;
          d = Math.max(d, e);
        }
        max = Math.max(max, d);
        if (d > 2) over2++;
        if (d > 8) over8++;
        if (d > 16) over16++;
        out.data[i] = d > 8 ? 255 : x.data[i] / 3;
        out.data[i + 1] = d > 8 ? 0 : x.data[i + 1] / 3;
        out.data[i + 2] = d > 8 ? 0 : x.data[i + 2] / 3;
        out.data[i + 3] = 255;
      }
      const c = document.createElement('canvas');
      c.width = x.width;
      c.height = x.height;
      c.getContext('2d').putImageData(out, 0, 0);
      return {
        size: [x.width, x.height],
        max,
        mean: sum / (3 * n),
        over2_pct: (100 * over2) / n,
        over8_pct: (100 * over8) / n,
        over16_pct: (100 * over16) / n,
        png: c.toDataURL('image/png'),
      };
    },
    [a, b],
  );
}

const save = (name, dataUrl) =>
  fs.writeFileSync(path.join(OUT, name), Buffer.from(dataUrl.split(',')[1], 'base64'));
const row = (name, d) =>
  `| ${name} | ${d.max} | ${d.mean.toFixed(3)} | ${d.over2_pct.toFixed(2)} % | ${d.over8_pct.toFixed(2)} % | ${d.over16_pct.toFixed(2)} % |`;

async function main() {
  const before = await startServer({ dir: path.resolve(opt('--before')) });
  const after = await startServer({ dir: path.resolve(opt('--after', path.join(ROOT, 'web/dist'))) });
  fs.mkdirSync(OUT, { recursive: true });
  const browser = await launch();
  const rest = [];
  const play = [];
  const lagging = [];
  try {
    for (const preset of PRESETS) {
      const a = await open(browser, before.url, preset);
      const shotA = await grab(a.page);
      await a.context.close();
      const b = await open(browser, AFTER_QUERY ? `${after.url}?${AFTER_QUERY}` : after.url, preset);
      const shotB = await grab(b.page);
      const d = await diff(b.page, shotA, shotB);
      save(`${preset}-before.png`, shotA);
      save(`${preset}-after.png`, shotB);
      save(`${preset}-diff.png`, d.png);
      rest.push(row(preset, d));
      console.error(
        `screens: ${preset} at rest: max ${d.max}, > 8: ${d.over8_pct.toFixed(2)} % ${b.errors.join(' ')}`,
      );
      // Playback frames: the composited frame against the full render of the same frame.
      const hasArm = await b.page.evaluate(
        () => window.__velocurve.state.hasArm && document.body.dataset.render !== 'direct',
      );
      if (hasArm) {
        await b.page.waitForFunction(() => window.__velocurveRender.stats.cacheReady, null, {
          timeout: 60000,
        });
        const count = await b.page.evaluate(() => window.__velocurve.state.count);
        for (const f of [Math.floor(count / 3), Math.floor((2 * count) / 3)]) {
          const pair = [];
          for (const mode of ['full', 'composite', 'composite-single']) {
            // Drawn and read in one task (an animation frame in between could draw again).
            const shot = await b.page.evaluate(
              ([f, mode]) => {
                const R = window.__velocurveRender;
                R.setFrame(f - 1);
                R.drawAs('full');
                R.setFrame(f);
                if (!R.drawAs(mode)) throw new Error(`could not draw by ${mode}`);
                return document.getElementById('gl').toDataURL('image/png');
              },
              [f, mode],
            );
            pair.push(shot);
          }
          const e = await diff(b.page, pair[0], pair[1]);
          save(`${preset}-frame${f}-composite-diff.png`, e.png);
          play.push(row(`${preset}, frame ${f}`, e));
          const g = await diff(b.page, pair[0], pair[2]);
          save(`${preset}-frame${f}-composite-single-diff.png`, g.png);
          lagging.push(row(`${preset}, frame ${f}`, g));
        }
      }
      await b.context.close();
    }
  } finally {
    await browser.close();
    await before.close();
    await after.close();
  }
  const head = '| | max | mean | > 2 | > 8 | > 16 |\n|---|---|---|---|---|---|';
  console.log(
    `At rest, before → after${AFTER_QUERY ? ` ?${AFTER_QUERY}` : ''} (${VIEWPORT.width}×${VIEWPORT.height}, the views' canvas):\n\n${head}`,
  );
  console.log(rest.join('\n'));
  console.log(`\nPlayback frames, composited → full render of the same frame (after):\n\n${head}`);
  console.log(play.join('\n'));
  console.log(
    `\nPlayback frames while playback lags (moving objects not multisampled) → full render:\n\n${head}`,
  );
  console.log(lagging.join('\n'));
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
