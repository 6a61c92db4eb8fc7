// Playback timing, with no DOM: which frame is due at each animation frame. The state is one
// object, `{ count, fps, frame, playing, clock, last }` (count: frames per sequence; clock:
// seconds of scene time since frame 0 of this loop; last: the previous tick's time in ms, -1
// for none), and every change is a function that returns a new state. timeline.js holds the
// state, calls tick() in the render loop and shows the frame.
//
// The rules:
// - real time: the clock advances by the time between ticks × rate, however long a frame took
//   to draw; the frame due is ⌊clock × fps⌋;
// - a frame due less than CATCH_UP frame periods ago is still shown rather than passed over, as
//   a video player does: one slow draw then delays frames instead of dropping one (on software
//   WebGL a scene's draw can span two frame boundaries). Playback lags real time by at most
//   that; a drawing too slow on average still skips frames to keep it;
// - past the last frame: with loop on, on from frame 0 (the clock wraps); off, playback stops
//   at the last frame;
// - lagging (the page then draws playback frames cheaper): frames were passed over although the
//   display could show each one (a scene rate within 60 frames/s), or, for a scene of more
//   frames per second than a display shows, the animation frames come further apart than
//   SLOW_TICK_MS.

/** How late (in frame periods) a frame may be shown during playback instead of passed over. */
export const CATCH_UP = 2;
/** A scene of over 60 frames/s (× rate) passes over frames anyway: its drawing lags when the
 * animation frames come further apart than this, 1.5 × a 60 Hz display's (the heaviest scenes'
 * playback frames come several refreshes apart: bench/heavy.mjs). */
export const SLOW_TICK_MS = 25;
/** The scene rate (frames/s × rate) above which frames are passed over by design. */
export const DISPLAY_FPS = 60;

/** A stopped clock at frame 0 of a scene of `count` frames at `fps`. */
export function createClock({ count = 1, fps = 24 } = {}) {
  return { count, fps, frame: 0, playing: false, clock: 0, last: -1 };
}

/** Playing from the frame shown (from frame 0 when at the last frame). */
export function start(s) {
  const frame = s.frame >= s.count - 1 ? 0 : s.frame;
  return { ...s, playing: true, frame, clock: frame / s.fps, last: -1 };
}

/** Stopped at the frame shown. */
export const stop = (s) => ({ ...s, playing: false });

/** Frame `n` (rounded, within the scene), the clock left as it is. */
export const toFrame = (s, n) => ({ ...s, frame: Math.min(Math.max(Math.round(n), 0), s.count - 1) });

/** While playing, the clock at the frame shown (after a jump: the slider). */
export const seek = (s) => (s.playing ? { ...s, clock: s.frame / s.fps } : s);

/** A new scene of `count` frames at `fps`: the frame kept when it fits. */
export function retime(s, count, fps) {
  const c = Math.max(count, 1);
  return seek({ ...s, count: c, fps, frame: Math.min(s.frame, c - 1) });
}

/** The next tick counts time from itself (a hidden tab: no time passes while it is hidden). */
export const restart = (s) => ({ ...s, last: -1 });

/** The animation frame at `now` (ms) with playback `rate` and `loop`: `{ state, lagging, ended }`
 * with state.frame the frame to show (unchanged: nothing to show), `ended` when playback stops
 * at the last frame (state.playing is then false). A stopped clock is returned as it is. */
export function tick(s, now, { rate = 1, loop = false } = {}) {
  if (!s.playing) return { state: s, lagging: false, ended: false };
  const last = s.last < 0 ? now : s.last;
  const dt = (now - last) / 1000;
  let clock = s.clock + dt * rate;
  // The frame due now, counted on from this loop's frame 0 (past the last frame: the next
  // loop's).
  const due = Math.floor(clock * s.fps + 1e-9);
  if (due === s.frame) return { state: { ...s, clock, last: now }, lagging: false, ended: false };
  const fast = s.fps * rate > DISPLAY_FPS;
  const behind = due > s.frame + 1 && !fast;
  const lagging = behind || (fast && dt * 1000 > SLOW_TICK_MS);
  let f = behind && clock * s.fps - (s.frame + 1) < CATCH_UP ? s.frame + 1 : due;
  let ended = false;
  if (f > s.count - 1) {
    if (loop && s.count > 1) {
      const loops = Math.floor(f / s.count);
      clock -= (loops * s.count) / s.fps;
      f -= loops * s.count;
    } else {
      f = s.count - 1;
      ended = true;
    }
  }
  return { state: { ...s, clock, last: now, frame: f, playing: !ended }, lagging, ended };
}

/** The shown-rate meter: `{ since, count }` (since: ms of its first frame, -1 for none). */
export const createMeter = () => ({ since: -1, count: 0 });

/** Count a frame shown at `now` (ms) against the scene's rate (frames/s × rate): `{ meter,
 * note }`, note undefined within a second of counting, else the note that frames are skipped
 * ('' when at least 90 % of the scene's frames were shown). */
export function countShown(meter, now, sceneRate) {
  const since = meter.since < 0 ? now : meter.since;
  const count = (meter.since < 0 ? 0 : meter.count) + 1;
  if (now - since < 1000) return { meter: { since, count }, note: undefined };
  const shownRate = (1000 * count) / (now - since);
  const note =
    shownRate < 0.9 * sceneRate
      ? `showing ${shownRate.toFixed(0)} of ${sceneRate.toFixed(0)} frames/s (real time kept)`
      : '';
  return { meter: { since: now, count: 0 }, note };
}
