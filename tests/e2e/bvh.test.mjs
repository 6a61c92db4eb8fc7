// The page's "Export BVH" file, loaded in the browser by three.js's BVHLoader: the hierarchy is
// shoulder → elbow → wrist → End Site, there is one frame per sample at 1/fps, and forward
// kinematics by three.js (AnimationMixer + world matrices) puts the End Site on every velocity
// sample within 1e-5.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { openPreset, download, useBrowser, pageState, THREE_DIR, E2E_DIR } from './harness.mjs';

let server;
let browser;
useBrowser((s) => ({ server, browser } = s), { mounts: { '/__three/': THREE_DIR, '/__test/': E2E_DIR } });

for (const preset of ['sphere-plane', 'arm-24fps', 'viviani']) {
  test(`BVHLoader: the exported hand tip follows the velocity samples (${preset})`, async () => {
    const { page } = await openPreset(browser, server.url, preset);
    const st = await pageState(page);
    const dl = await download(page, 'Export BVH');
    const text = fs.readFileSync(await dl.path(), 'utf8');
    const check = await browser.newPage();
    await check.goto(`${server.url}__test/bvh.html`);
    const got = await check.evaluate(async (bvh) => {
      const { BVHLoader } = await import('three/addons/loaders/BVHLoader.js');
      const { worldPath } = await import('/__test/clip.mjs');
      const { skeleton, clip } = new BVHLoader().parse(bvh);
      const root = skeleton.bones[0];
      const names = skeleton.bones.map((b) => b.name);
      const end = skeleton.bones.find((b) => b.name === 'ENDSITE');
      const times = clip.tracks[0].times;
      const tips = worldPath(root, clip, end);
      return { names, frames: times.length, dt: times[1] - times[0], tips };
    }, text);
    assert.deepEqual(got.names, ['shoulder', 'elbow', 'wrist', 'ENDSITE']);
    assert.equal(got.frames, st.count, 'one BVH frame per sample');
    assert.ok(Math.abs(got.dt - 1 / st.scene.fps) < 1e-6, `frame time ${got.dt}`);
    let worst = 0;
    for (let i = 0; i < st.velocity.length; i++)
      worst = Math.max(worst, Math.abs(got.tips[i] - st.velocity[i]));
    assert.ok(
      worst < 1e-5,
      `End Site off the velocity samples by ${worst}: first tips ${got.tips.slice(0, 6)}, samples ${st.velocity.slice(0, 6)}`,
    );
    await check.close();
    await page.close();
  });
}
