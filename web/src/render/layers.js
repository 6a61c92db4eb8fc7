// The camera layers and masks the render paths draw by (compositor.js): which objects are
// static, transparent, moved by playback or overlaid, per view.
import * as THREE from 'three';

/** The views' own layers: the left view shows the linear sequence, the right one the velocity
 * sequence (its markers, arm and arrows). */
export const LAYER_LINEAR = 1;
export const LAYER_VELOCITY = 2;
export const LAYERS = [LAYER_LINEAR, LAYER_VELOCITY];

/** Layers (the pipeline sets the camera's): 0 and the view's layer (1, 2) are static opaque objects;
 * these four per view layer (1 linear, 2 velocity) the rest. */
export const GLASS_COMMON = 6;
export const glassLayer = (viewLayer) => 6 + viewLayer; // 7, 8: transparent static objects of one view
export const movingLayer = (viewLayer) => 8 + viewLayer; // 9, 10: moved by playback
export const overlayLayer = (viewLayer) => 10 + viewLayer; // 11, 12: arrows (no depth test)

function mask(bits) {
  const l = new THREE.Layers();
  l.disableAll();
  for (const b of bits) l.enable(b);
  return l.mask;
}

/** The camera masks of view `layer`. */
export function masks(layer) {
  const opaque = [0, layer];
  const glass = [GLASS_COMMON, glassLayer(layer)];
  const moving = [movingLayer(layer)];
  const overlay = [overlayLayer(layer)];
  return {
    full: mask([...opaque, ...glass, ...moving, ...overlay]),
    first: mask([...opaque, ...moving]), // the page's first frame (frameScheduler.js)
    static: mask([...opaque, ...glass]),
    opaque: mask(opaque),
    glass: mask(glass),
    moving: mask(moving),
    overlay: mask(overlay),
  };
}

/** The layers of `key` ('full', 'moving', …) of every view's masks, as one camera mask. */
export const allOf = (allMasks, key) => allMasks.reduce((m, x) => m | x[key], 0);
