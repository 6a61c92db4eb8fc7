// The renderer string of this browser's WebGL, read on a throwaway context (no three.js here:
// main.js calls probeEarly() while the rest of the page loads, so that the GPU process makes its
// first context then, not while the page waits for its views).

/** The renderer string read early (probeEarly), if it was. */
const early = { string: null };

/** The renderer string of this browser's WebGL (UNMASKED_RENDERER_WEBGL, else RENDERER; '' for
 * no WebGL), read on a throwaway context that is lost at once. */
export function probeRendererString() {
  const canvas =
    typeof OffscreenCanvas === 'function' ? new OffscreenCanvas(1, 1) : document.createElement('canvas');
  const gl = canvas.getContext('webgl2') ?? canvas.getContext('webgl');
  if (!gl) return '';
  try {
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    return String(
      (info && gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) || gl.getParameter(gl.RENDERER) || '',
    );
  } finally {
    gl.getExtension('WEBGL_lose_context')?.loseContext();
  }
}

/** Read the renderer string now and keep it for rendererString(). */
export function probeEarly() {
  early.string = probeRendererString();
}

/** The renderer string: the one read early, else read now. */
export const rendererString = () => early.string ?? probeRendererString();
