// What the render paths need to know of an object, declared in one place: view3d/ marks its
// objects with these functions, compositor.js reads the marks with the readers below. An
// object is on exactly one kind of layer:
// - static opaque (onStaticLayer): drawn into the cached static layer, depth-tested there;
// - glass (onGlassLayer): transparent and static (the surfaces, the ghosts), depth-peeled into
//   the cache's layers; its material must be transparent and not write depth;
// - moving (onMovingLayer): moved by playback (arms, current markers), drawn every frame over
//   the cache;
// - overlay (onOverlayLayer): the arrows, drawn last without depth, over everything.
// Besides: markFast gives an object a coarser geometry for fast frames, and warmLater says
// that its kind is drawn by some scenes only (its programs are made after the first frame).
import { GLASS_COMMON, glassLayer, movingLayer, overlayLayer } from './layers.js';

/** `object` is static and opaque: on layer 0 (both views) or on view layer `viewLayer`. */
export function onStaticLayer(object, viewLayer = 0) {
  object.layers.set(viewLayer);
  return object;
}

/** `object` is transparent and static: in both views (`viewLayer` null) or in one. */
export function onGlassLayer(object, viewLayer = null) {
  object.layers.set(viewLayer === null ? GLASS_COMMON : glassLayer(viewLayer));
  return object;
}

/** `object` is moved by playback in the view of `viewLayer`. */
export function onMovingLayer(object, viewLayer) {
  object.layers.set(movingLayer(viewLayer));
  return object;
}

/** `object` and its children are drawn over everything in the view of `viewLayer`: without a
 * depth test, after the opaque objects (transparent), in every path alike. */
export function onOverlayLayer(object, viewLayer) {
  object.traverse((o) => {
    o.layers.set(overlayLayer(viewLayer));
    if (o.material) {
      o.material.depthTest = false;
      o.material.transparent = true;
    }
  });
  return object;
}

/** Fast frames draw `geometry` instead of `object`'s own (a coarser mesh); null: its own. */
export function markFast(object, geometry) {
  if (geometry) object.userData.fastGeometry = geometry;
  else delete object.userData.fastGeometry;
  return object;
}

/** The geometry fast frames draw for `object`, if it has one of its own for them. */
export const fastGeometryOf = (object) => object.userData.fastGeometry;

/** Swap the geometries of `objects` (each with a fast geometry) with their fast ones; twice
 * undoes it. */
export function swapFast(objects) {
  for (const o of objects) [o.geometry, o.userData.fastGeometry] = [o.userData.fastGeometry, o.geometry];
}

/** `object`'s kind is drawn by some scenes only (ghosts, singular points): its programs and
 * render states are made after the first frame, not at start-up. */
export function warmLater(object, later = true) {
  object.userData.warmLater = later;
  return object;
}

/** Whether `object`'s kind is made after the first frame (warmLater). */
export const isWarmLater = (object) => Boolean(object.userData.warmLater);
