// The layouts of the core's flat buffers, as the core defines them (the `FrameField`,
// `ArmField`, `SpeedField` and `SingularField` enums of rust/wasm): the worker sends them on
// request (client.layout()) and the page installs them here before its first bundle is drawn,
// so no module repeats an offset by hand.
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

/** Install the layouts the worker sent (client.layout()). */
export function setLayout(l) {
  Object.assign(layout, l);
}
