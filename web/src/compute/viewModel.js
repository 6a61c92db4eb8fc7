// What the page draws: the worker's bundle (frozen, see bundle.js) and what the page derives
// from it, as one new frozen object per bundle drawn. The bundle itself is never written to:
// a bundle without a trace (the curves did not change) takes the drawn curves from the previous
// view model, the bounds give the scene's radius, and the page-only method (the three.js arc
// table, arcTable.js) replaces the method's part of a bundle solved with method exact.
import { arcTable } from './arcTable.js';

/** @typedef {import('./bundle.js').Bundle} Bundle */

/**
 * @typedef {Bundle & {
 *   bundle: Bundle,
 *   components: readonly Float64Array[],
 *   closed: readonly boolean[],
 *   radius: number,
 *   arc: Float64Array | null,
 *   methodLabel: string | null,
 *   arcLength?: number,
 * }} ViewModel
 * The bundle's fields (typed arrays shared, not copied), with the method's part (`exact`,
 * `frameErrors`, `errors`) the page method's, and: `bundle` the bundle it was derived from,
 * `components`/`closed` the traced curves drawn (the bundle's trace, else the previous view
 * model's), `radius` half the diagonal of the bounds, `arc` the arc-table samples (null unless
 * the page method applies) and `methodLabel` the page method's name (null: the bundle's method).
 */

const NONE = Object.freeze([]);

/** Half the diagonal of the box `bounds` ([x0, y0, z0, x1, y1, z1]): the scale markers, arms
 * and arrows are sized by. */
export function radiusOf(bounds) {
  const [x0, y0, z0, x1, y1, z1] = bounds;
  return 0.5 * Math.hypot(x1 - x0, y1 - y0, z1 - z0);
}

/**
 * The view model of `bundle` (pure: reads its arguments, writes none of them).
 * @param {Bundle} bundle the worker's answer
 * @param {ViewModel | null} previous the view model drawn before (its curves are kept when the
 *   bundle has no trace)
 * @param {string} pageMethod '' or the page-only method (the three.js arc table), which applies
 *   to a bundle solved with method exact
 * @returns {Readonly<ViewModel>}
 */
export function toViewModel(bundle, previous, pageMethod) {
  const trace = bundle.trace;
  const components = trace ? trace.components : (previous?.components ?? NONE);
  const closed = trace ? trace.closed : (previous?.closed ?? NONE);
  // The method's part: the bundle's own, or the arc table's (null when the curve is not traced).
  const arc =
    pageMethod && bundle.method === 'exact' && arcTable(bundle.velocity, components[0], Boolean(closed[0]));
  const method = arc || {
    exact: bundle.exact,
    frameErrors: bundle.frameErrors,
    errors: bundle.errors,
    arc: null,
    methodLabel: null,
  };
  return Object.freeze({
    ...bundle,
    bundle,
    components,
    closed,
    radius: radiusOf(bundle.bounds),
    ...method,
  });
}
