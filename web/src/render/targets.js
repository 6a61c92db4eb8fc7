// The compositor's offscreen targets: one set per view, made lazily at the view's size in device
// pixels and remade when it changes.
//
// Render targets hold the colour exactly as the canvas would (sRGB-encoded bytes, blending in
// that space): three.js writes a render target's colour in linear space unless it is an XR
// target, whose texture colour space it writes; the targets are flagged so, with an RGBA8
// format (no sRGB decoding on write or read).
import * as THREE from 'three';

/** A w × h target: `samples` multisampled, with a float `depth` texture, `linear` filtering,
 * `float` colour (RGBA32F) or bytes (RGBA8). */
export function target(w, h, { samples = 0, depth = false, linear = false, float = false } = {}) {
  const filter = linear ? THREE.LinearFilter : THREE.NearestFilter;
  const rt = new THREE.WebGLRenderTarget(w, h, {
    samples,
    minFilter: filter,
    magFilter: filter,
    depthBuffer: true,
    type: float ? THREE.FloatType : THREE.UnsignedByteType,
    depthTexture: depth ? new THREE.DepthTexture(w, h, THREE.FloatType) : null,
  });
  rt.isXRRenderTarget = true; // see the header: colour written as the canvas holds it
  rt.texture.colorSpace = THREE.SRGBColorSpace;
  rt.texture.internalFormat = float ? 'RGBA32F' : 'RGBA8';
  return rt;
}

function disposeTarget(rt) {
  rt?.depthTexture?.dispose();
  rt?.dispose();
}

/**
 * The views' targets. `views[i]` is view i's record: its size `w`, `h` (device px) and its
 * targets `full` (full frames), `fast` (fast frames), `A` (static colour), `B` (static opaque
 * depth), `L[]` (peeled glass layers), `M` (moving objects, multisampled) and `P` (playback
 * frames drawn later), null until first used; the paths keep their own notes on it too.
 */
export function createViewTargets() {
  const state = { views: [] };

  /** Drop every target (the cache with them: `onDispose`). */
  function dispose() {
    for (const v of state.views)
      for (const rt of [v.full, v.fast, v.A, v.B, v.M, v.P, ...v.L]) disposeTarget(rt);
    state.views = [];
  }

  /** The views' sizes in device pixels ([width, height] each); true when they changed. */
  function resize(sizes) {
    const same =
      state.views.length === sizes.length &&
      state.views.every((v, i) => v.w === sizes[i][0] && v.h === sizes[i][1]);
    if (same) return false;
    dispose();
    state.views = sizes.map(([w, h]) => ({
      w,
      h,
      full: null,
      fast: null,
      A: null,
      B: null,
      M: null,
      P: null,
      L: [],
    }));
    return true;
  }

  /** `holder[key]`, (re)made as a w × h target of `opts` unless it is one of that size. */
  function rtOf(holder, key, opts, w = holder.w, h = holder.h) {
    if (!holder[key] || holder[key].width !== w || holder[key].height !== h) {
      disposeTarget(holder[key]);
      holder[key] = target(w, h, opts);
    }
    return holder[key];
  }

  return {
    get views() {
      return state.views;
    },
    resize,
    dispose,
    rtOf,
  };
}
