import { describe, expect, it } from 'vitest';
import { glove, label } from './fixtures';
import {
  axisEnd,
  boneColours,
  cellColours,
  groupRuns,
  msOf,
  nearestFrame,
  palmForce,
  tickStep,
  tierLabels,
  tierOptions,
  valueColour,
  xOf,
} from './glove';

describe('the glove view helpers', () => {
  it('finds the nearest frame', () => {
    const t = [0, 100, 200];
    expect([-5, 0, 49, 51, 140, 160, 999].map((ms) => nearestFrame(t, ms))).toEqual([0, 0, 0, 1, 1, 2, 2]);
    expect(nearestFrame([], 10)).toBe(0);
    expect(nearestFrame([5], 10)).toBe(0);
  });

  it('maps time to px and back on an axis that ends one frame after the last', () => {
    expect(axisEnd(glove.t_ms)).toBe(1000);
    const axis = { endMs: 1000, widthPx: 200 };
    expect(xOf(axis, 250)).toBe(50);
    expect(msOf(axis, 50)).toBe(250);
    expect(msOf(axis, -10)).toBe(0);
    expect(msOf(axis, 999)).toBe(1000);
    expect(tickStep(axis)).toBe(500);
  });

  it('groups channels by the name up to the first separator', () => {
    expect(groupRuns(glove.pose.names)).toEqual([
      { group: 'wrist', start: 0, count: 3 },
      { group: 'thumb', start: 3, count: 3 },
    ]);
    expect(groupRuns(glove.force.names).map((r) => r.group)).toEqual(['thumb', 'palm']);
  });

  it('colours force from white to dark red and pose around each channel mean', () => {
    const force = cellColours('force', glove.force);
    expect(force[1]?.[0]).toBe('rgb(255, 255, 255)');
    expect(force[3]?.[0]).toBe('rgb(60, 0, 20)');
    const flat = { names: ['a'], values: [[0.3, 0.3, 0.3]] };
    expect(cellColours('pose', flat)[0]).toEqual(['rgb(247, 247, 247)', 'rgb(247, 247, 247)', 'rgb(247, 247, 247)']);
    // One outlier among nine zeros: z = -3 saturates at the blue end; the zeros sit a third of a σ above the mean.
    const spread = cellColours('pose', { names: ['a'], values: [[-100, 0, 0, 0, 0, 0, 0, 0, 0, 0]] })[0] ?? [];
    expect(spread[0]).toBe('rgb(33, 102, 172)');
    expect(spread[1]).not.toBe('rgb(247, 247, 247)');
    expect(cellColours('pose', { names: ['a'], values: [[100, 0, 0, 0, 0, 0, 0, 0, 0, 0]] })[0]?.[0]).toBe('rgb(178, 24, 43)');
  });

  it('colours each bone by its sensor at the frame, grey without one', () => {
    expect(boneColours(glove.hand, glove.force, 9)).toEqual(['rgb(150, 158, 168)', 'rgb(165, 0, 38)']);
    expect(boneColours(glove.hand, glove.force, 0)[1]).toBe('rgb(150, 158, 168)');
    expect(palmForce(glove.hand, glove.force, 0)).toBe(0.75);
  });

  it('offers e0..e{k-1} (k at least 5) and the tier’s other values', () => {
    expect(tierOptions([label('a', 'events', 0, 1, 'e0'), label('b', 'events', 1, 2, 'e7')])).toEqual(['e0', 'e1', 'e2', 'e3', 'e4', 'e5', 'e6', 'e7']);
    expect(tierOptions([label('a', 'p', 0, 1, 'grasp'), label('b', 'p', 1, 2, 'approach')])).toEqual(['e0', 'e1', 'e2', 'e3', 'e4', 'approach', 'grasp']);
  });

  it('gives e{k} the same colour everywhere and other values their own', () => {
    expect(valueColour('e1', [])).toBe(valueColour('e1', ['grasp']));
    expect(valueColour('e0', [])).not.toBe(valueColour('e1', []));
    expect(valueColour('approach', ['approach', 'grasp'])).not.toBe(valueColour('grasp', ['approach', 'grasp']));
  });

  it('keeps a tier’s millisecond labels, by start', () => {
    const list = [label('b', 'events', 500, 600, 'e1'), { ...label('s', 'events', 0, 1, 'e0'), unit: 'state' as const }, label('a', 'events', 0, 500, 'e0')];
    expect(tierLabels(list, 'events').map((l) => l.id)).toEqual(['a', 'b']);
  });
});
