// The status line under the views and the box warning, as text made from a view model: what
// was computed (samples, method, arc length), the singular passages, and whether the arm reached
// every target. The tour quotes the arm's part (armText).
import { layout } from '../compute/layout.js';
import { countUnreached } from '../compute/records.js';

/** The arm's part of the status line: '' without an arm, else "every target reached" or how
 * many targets of each sequence are out of reach. */
export function armText(b) {
  if (!b.velocity.arm) return '';
  const missV = countUnreached(b.velocity.arm);
  const missL = countUnreached(b.linear.arm);
  return missV || missL
    ? `${missV} velocity and ${missL} linear targets out of reach (red)`
    : 'every target reached';
}

/** The status line: samples, method, arc length, singular passages, the arm's reach. */
export function statusText(b) {
  const S = layout.singular;
  const n = b.singular.length / S.Stride;
  const parts = [];
  for (let i = 0; i < n; i++) {
    const r = b.singular.subarray(i * S.Stride, (i + 1) * S.Stride);
    const at = `(${[r[S.P], r[S.P + 1], r[S.P + 2]].map((x) => +x.toFixed(3)).join(', ')})`;
    parts.push(
      r[S.Crossing] > 0.5
        ? `singular point ${at} crossed ${r[S.Crossings]}×`
        : `near-singular passage ${at} (σ = ${r[S.Sigma].toPrecision(2)}) followed round`,
    );
  }
  const arm = armText(b);
  return (
    `${b.count} samples per sequence · method ${b.methodLabel ?? b.method} · arc length ${b.length.toFixed(4)}` +
    parts.map((p) => ` · ${p}`).join('') +
    (arm ? ` · arm: ${arm}` : '')
  );
}

/** What to say when samples lie outside the box (or an automatic box hit its size limit); ''
 * when all is well. */
export function boxWarningText(b) {
  const [x0, y0, z0, x1, y1, z1] = b.bounds;
  const eps = 1e-9 * b.radius;
  let out = 0;
  for (const p of [b.velocity.positions, b.linear.positions]) {
    for (let i = 0; i + 2 < p.length; i += 3) {
      const x = p[i];
      const y = p[i + 1];
      const z = p[i + 2];
      if (x < x0 - eps || x > x1 + eps || y < y0 - eps || y > y1 + eps || z < z0 - eps || z > z1 + eps) out++;
    }
  }
  if (out) return `${out} samples lie outside the box: tick Box → Auto, or make the box larger.`;
  return b.boundsClipped ? 'The curve leaves the box: the automatic box stopped at its size limit.' : '';
}
