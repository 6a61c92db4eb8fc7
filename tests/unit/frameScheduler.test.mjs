// render/frameScheduler.js: the composited pipeline's rules of when to draw by which path, on
// a FrameState and a clock given by the test.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as F from '../../web/src/render/frameScheduler.js';

const idle = { moving: false, cacheReady: false, fastCost: 0 };

/** A state that shows a full frame of the current static state, changed at `t`. */
function atRest(t = 0) {
  const s = F.createFrameState();
  F.changed(s, t);
  F.settle(s);
  F.shownFrame(s, 'full');
  return s;
}

test('the first frame is the partial one, at once; then a fast frame of everything', () => {
  const s = F.createFrameState();
  F.changed(s, 0);
  const first = F.decide(s, 1, idle);
  assert.equal(first.draw, 'first');
  assert.equal(first.now, true);
  F.shownFrame(s, 'first');
  assert.equal(F.shownCurrent(s), false, 'the first frame is not the current scene shown');
  const next = F.decide(s, 2, idle);
  assert.deepEqual([next.draw, next.now], ['fast', true]);
});

test('a change soon after the one before is a burst (fast); a lone change is drawn in full', () => {
  const s = atRest(0);
  F.changed(s, 5000); // alone: the one before was long ago
  assert.equal(F.decide(s, 5001, idle).draw, 'full');
  F.shownFrame(s, 'full');
  F.changed(s, 5000 + F.BURST_MS - 1); // within BURST_MS of it
  assert.equal(F.decide(s, 6100, idle).draw, 'fast');
  // A moving camera is a burst whatever the times.
  const t = atRest(0);
  F.changed(t, 9000);
  assert.equal(F.decide(t, 9001, { ...idle, moving: true }).draw, 'fast');
});

test('settle ends a burst: the next change is drawn in full at once', () => {
  const s = atRest(0);
  F.changed(s, 100);
  F.changed(s, 200);
  assert.equal(F.decide(s, 201, idle).draw, 'fast');
  F.settle(s);
  assert.equal(F.decide(s, 201, idle).draw, 'full');
});

test('after fast frames, full quality returns REST_MS after the last change of either kind', () => {
  const s = atRest(0);
  F.changed(s, 1000);
  F.shownFrame(s, 'fast');
  assert.equal(F.decide(s, 1000 + F.REST_MS - 1, idle).draw, null, 'not yet');
  assert.equal(F.decide(s, 1000 + F.REST_MS, idle).draw, 'full');
  F.frameChanged(s, 1200);
  F.endFrame(s); // the frame change drawn
  assert.equal(F.decide(s, 1000 + F.REST_MS, idle).draw, null, 'a frame change 50 ms before');
  assert.equal(F.decide(s, 1200 + F.REST_MS, idle).draw, 'full');
});

test('idle at full quality, the cache is built CACHE_IDLE_MS after the last change', () => {
  const s = atRest(0);
  assert.equal(F.decide(s, F.CACHE_IDLE_MS - 1, idle).action, 'idle');
  const d = F.decide(s, F.CACHE_IDLE_MS, idle);
  assert.deepEqual([d.action, d.step, d.draw, d.drew], ['build', true, null, false]);
  assert.equal(F.decide(s, F.CACHE_IDLE_MS, { ...idle, cacheReady: true }).action, 'idle');
});

test('playback: composited later once the cache is ready; before, fast frames unless they are slow', () => {
  const s = atRest(0);
  F.frameChanged(s, 5000);
  const ready = F.decide(s, 5001, { ...idle, cacheReady: true });
  assert.deepEqual([ready.later, ready.draw, ready.drew], [true, null, false]);
  const fast = F.decide(s, 5001, { ...idle, fastCost: F.SLOW_FRAME_MS });
  assert.deepEqual([fast.draw, fast.step], ['fast', true], 'settled: a build step follows');
  const slow = F.decide(s, 5001, { ...idle, fastCost: F.SLOW_FRAME_MS + 1 });
  assert.deepEqual([slow.draw, slow.step], [null, true], 'slow fast frames: only the cache is built');
  F.changed(s, 4900); // a change 100 ms before: not settled, no build step
  F.shownFrame(s, 'full');
  assert.equal(F.decide(s, 5001, { ...idle, fastCost: 1 }).step, false);
});

test('lag: three lagging frame changes of the last eight turn multisampling off, a full frame on', () => {
  const s = atRest(0);
  for (let i = 0; i < 2; i++) {
    F.frameChanged(s, i, true);
    F.endFrame(s);
  }
  assert.equal(s.multisample, true, 'two lags');
  F.frameChanged(s, 3, true);
  assert.equal(s.multisample, false, 'the third');
  F.shownFrame(s, 'full');
  assert.deepEqual([s.multisample, s.lags.length], [true, 0], 'back at rest');
  // Lags older than LAG_WINDOW changes are forgotten.
  const t = atRest(0);
  F.frameChanged(t, 0, true);
  F.endFrame(t);
  F.frameChanged(t, 1, true);
  F.endFrame(t);
  for (let i = 0; i < F.LAG_WINDOW - 1; i++) {
    F.frameChanged(t, 2 + i, false);
    F.endFrame(t);
  }
  F.frameChanged(t, 100, true);
  assert.equal(t.multisample, true, 'the first lag left the window');
});

test('lag: a frame change over one not drawn yet (or a frame drawn later, not shown) lags', () => {
  const s = atRest(0);
  F.frameChanged(s, 0);
  F.frameChanged(s, 1); // the first not drawn
  assert.deepEqual(s.lags, [false, true]);
  F.endFrame(s);
  assert.equal(F.queueLater(s), true);
  assert.equal(F.queueLater(s), false, 'one task at a time');
  F.frameChanged(s, 2); // a task queued
  F.laterRan(s, true);
  F.drawn(s, 'composite', true);
  F.endFrame(s);
  F.frameChanged(s, 3); // its frame pending
  assert.deepEqual(s.lags, [false, true, true, true]);
  assert.equal(s.multisample, false);
});

test('catch-up: a pending playback frame of a changed scene is dropped, a full one is shown', () => {
  const s = atRest(0);
  F.drawn(s, 'composite', true);
  F.changed(s, 10);
  assert.equal(F.takePending(s), null, 'stale: dropped');
  assert.equal(s.pending, null);
  F.drawn(s, 'full', true);
  F.changed(s, 20);
  assert.equal(F.takePending(s).mode, 'full', 'a full frame is shown even if stale');
  // After a playback frame is shown, the next one is drawn later if a frame change waits.
  F.drawn(s, 'composite', true);
  const p = F.takePending(s);
  assert.equal(F.continuePlayback(s, p, true), false, 'no frame change');
  F.frameChanged(s, 30);
  assert.equal(F.continuePlayback(s, p, false), false, 'cache not ready');
  assert.equal(F.continuePlayback(s, p, true), true);
  assert.equal(s.frameDirty, false, 'the frame change is taken');
});

test('the GPU: frames wait for an unfinished fence unless a playback frame is nearly done', () => {
  const s = atRest(0);
  F.holdFor(s, { at: 1000, done: false });
  assert.equal(F.gpuWait(s, 1001, false), true);
  assert.equal(F.gpuWait(s, 1001, true), false, 'a lost context waits for nothing');
  assert.equal(s.fence, null);
  F.holdFor(s, { at: 1000, done: true });
  assert.equal(F.gpuWait(s, 1001, false), false);
  assert.equal(s.fence, null, 'a done fence is dropped');
  // A playback frame measured at 30 ms: shown once within NEARLY_MS of its expected end.
  s.cost.composite = 30;
  F.drawn(s, 'composite', true);
  F.holdFor(s, { at: 1000, done: false });
  assert.equal(F.gpuWait(s, 1000 + 30 - F.NEARLY_MS - 1, false), true);
  assert.equal(F.gpuWait(s, 1000 + 30 - F.NEARLY_MS, false), false);
  assert.equal(s.fence, null);
  // A laterRan that cannot draw leaves the frame change for later.
  F.queueLater(s);
  F.laterRan(s, false);
  assert.deepEqual([s.laterQueued, s.frameDirty], [false, true]);
});

test('fast frames: the scale shrinks when they come slowly, grows when quickly, within bounds', () => {
  const s = F.createFrameState();
  F.adaptScale(s, 0); // the first: no interval
  assert.equal(s.scale, 0.6);
  F.adaptScale(s, 100); // 100 ms > 1.2 × 50
  assert.equal(s.scale, 0.6 * 0.85);
  for (let t = 200; t < 3000; t += 100) F.adaptScale(s, t);
  assert.equal(s.scale, F.SCALE_MIN);
  F.adaptScale(s, 2900 + 20); // 20 ms < 0.6 × 50
  assert.ok(Math.abs(s.scale - F.SCALE_MIN * 1.1) < 1e-12);
  for (let t = 2940; t < 4000; t += 20) F.adaptScale(s, t);
  assert.equal(s.scale, 1);
  F.adaptScale(s, 6000); // a pause of seconds: no change
  assert.equal(s.scale, 1);
  // Costs: measured frames average, a fast frame's is half a full one's until measured.
  F.measured(s.cost, 'full', 100);
  F.measured(s.cost, 'full', 200);
  F.measured(s.cost, 'step', 999);
  assert.deepEqual([s.cost.full, F.fastCost(s.cost)], [150, 75]);
  F.measured(s.cost, 'fast', 40);
  assert.equal(F.fastCost(s.cost), 40);
});
