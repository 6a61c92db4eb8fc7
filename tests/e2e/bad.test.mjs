// The bad-input corpus (tests/fixtures/bad/, shared with the CLI test): each file imported through
// "Import scene" shows the core's one-line message naming the field next to the button (the
// import's result, an alert), and the page keeps the last valid scene (samples unchanged) and the
// saved state.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { openPreset, pageState, useBrowser, importFile } from './harness.mjs';

const BAD = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../fixtures/bad');
const EXPECT = JSON.parse(fs.readFileSync(path.join(BAD, 'expect.json'), 'utf8'));

let server, browser;
useBrowser((s) => ({ server, browser } = s));

test('every bad scene shows its message and keeps the last valid scene', async () => {
  const { page, errors } = await openPreset(browser, server.url, 'sphere-plane');
  const valid = await pageState(page);
  const savedScene = () => page.evaluate(() => JSON.parse(localStorage.getItem('velocurve:v1')).scene);
  const saved = await savedScene();
  assert.ok(saved?.surfaces, 'a valid scene is saved');
  const names = Object.keys(EXPECT).sort();
  assert.ok(names.length >= 40, `only ${names.length} bad scenes`);
  const result = page.locator('#import-result');
  for (const name of names) {
    // Clear the previous message so that each file's own message is awaited.
    await page.evaluate(() => {
      document.getElementById('import-result').textContent = '';
    });
    await importFile(page, path.join(BAD, name));
    const want = EXPECT[name];
    await page
      .waitForFunction(
        () => /^Not imported/.test(document.getElementById('import-result')?.textContent ?? ''),
        null,
        { timeout: 20000 },
      )
      .catch(() => assert.fail(`${name}: no message was shown`));
    await page.waitForFunction(() => document.body.dataset.busy === 'false');
    assert.equal(await result.getAttribute('role'), 'alert', `${name}: the refusal is an alert`);
    const text = (await result.textContent()).trim();
    assert.ok(text.includes(`${want}`), `${name}: wanted a message naming ${want}, got "${text}"`);
    assert.ok(
      !text.includes('\n') && !/panicked|undefined|NaN|RuntimeError/.test(text),
      `${name}: "${text}"`,
    );
    const st = await pageState(page);
    assert.deepEqual(st.velocity, valid.velocity, `${name}: the last valid scene must stay drawn`);
  }
  // The last valid scene stays saved (a refused import is not even kept as the draft: it was refused as a whole).
  assert.deepEqual(await savedScene(), saved, 'the saved valid scene is untouched');
  assert.deepEqual(errors, [], `console errors: ${errors.join(' | ')}`);
  await page.close();
});

test('an over-long share link and an over-large file are refused with the limit named', async () => {
  const { page } = await openPreset(browser, server.url, 'helix');
  const valid = await pageState(page);
  await page.goto(`${server.url}#scene=${'A'.repeat(250_000)}`);
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
  const notice = await page.locator('#notice').textContent();
  assert.match(notice, /the link is 2500\d\d characters long, the limit is 200000/);
  assert.deepEqual((await pageState(page)).velocity, valid.velocity, 'fell back to the saved scene');

  const big = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'velocurve-')), 'big.json');
  fs.writeFileSync(big, `{"pad": "${'x'.repeat(1 << 20)}"}`);
  await importFile(page, big);
  await page.waitForFunction(() =>
    /limit is 1048576/.test(document.getElementById('import-result').textContent),
  );
  assert.deepEqual((await pageState(page)).velocity, valid.velocity);
  await page.close();
});
