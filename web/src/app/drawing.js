// Drawing a bundle apart from the parts the page composes: running the drawing in stages (no
// long task), and the pure functions of a view model that say what to show — the markers' size
// and stages, the points the camera frames.
import * as THREE from 'three';
import { layout } from '../compute/layout.js';
import { records, unreachedMask } from '../compute/records.js';

/** A stage starts in a task of its own once the stages before it in this task took `sliceMs`:
 * a task then holds at most that and one stage. SLICE_MS for most bundles, whose stages are
 * light; HEAVY_SLICE_MS for bundles of more than HEAVY_COUNT samples per sequence, whose
 * heaviest stages (one sequence's markers, a plot, the camera framing) are long enough that a
 * light stage beside one would make a long task. A short slice for every bundle would draw
 * fewer results a second while a slider is dragged. */
export const SLICE_MS = 20;
export const HEAVY_SLICE_MS = 4;
export const HEAVY_COUNT = 20000;
/** runInSlices' slice for a bundle of `count` samples per sequence. */
export const sliceFor = (count) => (count > HEAVY_COUNT ? HEAVY_SLICE_MS : SLICE_MS);

const nextTask = () =>
  globalThis.scheduler?.yield ? globalThis.scheduler.yield() : new Promise((r) => setTimeout(r, 0));

/** Run `stages` (functions) in order, yielding to the browser between them once a run of them
 * has taken `sliceMs`, so that a heavy scene (100,001 frames per sequence) does not hold the
 * main thread for one long task. Stops, and resolves false, when `superseded()` says a newer
 * bundle is being drawn; else resolves true. */
export async function runInSlices(stages, superseded, sliceMs = SLICE_MS) {
  let t = performance.now();
  for (const stage of stages) {
    if (performance.now() - t > sliceMs) {
      await nextTask();
      if (superseded()) return false;
      t = performance.now();
    }
    stage();
  }
  return true;
}

/** The markers' radius: 0.4 of the linear step across (gaps stay visible), within sane bounds
 * of the scene, times the display's marker size. */
export function markerRadius(b, markerSize) {
  const step = Math.abs(b.length) / Math.max(b.count - 1, 1);
  return Math.min(Math.max(step * 0.2, b.radius * 0.005), b.radius * 0.02) * markerSize;
}

/** The markers of both sequences and the ghosts of view model `b`, as stages (one per
 * sequence: both in one stage is a long task for the largest scenes), red
 * where a target is out of the arm's reach or a frame over a limit (`violationMask(b, seq)`,
 * ui/limits.js); `objects`: view3d/objects.js; `size()`: the display's marker size. Their radius is read
 * when the first stage runs, once the stages before have placed the bundle (b.radius). */
export function markerStagesOf(b, objects, violationMask, size) {
  let r = 0;
  const red = (arm, seq) => {
    const a = unreachedMask(arm, b.count);
    const v = violationMask(b, seq);
    if (!v) return a;
    if (a) for (let i = 0; i < v.length; i++) v[i] |= a[i];
    return v;
  };
  // The radius and the red samples, then the markers, per sequence: four stages (the largest
  // scenes' red samples and markers of one sequence together are a long task).
  const masks = [];
  return [
    () => {
      r = markerRadius(b, size());
      masks[0] = red(b.linear.arm, 1);
    },
    () => objects.setMarkers('linear', b.linear.positions, r, masks[0]),
    () => (masks[1] = red(b.velocity.arm, 0)),
    () => objects.setMarkers('velocity', b.arc ?? b.velocity.positions, r, masks[1]),
    () => objects.setGhosts(b.exact, r * 1.25),
  ];
}

/** The points the camera frames (flat xyz arrays): the curve inside the bounds, the samples,
 * and the whole arm unless it would shrink the curve to a corner (the automatic arm stands far
 * off; then only its hand, a sample, comes into view). */
export function framingPoints(b) {
  const arrays = [
    ...(b.components ?? []),
    records(b.velocity.positions, 3, 3),
    records(b.linear.positions, 3, 3),
  ];
  const arm = b.velocity.arm;
  if (!arm) return arrays;
  // The joints' xyz of every frame (the fields before Reached).
  const A = layout.arm;
  const withArm = [...arrays, records(arm, A.Stride, A.Reached)];
  return diagonal(withArm) <= 1.6 * diagonal(arrays) ? withArm : arrays;
}

/** The diagonal of the bounding box of flat xyz arrays (0 for none). */
function diagonal(list) {
  const box = new THREE.Box3();
  const v = new THREE.Vector3();
  for (const a of list) for (let i = 0; i + 2 < a.length; i += 3) box.expandByPoint(v.fromArray(a, i));
  return box.isEmpty() ? 0 : box.getSize(v).length();
}
