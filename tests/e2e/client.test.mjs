// web/src/compute/client.js against a stand-in Worker (Node, no browser): what a drag that outruns the
// core gets. An answer that finds a newer scene waiting resolves as a bundle to draw (it is
// still newer than what the page shows), the newer scene is posted once the page says it showed
// it (drawn()) or HOLD_MS later, and its `have` is read then; an error answer is dropped as
// before. (Before: every such answer resolved {stale: true}, and inputs that kept coming faster
// than the core answered drew nothing until they stopped.)
import { test } from 'node:test';
import assert from 'node:assert/strict';

/** A Worker that records what it is sent; the test answers for it. */
class FakeWorker {
  static all = [];
  constructor() {
    this.sent = [];
    FakeWorker.all.push(this);
  }
  postMessage(m) {
    this.sent.push(m);
  }
  terminate() {}
  /** Answer compute request `id` (as worker.js does). */
  answer(data) {
    this.onmessage({ data });
  }
  computes() {
    return this.sent.filter((m) => m.type === 'compute');
  }
}
globalThis.Worker = FakeWorker;
const { createClient } = await import('../../web/src/compute/client.js');

const bundle = (k) => ({ meshKey: `m${k}`, traceKey: `t${k}`, scene: { k } });
const settle = () => new Promise((r) => setTimeout(r, 0));

test('an answer a newer scene superseded is drawn; the newer scene goes once it is shown', async () => {
  const client = createClient();
  const w = FakeWorker.all.at(-1);
  let drawn = { meshKey: null, traceKey: null };
  const a = client.compute('A', () => drawn);
  const b = client.compute('B', () => drawn); // waits behind A
  assert.equal(w.computes().length, 1);
  w.answer({ id: w.computes()[0].id, bundle: bundle('A') });
  const ra = await a;
  assert.equal(ra.superseded, true, 'A is drawn although B is newer');
  assert.deepEqual(ra.bundle, bundle('A'));
  // The page draws A; B is not asked before the page says so.
  drawn = { meshKey: 'mA', traceKey: 'tA' };
  await settle();
  assert.equal(w.computes().length, 1, 'B waits for A to be shown');
  const c = client.compute('C', () => drawn); // replaces B while A is being drawn
  assert.deepEqual(await b, { stale: true });
  client.drawn();
  const posted = w.computes();
  assert.equal(posted.length, 2);
  assert.equal(posted[1].sceneJson, 'C');
  assert.deepEqual(posted[1].have, { meshKey: 'mA', traceKey: 'tA' }, 'asked relative to what is drawn');
  w.answer({ id: posted[1].id, bundle: bundle('C') });
  assert.deepEqual(await c, { bundle: bundle('C') });
  assert.equal(client.busy, false);
});

test('inputs faster than the core: every answer is drawn, none dropped', async () => {
  const client = createClient();
  const w = FakeWorker.all.at(-1);
  const results = [];
  let k = 0;
  const ask = () => client.compute(`S${k++}`).then((r) => results.push(r));
  ask();
  for (let round = 0; round < 10; round++) {
    ask(); // two inputs per answer
    ask();
    const last = w.computes().at(-1);
    w.answer({ id: last.id, bundle: bundle(last.sceneJson) });
    await settle();
    client.drawn();
  }
  const final = w.computes().at(-1);
  w.answer({ id: final.id, bundle: bundle(final.sceneJson) });
  await settle();
  const drawnOnes = results.filter((r) => r.bundle);
  assert.equal(drawnOnes.length, 11, 'one drawn per answer');
  assert.equal(drawnOnes.at(-1).superseded, undefined, 'the last one is the newest scene');
  assert.equal(drawnOnes.at(-1).bundle.scene.k, final.sceneJson);
});

test('a newer scene is posted HOLD_MS after a superseded answer if the page never says it showed it', async () => {
  const client = createClient();
  const w = FakeWorker.all.at(-1);
  client.compute('A');
  const b = client.compute('B');
  w.answer({ id: w.computes()[0].id, bundle: bundle('A') });
  await new Promise((r) => setTimeout(r, 1100));
  assert.equal(w.computes().length, 2, 'B posted after the hold');
  w.answer({ id: w.computes()[1].id, bundle: bundle('B') });
  assert.deepEqual(await b, { bundle: bundle('B') });
});

test('an error answer with a newer scene waiting is dropped and the newer one posted at once', async () => {
  const client = createClient();
  const w = FakeWorker.all.at(-1);
  const a = client.compute('A');
  const b = client.compute('B');
  w.answer({ id: w.computes()[0].id, error: 'bad', field: 'g' });
  assert.deepEqual(await a, { stale: true });
  assert.equal(w.computes().length, 2);
  w.answer({ id: w.computes()[1].id, bundle: bundle('B') });
  assert.deepEqual(await b, { bundle: bundle('B') });
});
