import { describe, expect, it } from 'vitest';
import { compensate, frameAt, frameStartMs, msToX, seekMsOfFrame, snap, statesCovering, timeAndFrame, xToMs } from './time';

describe('frames and milliseconds', () => {
  it('counts frames without drift over a long recording', () => {
    for (const fps of [25, 30, 29.97, 60]) {
      for (let f = 0; f < 200_000; f += 997) {
        expect(frameAt(frameStartMs(f, fps), fps)).toBe(f);
        expect(frameAt(seekMsOfFrame(f, fps), fps)).toBe(f);
      }
    }
  });
  it('shows time and frame together', () => {
    expect(timeAndFrame(83_456, 25)).toBe('1:23.456 · f 2086');
    expect(timeAndFrame(40, 25)).toBe('0:00.040 · f 1');
    expect(timeAndFrame(999, null)).toBe('0:00.999');
  });
});

describe('pixels and snapping', () => {
  const s = { pxPerSec: 100 };
  it('maps both ways', () => {
    expect(msToX(1500, s)).toBe(150);
    expect(xToMs(150, s)).toBe(1500);
    expect(xToMs(-5, s)).toBe(0);
  });
  it('snaps within the tolerance only, to the nearest target', () => {
    expect(snap(1040, [1000, 2000], 8, s)).toBe(1000);
    expect(snap(1100, [1000, 2000], 8, s)).toBe(1100);
    expect(snap(1045, [1000, 1050], 8, s)).toBe(1050);
  });
  it('moves key-press segments back by the reaction lag', () => {
    expect(compensate(1200, 200)).toBe(1000);
    expect(compensate(100, 200)).toBe(0);
  });
});

describe('the states an utterance covers', () => {
  const times = [0, 1000, 2000, 3000, 4000];
  it('takes the states inside the span', () => {
    expect(statesCovering(times, 900, 3100)).toEqual([1, 3]);
  });
  it('widens one inside state to the change that ends there', () => {
    expect(statesCovering(times, 1900, 2100)).toEqual([1, 2]);
  });
  it('falls back to the nearest change', () => {
    expect(statesCovering(times, 2300, 2600)).toEqual([1, 2]);
    expect(statesCovering([], 0, 10)).toBeNull();
  });
});
