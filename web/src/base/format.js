// How the page writes numbers, one function per place a number is shown, so that the same kind
// of number reads the same everywhere (the tour quotes the math panel and the error readout in
// their own formats).

/** A value of the math panel (and the tour's quotes of it): 4 decimals; exponential with 4
 * significant digits below 1e-3 or from 1e5; non-finite as String (NaN, Infinity). */
export function formatValue(x) {
  if (!Number.isFinite(x)) return String(x);
  const a = Math.abs(x);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return x.toExponential(3);
  return x.toFixed(4);
}

/** An error of the error readout (residual, position or timing error): 3 significant digits,
 * exponential below 1e-3. */
export const formatError = (x) =>
  Math.abs(x) !== 0 && Math.abs(x) < 1e-3 ? x.toExponential(2) : x.toPrecision(3);

/** A plot's tick label: up to 3 decimals without trailing zeros; exponential (1 digit) from
 * 1e4 or below 1e-2. */
export const formatTick = (x) =>
  Math.abs(x) >= 1e4 || (x !== 0 && Math.abs(x) < 1e-2) ? x.toExponential(0) : String(+x.toFixed(3));

/** A value shown in a form field: a number to 6 significant digits without trailing zeros, text
 * as it is ('' for none). */
export const formatField = (x) => (typeof x === 'number' ? String(+x.toPrecision(6)) : String(x ?? ''));
