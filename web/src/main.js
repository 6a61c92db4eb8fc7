// Composes the page. The scene being edited (the draft) goes to the worker on every edit; each
// answer (a bundle with everything computed) is drawn once, then playback only moves what is
// already there. State lives in the URL hash and localStorage (state.js).
import * as THREE from 'three';
import GUI from 'lil-gui';
import { createClient } from './client.js';
import { createViews, LAYER_LINEAR, LAYER_VELOCITY } from './views.js';
import { createObjects, COLORS } from './objects.js';
import { createArm } from './arm.js';
import { layout, setLayout } from './layout.js';
import { createOverlay } from './overlay.js';
import { createSpeedEditor } from './speedEditor.js';
import { createPlots } from './plots.js';
import { createTimeline } from './timeline.js';
import { createPanel } from './panel.js';
import { PRESETS, DEFAULT_PRESET, presetScene } from './presets.js';
import { readHash, writeHash, loadSaved, saveValid, saveDraft, sceneText } from './state.js';
import { download, onFilePicked } from './files.js';

const $ = (id) => document.getElementById(id);
const body = document.body;

// Display settings (lil-gui); changes touch materials and visibility only.
const display = {
  surfaceG: true,
  surfaceQ: true,
  opacity: 0.38,
  otherComponents: true,
  markers: true,
  markerSize: 1,
  arm: true,
  arrows: true,
  resolution: 48,
};

async function main() {
  const client = createClient({
    onBusy(b) {
      // The drawing of an answer runs after this callback: report idle once it is done.
      if (b) body.dataset.busy = 'true';
      else setTimeout(() => (body.dataset.busy = String(client.busy)), 0);
    },
  });
  // The buffer layouts come from the core; every module reads them.
  setLayout(await client.layout());

  const views = createViews($('gl'), [$('label-linear'), $('label-velocity')]);
  const objects = createObjects(views.scene);
  const arms = [
    createArm(views.scene, LAYER_LINEAR, COLORS.linear),
    createArm(views.scene, LAYER_VELOCITY, COLORS.velocity),
  ];
  const overlay = createOverlay(views.scene, $('math'));
  const plots = createPlots($('plot-v'), $('plot-ds'));

  let draft = null; // the scene as edited (may be invalid)
  let valid = null; // the last scene the core accepted (normalised)
  let current = null; // the bundle drawn
  let currentText = null; // the scene text that bundle was solved from (for the exports)
  let revision = 0;
  const drawn = { meshKey: null, traceKey: null };

  const panel = createPanel($('side'), {
    presets: PRESETS,
    onEdit: (change) => edit(change),
    onPreset: (name) => load(presetScene(name), { reframe: true }),
  });
  const editor = createSpeedEditor($('speed'), { onChange: (speed) => edit((d) => (d.speed = speed)) });

  function onFrame(n) {
    views.invalidate();
    objects.setCurrent(n);
    arms[0].show(n);
    arms[1].show(n);
    overlay.show(n);
    const t = current ? current.velocity.t[Math.min(n, current.velocity.t.length - 1)] : 0;
    plots.setTime(t);
    editor.setTime(t);
  }
  const timeline = createTimeline($('timeline'), {
    onFrame,
    onTiming: (t) => edit((d) => Object.assign(d, t)),
  });

  // ---- recompute -------------------------------------------------------------------------
  function edit(change) {
    if (!draft) return;
    const d = structuredClone(draft);
    change(d);
    draft = d;
    panel.setPreset('');
    panel.render(draft);
    submit();
  }

  /** Send the draft to the worker; draw the answer unless a newer edit superseded it.
   * Resolves the client's answer ({bundle} | {error} | {stale}). */
  async function submit({ reframe = false, keepDraft = true } = {}) {
    const sent = draft;
    const res = await client.compute(sceneText(sent), () => drawn);
    if (res.stale) return res;
    revision++;
    if (res.error !== undefined) {
      panel.showError(res.error, res.field);
      if (keepDraft && valid) saveDraft(sent, valid);
    } else {
      panel.showError('');
      currentText = sceneText(sent);
      draw(res.bundle, reframe);
      valid = res.bundle.scene;
      draft = structuredClone(valid);
      panel.render(draft);
      saveValid(valid);
      writeHash(valid);
    }
    body.dataset.revision = String(revision);
    return res;
  }

  /** Replace the draft with a whole scene (preset, import, start-up). */
  function load(scene, opts = {}) {
    draft = scene;
    try {
      panel.render(draft);
    } catch (e) {
      // A hostile scene may not even fill the form; the core still says what is wrong with it.
      console.warn('velocurve: could not show the scene in the form:', e);
    }
    return submit(opts);
  }

  // ---- drawing a bundle ------------------------------------------------------------------
  let lastBounds = '';
  function draw(b, reframe) {
    views.invalidate();
    const s = b.scene;
    b.components = current?.components ?? [];
    current = b;
    if (b.meshes) {
      b.meshes.forEach((m, i) => objects.setSurface(i, m.positions, m.normals, m.indices));
      drawn.meshKey = b.meshKey;
    }
    if (b.trace) {
      objects.setCurves(b.trace.components, b.trace.closed, b.trace.active);
      b.components = b.trace.components;
      drawn.traceKey = b.traceKey;
    }
    const lo = s.bounds[0];
    const hi = s.bounds[1];
    const R = 0.5 * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    b.radius = R;
    placeMarkers(b);
    objects.setPoints(b.singular, s.start, R * 0.025);
    for (const [i, name] of [
      [0, 'linear'],
      [1, 'velocity'],
    ]) {
      arms[i].setPoses(b[name].arm, b[name].positions, R);
    }
    overlay.setFrames(b.linear.frames, b.velocity.frames, R);
    plots.setData(b);
    editor.setProfile(s.speed, s.duration);
    editor.setCurve(b.speed, s.duration);
    panel.showErrors(b.method, b.errors);
    $('btn-bvh').disabled = !b.hasBvh;
    $('btn-bvh').title = b.hasBvh ? '' : 'needs bvh() from the core (not in this build)';
    const sing = b.singular.length / layout.singular.Stride;
    const missV = countUnreached(b.velocity.arm);
    const missL = countUnreached(b.linear.arm);
    const armText = !b.velocity.arm
      ? ''
      : missV || missL
        ? ` · arm: ${missV} velocity and ${missL} linear targets out of reach (red)`
        : ' · arm: every target reached';
    $('status').textContent =
      `${b.count} samples per sequence · method ${b.method} · arc length ${b.length.toFixed(4)}` +
      (sing ? ` · ${sing} singular point${sing > 1 ? 's' : ''} crossed` : '') +
      armText;
    display.resolution = s.resolution;
    gui.controllersRecursive().forEach((c) => c.updateDisplay());
    const boundsKey = JSON.stringify(s.bounds);
    if (reframe || boundsKey !== lastBounds) frameCamera(b);
    lastBounds = boundsKey;
    timeline.setTiming(b.count, s.fps, s.duration);
    onFrame(timeline.frame);
  }

  function countUnreached(arm) {
    if (!arm) return 0;
    let n = 0;
    const A = layout.arm;
    for (let i = A.Reached; i < arm.length; i += A.Stride) if (arm[i] < 0.5) n++;
    return n;
  }

  function unreachedMask(arm, count) {
    if (!arm) return null;
    const m = new Uint8Array(count);
    const A = layout.arm;
    for (let i = 0; i < count; i++) m[i] = arm[i * A.Stride + A.Reached] < 0.5 ? 1 : 0;
    return m;
  }

  function placeMarkers(b) {
    // Markers 0.4 of the linear step across (gaps stay visible), within sane bounds of the scene.
    const step = Math.abs(b.length) / Math.max(b.count - 1, 1);
    const r = Math.min(Math.max(step * 0.2, b.radius * 0.005), b.radius * 0.02) * display.markerSize;
    objects.setMarkers('linear', b.linear.positions, r, unreachedMask(b.linear.arm, b.count));
    objects.setMarkers('velocity', b.velocity.positions, r, unreachedMask(b.velocity.arm, b.count));
  }

  /** Fit the camera to what matters: the curve inside the bounds, the samples, the arm. */
  function frameCamera(b) {
    const arrays = [...(b.components ?? []), b.velocity.positions, b.linear.positions];
    const size = (list) => {
      const box = new THREE.Box3();
      const v = new THREE.Vector3();
      for (const a of list) for (let i = 0; i + 2 < a.length; i += 3) box.expandByPoint(v.fromArray(a, i));
      return box.isEmpty() ? 0 : box.getSize(v).length();
    };
    // The whole arm too, unless it would shrink the curve to a corner (the automatic arm stands
    // far off); then only its hand comes into view.
    const arm = b.velocity.arm;
    if (arm) {
      // The joints' xyz of every frame (the fields before Reached).
      const A = layout.arm;
      const withArm = [...arrays, arm.filter((_, i) => i % A.Stride < A.Reached)];
      if (size(withArm) <= 1.6 * size(arrays)) arrays.splice(0, arrays.length, ...withArm);
    }
    if (!views.fitPoints(arrays)) views.frame(b.scene.bounds);
  }

  // ---- lil-gui: display toggles and the mesh resolution -------------------------------------
  const gui = new GUI({ container: $('gui'), title: 'Display', width: 320 });
  gui.onChange(() => views.invalidate());
  gui
    .add(display, 'resolution', 8, 160, 1)
    .name('mesh resolution')
    .onFinishChange((r) => edit((d) => (d.resolution = r)));
  // Toggles that only set the objects' display flag of the same name.
  for (const [key, label, ...range] of [
    ['surfaceG', 'surface g'],
    ['surfaceQ', 'surface q'],
    ['opacity', 'surface opacity', 0.05, 1, 0.01],
    ['otherComponents', 'other components'],
    ['markers', 'sample markers'],
  ]) {
    gui
      .add(display, key, ...range)
      .name(label)
      .onChange((v) => (objects.display[key] = v));
  }
  gui
    .add(display, 'markerSize', 0.3, 3, 0.05)
    .name('marker size')
    .onChange(() => {
      if (current) {
        placeMarkers(current);
        objects.setCurrent(-1);
        objects.setCurrent(timeline.frame);
      }
    });
  gui
    .add(display, 'arm')
    .name('arm')
    .onChange((v) => arms.forEach((a) => (a.enabled = v)));
  gui
    .add(display, 'arrows')
    .name('∇g ∇q k c arrows')
    .onChange((v) => {
      overlay.enabled = v;
      onFrame(timeline.frame);
    });

  $('math').addEventListener('toggle', () => onFrame(timeline.frame));

  // ---- picking the start point on the curve -------------------------------------------------
  const raycaster = new THREE.Raycaster();
  const ndc = new THREE.Vector2();
  let down = null;
  const gl = $('gl');
  gl.addEventListener('pointerdown', (e) => (down = { x: e.clientX, y: e.clientY, t: performance.now() }));
  gl.addEventListener('pointerup', (e) => {
    if (!down || !current) return;
    const moved = Math.hypot(e.clientX - down.x, e.clientY - down.y);
    const quick = performance.now() - down.t < 600;
    down = null;
    if (moved > 4 || !quick || e.button !== 0) return;
    if (views.viewAt(e.clientX, e.clientY, ndc) < 0) return;
    raycaster.setFromCamera(ndc, views.camera);
    raycaster.params.Line.threshold = current.radius * 0.02;
    const hit = raycaster.intersectObjects(objects.pickables(), false)[0];
    if (!hit) return;
    const p = hit.point;
    edit((d) => (d.start = [p.x, p.y, p.z].map((x) => +x.toPrecision(12))));
  });

  // ---- files, share link ---------------------------------------------------------------------
  function notice(msg) {
    const el = $('notice');
    el.textContent = msg;
    el.hidden = !msg;
  }
  $('btn-export').addEventListener('click', () => {
    if (valid) download('velocurve-scene.json', JSON.stringify(valid, null, 2) + '\n', 'application/json');
  });
  $('btn-import').addEventListener('click', () => $('file-import').click());
  onFilePicked(
    $('file-import'),
    (text, name) => {
      let scene;
      try {
        scene = JSON.parse(text);
      } catch (e) {
        panel.showError(`scene: invalid JSON in ${name}: ${e.message}`, 'scene');
        return;
      }
      notice(`Imported ${name}.`);
      load(scene, { reframe: true });
    },
    (e) => panel.showError(`scene: ${e.message}`, 'scene'),
  );
  $('btn-csv').addEventListener('click', async () => {
    if (!current) return;
    try {
      download('velocurve-samples.csv', await client.exportText('csv', currentText), 'text/csv');
    } catch (e) {
      notice(`CSV export failed: ${e.message}`);
    }
  });
  $('btn-bvh').addEventListener('click', async () => {
    if (!current) return;
    try {
      const sequence = $('sel-bvh-seq').value;
      const up = $('chk-bvh-yup').checked ? 'y' : 'z';
      const text = await client.exportText('bvh', currentText, { sequence, up });
      download(`velocurve-${sequence}${up === 'y' ? '-yup' : ''}.bvh`, text, 'text/plain');
    } catch (e) {
      notice(`BVH export failed: ${e.message}`);
    }
  });
  $('btn-gltf').addEventListener('click', async () => {
    if (!current) return;
    try {
      const bytes = await client.exportText('gltf', currentText, { surfaces: true });
      download('velocurve.glb', bytes, 'model/gltf-binary');
    } catch (e) {
      notice(`glTF export failed: ${e.message}`);
    }
  });
  $('btn-share').addEventListener('click', async () => {
    if (valid) writeHash(valid);
    const url = location.href;
    try {
      await navigator.clipboard.writeText(url);
      notice('Share link copied to the clipboard.');
    } catch {
      notice(`Copy this share link: ${url}`);
    }
  });

  // ---- read-only view for tests and tooling -------------------------------------------------
  Object.defineProperty(window, '__velocurve', {
    value: Object.freeze({
      get state() {
        return {
          revision,
          busy: client.busy,
          error: $('error').hidden ? '' : $('error').textContent,
          scene: valid && structuredClone(valid),
          draft: draft && structuredClone(draft),
          count: current?.count ?? 0,
          frame: timeline.frame,
          playing: timeline.playing,
          linear: current ? Array.from(current.linear.positions) : [],
          velocity: current ? Array.from(current.velocity.positions) : [],
          components: current?.components?.length ?? 0,
          hasArm: Boolean(current?.velocity.arm),
          arm: {
            linear: current?.linear.arm ? Array.from(current.linear.arm) : [],
            velocity: current?.velocity.arm ? Array.from(current.velocity.arm) : [],
          },
          hasBvh: Boolean(current?.hasBvh),
          knots: editor.knotClientPositions(),
          calls: current?.calls ? { ...current.calls } : null,
          stats: current?.stats ? [...current.stats] : null,
        };
      },
      /** Every string in the last bundle outside its `scene` object, with its path: the core
       * sends data as typed arrays and numbers, so only short keys and names may appear. */
      bundleStrings() {
        const out = [];
        const walk = (v, path) => {
          if (typeof v === 'string') out.push([path, v]);
          else if (v && typeof v === 'object' && !ArrayBuffer.isView(v))
            for (const [k, x] of Object.entries(v))
              if (!(path === '' && k === 'scene')) walk(x, `${path}.${k}`);
        };
        walk(current, '');
        return out;
      },
      /** Client coordinates of world point `xyz` in view 0 (linear) or 1 (velocity). */
      project(xyz, view) {
        const p = new THREE.Vector3(...xyz).project(views.camera);
        const r = views.rects[view];
        const box = gl.getBoundingClientRect();
        return [box.left + r.x + ((p.x + 1) / 2) * r.w, box.top + r.y + ((1 - p.y) / 2) * r.h];
      },
    }),
  });

  // ---- start-up: the hash, else the last saved scene, else the default preset -----------------
  async function start() {
    const fromHash = readHash();
    const saved = loadSaved();
    const fallback = () => saved.scene ?? presetScene(DEFAULT_PRESET);
    let res;
    if (fromHash?.scene) {
      res = await load(fromHash.scene, { reframe: true, keepDraft: false });
      if (res.error !== undefined) {
        notice(`This share link's scene is not valid (${res.error}); showing your last saved scene instead.`);
        res = await load(fallback(), { reframe: true, keepDraft: false });
      }
    } else {
      if (fromHash?.error)
        notice(`This share link is broken: ${fromHash.error}; showing your last saved scene.`);
      res = await load(fallback(), { reframe: true, keepDraft: false });
    }
    if (res.error !== undefined)
      res = await load(presetScene(DEFAULT_PRESET), { reframe: true, keepDraft: false });
    // An edit that did not compile yet (e.g. a half-typed expression) comes back as it was.
    if (valid && saved.draft && saved.draftBase === sceneText(valid)) {
      const d = saved.draft;
      const changed = sceneText(d) !== sceneText(valid);
      if (changed) await load(d);
    }
    // Performance marks read by the benchmark (bench/page.mjs): the first rendered frame, and the
    // main-thread time of every animation frame.
    let first = true;
    views.renderer.setAnimationLoop((now) => {
      const t0 = performance.now();
      timeline.tick(now);
      views.update();
      performance.measure('velocurve:frame', { start: t0, end: performance.now() });
      if (first) {
        first = false;
        performance.mark('velocurve:first-frame');
      }
    });
    body.dataset.ready = 'true';
  }
  return start();
}

main().catch((e) => {
  const el = $('error');
  el.textContent = `velocurve failed to start: ${e.message ?? e}`;
  el.hidden = false;
  console.error(e);
});
