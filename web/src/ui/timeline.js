// The timeline: Play/Pause, scrub slider, step back/forward, loop, playback rate, and the
// scene's fps and duration. Space plays/pauses and ← → step one frame when the focus is on the
// page itself, the views or the frame slider; on any other control Space and Enter press that
// control, as everywhere. tick(now) runs in the render loop and calls onFrame(n, lagging) only
// when the frame changes (lagging: the drawing lags, playbackClock.js), onPause(n) when playback
// stops. The timing rules (real time, catching up, looping, lagging) are playbackClock.js's;
// this file shows the frame and wires the controls. fps and duration are sent as typed
// (onTiming(key, text)); the core says what is wrong with a bad value, next to its input.
import * as playback from './playbackClock.js';

/** Where the playback keys act: the page body, the 3D views, the frame slider. */
function playbackTarget(t) {
  if (!t || t === document.body || t === document.documentElement) return true;
  if (t.id === 'gl') return true;
  return t.matches?.('input[type="range"][data-tl="slider"]') ?? false;
}

const FIGURE_SPACE = '\u2007';

/** The readout: "frame n / N · t = … s" and the note that frames are skipped. Its text is as
 * wide for every frame of a scene (the numbers padded with figure spaces, as wide as a digit in
 * tabular figures), and the note is laid over the views: a timeline that changed width or
 * wrapped while playing would resize the views, and so redraw them at full cost (the static
 * layer cached for playback is dropped). */
function createReadout(readout) {
  const counter = document.createElement('span');
  const skipNote = document.createElement('span');
  skipNote.className = 'skip-note';
  skipNote.hidden = true;
  readout.replaceChildren(counter, skipNote);
  return function show({ frame, count, fps }, skipping) {
    const last = String(count - 1);
    const t = (frame / fps).toFixed(3);
    const tMax = ((count - 1) / fps).toFixed(3);
    counter.textContent =
      `frame ${String(frame).padStart(last.length, FIGURE_SPACE)} / ${last}` +
      ` · t = ${t.padStart(tMax.length, FIGURE_SPACE)} s`;
    if (skipNote.dataset.text !== skipping) {
      // The separator is read out but not shown (the note stands apart, over the views).
      const sep = Object.assign(document.createElement('span'), {
        className: 'skip-sep',
        textContent: ' · ',
      });
      skipNote.replaceChildren(sep, skipping);
      skipNote.dataset.text = skipping;
      skipNote.hidden = !skipping;
    }
  };
}

/** The scene's fps and duration inputs: `onTiming(key, text)` on a change; returns
 * `showTiming(fps, duration, {whole})`. */
function createTimingInputs(fpsIn, durIn, onTiming) {
  const timing = (input, key) => input.addEventListener('change', () => onTiming(key, input.value));
  timing(fpsIn, 'fps');
  timing(durIn, 'duration');
  /** Show fps and duration as typed, valid or not (not in the field the user is typing in,
   * unless `whole`: see panel.render). */
  return function showTiming(f, duration, { whole = false } = {}) {
    const active = whole ? null : document.activeElement;
    if (active !== fpsIn) fpsIn.value = String(f ?? '');
    if (active !== durIn) durIn.value = String(duration ?? '');
  };
}

/** The playback keys on the page (playbackTarget): Space plays/pauses, ← → step. */
function wirePlaybackKeys(tl) {
  document.addEventListener('keydown', (e) => {
    if (e.defaultPrevented || e.ctrlKey || e.metaKey || e.altKey) return;
    if (!playbackTarget(e.target)) return;
    if (e.key === ' ' || e.code === 'Space') {
      e.preventDefault();
      tl.setPlaying(!tl.playing);
    } else if (e.key === 'ArrowLeft') {
      e.preventDefault();
      tl.setFrame(tl.frame - 1);
    } else if (e.key === 'ArrowRight') {
      e.preventDefault();
      tl.setFrame(tl.frame + 1);
    }
  });
}

/** The timeline in `root` (its [data-tl] controls). */
export function createTimeline(root, { onFrame, onTiming, onPause = () => {} }) {
  const el = (name) => root.querySelector(`[data-tl=${name}]`);
  const play = el('play');
  const slider = el('slider');
  const loop = el('loop');
  const rate = el('rate');
  const showReadout = createReadout(el('readout'));
  const state = {
    clock: playback.createClock(), // playbackClock.js: frame, playing, scene time
    // Frames shown per second while playing (over the last second), against the scene's frames
    // per second × rate: playback keeps real time and skips frames it cannot show.
    meter: playback.createMeter(),
    skipping: '', // the note that frames are skipped ('' for none)
  };

  /** Show the frame; `lagging`: the drawing lags (playbackClock.tick). */
  function showFrame(lagging = false) {
    slider.value = String(state.clock.frame);
    showReadout(state.clock, state.skipping);
    onFrame(state.clock.frame, lagging);
  }

  function setFrame(n) {
    const c = playback.toFrame(state.clock, n);
    if (c.frame === state.clock.frame) return;
    state.clock = c;
    showFrame();
  }

  function setPlaying(p) {
    state.clock = p ? playback.start(state.clock) : playback.stop(state.clock);
    play.textContent = p ? 'Pause' : 'Play';
    play.setAttribute('aria-pressed', String(p));
    state.meter = playback.createMeter();
    if (!p && state.skipping) {
      state.skipping = '';
      showFrame();
    }
    if (!p) onPause(state.clock.frame);
  }

  function tick(now) {
    if (!state.clock.playing) return;
    const before = state.clock.frame;
    const rateNow = parseFloat(rate.value);
    const r = playback.tick(state.clock, now, { rate: rateNow, loop: loop.checked });
    if (r.ended) {
      // Paused at the frame shown, then the last frame shown.
      state.clock = { ...r.state, frame: before };
      setPlaying(false);
    }
    state.clock = r.state;
    if (r.state.frame === before) return;
    const m = playback.countShown(state.meter, now, state.clock.fps * rateNow);
    state.meter = m.meter;
    if (m.note !== undefined) state.skipping = m.note;
    showFrame(r.lagging);
  }
  document.addEventListener('visibilitychange', () => (state.clock = playback.restart(state.clock)));

  /** A new scene: samples per sequence, fps and duration. Keeps the frame when it fits. */
  function setTiming(c, f, duration) {
    state.clock = playback.retime(state.clock, c, f);
    slider.max = String(state.clock.count - 1);
    showFrame();
  }

  play.addEventListener('click', () => setPlaying(!state.clock.playing));
  el('back').addEventListener('click', () => setFrame(state.clock.frame - 1));
  el('forward').addEventListener('click', () => setFrame(state.clock.frame + 1));
  slider.addEventListener('input', () => {
    setFrame(parseInt(slider.value, 10));
    state.clock = playback.seek(state.clock);
  });
  const showTiming = createTimingInputs(el('fps'), el('duration'), onTiming);

  const tl = {
    tick,
    setTiming,
    showTiming,
    setFrame,
    setPlaying,
    get frame() {
      return state.clock.frame;
    },
    get playing() {
      return state.clock.playing;
    },
  };
  wirePlaybackKeys(tl);
  setPlaying(false);
  return tl;
}
