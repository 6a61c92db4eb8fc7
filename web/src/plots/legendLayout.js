// Where a plot's title and legend go, as pure rules over measured text widths (no canvas here:
// plotkit.js measures, these decide). The legend never covers the plot: it shares the title's
// line when both fit there, else it takes lines of its own between the title and the plot,
// which then starts lower. A caption too long for its canvas is wrapped onto more lines.

/** The room kept between the title and a legend on the same line, and between legend items. */
export const TITLE_GAP = 8;
export const ITEM_GAP = 10;

/** The legend of a plot `plotWidth` px wide whose title is `titleWidth` px, with items
 * `itemWidths` px: {beside, rows}. `beside`: on the title's line, right-aligned, when title, gap
 * and items fit in the width; else `rows` (arrays of item indices, in order) packed greedily
 * into lines no wider than the plot (an item wider than the plot gets a line alone). Every item
 * is in exactly one row. */
export function legendLayout(titleWidth, itemWidths, plotWidth) {
  const total = itemWidths.reduce((a, w) => a + w + ITEM_GAP, -ITEM_GAP);
  const all = itemWidths.map((_, i) => i);
  if (itemWidths.length === 0) return { beside: true, rows: [] };
  if (titleWidth + TITLE_GAP + total <= plotWidth) return { beside: true, rows: [all] };
  const rows = [];
  let row = [];
  let used = 0;
  for (const i of all) {
    const w = itemWidths[i];
    if (row.length > 0 && used + ITEM_GAP + w > plotWidth) {
      rows.push(row);
      row = [];
      used = 0;
    }
    used += (row.length > 0 ? ITEM_GAP : 0) + w;
    row.push(i);
  }
  rows.push(row);
  return { beside: false, rows };
}

/** `pieces` joined by `sep` into lines no wider than `room` px (`widthOf(text)`), greedily: as
 * many pieces on a line as fit, a piece wider than `room` on a line alone. One line when the
 * whole text fits. */
export function wrapText(pieces, sep, widthOf, room) {
  const lines = [];
  for (const piece of pieces) {
    const last = lines.length - 1;
    const joined = last >= 0 ? lines[last] + sep + piece : piece;
    if (last >= 0 && widthOf(joined) <= room) lines[last] = joined;
    else lines.push(piece);
  }
  return lines;
}
