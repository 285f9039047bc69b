import { describe, expect, it } from 'vitest';
import { diffLines, marksForModel, marksForOther, toModelDiff } from './diff';
import { toAogGraph } from './model';

const model = toAogGraph({
  nodes: [
    { id: 0, kind: 'or', start_state: 0, end_state: 2, label: null, labels: [], support: 3, root: true },
    { id: 1, kind: 'and', start_state: 0, end_state: 2, label: 'FOLD [PART: sleeves]', labels: [], support: 2, root: false },
    { id: 2, kind: 'terminal', start_state: 0, end_state: 2, label: null, labels: [], support: 1, root: false },
  ],
  edges: [
    { from: 0, to: 1, probability: 0.6 },
    { from: 0, to: 2, probability: 0.4 },
  ],
});
const other = toAogGraph({
  nodes: [
    { id: 0, kind: 'or', start_state: 0, end_state: 2, label: null, labels: [], support: 2, root: true },
    { id: 3, kind: 'and', start_state: 0, end_state: 2, label: 'FOLD', labels: [], support: 2, root: false },
    { id: 7, kind: 'terminal', start_state: 0, end_state: 1, label: null, labels: [], support: 1, root: false },
  ],
  edges: [{ from: 0, to: 3, probability: 1 }],
});

const diff = toModelDiff({
  added: [2],
  removed: [7, 'x'],
  relabelled: [{ node: 1, other_node: 3, before: 'FOLD', after: 'FOLD [PART: sleeves]' }, { node: 'bad' }],
  probability_changed: [{ node: 0, other_node: 0, child: 1, other_child: 3, before: 1, after: 0.6 }],
  matched: [
    [0, 0],
    [1, 3],
    [5],
  ],
});

describe('reading a diff', () => {
  it('keeps the well-formed entries', () => {
    expect(diff.added).toEqual([2]);
    expect(diff.removed).toEqual([7]);
    expect(diff.relabelled).toHaveLength(1);
    expect(diff.probability_changed).toHaveLength(1);
    expect(diff.matched).toEqual([
      [0, 0],
      [1, 3],
    ]);
    expect(toModelDiff(null)).toEqual({ added: [], removed: [], relabelled: [], probability_changed: [], matched: [] });
  });
});

describe('diff marks', () => {
  it('marks this model: added, relabelled (before → after), changed branches', () => {
    const m = marksForModel(diff);
    expect(m.nodes.get(2)).toEqual({ mark: 'added' });
    expect(m.nodes.get(1)).toEqual({ mark: 'relabelled', note: 'FOLD → FOLD [PART: sleeves]' });
    expect(m.nodes.has(7)).toBe(false);
    expect(m.edges.get('0->1')).toBe('1.00 → 0.60');
  });

  it('marks the other model: removed, relabelled, changed branches by its own ids', () => {
    const m = marksForOther(diff);
    expect(m.nodes.get(7)).toEqual({ mark: 'removed' });
    expect(m.nodes.get(3)?.mark).toBe('relabelled');
    expect(m.nodes.has(2)).toBe(false);
    expect(m.edges.get('0->3')).toBe('1.00 → 0.60');
  });

  it('marks a branch that is in one graph only on that side', () => {
    const d = toModelDiff({
      probability_changed: [
        { node: 0, other_node: 0, child: 2, other_child: null, before: null, after: 0.4 },
        { node: 0, other_node: 0, child: null, other_child: 7, before: 0.2, after: null },
        { node: 0, other_node: 0, child: null, other_child: null },
      ],
    });
    expect(d.probability_changed).toHaveLength(2);
    expect([...marksForModel(d).edges]).toEqual([['0->2', '— → 0.40']]);
    expect([...marksForOther(d).edges]).toEqual([['0->7', '0.20 → —']]);
    expect(diffLines(d, model, other).map((l) => l.text)).toEqual([
      'Branch O0 s0→s2 → T2 s0→s2 (only after): — → 0.40',
      'Branch O0 s0→s2 → T7 s0→s1 (only before): 0.20 → —',
    ]);
  });

  it('writes a missing label as (no label)', () => {
    const d = toModelDiff({ relabelled: [{ node: 1, other_node: 3, before: null, after: 'X' }] });
    expect(marksForModel(d).nodes.get(1)?.note).toBe('(no label) → X');
  });
});

describe('the textual list', () => {
  it('says what changed, naming nodes by symbol, label and states', () => {
    expect(diffLines(diff, model, other).map((l) => [l.kind, l.text])).toEqual([
      ['added', 'Added T2 s0→s2'],
      ['removed', 'Removed T7 s0→s1'],
      ['relabelled', 'Relabelled A1 s0→s2: FOLD → FOLD [PART: sleeves]'],
      ['probability', 'Branch O0 s0→s2 → A1 “FOLD [PART: sleeves]” s0→s2: 1.00 → 0.60'],
    ]);
  });

  it('falls back to #id for nodes it cannot find', () => {
    expect(diffLines(toModelDiff({ added: [9] }), null, null)[0]?.text).toBe('Added #9');
  });
});
