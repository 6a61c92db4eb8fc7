// The plot legend's place and the caption's lines (web/src/plots/legendLayout.js).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { legendLayout, wrapText, TITLE_GAP, ITEM_GAP } from '../../web/src/plots/legendLayout.js';

const rowWidth = (row, widths) => row.reduce((a, i) => a + widths[i] + ITEM_GAP, -ITEM_GAP);

test('the legend shares the title line exactly when title, gap and items fit the width', () => {
  const items = [60, 50];
  const need = 40 + TITLE_GAP + 60 + ITEM_GAP + 50;
  assert.deepEqual(legendLayout(40, items, need), { beside: true, rows: [[0, 1]] });
  assert.equal(legendLayout(40, items, need - 1).beside, false);
});

test('lines of its own: every item once, in order, each line within the plot width', () => {
  for (const width of [30, 70, 100, 125, 200]) {
    const widths = [60, 50, 45, 80, 20];
    const { beside, rows } = legendLayout(500, widths, width);
    assert.equal(beside, false);
    assert.deepEqual(rows.flat(), [0, 1, 2, 3, 4], `width ${width}`);
    for (const row of rows) {
      assert.ok(row.length === 1 || rowWidth(row, widths) <= width, `width ${width}: ${row}`);
    }
    for (let r = 0; r + 1 < rows.length; r++) {
      const grown = [...rows[r], rows[r + 1][0]];
      assert.ok(rowWidth(grown, widths) > width, `width ${width}: line ${r} could hold more`);
    }
  }
});

test('the caption: one line when it fits, else greedy lines within the room', () => {
  const pieces = ['aaaa', 'bb', 'cccccc'];
  const widthOf = (t) => 10 * t.length;
  const whole = 'aaaa · bb · cccccc';
  assert.deepEqual(wrapText(pieces, ' · ', widthOf, 10 * whole.length), [whole]);
  for (let room = 10; room < 10 * whole.length; room += 10) {
    const lines = wrapText(pieces, ' · ', widthOf, room);
    assert.equal(lines.join(' · '), whole, `room ${room}`);
    for (const line of lines)
      assert.ok(widthOf(line) <= room || !line.includes(' · '), `room ${room}: ${line}`);
    for (let k = 0; k + 1 < lines.length; k++) {
      const next = lines[k + 1].split(' · ')[0];
      assert.ok(widthOf(`${lines[k]} · ${next}`) > room, `room ${room}: line ${k} could hold more`);
    }
  }
});
