// State is never lost: the URL hash restores the scene (also for a new visitor), a bad share
// link falls back to the saved scene without touching localStorage, a half-typed expression
// survives a reload, and scene JSON / CSV / BVH exports are what they claim to be.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { BVHLoader } from 'three/addons/loaders/BVHLoader.js';
import {
  openPage,
  openPreset,
  download,
  pageState,
  revision,
  waitForRecompute,
  choosePreset,
  useBrowser,
  editAndWait,
  importFile,
  shareUrl,
} from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

const edit = editAndWait;

async function downloadText(page, buttonName) {
  const dl = await download(page, buttonName);
  return { name: dl.suggestedFilename(), text: fs.readFileSync(await dl.path(), 'utf8') };
}

test('a reload, and a new visitor with the link, get the scene back from the URL hash', async () => {
  const { page } = await openPreset(browser, server.url, 'sphere-plane');
  const st = await edit(page, () => page.getByLabel('q(x, y, z)', { exact: true }).fill('z - 0.3'));
  const url = await shareUrl(page);
  assert.match(
    url,
    /#scene=[A-Za-z0-9_-]+(&view=[A-Za-z0-9_-]+)?$/,
    'the scene (and the view) is in the hash',
  );

  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  const again = await pageState(page);
  assert.deepEqual(again.scene, st.scene);
  assert.deepEqual(again.velocity, st.velocity);
  assert.equal(await page.getByLabel('q(x, y, z)', { exact: true }).inputValue(), 'z - 0.3');

  // A fresh browser context has no localStorage: only the hash can restore the scene.
  const visitor = await openPage(browser, url);
  const v = await pageState(visitor.page);
  assert.deepEqual(v.scene, st.scene);
  assert.deepEqual(v.velocity, st.velocity);
  assert.deepEqual(visitor.errors, []);
  await visitor.page.close();
  await page.close();
});

test('a reload in the middle of a drag, before the lagging link is written, keeps the newest scene', async () => {
  const { page } = await openPreset(browser, server.url, 'sphere-plane');
  const r = page.getByLabel('r', { exact: true });
  const set = (v) =>
    r.evaluate((el, v) => {
      el.value = String(v);
      el.dispatchEvent(new Event('input', { bubbles: true }));
    }, v);
  // Values in quick succession, as a drag delivers them, until a link write waits (the link is
  // written at once after a pause, then at most every LINK_MS).
  let st = null;
  let linked = null;
  for (let i = 1; i <= 20 && !linked?.pending; i++) {
    st = await edit(page, () => set(1 + 0.01 * i));
    linked = await page.evaluate(() => ({
      pending: window.__velocurve.summary.linkPending,
      r: JSON.parse(
        atob(
          location.hash
            .match(/scene=([^&]+)/)[1]
            .replace(/-/g, '+')
            .replace(/_/g, '/'),
        ),
      ).params.r,
    }));
  }
  assert.ok(
    linked.pending && linked.r !== st.scene.params.r,
    `the link lags the drag (r ${linked.r} in the URL)`,
  );
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  assert.deepEqual((await pageState(page)).scene, st.scene, 'the reload shows the newest scene');
  assert.equal(Number(await r.inputValue()), st.scene.params.r);
  // Once written, the link holds the newest scene for a new visitor too.
  const visitor = await openPage(browser, await shareUrl(page));
  assert.deepEqual((await pageState(visitor.page)).scene, st.scene);
  await visitor.page.close();
  await page.close();
});

test("a link of the tab's own taken again (a hash-only change) is what a reload shows", async () => {
  const { page } = await openPreset(browser, server.url, 'helix');
  const helix = await shareUrl(page);
  const scene = (await pageState(page)).scene;
  await choosePreset(page, 'viviani');
  await shareUrl(page);
  await page.goto(helix); // the address bar: a hash-only change, no reload by itself
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  assert.deepEqual((await pageState(page)).scene, scene, 'the link, not the newest scene of the tab');
  await page.close();
});

test('Copy share link puts the URL with the scene on the clipboard', async () => {
  const { page } = await openPage(browser, server.url);
  await page.context().grantPermissions(['clipboard-read', 'clipboard-write'], { origin: server.url });
  await choosePreset(page, 'viviani');
  await page.getByRole('button', { name: 'Copy share link', exact: true }).click();
  await page.waitForFunction(() => !document.getElementById('notice').hidden);
  assert.match(await page.locator('#notice').textContent(), /copied/);
  const copied = await page.evaluate(() => navigator.clipboard.readText());
  assert.equal(copied, page.url());
  const visitor = await openPage(browser, copied);
  assert.deepEqual((await pageState(visitor.page)).scene, (await pageState(page)).scene);
  await visitor.page.close();
  await page.close();
});

test('a bad share link shows a message, falls back to the saved scene and keeps localStorage', async () => {
  const { page } = await openPreset(browser, server.url, 'helix');
  const saved = await pageState(page);
  const store = await page.evaluate(() => localStorage.getItem('velocurve:v1'));
  assert.ok(store && JSON.parse(store).scene, 'the scene is saved');

  for (const hash of [
    '#scene=%%%not-base64',
    `#scene=${Buffer.from('{"surfaces": 1}').toString('base64url')}`,
  ]) {
    await page.goto(`${server.url}${hash}`);
    await page.reload(); // a hash-only change does not reload by itself
    await page.waitForSelector('body[data-ready="true"]');
    const notice = page.locator('#notice');
    assert.equal(await notice.isVisible(), true, `a message for ${hash}`);
    assert.match(await notice.textContent(), /share link/);
    const st = await pageState(page);
    assert.deepEqual(st.scene, saved.scene, 'the last saved scene is shown');
    const kept = JSON.parse(await page.evaluate(() => localStorage.getItem('velocurve:v1')));
    assert.deepEqual(kept.scene, JSON.parse(store).scene, 'localStorage still holds the saved scene');
  }
  await page.close();
});

test('an invalid expression stays in its field across a reload, shown as invalid', async () => {
  const { page } = await openPreset(browser, server.url, 'sphere-plane');
  const valid = await pageState(page);
  const g = page.getByLabel('g(x, y, z)', { exact: true });
  await edit(page, () => g.fill('x^2 + y^2 + z^2 - r^'));
  assert.match((await pageState(page)).error, /^surfaces\.g: /);

  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
  assert.equal(await g.inputValue(), 'x^2 + y^2 + z^2 - r^', 'the draft is back in its field');
  assert.equal(await g.getAttribute('aria-invalid'), 'true');
  const alert = page.getByRole('alert');
  assert.equal(await alert.isVisible(), true);
  assert.match(await alert.textContent(), /^surfaces\.g: /);
  const st = await pageState(page);
  assert.deepEqual(st.scene, valid.scene, 'the last valid scene is drawn');
  assert.deepEqual(st.velocity, valid.velocity);
  await page.close();
});

test('an exported scene imports back exactly, and exports the same text again', async () => {
  const { page, errors } = await openPreset(browser, server.url, 'torus-plane');
  await edit(page, () => page.getByLabel('Method').selectOption('taylor-projected'));
  const exported = await downloadText(page, 'Export scene');
  assert.match(exported.name, /\.json$/);
  const scene = JSON.parse(exported.text);
  assert.deepEqual(scene, (await pageState(page)).scene, 'the export is the scene in the page');
  assert.equal(scene.method, 'taylor-projected');

  await choosePreset(page, 'helix'); // something else
  const file = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'velocurve-')), 'scene.json');
  fs.writeFileSync(file, exported.text);
  const r = await revision(page);
  await importFile(page, file);
  await waitForRecompute(page, r);
  const st = await pageState(page);
  assert.deepEqual(st.scene, scene, 'imported exactly');
  assert.equal((await downloadText(page, 'Export scene')).text, exported.text, 'round trip');
  assert.deepEqual(errors, []);
  await page.close();
});

test('the samples export as CSV with one row per sample of each sequence', async () => {
  const { page } = await openPreset(browser, server.url, 'sphere-plane');
  const st = await pageState(page);
  const { name, text } = await downloadText(page, 'Export samples (CSV)');
  assert.match(name, /\.csv$/);
  const lines = text.trim().split('\n');
  assert.equal(lines[0], 'sequence,n,t,s,v,x,y,z,residual');
  assert.equal(lines.length, 1 + 2 * st.count);
  const row = lines
    .find((l) => l.startsWith('velocity,1,'))
    .split(',')
    .map(Number);
  assert.deepEqual(row.slice(5, 8), st.velocity.slice(3, 6), 'positions match the page');
  await page.close();
});

test('the exported BVH loads with three.js BVHLoader', async (t) => {
  const { page } = await openPreset(browser, server.url, 'arm-24fps');
  const st = await pageState(page);
  if (!st.hasBvh) {
    t.skip('the wasm core in web/pkg has no bvh() yet');
    await page.close();
    return;
  }
  const { name, text } = await downloadText(page, 'Export BVH');
  assert.match(name, /\.bvh$/);
  const result = new BVHLoader().parse(text);
  const bones = result.skeleton.bones;
  assert.ok(bones.length >= 4, `a hierarchy of ${bones.length} bones (root, shoulder, elbow, wrist…)`);
  assert.ok(result.clip.tracks.length > 0, 'the clip animates');
  const times = result.clip.tracks[0].times;
  assert.equal(times.length, st.count, 'one key per frame');
  assert.ok(Math.abs(times[1] - times[0] - 1 / 24) < 1e-6, '24 frames per second');
  await page.close();
});

test('after an orbit the camera saved at rest is the camera shown from then on', async () => {
  // Found by the soak (seed 9): OrbitControls' damping has a tail below its change threshold
  // that kept moving the camera after the page had saved it at rest.
  const { page } = await openPreset(browser, server.url, 'sphere-plane');
  const box = await page.locator('#gl').boundingBox();
  const [x, y] = [box.x + box.width * 0.7, box.y + box.height * 0.5];
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x + 120, y + 40, { steps: 3 });
  await page.mouse.up();
  const camera = () => page.evaluate(() => JSON.stringify(window.__velocurve.summary.view.camera));
  let last = await camera();
  for (let i = 0, still = 0; i < 120 && still < 5; i++) {
    await page.waitForTimeout(200);
    const now = await camera();
    still = now === last ? still + 1 : 0;
    last = now;
  }
  const saved = await page.evaluate(() => JSON.parse(localStorage.getItem('velocurve:v1')).view.camera);
  const shown = JSON.parse(last);
  for (const k of ['p', 't'])
    shown[k].forEach((v, i) =>
      assert.ok(Math.abs(v - saved[k][i]) <= 1e-9, `camera ${k}[${i}]: shown ${v}, saved ${saved[k][i]}`),
    );
  await page.close();
});
