// Composes the page: core (wasm), views, drawable objects. One scene is loaded at start.
import { createCore } from './core.js';
import { createViews } from './views.js';
import { createObjects } from './objects.js';
import defaultScene from '../../tests/fixtures/sphere-plane.json';

const $ = (id) => document.getElementById(id);

function showError(msg) {
  const el = $('error');
  el.textContent = msg;
  el.hidden = !msg;
}

async function main() {
  const core = await createCore();
  const views = createViews($('gl'), [$('label-linear'), $('label-velocity')]);
  const objects = createObjects(views.scene);

  function load(scene) {
    try {
      core.setScene(JSON.stringify(scene));
    } catch (e) {
      showError(e.message ?? String(e));
      return false;
    }
    showError('');
    const s = JSON.parse(core.sceneJson());
    for (const i of [0, 1]) {
      core.meshSurface(i, s.resolution);
      objects.setSurface(i, core.meshPositions(), core.meshNormals(), core.meshIndices());
    }
    const n = core.traceCurve();
    const comps = [];
    const closed = [];
    for (let i = 0; i < n; i++) {
      comps.push(core.componentPoints(i));
      closed.push(core.componentClosed(i));
    }
    objects.setCurves(comps, closed, core.activeComponent());
    const diag = Math.hypot(...s.bounds[1].map((v, i) => v - s.bounds[0][i]));
    const r = diag * 0.006;
    objects.setMarkers('linear', core.linearPositions(), r);
    objects.setMarkers('velocity', core.velocityPositions(), r);
    views.frame(s.bounds);
    $('status').textContent =
      `${core.sampleCount()} samples per sequence · method ${core.method()} · ` +
      `arc length ${core.length().toFixed(4)}`;
    return true;
  }

  load(defaultScene);
  views.renderer.setAnimationLoop(() => views.render());
  document.body.dataset.ready = 'true';
}

main().catch((e) => {
  showError(`velocurve failed to start: ${e.message ?? e}`);
  console.error(e);
});
