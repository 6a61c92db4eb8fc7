// A parameter is used when its name is a whole name token of g or q, read as the core's
// tokenizer reads it: not a part of a longer name, not the exponent of a number.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { namesIn, usedParams } from '../../web/src/scene/paramUse.js';

const scene = (g, q, params) => ({ surfaces: { g, q }, params });
const used = (g, q, params) => [...usedParams(scene(g, q, params))].sort();

test('a parameter in g or in q is used; one in neither is not', () => {
  assert.deepEqual(used('x^2 + y^2 - r^2', 'z', { r: 1 }), ['r']);
  assert.deepEqual(used('x^2 + y^2 - 1', 'z - 0.6*k', { k: 1 }), ['k']);
  assert.deepEqual(used('x^2 + y^2 + z^2 - 1', 'z - 0.6', { r: 0.3 }), []);
});

test('a name inside a longer name is not a use: r in sqrt, r in r2, R beside r', () => {
  assert.deepEqual(used('sqrt(x^2 + y^2) - 1', 'z', { r: 1 }), []);
  assert.deepEqual(used('x - r2', 'z', { r: 1, r2: 2 }), ['r2']);
  assert.deepEqual(used('(sqrt(x^2 + y^2) - R)^2 + z^2 - r^2', 'z', { R: 1, r: 0.4 }), ['R', 'r']);
  assert.deepEqual(used('x - R', 'z', { r: 1 }), [], 'names are case-sensitive');
  assert.deepEqual(used('x - _r', 'z', { r: 1, _r: 2 }), ['_r']);
});

test("a number's exponent is part of the number; a name right after a number is a name", () => {
  assert.deepEqual([...namesIn('2e5*x + 1.5E-3')], ['x']);
  assert.deepEqual(used('x - 2e5', 'z', { e5: 1 }), []);
  assert.deepEqual(used('x - 2r', 'z', { r: 1 }), ['r'], 'the number 2 then the name r');
  assert.deepEqual([...namesIn('a*x+b1*(y)')].sort(), ['a', 'b1', 'x', 'y']);
});

test('a missing surface or params reads as empty', () => {
  assert.deepEqual([...usedParams({})], []);
  assert.deepEqual([...usedParams({ surfaces: { g: 'x - r' } })], []);
  assert.deepEqual(used('x - r', undefined, { r: 1 }), ['r']);
});
