import { describe, expect, it } from 'vitest';
import { recognition } from './fixtures';
import { heatmapCells, logSumExp, prefixPosterior, softmax, terminalColour, TERMINAL_PALETTE } from './tiers';

describe('heatmapCells', () => {
  const xOf = (ms: number) => ms / 10;
  const cells = heatmapCells(recognition, xOf);

  it('has one cell per step and terminal, from the step start for a step long', () => {
    expect(cells).toHaveLength(12 * 7);
    expect(cells[0]).toEqual({ x: 0, width: 25, row: 0, value: 0.1174, onPath: false });
    const step8contact = cells[7 * 7 + 4];
    expect(step8contact).toEqual({ x: 175, width: 25, row: 4, value: 1, onPath: true });
  });

  it('marks exactly the path: one cell per step, none where SKIP absorbed the step', () => {
    const onPath = cells.filter((c) => c.onPath);
    expect(onPath).toHaveLength(11);
    expect(onPath.map((c) => recognition.terminals[c.row])).toEqual(recognition.path?.filter((t) => t !== 'SKIP'));
    expect(onPath.some((c) => c.x === 150)).toBe(false);
  });

  it('reads a missing value as 0 and no path as nothing outlined', () => {
    const r = { ...recognition, path: null, detectors: [[0.5]] };
    const c = heatmapCells(r, xOf);
    expect(c[1]?.value).toBe(0);
    expect(c.every((x) => !x.onPath)).toBe(true);
  });
});

describe('prefixPosterior', () => {
  const actions = ['NEXTBOX', 'DROP', 'PLACE'];
  const post = prefixPosterior(recognition.prefix, actions);

  it('sums to 1 over the actions wherever some action has a prefix', () => {
    expect(post).toHaveLength(3);
    for (let s = 0; s < 11; s++) {
      const sum = post.reduce((acc, row) => acc + (row[s] ?? 0), 0);
      expect(sum).toBeCloseTo(1, 12);
    }
  });

  it('gives a null prefix probability 0 and the right shares', () => {
    expect(post[0]?.[0]).toBeCloseTo(Math.exp(-0.5) / (2 * Math.exp(-0.5) + Math.exp(-1)), 12);
    expect(post[2]?.[5]).toBe(0);
    expect(post[1]?.[10]).toBe(1);
  });

  it('leaves a gap where no action has a prefix, and copes with huge negative logs', () => {
    expect(post.map((row) => row[11])).toEqual([null, null, null]);
    const far = prefixPosterior({ A: [-10000], B: [-10001] }, ['A', 'B']);
    expect(far[0]?.[0]).toBeCloseTo(1 / (1 + Math.exp(-1)), 9);
    expect(prefixPosterior({}, ['A'])).toEqual([[]]);
  });
});

describe('helpers', () => {
  it('log-sum-exp and softmax stay finite', () => {
    expect(logSumExp([-1000, -1000])).toBeCloseTo(-1000 + Math.log(2), 9);
    expect(logSumExp([])).toBe(-Infinity);
    expect(softmax([null, null])).toEqual([null, null]);
    expect(softmax([0, null])).toEqual([1, 0]);
  });

  it('colours a terminal by its place in the list', () => {
    expect(terminalColour(['a', 'b'], 'b')).toBe(TERMINAL_PALETTE[1]);
    expect(terminalColour(['a'], 'zzz')).toBe('#a0aec0');
  });
});
