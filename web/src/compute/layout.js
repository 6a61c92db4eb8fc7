// The layouts of the core's flat buffers, as the core defines them (the `FrameField`,
// `ArmField`, `SpeedField` and `SingularField` enums of rust/wasm): the worker sends them with
// every bundle and main.js installs them here, so no module repeats an offset by hand.
// Read them at call time (`layout.frame.Stride`), not at import time.
export const layout = {
  frame: null,
  arm: null,
  speed: null,
  singular: null,
  errors: null,
  kinematics: null,
  violation: null,
  phase: null,
  limit: null,
};

/** Install the layouts of a bundle (`bundle.layout`). */
export function setLayout(l) {
  Object.assign(layout, l);
}
