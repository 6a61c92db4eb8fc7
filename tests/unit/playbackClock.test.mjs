// Playback timing (web/src/ui/playbackClock.js): animation frames at given times, no browser.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as P from '../../web/src/ui/playbackClock.js';

/** Play a clock through ticks at `times` (ms); returns each tick's result. */
function play(s, times, opts) {
  const out = [];
  for (const now of times) {
    const r = P.tick(s, now, opts);
    out.push(r);
    s = r.state;
  }
  return out;
}
const every = (ms, n, from = 1000) => Array.from({ length: n }, (_, i) => from + i * ms);

test('real time: the frame shown is ⌊elapsed · fps · rate⌋', () => {
  for (const [fps, rate, ms] of [
    [24, 1, 16.7],
    [30, 1.5, 16.7],
    [24, 0.5, 33.3],
  ]) {
    const times = every(ms, 120);
    const rs = play(P.start(P.createClock({ count: 10000, fps })), times, { rate });
    const elapsed = (times.at(-1) - times[0]) / 1000;
    const frame = rs.at(-1).state.frame;
    assert.equal(frame, Math.floor(elapsed * fps * rate + 1e-9), `fps ${fps} × ${rate}: frame ${frame}`);
    assert.ok(
      rs.every((r) => !r.lagging),
      'a display showing every frame does not lag',
    );
  }
});

test('with loop on, past the last frame playback goes on from frame 0 in time', () => {
  const s = P.start(P.createClock({ count: 10, fps: 10 }));
  // 1.35 s at 10 fps: frame 13 of an endless sequence, 3 of the second loop.
  const rs = play(s, every(50, 28), { loop: true });
  const last = rs.at(-1).state;
  assert.equal(last.frame, 3);
  assert.ok(last.playing);
  assert.ok(Math.abs(last.clock - 0.35) < 1e-9, `clock ${last.clock}`);
  assert.ok(!rs.some((r) => r.ended));
  const frames = rs.map((r) => r.state.frame);
  assert.ok(frames.includes(9) && frames.indexOf(0, frames.indexOf(9)) > 0, 'frame 9, then 0');
});

test('with loop off, playback stops at the last frame; Play then starts from frame 0', () => {
  const rs = play(P.start(P.createClock({ count: 10, fps: 10 })), every(50, 40), { loop: false });
  const end = rs.findIndex((r) => r.ended);
  assert.ok(end > 0, 'ended');
  assert.equal(rs[end].state.frame, 9);
  assert.equal(rs[end].state.playing, false);
  assert.equal(rs.at(-1).state.frame, 9, 'a stopped clock stays');
  assert.equal(rs.filter((r) => r.ended).length, 1);
  assert.equal(P.start(rs.at(-1).state).frame, 0);
});

test('a rate change mid-play keeps the frame continuous, and the new rate holds from then on', () => {
  let s = P.start(P.createClock({ count: 100000, fps: 30 }));
  const first = play(s, every(16, 63, 0), { rate: 1 }); // 0 … 992 ms: frame 29
  s = first.at(-1).state;
  assert.equal(s.frame, 29);
  const r = P.tick(s, 1008, { rate: 4 }); // 16 ms at 4×: 0.064 s more of scene time
  assert.ok(r.state.frame - s.frame <= 2, `no jump: ${s.frame} → ${r.state.frame}`);
  const rs = play(r.state, every(16, 62, 1024), { rate: 4 });
  const t = 0.992 + 0.016 * 4 + ((1024 + 61 * 16 - 1008) / 1000) * 4;
  assert.equal(rs.at(-1).state.frame, Math.floor(t * 30 + 1e-9));
});

test('a frame due less than CATCH_UP periods ago is shown, not passed over; later ones are skipped', () => {
  // 24 fps (41.7 ms a frame); ticks 75 ms apart: frame 1 is due at 41.7, 2 at 83.3 ms.
  const s = P.start(P.createClock({ count: 1000, fps: 24 }));
  let r = P.tick(s, 0);
  r = P.tick(r.state, 75 + 41.7); // 2.8 frames of time since frame 0: frame 1 is less than 2 late
  assert.equal(r.state.frame, 1, 'frame 1 shown, though frame 2 is due');
  assert.ok(r.lagging, 'frames passed over at 24 fps: the drawing lags');
  r = P.tick(r.state, 500); // 12 frames due: far behind, skips to the frame due
  assert.equal(r.state.frame, 12);
});

test('lag rule: over 60 frames/s, animation frames more than SLOW_TICK_MS apart lag, closer ones do not', () => {
  const fast = P.start(P.createClock({ count: 100000, fps: 1000 }));
  const a = play(fast, every(16, 10), {});
  assert.ok(
    a.slice(1).every((r) => r.state.frame > 0 && !r.lagging),
    'every 16 ms: frames skipped by design',
  );
  const b = play(fast, every(P.SLOW_TICK_MS + 5, 10), {});
  assert.ok(
    b.slice(1).every((r) => r.lagging),
    `every ${P.SLOW_TICK_MS + 5} ms: lagging`,
  );
  // 40 fps × rate 2 = 80 frames/s: the fast rule too.
  const c = play(P.start(P.createClock({ count: 1000, fps: 40 })), every(16, 10), { rate: 2 });
  assert.ok(c.slice(1).every((r) => !r.lagging));
});

test('the shown-rate meter notes, each second, when fewer than 90 % of the frames are shown', () => {
  let m = P.createMeter();
  let note;
  for (let i = 0; i <= 30; i++) ({ meter: m, note } = P.countShown(m, i * (1000 / 30), 60));
  assert.equal(note, 'showing 31 of 60 frames/s (real time kept)');
  m = P.createMeter();
  for (let i = 0; i <= 60; i++) ({ meter: m, note } = P.countShown(m, i * (1000 / 60), 60));
  assert.equal(note, '');
});

test('frame, seek and retime: frames clamp to the scene, the clock follows a jump while playing', () => {
  const s = P.createClock({ count: 10, fps: 10 });
  assert.equal(P.toFrame(s, 12.4).frame, 9);
  assert.equal(P.toFrame(s, -3).frame, 0);
  assert.equal(P.toFrame(s, 3.6).frame, 4);
  const p = P.seek(P.toFrame(P.start(s), 5));
  assert.equal(p.clock, 0.5);
  assert.equal(P.seek(P.toFrame(s, 5)).clock, 0, 'stopped: the clock is left');
  const r = P.retime(P.toFrame(P.start(s), 8), 5, 20);
  assert.deepEqual([r.count, r.frame, r.clock], [5, 4, 0.2]);
});
