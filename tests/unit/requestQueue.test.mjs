// The rules of the page's requests to the worker (web/src/compute/requestQueue.js), without a
// worker: what is posted, what waits, what each answer resolves, what a new worker is sent.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { RequestQueue, MAX_ATTEMPTS } from '../../web/src/compute/requestQueue.js';

/** A queue whose posts are recorded, and requests whose answers are recorded. */
function setUp() {
  const sent = [];
  const queue = new RequestQueue((m) => sent.push(m));
  const answers = {};
  let drawn = {};
  const req = (sceneJson) => ({
    sceneJson,
    have: () => drawn,
    resolve: (a) => (answers[sceneJson] = a),
  });
  const computes = () => sent.filter((m) => m.type === 'compute');
  return { queue, sent, computes, answers, req, setDrawn: (d) => (drawn = d) };
}

test('one compute in flight, one waiting: a newer scene replaces the one waiting (stale)', () => {
  const { queue, computes, answers, req } = setUp();
  queue.enqueue(req('A'));
  queue.enqueue(req('B'));
  queue.enqueue(req('C'));
  assert.deepEqual(
    computes().map((m) => m.sceneJson),
    ['A'],
    'only A is posted',
  );
  assert.deepEqual(answers, { B: { stale: true } }, 'B skipped, A and C pending');
  assert.equal(queue.busy, true);
  queue.answer({ id: computes()[0].id, error: 'bad', field: 'g' });
  assert.deepEqual(answers.A, { stale: true }, 'an error older than the newest scene is stale');
  assert.equal(computes().at(-1).sceneJson, 'C', 'and the newest is posted at once');
  queue.answer({ id: computes()[1].id, bundle: 'c' });
  assert.deepEqual(answers.C, { bundle: 'c' });
  assert.equal(queue.busy, false);
});

test('an answer a newer scene superseded is drawn; the newer scene is posted once the page showed it', () => {
  const { queue, computes, answers, req, setDrawn } = setUp();
  queue.enqueue(req('A'));
  queue.enqueue(req('B'));
  const { answered, hold } = queue.answer({ id: computes()[0].id, bundle: 'a' });
  assert.deepEqual([answered, hold], ['compute', true]);
  assert.deepEqual(answers.A, { bundle: 'a', superseded: true });
  setDrawn({ meshKey: 'mA', traceKey: 'tA' });
  queue.enqueue(req('C')); // while A is drawn: waits too, replaces B
  assert.deepEqual(answers.B, { stale: true });
  assert.equal(computes().length, 1, 'nothing posted while A is drawn');
  assert.equal(queue.drawn(), true);
  assert.equal(computes().at(-1).sceneJson, 'C');
  assert.deepEqual(computes().at(-1).have, { meshKey: 'mA', traceKey: 'tA' }, '`have` read when posted');
  assert.equal(queue.drawn(), false, 'nothing held any more');
  assert.equal(computes().length, 2);
  // The newest scene's own answer is not superseded.
  queue.answer({ id: computes()[1].id, bundle: 'c' });
  assert.deepEqual(answers.C, { bundle: 'c' });
});

test('drawn() without a hold posts nothing; an answer to no pending request is ignored', () => {
  const { queue, computes, req } = setUp();
  queue.enqueue(req('A'));
  assert.equal(queue.drawn(), false);
  assert.equal(computes().length, 1);
  assert.deepEqual(queue.answer({ id: 999, bundle: 'x' }), { answered: null, hold: false });
  assert.equal(queue.busy, true, 'A still in flight');
});

test('cancel: the compute in flight and the one waiting resolve cancelled; a late answer is ignored', () => {
  const { queue, computes, answers, req } = setUp();
  assert.equal(queue.cancel(), false, 'nothing to cancel');
  queue.enqueue(req('A'));
  queue.enqueue(req('B'));
  assert.equal(queue.cancel(), true);
  assert.deepEqual(answers, { A: { cancelled: true }, B: { cancelled: true } });
  assert.equal(queue.busy, false);
  assert.equal(queue.answer({ id: computes()[0].id, bundle: 'a' }).answered, null);
  assert.deepEqual(answers.A, { cancelled: true });
  assert.equal(queue.resend('lost'), false, 'a new worker is sent nothing');
  assert.equal(computes().length, 1);
});

test('after a restart the compute in flight is sent again, and answered with an error at its second death', () => {
  const { queue, computes, answers, req } = setUp();
  queue.enqueue(req('A'));
  assert.equal(queue.resend('the worker stopped'), true);
  assert.equal(computes().length, 2);
  assert.equal(computes()[1].sceneJson, 'A');
  assert.notEqual(computes()[1].id, computes()[0].id, 'under a new id');
  assert.equal(queue.answer({ id: computes()[0].id, bundle: 'old' }).answered, null, "the dead worker's id");
  assert.equal(MAX_ATTEMPTS, 2);
  assert.equal(queue.resend('the worker stopped'), true);
  assert.equal(computes().length, 2, 'not sent a third time');
  assert.deepEqual(answers.A, { error: 'the worker stopped twice while computing this scene', field: null });
  assert.equal(queue.busy, false);
});

test('after a restart the scene waiting goes first; the one in flight is stale', () => {
  const { queue, computes, answers, req } = setUp();
  queue.enqueue(req('A'));
  queue.enqueue(req('B'));
  queue.resend('lost');
  assert.deepEqual(answers.A, { stale: true });
  assert.deepEqual(
    computes().map((m) => m.sceneJson),
    ['A', 'B'],
  );
  // A hold ends with the worker: the scene waiting behind a superseded answer is posted.
  const q = setUp();
  q.queue.enqueue(q.req('X'));
  q.queue.enqueue(q.req('Y'));
  q.queue.answer({ id: q.computes()[0].id, bundle: 'x' });
  assert.equal(q.queue.resend('lost'), true);
  assert.equal(q.computes().at(-1).sceneJson, 'Y');
  assert.equal(q.queue.drawn(), false);
});

test('calls are sent again after a restart once, then rejected', async () => {
  const { queue, sent } = setUp();
  const csv = queue.call({ type: 'csv', sceneJson: 'A' });
  assert.equal(queue.pending, true);
  queue.resend('lost');
  assert.equal(sent.length, 2);
  assert.deepEqual(sent[1], sent[0], 'the same message, the same id');
  queue.resend('lost');
  await assert.rejects(csv, /lost twice while working on it/);
  assert.equal(queue.pending, false);
  const layout = queue.call({ type: 'layout' });
  queue.answer({ id: sent.at(-1).id, layout: { frame: 1 } });
  assert.deepEqual(await layout, { frame: 1 });
  const bad = queue.call({ type: 'bvh' });
  queue.answer({ id: sent.at(-1).id, error: 'no', field: 'up' });
  await assert.rejects(bad, (e) => e.message === 'no' && e.field === 'up');
});

test('a hung request is answered with an error and not sent to the new worker', async () => {
  const { queue, computes, sent, answers, req } = setUp();
  queue.enqueue(req('A'));
  const csv = queue.call({ type: 'csv', sceneJson: 'A' });
  queue.hung('no answer within 2 s');
  assert.deepEqual(answers.A, { error: 'no answer within 2 s', field: null });
  assert.equal(queue.resend('lost'), false, 'the compute is not sent again');
  assert.equal(computes().length, 1);
  assert.equal(sent.filter((m) => m.type === 'csv').length, 2, 'the call (not the oldest) is');
  // With no compute pending, the calls were the oldest: rejected, not sent again.
  queue.hung('no answer');
  await assert.rejects(csv, /no answer/);
  assert.equal(queue.pending, false);
});

test('giving up answers everything pending with the error', async () => {
  const { queue, answers, req } = setUp();
  queue.enqueue(req('A'));
  queue.enqueue(req('B'));
  const mem = queue.call({ type: 'memory' });
  queue.giveUp('the worker stopped', '5 times in a row');
  assert.deepEqual(answers.A, { error: 'the worker stopped 5 times in a row', field: null });
  assert.deepEqual(answers.B, answers.A);
  await assert.rejects(mem, /^Error: the worker stopped$/);
  assert.equal(queue.busy || queue.pending, false);
});

test('a prefetched answer is taken by the first compute of its scene while nothing is drawn', () => {
  const { queue } = setUp();
  const answer = Promise.resolve({ bundle: 'a' });
  queue.prefetched('A', answer);
  assert.equal(
    queue.takeEarly('A', () => ({ meshKey: 'm' })),
    null,
    'not once something is drawn',
  );
  assert.equal(
    queue.takeEarly('A', () => ({})),
    null,
    'used up',
  );
  queue.prefetched('A', answer);
  assert.equal(
    queue.takeEarly('B', () => ({})),
    null,
    'another scene',
  );
  queue.prefetched('A', answer);
  assert.equal(
    queue.takeEarly('A', () => ({})),
    answer,
  );
});
