// The WebGL renderer the chosen pipeline needs, chosen before it is made: a context's
// attributes (antialias, preserveDrawingBuffer) are fixed when it is created, so the renderer
// string is read from a throwaway context first (probe.js).
import * as THREE from 'three';
import { chooseMode, askedMode } from './classify.js';
import { rendererString as readRendererString } from './probe.js';

/** The `render` choice leaves the address once read: share links and embed codes are made from
 * the address (ui/exports.js, teaching/embed.js) and should not carry a debugging switch. */
function forgetAsked() {
  const url = new URL(location.href);
  if (!url.searchParams.has('render')) return;
  url.searchParams.delete('render');
  history.replaceState(history.state, '', url.href);
}

/** The renderer options of each pipeline: the direct one draws onto an antialiased canvas
 * that is cleared after each frame is shown; the composited one multisamples its own targets
 * (a multisampled canvas made every frame of software WebGL pay for it, also those that only
 * copy a cached layer) and redraws only what changed, so the canvas keeps its drawing buffer. */
const OPTIONS = {
  direct: { antialias: true, preserveDrawingBuffer: false },
  composited: { antialias: false, preserveDrawingBuffer: true },
};

/** A renderer on `canvas` for the pipeline this browser's WebGL suits, or the one the address
 * asks for (`?render=direct|composited`, then removed from it): { renderer, mode,
 * rendererString }. The mode is on the page as `document.body.dataset.render`. */
export function createRenderer(canvas, { search = location.search } = {}) {
  const rendererString = readRendererString();
  const mode = chooseMode(rendererString, search);
  if (askedMode(search)) forgetAsked();
  const renderer = new THREE.WebGLRenderer({ canvas, ...OPTIONS[mode] });
  document.body.dataset.render = mode;
  return { renderer, mode, rendererString };
}
