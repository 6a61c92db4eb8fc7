// The scene objects' colours, on the dark background and on the light one (teaching/theme.js).

/** The colours in use (setPalette in objects.js switches them). */
export const COLORS = {
  g: 0x5c6bc0,
  q: 0x26a69a,
  curve: 0xffffff,
  curveOther: 0x7d838c,
  linear: 0x4fc3f7,
  velocity: 0xffb74d,
  current: 0xff4081,
  unreached: 0xe53935,
  singular: 0xffee58,
  start: 0xffffff,
};

/** The colours on the dark background, and on a light one (those that change; the rest read
 * well on both). */
export const DARK = { ...COLORS, ghost: 0xffffff };
export const LIGHT = {
  ...DARK,
  curve: 0x1b1e24,
  curveOther: 0x8a9099,
  linear: 0x0277bd,
  velocity: 0xe65100,
  singular: 0xb08900,
  start: 0x1b1e24,
  ghost: 0x1b1e24,
};
