// Picking the start point: a quick click (not a drag) on the curve in either view moves the
// scene's start there (an edit).
import * as THREE from 'three';

/** Wire picking on canvas `gl`: `parts.views`, `parts.objects`, `parts.session`. */
export function wirePicking(gl, store, parts) {
  const raycaster = new THREE.Raycaster();
  const ndc = new THREE.Vector2();
  const press = { down: null }; // where and when the pointer went down
  gl.addEventListener(
    'pointerdown',
    (e) => (press.down = { x: e.clientX, y: e.clientY, t: performance.now() }),
  );
  gl.addEventListener('pointerup', (e) => {
    const { down } = press;
    const vm = store.state.viewModel;
    if (!down || !vm) return;
    const moved = Math.hypot(e.clientX - down.x, e.clientY - down.y);
    const quick = performance.now() - down.t < 600;
    press.down = null;
    if (moved > 4 || !quick || e.button !== 0) return;
    if (parts.views.viewAt(e.clientX, e.clientY, ndc) < 0) return;
    raycaster.setFromCamera(ndc, parts.views.camera);
    raycaster.params.Line.threshold = vm.radius * 0.02;
    const hit = raycaster.intersectObjects(parts.objects.pickables(), false)[0];
    if (!hit) return;
    const p = hit.point;
    store.edited();
    parts.session.edit((d) => (d.start = [p.x, p.y, p.z].map((x) => +x.toPrecision(12))));
  });
}
