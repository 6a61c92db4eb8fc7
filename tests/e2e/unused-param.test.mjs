// A parameter that neither g nor q uses says so on its row ("unused", also in the inputs'
// accessible description), one click on its Remove takes it out, and the exported scene then
// holds no such parameter. A parameter the curve uses shows no such line.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { openPreset, download, pageState, editAndWait, useBrowser } from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

/** Parameter `name`'s row: its visible text and the accessible description of its slider. */
function rowOf(page, name) {
  return page.getByLabel(name, { exact: true }).evaluate((el) => {
    const row = el.closest('.param');
    const described = (el.getAttribute('aria-describedby') ?? '')
      .split(/\s+/)
      .map((id) => document.getElementById(id))
      .filter((d) => d && !d.hidden)
      .map((d) => d.textContent)
      .join(' ');
    return { text: row.innerText, described };
  });
}

test('a parameter the curve no longer uses says unused, and one click removes it from the scene', async () => {
  const { page } = await openPreset(browser, server.url, 'arm-24fps');
  let row = await rowOf(page, 'r');
  assert.doesNotMatch(row.text, /unused/i, 'r is used by the preset’s g: no unused line');

  let st = await editAndWait(page, () =>
    page.getByLabel('g(x, y, z)', { exact: true }).fill('x^2 + y^2 + z^2 - 1'),
  );
  assert.equal(st.error, '');
  assert.equal(st.scene.params.r, 0.3, 'the parameter stays in the scene until removed');
  row = await rowOf(page, 'r');
  assert.match(row.text, /unused/i, 'the row says r is unused');
  assert.match(row.described, /unused/i, "and the slider's accessible description says it");

  st = await editAndWait(page, () => page.getByRole('button', { name: 'Remove parameter r' }).click());
  assert.equal(st.error, '');
  assert.equal(await page.getByLabel('r', { exact: true }).count(), 0, 'one click removed the row');
  const dl = await download(page, 'Export scene');
  const scene = JSON.parse(fs.readFileSync(await dl.path(), 'utf8'));
  assert.equal(scene.surfaces.g, 'x^2 + y^2 + z^2 - 1');
  assert.ok(!('r' in (scene.params ?? {})), 'the exported scene has no r');
  await page.close();
});

test('r inside sqrt is not a use of r; r itself is', async () => {
  const { page } = await openPreset(browser, server.url, 'torus-plane');
  const g = page.getByLabel('g(x, y, z)', { exact: true });
  await editAndWait(page, () => g.fill('(sqrt(x^2 + y^2) - R)^2 + z^2 - 0.16'));
  assert.match((await rowOf(page, 'r')).text, /unused/i, 'sqrt does not use r');
  assert.doesNotMatch((await rowOf(page, 'R')).text, /unused/i, 'R is used');
  await editAndWait(page, () => g.fill('(sqrt(x^2 + y^2) - R)^2 + z^2 - r^2'));
  assert.doesNotMatch((await rowOf(page, 'r')).text, /unused/i, 'a curve using r shows no unused');
  assert.equal((await pageState(page)).error, '');
  await page.close();
});
