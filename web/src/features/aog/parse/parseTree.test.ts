import { describe, expect, it } from 'vitest';
import { fragments, fullTree, node } from './fixtures';
import {
  confidenceOpacity,
  flatten,
  layoutBrackets,
  nodeLabel,
  percentOf,
  percentText,
  rowCount,
  shows,
  spanMs,
  stateMs,
  type TimeContext,
} from './parseTree';

const ctx: TimeContext = { stateTimes: [0, 1000, 2000, 3000, 4000], durationMs: 4000, stateCount: 5 };
const spans = (bs: { node: { state_span: [number, number] }; row: number }[]) =>
  bs.map((b) => `${String(b.node.state_span[0])}-${String(b.node.state_span[1])}@${String(b.row)}`);

describe('time → position', () => {
  it('maps ms to a percent of the duration, clamped', () => {
    expect(percentOf(1000, 4000)).toBe(25);
    expect(percentOf(-5, 4000)).toBe(0);
    expect(percentOf(9000, 4000)).toBe(100);
    expect(percentOf(10, 0)).toBe(0);
  });

  it("uses a node's own times, else its states' times, else a proportional guess", () => {
    expect(spanMs({ time_span_ms: [100, 900], state_span: [0, 1] }, ctx)).toEqual([100, 900]);
    expect(spanMs({ time_span_ms: [null, null], state_span: [1, 3] }, ctx)).toEqual([1000, 3000]);
    const noTimes: TimeContext = { stateTimes: [], durationMs: 10000, stateCount: 6 };
    expect(stateMs(2, noTimes)).toBe(4000);
    expect(spanMs({ time_span_ms: [null, 6000], state_span: [5, 3] }, noTimes)).toEqual([6000, 10000]);
  });
});

describe('granularity', () => {
  const all = flatten([fullTree], ctx);

  it('flattens parents before children with keys and depths', () => {
    expect(all.map((p) => `${p.key}:${String(p.depth)}`)).toEqual(['0:0', '0.0:1', '0.0.0:2', '0.0.1:2', '0.0.1.0:3', '0.0.1.1:3']);
  });

  it('primitive shows the terminals, intermediate the non-root non-terminals, task the root', () => {
    const kinds = (g: 'primitive' | 'intermediate' | 'task') => all.filter((p) => shows(g, p, false)).map((p) => p.key);
    expect(kinds('primitive')).toEqual(['0.0.0', '0.0.1.0', '0.0.1.1']);
    expect(kinds('intermediate')).toEqual(['0.0', '0.0.1']);
    expect(kinds('task')).toEqual(['0']);
  });

  it('in a partial parse the fragments stand in for the task, and unexplained stretches always show', () => {
    const parts = flatten(fragments, ctx);
    expect(parts.filter((p) => shows('task', p, true)).map((p) => p.key)).toEqual(['0', '1', '2']);
    expect(parts.filter((p) => shows('intermediate', p, true)).map((p) => p.key)).toEqual(['0', '1']);
    expect(parts.filter((p) => shows('primitive', p, true)).map((p) => p.key)).toEqual(['0.0', '0.1', '1', '2']);
  });
});

describe('bracket rows', () => {
  it('puts brackets in rows by their depth among the shown nodes', () => {
    const all = flatten([fullTree], ctx);
    expect(spans(layoutBrackets(all, 'intermediate', false))).toEqual(['0-3@0', '1-3@1']);
    // Terminals have no shown ancestors: one row.
    const prim = layoutBrackets(all, 'primitive', false);
    expect(spans(prim)).toEqual(['0-1@0', '1-2@0', '2-3@0']);
    expect(rowCount(prim)).toBe(1);
  });

  it('moves a bracket down when its row already has an overlapping one', () => {
    const overlapping = flatten([node('terminal', [0, 2], 'a'), node('terminal', [1, 3], 'b'), node('terminal', [2, 3], 'c')], ctx);
    const bs = layoutBrackets(overlapping, 'primitive', true);
    expect(spans(bs)).toEqual(['0-2@0', '1-3@1', '2-3@0']);
    expect(rowCount(bs)).toBe(2);
    expect(rowCount([])).toBe(0);
  });
});

describe('labels and confidence', () => {
  it('names a node, "?" when unlabelled, "unexplained" for unknown', () => {
    expect(nodeLabel({ kind: 'and', name: 'FOLD' })).toBe('FOLD');
    expect(nodeLabel({ kind: 'terminal', name: null })).toBe('?');
    expect(nodeLabel({ kind: 'unknown', name: null })).toBe('unexplained');
  });

  it('shows confidence as a percent and an opacity that never vanishes', () => {
    expect(percentText(0.873)).toBe('87%');
    expect(percentText(1.2)).toBe('100%');
    expect(confidenceOpacity(0)).toBeCloseTo(0.35);
    expect(confidenceOpacity(1)).toBeCloseTo(1);
  });
});
