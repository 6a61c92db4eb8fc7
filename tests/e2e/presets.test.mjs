// Every preset scene (tests/fixtures/presets/*.json) loads in the page without an error, draws
// both sequences and the arm, and leaves a screenshot tests/screenshots/preset-<name>.png.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {
  nonBackgroundPixels,
  shotPath,
  pageState,
  choosePreset,
  presetNames,
  PRESET_DIR,
  useBrowser,
} from './harness.mjs';

let page, errors;
useBrowser((s) => ({ page, errors } = s), { open: true });

const names = presetNames();

test('there are at least 7 presets', () => {
  assert.ok(names.length >= 7, `only ${names.length} presets: ${names.join(', ')}`);
});

for (const name of names) {
  test(`preset ${name} loads and draws`, async () => {
    const file = JSON.parse(fs.readFileSync(path.join(PRESET_DIR, `${name}.json`), 'utf8'));
    await choosePreset(page, name);
    await page.waitForTimeout(250); // a few frames of the render loop
    const st = await pageState(page);
    assert.equal(st.error, '', `alert shown: ${st.error}`);
    assert.equal(await page.locator('#error').isVisible(), false);
    assert.deepEqual(st.scene.surfaces, file.surfaces, 'the page shows the preset');
    const n = Math.round(file.duration * (file.fps ?? 24)) + 1;
    assert.equal(st.count, n, 'N + 1 samples per sequence');
    assert.equal(st.velocity.length, 3 * n);
    assert.equal(st.linear.length, 3 * n);
    assert.ok(st.hasArm, 'the arm is drawn');
    // The hand tip is on the sample of every frame (the presets are in reach of their arms):
    // 14 floats per frame, tip xyz at 9..11, reached at 12.
    for (const seq of ['linear', 'velocity']) {
      const arm = st.arm[seq];
      assert.equal(arm.length, 14 * n);
      for (let i = 0; i < n; i++) {
        assert.equal(arm[14 * i + 12], 1, `${seq} frame ${i} reached`);
        const d = Math.hypot(...[0, 1, 2].map((k) => arm[14 * i + 9 + k] - st[seq][3 * i + k]));
        assert.ok(d < 1e-9, `${seq} frame ${i}: hand tip ${d} from the sample`);
      }
    }
    const [left, right] = await nonBackgroundPixels(page);
    assert.ok(left > 5000 && right > 5000, `views drew ${left} and ${right} pixels`);
    await page.screenshot({ path: shotPath(`preset-${name}.png`) });
    assert.deepEqual(errors, [], `console errors: ${errors.join(' | ')}`);
  });
}
