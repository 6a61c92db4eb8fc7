// The timeline: Play/Pause, scrub slider, step back/forward, loop, playback rate, and the
// scene's fps and duration. Space plays/pauses and ← → step one frame when the focus is on the
// page itself, the views or the frame slider; on any other control Space and Enter press that
// control, as everywhere. tick(now) runs in the render loop and calls onFrame(n, lagging) only
// when the frame changes (lagging: the drawing lags — playback is more than a frame late, or for
// a scene of more frames per second than a display shows, the animation frames come slowly),
// onPause(n) when playback stops. Playback keeps real time; a frame due less than two frame
// periods ago is still shown rather than passed over (CATCH_UP). fps and duration are sent as
// typed (onTiming(key, text)); the core says what is wrong with a bad value, next to its input.

/** Where the playback keys act: the page body, the 3D views, the frame slider. */
function playbackTarget(t) {
  if (!t || t === document.body || t === document.documentElement) return true;
  if (t.id === 'gl') return true;
  return t.matches?.('input[type="range"][data-tl="slider"]') ?? false;
}

/** How late (in frame periods) a frame may be shown during playback instead of passed over. */
const CATCH_UP = 2;
/** A scene of over 60 frames/s (× rate) passes over frames anyway: its drawing lags when the
 * animation frames come further apart than this (1.5 × a 60 Hz display's; the 100,001-frame
 * scene's multisampled playback frames came 40–110 ms apart, long tasks: bench/heavy.mjs). */
const SLOW_TICK_MS = 25;

export function createTimeline(root, { onFrame, onTiming, onPause = () => {} }) {
  const el = (name) => root.querySelector(`[data-tl=${name}]`);
  const play = el('play');
  const slider = el('slider');
  const back = el('back');
  const fwd = el('forward');
  const loop = el('loop');
  const rate = el('rate');
  const readout = el('readout');
  // The readout's text is as wide for every frame of a scene (the numbers padded with figure
  // spaces, as wide as a digit in tabular figures), and the note that frames are skipped is laid
  // over the views: a timeline that changed width or wrapped while playing would resize the
  // views, and so redraw them at full cost (the static layer cached for playback is dropped).
  const counter = document.createElement('span');
  const skipNote = document.createElement('span');
  skipNote.className = 'skip-note';
  skipNote.hidden = true;
  readout.replaceChildren(counter, skipNote);
  const fpsIn = el('fps');
  const durIn = el('duration');

  let count = 1; // samples per sequence (N + 1)
  let fps = 24;
  let frame = 0;
  let playing = false;
  let clock = 0; // seconds of scene time since frame 0, while playing
  let last = -1; // previous tick time (ms)
  // Displayed frames per second while playing (over the last second), against the scene's
  // frames per second × rate: playback keeps real time and skips frames it cannot show.
  let shownSince = -1;
  let shownCount = 0;
  let skipping = '';

  const FIGURE_SPACE = '\u2007';
  /** `lagging`: playback is more than a frame late (see tick). */
  function showFrame(lagging = false) {
    slider.value = String(frame);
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
    onFrame(frame, lagging);
  }

  /** Count a displayed frame at `now` (ms); once a second, say whether frames are skipped. */
  function countShown(now) {
    if (shownSince < 0) ((shownSince = now), (shownCount = 0));
    shownCount++;
    if (now - shownSince < 1000) return;
    const shownRate = (1000 * shownCount) / (now - shownSince);
    const sceneRate = fps * parseFloat(rate.value);
    skipping =
      shownRate < 0.9 * sceneRate
        ? `showing ${shownRate.toFixed(0)} of ${sceneRate.toFixed(0)} frames/s (real time kept)`
        : '';
    shownSince = now;
    shownCount = 0;
  }

  function setFrame(n) {
    const f = Math.min(Math.max(Math.round(n), 0), count - 1);
    if (f === frame) return;
    frame = f;
    showFrame();
  }

  function setPlaying(p) {
    playing = p;
    play.textContent = p ? 'Pause' : 'Play';
    play.setAttribute('aria-pressed', String(p));
    if (p) {
      if (frame >= count - 1) frame = 0;
      clock = frame / fps;
      last = -1;
    }
    shownSince = -1;
    if (!p && skipping) {
      skipping = '';
      showFrame();
    }
    if (!p) onPause(frame);
  }

  function tick(now) {
    if (!playing) return;
    if (last < 0) last = now;
    // Real time, however long a frame took to draw (a hidden tab restarts the clock instead).
    const dt = (now - last) / 1000;
    last = now;
    clock += dt * parseFloat(rate.value);
    // The frame due now, counted on from this loop's frame 0 (past the last frame: the next
    // loop's).
    const due = Math.floor(clock * fps + 1e-9);
    if (due === frame) return;
    // Frames passed over although the display could show each one (a scene rate within
    // 60/s), or slow animation frames where it cannot: the drawing lags (views.js then draws
    // playback frames cheaper).
    const fast = fps * parseFloat(rate.value) > 60;
    const behind = due > frame + 1 && !fast;
    const lagging = behind || (fast && dt * 1000 > SLOW_TICK_MS);
    // A frame due less than CATCH_UP frame periods ago is still shown rather than passed over,
    // as a video player does: one slow draw then delays frames instead of dropping one (on
    // software WebGL a 24 fps scene's draws take two to four display refreshes, and a draw of
    // three, 50 ms, spans two frame boundaries one time in five). Playback lags real time by at
    // most that; a drawing too slow on average still skips frames to keep it.
    let f = behind && clock * fps - (frame + 1) < CATCH_UP ? frame + 1 : due;
    if (f > count - 1) {
      if (loop.checked && count > 1) {
        const loops = Math.floor(f / count);
        clock -= (loops * count) / fps;
        f -= loops * count;
      } else {
        f = count - 1;
        setPlaying(false);
      }
    }
    if (f !== frame) {
      frame = f;
      countShown(now);
      showFrame(lagging);
    }
  }
  document.addEventListener('visibilitychange', () => (last = -1));

  /** A new scene: samples per sequence, fps and duration. Keeps the frame when it fits. */
  function setTiming(c, f, duration) {
    count = Math.max(c, 1);
    fps = f;
    slider.max = String(count - 1);
    frame = Math.min(frame, count - 1);
    if (playing) clock = frame / fps;
    showFrame();
  }

  play.addEventListener('click', () => setPlaying(!playing));
  back.addEventListener('click', () => setFrame(frame - 1));
  fwd.addEventListener('click', () => setFrame(frame + 1));
  slider.addEventListener('input', () => {
    setFrame(parseInt(slider.value, 10));
    if (playing) clock = frame / fps;
  });
  /** Show the draft's fps and duration as typed (valid or not), unless being typed in. */
  /** Show fps and duration (not in the field the user is typing in, unless `whole`: see
   * panel.render). */
  function showTiming(f, duration, { whole = false } = {}) {
    const active = whole ? null : document.activeElement;
    if (active !== fpsIn) fpsIn.value = String(f ?? '');
    if (active !== durIn) durIn.value = String(duration ?? '');
  }
  const timing = (input, key) => input.addEventListener('change', () => onTiming(key, input.value));
  timing(fpsIn, 'fps');
  timing(durIn, 'duration');

  document.addEventListener('keydown', (e) => {
    const t = e.target;
    if (e.defaultPrevented || e.ctrlKey || e.metaKey || e.altKey) return;
    if (!playbackTarget(t)) return;
    if (e.key === ' ' || e.code === 'Space') {
      e.preventDefault();
      setPlaying(!playing);
    } else if (e.key === 'ArrowLeft') {
      e.preventDefault();
      setFrame(frame - 1);
    } else if (e.key === 'ArrowRight') {
      e.preventDefault();
      setFrame(frame + 1);
    }
  });

  setPlaying(false);
  return {
    tick,
    setTiming,
    showTiming,
    setFrame,
    setPlaying,
    get frame() {
      return frame;
    },
    get playing() {
      return playing;
    },
  };
}
