// Import scene: the result is said next to the button — "Imported NAME." for a scene the core
// took, "Not imported: NAME: <why>" as an alert for one it refused — and a refused file changes
// nothing else: not the drawn scene, not the form's messages, not the preset, not storage.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { openPreset, pageState, useBrowser, importFile, PRESET_DIR } from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

/** A scene file named `name` in a fresh folder: the helix preset changed by `change`. */
function sceneFile(name, change) {
  const scene = JSON.parse(fs.readFileSync(path.join(PRESET_DIR, 'helix.json'), 'utf8'));
  change(scene);
  const file = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'velocurve-')), name);
  fs.writeFileSync(file, JSON.stringify(scene));
  return file;
}

/** Import `file` and wait for the result next to the button: {text, role, inView, nearButton}. */
async function importAndRead(page, file) {
  await page.getByRole('button', { name: 'Import scene', exact: true }).scrollIntoViewIfNeeded();
  await importFile(page, file);
  await page.waitForFunction(() => {
    const el = document.getElementById('import-result');
    return el && !el.hidden && !/^Importing/.test(el.textContent);
  });
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
  return page.evaluate(() => {
    const el = document.getElementById('import-result');
    const r = el.getBoundingClientRect();
    const b = document.getElementById('btn-import').getBoundingClientRect();
    return {
      text: el.textContent,
      role: el.getAttribute('role'),
      inView: r.top >= 0 && r.bottom <= innerHeight && r.height > 0,
      nearButton: r.top - b.bottom < 120 && r.top >= b.top,
    };
  });
}

const formMessages = (page) =>
  page.evaluate(() => {
    const el = document.getElementById('error');
    return { alert: el.hidden ? '' : el.textContent, notice: document.getElementById('notice').textContent };
  });

test('a refused import says so next to the button, names the key, and changes nothing else', async () => {
  const { page, errors } = await openPreset(browser, server.url, 'helix');
  const before = await pageState(page);
  const presetShown = await page.getByLabel('Preset', { exact: true }).inputValue();
  const messages = await formMessages(page);
  const stored = await page.evaluate(() => localStorage.getItem('velocurve:v1'));

  const got = await importAndRead(
    page,
    sceneFile('bad.json', (s) => (s.fpss = 24)),
  );
  assert.match(got.text, /^Not imported: bad\.json: /, got.text);
  assert.match(got.text, /unknown key 'fpss'/, got.text);
  assert.match(got.text, /did you mean 'fps'/, got.text);
  assert.equal(got.role, 'alert', 'a refusal is announced');
  assert.ok(got.inView && got.nearButton, 'the message is next to the button, in view');

  assert.deepEqual((await pageState(page)).velocity, before.velocity, 'the scene drawn stays');
  assert.deepEqual(await formMessages(page), messages, 'no other message appears, "Imported" least of all');
  assert.equal(
    await page.getByLabel('Preset', { exact: true }).inputValue(),
    presetShown,
    'the preset stays',
  );
  assert.equal(await page.evaluate(() => localStorage.getItem('velocurve:v1')), stored, 'storage untouched');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a file that is not JSON is refused next to the button too; a good one is imported', async () => {
  const { page, errors } = await openPreset(browser, server.url, 'helix');
  const messages = await formMessages(page);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'velocurve-'));
  fs.writeFileSync(path.join(dir, 'broken.json'), '{"surfaces": ');
  const broken = await importAndRead(page, path.join(dir, 'broken.json'));
  assert.match(broken.text, /^Not imported: broken\.json: scene: invalid JSON: /, broken.text);
  assert.equal(broken.role, 'alert');
  assert.deepEqual(await formMessages(page), messages, 'the form shows no message about the file');

  const good = await importAndRead(
    page,
    sceneFile('good.json', (s) => (s.fps = 30)),
  );
  assert.equal(good.text, 'Imported good.json.');
  assert.equal(good.role, 'status');
  assert.equal((await pageState(page)).scene.fps, 30, 'the imported scene is the one drawn');
  assert.deepEqual(errors, []);
  await page.close();
});
