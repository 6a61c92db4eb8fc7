// Embed mode (issue #13): ?embed=1 in an iframe of a test parent page (tests/e2e/embed-parent.html)
// at 320×240 and 800×450 shows the two views, the timeline and the legend and nothing else,
// without scrolling; the parent drives play, pause, seek, scene and tour, and receives ready and
// frame; malformed messages (and messages not from the parent) are ignored; a hostile scene is
// refused like a bad share link (an error message, the scene shown stays); the embedded page
// never writes this browser's saved scene; "Copy embed code" gives a snippet that shows the
// full page's scene.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {
  startServer,
  launch,
  openPage,
  pageState,
  choosePreset,
  nonBackgroundPixels,
  shotPath,
  E2E_DIR,
  ROOT,
} from './harness.mjs';

let server, browser;
before(async () => {
  server = await startServer({ mounts: { '/__test/': E2E_DIR } });
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.close();
});

const preset = (name) =>
  JSON.parse(fs.readFileSync(path.join(ROOT, `tests/fixtures/presets/${name}.json`), 'utf8'));

/** The parent page with the embed at w×h; resolves {page, frame} once the embed said ready. */
async function openParent(w, h, src = `${server.url}?embed=1`) {
  const page = await browser.newPage({ viewport: { width: w + 40, height: h + 80 }, colorScheme: 'dark' });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  const url = `${server.url}__test/embed-parent.html?w=${w}&h=${h}&src=${encodeURIComponent(src)}`;
  await page.goto(url);
  await page.waitForFunction(() => window.received.some((m) => m?.velocurve === 'ready'), null, {
    timeout: 30000,
  });
  const frame = page.frames().find((f) => f.url().includes('embed=1'));
  await frame.waitForFunction(() => document.body.dataset.busy === 'false');
  return { page, frame, errors };
}

const received = (page) => page.evaluate(() => window.received);
const send = (page, msg) => page.evaluate((m) => window.send(m), msg);
/** Wait for a message from the embed matching `pred` (a function source string of m). */
const waitFor = (page, pred) =>
  page.waitForFunction((p) => window.received.some(new Function('m', `return ${p}`)), pred, {
    timeout: 30000,
  });

for (const [w, h] of [
  [320, 240],
  [800, 450],
]) {
  test(`embed at ${w}×${h}: views, timeline and legend only, fitting the frame`, async () => {
    const { page, frame, errors } = await openParent(w, h);
    const layout = await frame.evaluate(() => {
      const shown = (sel) => {
        const el = document.querySelector(sel);
        if (!el) return null;
        const r = el.getBoundingClientRect();
        return getComputedStyle(el).display !== 'none' && r.width > 0 && r.height > 0
          ? { x: r.x, y: r.y, w: r.width, h: r.height }
          : null;
      };
      return {
        inner: [innerWidth, innerHeight],
        scroll: [document.documentElement.scrollWidth, document.documentElement.scrollHeight],
        gl: shown('#gl'),
        play: shown('[data-tl="play"]'),
        slider: shown('[data-tl="slider"]'),
        legend: shown('#embed-legend'),
        header: shown('header'),
        side: shown('#side'),
        graphs: shown('#graphs'),
        labels: [shown('#label-linear'), shown('#label-velocity')],
      };
    });
    assert.deepEqual(layout.inner, [w, h]);
    assert.ok(layout.scroll[0] <= w && layout.scroll[1] <= h, `no scrolling: ${layout.scroll} in ${w}×${h}`);
    assert.equal(layout.header, null, 'no header');
    assert.equal(layout.side, null, 'no scene form');
    assert.equal(layout.graphs, null, 'no plots');
    for (const k of ['gl', 'play', 'slider', 'legend'])
      assert.ok(
        layout[k] && layout[k].y + layout[k].h <= h + 0.5 && layout[k].x + layout[k].w <= w + 0.5,
        `${k} inside`,
      );
    assert.ok(layout.gl.h >= h * 0.55, `the views take most of the frame (${layout.gl.h} of ${h})`);
    assert.ok(layout.slider.w >= 40, `the slider is usable (${layout.slider.w} px)`);
    // Side by side (the frame is wider than high), both drawn.
    assert.ok(layout.labels[1].x > layout.labels[0].x + w / 3, 'the views are side by side');
    const [left, right] = await nonBackgroundPixels(frame);
    assert.ok(left > 300 && right > 300, `both views drawn: ${left}, ${right}`);
    await page.screenshot({ path: shotPath(`embed-${w}x${h}.png`) });
    assert.deepEqual(errors, []);
    await page.close();
  });
}

test('the parent drives play, pause, seek, scene and tour, and receives ready and frame', async () => {
  const { page, frame, errors } = await openParent(800, 450);
  const msgs = await received(page);
  assert.deepEqual(msgs[0], { velocurve: 'ready' }, 'ready comes first');

  await send(page, { velocurve: 'play' });
  await page.waitForFunction(() => window.received.filter((m) => m.velocurve === 'frame').length >= 3, null, {
    timeout: 30000,
  });
  assert.equal((await pageState(frame)).playing, true);
  await send(page, { velocurve: 'pause' });
  await frame.waitForFunction(() => !window.__velocurve.state.playing);
  const frames = (await received(page)).filter((m) => m.velocurve === 'frame');
  for (let i = 1; i < frames.length; i++)
    assert.ok(frames[i].frame !== frames[i - 1].frame, 'one message per change');
  for (const m of frames) {
    assert.deepEqual(Object.keys(m).sort(), ['frame', 't', 'velocurve']);
    assert.ok(Math.abs(m.t - m.frame / 24) < 1e-9, `t = frame / fps (${m.frame}, ${m.t})`);
  }

  await send(page, { velocurve: 'seek', frame: 10 });
  await waitFor(page, "m.velocurve === 'frame' && m.frame === 10");
  assert.equal((await pageState(frame)).frame, 10);
  await send(page, { velocurve: 'seek', frame: 100000 });
  await frame.waitForFunction(() => window.__velocurve.state.frame === window.__velocurve.state.count - 1);

  const viviani = preset('viviani');
  await send(page, { velocurve: 'scene', scene: viviani });
  await frame.waitForFunction(
    (q) => window.__velocurve.state.scene.surfaces.q === q && document.body.dataset.busy === 'false',
    viviani.surfaces.q,
  );
  const st = await pageState(frame);
  assert.equal(st.scene.surfaces.g, viviani.surfaces.g);
  assert.equal(st.count, Math.round(viviani.duration * viviani.fps) + 1);
  assert.ok(!(await received(page)).some((m) => m.velocurve === 'error'), 'no error');
  // The hash of the embed keeps the scene (the "Open in velocurve" link has it too).
  const open = await frame.locator('#embed-open').getAttribute('href');
  assert.ok(!open.includes('embed=1') && open.includes('#scene='), open);

  await send(page, { velocurve: 'tour', step: 3 });
  await frame.waitForFunction(() => document.querySelector('.tour-count')?.textContent === 'step 3 of 10');
  await frame.locator('.tour').press('Escape');
  await frame.waitForFunction(() => !document.querySelector('.tour'));
  // Nothing of this browser's saved state was written by the embed.
  assert.equal(await page.evaluate(() => localStorage.getItem('velocurve:v1')), null);
  assert.deepEqual(errors, []);
  await page.close();
});

test('malformed messages, and messages not from the parent, are ignored', async () => {
  const { page, frame } = await openParent(800, 450);
  const before = await pageState(frame);
  for (const m of [
    'play',
    null,
    42,
    ['play'],
    { velocurve: 'PLAY' },
    { velocurve: 'play', now: true },
    { velocurve: 'seek' },
    { velocurve: 'seek', frame: 2.5 },
    { velocurve: 'seek', frame: '3' },
    { velocurve: 'seek', frame: -1 },
    { velocurve: 'seek', frame: 4, extra: 1 },
    { velocurve: 'tour', step: 0 },
    { velocurve: 'tour', step: 11 },
    { velocurve: 'scene' },
    { velocurve: 'nope' },
    { seek: 3 },
    { velocurve: ['play'] },
  ])
    await send(page, m);
  // Not from the parent: the embed posting to itself.
  await frame.evaluate(() => window.postMessage({ velocurve: 'seek', frame: 3 }, '*'));
  await send(page, { velocurve: 'seek', frame: 5 }); // a sentinel: handled after all the others
  await waitFor(page, "m.velocurve === 'frame' && m.frame === 5");
  const after = await pageState(frame);
  assert.equal(after.frame, 5);
  assert.equal(after.playing, false);
  assert.deepEqual(after.scene, before.scene);
  assert.equal(await frame.locator('.tour').count(), 0, 'no tour opened');
  const msgs = await received(page);
  assert.deepEqual(
    msgs.filter((m) => m.velocurve !== 'ready'),
    [{ velocurve: 'frame', frame: 5, t: 5 / 24 }],
    'the sentinel is the only thing that happened',
  );
  await page.close();
});

test('a hostile scene message is refused like a bad share link; the scene shown stays', async () => {
  const { page, frame, errors } = await openParent(800, 450);
  const before = await pageState(frame);
  const base = preset('sphere-plane');
  const cases = [
    [{ ...base, surfaces: { g: 'x+'.repeat(1500) + 'x', q: 'z' } }, /surfaces\.g/],
    [{ ...base, duration: 1e7 }, /duration/],
    [{ ...base, evil: '<img src=x onerror=alert(1)>' }, /evil/],
    [{ ...base, params: { r: 'x'.repeat(250000) } }, /limit is 200000/],
    ['{"version": 1}', /not a scene object/],
    [[1, 2, 3], /not a scene object/],
  ];
  for (const [scene, pattern] of cases) {
    const n = (await received(page)).filter((m) => m.velocurve === 'error').length;
    await send(page, { velocurve: 'scene', scene });
    await page.waitForFunction((k) => window.received.filter((m) => m.velocurve === 'error').length > k, n, {
      timeout: 30000,
    });
    await frame.waitForFunction(() => document.body.dataset.busy === 'false');
    const err = (await received(page)).filter((m) => m.velocurve === 'error').at(-1);
    assert.deepEqual(Object.keys(err).sort(), ['message', 'velocurve']);
    assert.match(err.message, /^This scene is not valid: /);
    assert.match(err.message, pattern);
    const st = await pageState(frame);
    assert.deepEqual(st.scene, before.scene, 'the scene shown stays');
    assert.deepEqual(st.draft, before.draft, 'and so does the draft');
    assert.deepEqual(st.velocity, before.velocity);
  }
  assert.equal(await frame.evaluate(() => document.querySelectorAll('img[src="x"]').length), 0);
  assert.deepEqual(errors, []);
  await page.close();
});

test('"Copy embed code" gives an iframe snippet that shows the full page\'s scene', async () => {
  const ctx = await browser.newContext({
    viewport: { width: 1280, height: 720 },
    colorScheme: 'dark',
    permissions: ['clipboard-read', 'clipboard-write'],
  });
  const { page } = await openPage(ctx, server.url);
  await choosePreset(page, 'helix');
  await page.getByRole('button', { name: 'Copy embed code' }).click();
  await page.waitForFunction(() => !document.getElementById('notice').hidden);
  const code = await page.evaluate(() => navigator.clipboard.readText());
  const m = code.match(
    /^<iframe src="([^"]+)" width="800" height="450" style="border: 0" title="[^"]+"[^>]*><\/iframe>$/,
  );
  assert.ok(m, code);
  const src = m[1].replace(/&amp;/g, '&');
  assert.match(src, /\?embed=1#scene=/);
  const full = await pageState(page);
  await ctx.close();
  const { page: parent, frame } = await openParent(800, 450, src);
  const st = await pageState(frame);
  assert.deepEqual(st.scene, full.scene);
  await parent.close();
});
