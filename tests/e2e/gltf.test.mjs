// The glTF export. (1) The Khronos glTF-Validator reports 0 errors and 0 warnings on the CLI's
// export of every preset (`velocurve gltf`, built here by cargo) and on the page's "Export glTF"
// file. (2) The page's file loaded in Chromium by three.js's GLTFLoader: each animation
// ('velocity', 'linear') played by an AnimationMixer puts its arm's `hand` node on every sample
// of that sequence, in glTF's y-up axes (x, y, z) ↦ (x, z, −y), within 1e-5 (f32).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { validateBytes } from 'gltf-validator';
import {
  openPreset,
  download,
  useBrowser,
  pageState,
  presetNames,
  PRESET_DIR,
  THREE_DIR,
  E2E_DIR,
} from './harness.mjs';

const ROOT = path.resolve(E2E_DIR, '../..');

/** The validator's report: counts and the messages that are errors or warnings. */
async function validate(bytes) {
  const report = await validateBytes(new Uint8Array(bytes));
  const { numErrors, numWarnings, numInfos, messages } = report.issues;
  const bad = messages.filter((m) => m.severity <= 1).map((m) => `${m.code} ${m.message} ${m.pointer ?? ''}`);
  return { numErrors, numWarnings, numInfos, bad };
}

test('glTF-Validator: 0 errors and 0 warnings on the CLI export of every preset', async () => {
  // Whatever was built before, use this tree's CLI (a no-op after `cargo test`).
  execFileSync('cargo', ['build', '-q', '-p', 'velocurve-cli'], { cwd: ROOT, stdio: 'inherit' });
  const cli = path.join(ROOT, 'target/debug/velocurve');
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'velocurve-gltf-'));
  for (const name of presetNames()) {
    const out = path.join(dir, `${name}.glb`);
    execFileSync(cli, ['gltf', path.join(PRESET_DIR, `${name}.json`), '-o', out]);
    const bytes = fs.readFileSync(out);
    const r = await validate(bytes);
    console.log(
      `${name}.glb: ${bytes.length} bytes, ${r.numErrors} errors, ${r.numWarnings} warnings, ${r.numInfos} infos`,
    );
    assert.equal(r.numErrors + r.numWarnings, 0, `${name}: ${r.bad.join('; ')}`);
  }
  fs.rmSync(dir, { recursive: true });
});

let server;
let browser;
useBrowser((s) => ({ server, browser } = s), { mounts: { '/__three/': THREE_DIR, '/__test/': E2E_DIR } });

for (const preset of ['arm-24fps', 'viviani', 'sphere-plane']) {
  test(`GLTFLoader: each animation puts its arm's hand on every sample (${preset})`, async () => {
    const { page, errors } = await openPreset(browser, server.url, preset);
    const st = await pageState(page);
    const dl = await download(page, 'Export glTF');
    assert.equal(dl.suggestedFilename(), 'velocurve.glb');
    const bytes = fs.readFileSync(await dl.path());
    const r = await validate(bytes);
    assert.equal(r.numErrors + r.numWarnings, 0, `page export: ${r.bad.join('; ')}`);

    // The bvh.html test page only provides the import map for three.js.
    const check = await browser.newPage();
    await check.goto(`${server.url}__test/bvh.html`);
    const got = await check.evaluate(async (b64) => {
      const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
      const { worldPath } = await import('/__test/clip.mjs');
      const data = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0)).buffer;
      const gltf = await new GLTFLoader().parseAsync(data, '');
      const { parser } = gltf;
      const nameOf = (o) => {
        const a = parser.associations.get(o);
        return a?.nodes === undefined ? null : parser.json.nodes[a.nodes].name;
      };
      const out = { animations: gltf.animations.map((c) => c.name), seqs: {} };
      for (const clip of gltf.animations) {
        const group = gltf.scene.getObjectByName(`arm_${clip.name}`);
        // The chain below the group, by the names in the file (three.js makes the second arm's
        // names unique: hand_1, …).
        const chain = [];
        for (
          let o = group.children[0];
          o;
          o = o.children.find((c) => nameOf(c) !== null && !nameOf(c).endsWith('_bone'))
        )
          chain.push(o);
        const hand = chain[chain.length - 1];
        out.seqs[clip.name] = {
          chain: chain.map(nameOf),
          tracks: clip.tracks.map((t) => t.name.split('.').pop()),
          times: Array.from(clip.tracks[0].times),
          hands: worldPath(gltf.scene, clip, hand),
        };
      }
      out.meshes = parser.json.meshes.map((m) => m.name);
      out.extras = gltf.scene.userData.velocurve?.scene?.fps;
      return out;
    }, bytes.toString('base64'));

    assert.deepEqual(got.animations, ['velocity', 'linear']);
    for (const m of ['curve', 'samples_velocity', 'samples_linear', 'surface_g', 'surface_q'])
      assert.ok(got.meshes.includes(m), `mesh ${m}`);
    assert.equal(got.extras, st.scene.fps, 'the scene in extras');
    let worst = 0;
    for (const seq of ['velocity', 'linear']) {
      const s = got.seqs[seq];
      assert.deepEqual(s.chain, ['shoulder', 'elbow', 'wrist', 'hand']);
      assert.deepEqual(s.tracks, ['quaternion', 'quaternion', 'quaternion']);
      assert.equal(s.times.length, st.count, 'one keyframe per sample');
      for (let n = 0; n < s.times.length; n++)
        assert.ok(Math.abs(s.times[n] - n / st.scene.fps) < 1e-6, `t${n} = ${s.times[n]}`);
      const p = st[seq];
      for (let n = 0; n < st.count; n++) {
        const want = [p[3 * n], p[3 * n + 2], -p[3 * n + 1]];
        for (let k = 0; k < 3; k++) worst = Math.max(worst, Math.abs(s.hands[3 * n + k] - want[k]));
      }
      assert.ok(worst < 1e-5, `${seq}: hand off the samples by ${worst}`);
    }
    console.log(
      `${preset}: page export ${bytes.length} bytes, max |hand − sample| ${worst.toExponential(2)}`,
    );
    assert.deepEqual(errors, []);
    await check.close();
    await page.close();
  });
}
