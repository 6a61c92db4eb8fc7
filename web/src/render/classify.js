// Which render pipeline suits a WebGL renderer (pipeline.js), from its renderer string. Pure: no
// three.js, no DOM.
//
// Software renderers draw every pixel on the CPU, and the page composites them in software
// too: there the composited pipeline (cached layers, fences, fast frames) keeps the page fluid.
// Everywhere else the direct one draws each view with one render, as three.js's examples do.
// Strings that name no GPU are taken as hardware: a browser that hides the GPU
// (Firefox's resistFingerprinting answers "Mozilla", its sanitised strings "Generic Renderer" for
// a GPU it does not list; Safari answers "Apple GPU"; Chromium without the debug extension
// "WebKit WebGL") is almost always running on one, and the direct pipeline draws the same
// picture everywhere, only more slowly on a CPU. An empty string (no WebGL, or no answer) too.

/** Software rasterisers as their renderer strings name them: SwiftShader (Chromium's, also
 * behind ANGLE's Vulkan), Mesa's llvmpipe, softpipe and lavapipe, Windows's WARP ("Microsoft
 * Basic Render Driver") and GDI ("GDI Generic"), Apple's software renderer, and any string that
 * says "software" or "softpipe". */
const SOFTWARE = [
  /swiftshader/i,
  /llvmpipe/i,
  /softpipe/i,
  /lavapipe/i,
  /microsoft basic render/i,
  /gdi generic/i,
  /software/i,
];

/** 'software' or 'hardware' for a WebGL renderer string (UNMASKED_RENDERER_WEBGL or RENDERER). */
export function rendererKind(rendererString) {
  const s = String(rendererString ?? '');
  return SOFTWARE.some((re) => re.test(s)) ? 'software' : 'hardware';
}

/** The pipelines, by name as the URL asks for them (`?render=direct|composited`). */
export const MODES = ['direct', 'composited'];

/** The `render` value of a URL query (`?render=…`, or URLSearchParams), if it names a mode. */
export function askedMode(query) {
  const value = new URLSearchParams(query ?? '').get('render');
  return MODES.includes(value) ? value : null;
}

/** The pipeline for `rendererString`: the one the query asks for (`render=direct|composited`),
 * else 'composited' for a software renderer and 'direct' for a hardware one. */
export function chooseMode(rendererString, query = '') {
  return askedMode(query) ?? (rendererKind(rendererString) === 'software' ? 'composited' : 'direct');
}
