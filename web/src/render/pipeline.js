// web/src/render/: how the 3D scene reaches the canvas. It owns the WebGL renderer's making
// (context.js, classify.js), the render pipelines (direct.js, composited.js: when to draw,
// frameScheduler.js; what, compositor.js and its units drawKit, targets, staticCache, playback,
// compositorWarm, warmup, variants, shaders, screenBox, select, fence) and the contract its
// objects keep (layers.js, contract.js). It knows nothing of the scene's content: it imports
// only base/, compute/ and scene/ (eslint.config.js FOLDERS) and three.js; view3d/ builds the
// objects and the views' camera on top of it.
//
// A pipeline is chosen once, before the renderer is made (context.js createRenderer):
// - 'direct' on a GPU: each view is one renderer.render onto the antialiased canvas;
// - 'composited' on a software renderer (SwiftShader, llvmpipe, …): multisampled targets,
//   cached static layers, fast frames while changes come quickly, fences against
//   back-pressure — the canvas keeps its drawing buffer and playback redraws what moved;
// or as the address asks: `?render=direct` or `?render=composited` (then removed from it).
import { createDirectPipeline } from './direct.js';
import { createCompositedPipeline } from './composited.js';

/**
 * The render pipeline of `scene` seen by `camera` through `renderer` (made by context.js for
 * `mode`). Options: `mode` ('direct' or 'composited'), `canvas` (the renderer's, shown from the
 * first frame on), `viewRects()` (the views' rects on the canvas now: canvas px, GL origin) and
 * `masks` (each view's layers.js masks).
 *
 * Both pipelines have one interface:
 * - `update(moving)`: one animation-loop step (`moving`: the camera moves); true if the canvas
 *   changed;
 * - `invalidate()`: something static changed; `settle()`: the last change ends its burst;
 *   `invalidateFrame(lagging)`: only the frame changed (playback); `tag = t`: what the scene
 *   holds, reported as `stats.shownTag` once shown;
 * - `render()`: both views at full quality now; `drawAs(path)`: by one path now (tools);
 *   `snapshot(W, H, background, clear, read)`: both views side by side at W × H each, `read()`
 *   called while they are on the canvas;
 * - `prepare()`: the first frame's programs, before the first scene; `resize(sizes)`: the views'
 *   sizes in device px; `setClearColor(hex)`; `mode`; `stats` (frames per path, and whether the
 *   canvas shows the current state: `shownCurrent`).
 */
export function createRenderPipeline(renderer, scene, camera, { mode = 'composited', ...options }) {
  return mode === 'direct'
    ? createDirectPipeline(renderer, scene, camera, options)
    : createCompositedPipeline(renderer, scene, camera, options);
}
