// Per-frame record helpers over the bundle's flat arrays (layout.js): the arm's reach, and an
// evenly spread selection of records for framing the camera on long scenes.
import { layout } from './layout.js';

/** Records per sequence that frame the camera (app/bundleDrawer.js frameCamera). */
const FRAMING_RECORDS = 4000;

/** Frames of arm poses `arm` (layout.arm records) whose target is out of reach. */
export function countUnreached(arm) {
  if (!arm) return 0;
  let n = 0;
  const A = layout.arm;
  for (let i = A.Reached; i < arm.length; i += A.Stride) if (arm[i] < 0.5) n++;
  return n;
}

/** 1 for each of `count` frames whose target is out of reach, else 0 (null without an arm). */
export function unreachedMask(arm, count) {
  if (!arm) return null;
  const m = new Uint8Array(count);
  const A = layout.arm;
  for (let i = 0; i < count; i++) m[i] = arm[i * A.Stride + A.Reached] < 0.5 ? 1 : 0;
  return m;
}

/** The first `width` numbers of each `stride`-long record of `a`, for at most FRAMING_RECORDS
 * records spread evenly (the first and last included): a 100,000-frame scene is framed from
 * its samples' shape, not from every sample (the page's main thread stays free). */
export function records(a, stride, width) {
  const n = Math.floor(a.length / stride);
  const k = Math.max(1, Math.ceil(n / FRAMING_RECORDS));
  const picks = [];
  for (let i = 0; i < n; i += k) picks.push(i);
  if (n && picks[picks.length - 1] !== n - 1) picks.push(n - 1);
  const out = new Float64Array(picks.length * width);
  picks.forEach((r, j) => out.set(a.subarray(r * stride, r * stride + width), j * width));
  return out;
}
