// app/store.js: the application state's transitions and their change events.
import test from 'node:test';
import assert from 'node:assert/strict';
import { createStore, DISPLAY_DEFAULTS } from '../../web/src/app/store.js';

const record = (store, types) => {
  const seen = [];
  for (const t of types) store.events.addEventListener(t, (e) => seen.push([t, e.detail]));
  return seen;
};

test('edited() clears the preset once and says so; a custom scene stays custom without an event', () => {
  const store = createStore();
  const seen = record(store, ['preset']);
  store.setPreset('helix');
  assert.equal(store.state.preset, 'helix');
  store.edited();
  store.edited();
  assert.equal(store.state.preset, '');
  assert.deepEqual(seen, [
    ['preset', 'helix'],
    ['preset', ''],
  ]);
});

test('a frame change is a view change (saved), a view model or page method change is not', () => {
  const store = createStore();
  const seen = record(store, ['view', 'frame', 'viewModel', 'pageMethod']);
  store.setFrame(7);
  store.setViewModel({ count: 3 });
  store.setPageMethod('arc-table');
  store.setPageMethod('arc-table'); // unchanged: no event
  store.viewChanged();
  assert.deepEqual(
    seen.map(([t]) => t),
    ['frame', 'view', 'viewModel', 'pageMethod', 'view'],
  );
  assert.equal(store.state.frame, 7);
  assert.deepEqual(store.state.viewModel, { count: 3 });
});

test('the display starts at the defaults, in an object of its own per store', () => {
  const a = createStore();
  const b = createStore();
  assert.deepEqual(a.state.display, DISPLAY_DEFAULTS);
  a.state.display.opacity = 0.9;
  assert.equal(b.state.display.opacity, DISPLAY_DEFAULTS.opacity);
  assert.ok(Object.isFrozen(DISPLAY_DEFAULTS));
});

test('the scene part is read through the attached session', () => {
  const store = createStore();
  assert.equal(store.draft, null);
  const session = { draft: { fps: 24 }, valid: { fps: 24 }, locks: { bounds: true, arm: false } };
  store.attachSession(session);
  assert.equal(store.draft, session.draft);
  assert.equal(store.valid, session.valid);
  assert.equal(store.locks.bounds, true);
});
