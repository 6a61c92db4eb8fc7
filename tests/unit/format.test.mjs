// How the page writes numbers (web/src/base/format.js): each format's digits and where it turns
// exponential.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { formatValue, formatError, formatTick, formatField } from '../../web/src/base/format.js';

test('formatValue (math panel, tour): 4 decimals; exponential below 1e-3 and from 1e5; non-finite as is', () => {
  assert.equal(formatValue(0), '0.0000');
  assert.equal(formatValue(1.23456), '1.2346');
  assert.equal(formatValue(-0.001), '-0.0010');
  assert.equal(formatValue(0.000999), '9.990e-4');
  assert.equal(formatValue(99999.5), '99999.5000');
  assert.equal(formatValue(100000), '1.000e+5');
  assert.equal(formatValue(NaN), 'NaN');
  assert.equal(formatValue(-Infinity), '-Infinity');
});

test('formatError (error readout): 3 significant digits, exponential below 1e-3', () => {
  assert.equal(formatError(0), '0.00');
  assert.equal(formatError(1.11e-16), '1.11e-16');
  assert.equal(formatError(0.000999), '9.99e-4');
  assert.equal(formatError(0.001), '0.00100');
  assert.equal(formatError(12.345), '12.3');
  assert.equal(formatError(123456), '1.23e+5', 'large: toPrecision goes exponential itself');
});

test('formatTick (plot axes): up to 3 decimals without trailing zeros; 1-digit exponential from 1e4 and below 1e-2', () => {
  assert.equal(formatTick(0), '0');
  assert.equal(formatTick(0.5), '0.5');
  assert.equal(formatTick(2.25), '2.25');
  assert.equal(formatTick(0.0125), '0.013');
  assert.equal(formatTick(0.01), '0.01');
  assert.equal(formatTick(0.005), '5e-3');
  assert.equal(formatTick(9999), '9999');
  assert.equal(formatTick(10000), '1e+4');
  assert.equal(formatTick(-25000), '-3e+4');
});

test('formatField (form fields): numbers to 6 significant digits without trailing zeros, text as is', () => {
  assert.equal(formatField(0.1 + 0.2), '0.3');
  assert.equal(formatField(1 / 3), '0.333333');
  assert.equal(formatField(1234567), '1234570');
  assert.equal(formatField(2e-7), '2e-7');
  assert.equal(formatField('r/2'), 'r/2');
  assert.equal(formatField(undefined), '');
  assert.equal(formatField(null), '');
});
