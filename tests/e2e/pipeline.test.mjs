// One pipeline: every recompute is ONE call of the core's `solve` (then getters of its result),
// meshes are asked for only when the core's mesh key changes, the trace is reused when the
// core's trace key is unchanged, and no JSON text comes back across the boundary (the data
// are typed arrays and numbers; the core's counted work comes with every bundle).
import { test, beforeEach } from 'node:test';
import assert from 'node:assert/strict';
import { choosePreset, useBrowser, editAndWait } from './harness.mjs';

let page, errors;
useBrowser((s) => ({ page, errors } = s), { open: true });
beforeEach(async () => {
  await choosePreset(page, 'sphere-plane');
});

const edit = (action) => editAndWait(page, action);

/** stats = [compiles, samplingHessians, substeps, eq10Steps, traceHessians, traceReused]. */
function checkCounted(st, what) {
  assert.equal(st.calls.solve, 1, `${what}: one solve call`);
  const [compiles, hessians, substeps, eq10] = st.stats;
  assert.equal(compiles, 0, `${what}: solve compiles nothing more (the scene compiled g and q)`);
  assert.equal(hessians, 1 + substeps + eq10, `${what}: Hessians once per substep / eq. (10) step`);
}

test('a recompute is one solve call; meshes and trace follow their keys', async () => {
  // A parameter change: new meshes, new trace.
  let st = await edit(() =>
    page.getByLabel('r', { exact: true }).evaluate((el) => {
      el.value = '1.1';
      el.dispatchEvent(new Event('input', { bubbles: true }));
    }),
  );
  checkCounted(st, 'parameter edit');
  assert.equal(st.calls.meshes, 1, 'the surfaces changed: meshed once');
  assert.equal(st.calls.coarseMeshes, 1, 'and the coarse meshes drawn while dragging, once');
  assert.equal(st.stats[5], 0, 'the curve changed: traced again');
  assert.ok(st.stats[4] > 0);

  // A method change: the same meshes and trace, nothing meshed or traced.
  st = await edit(() => page.getByLabel('Method').selectOption('taylor'));
  checkCounted(st, 'method edit');
  assert.ok(st.stats[3] > 0, 'eq. (10) steps counted');
  assert.equal(st.calls.meshes, 0, 'mesh key unchanged: no meshing call');
  assert.equal(st.calls.coarseMeshes, 0, 'nor a coarse one');
  assert.equal(st.stats[5], 1, 'trace key unchanged: the trace is reused');
  assert.equal(st.stats[4], 0);
  assert.deepEqual(errors, []);
});

test('no JSON text comes back from the core', async () => {
  await edit(() => page.getByLabel('Method').selectOption('taylor-projected'));
  const strings = await page.evaluate(() => window.__velocurve.bundleStrings());
  assert.ok(strings.length > 0, 'the keys and the method name are strings');
  for (const [path, s] of strings) {
    assert.ok(s.length <= 32 && !/^[[{]/.test(s), `${path} is data, not text: ${s.slice(0, 60)}`);
  }
});
