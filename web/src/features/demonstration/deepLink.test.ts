import { describe, expect, it } from 'vitest';
import { deepLink, parseDeepLink } from './deepLink';

describe('deep link', () => {
  it('reads the span, ordered', () => {
    expect(parseDeepLink('?start_ms=12000&end_ms=18000')).toEqual([12000, 18000]);
    expect(parseDeepLink('?start_ms=18000&end_ms=12000')).toEqual([12000, 18000]);
    expect(parseDeepLink('?start_ms=500')).toEqual([500, 500]);
    expect(parseDeepLink('?start_ms=12.6&end_ms=x')).toEqual([13, 13]);
  });

  it('ignores missing or bad values', () => {
    expect(parseDeepLink('')).toBeNull();
    expect(parseDeepLink('?end_ms=5')).toBeNull();
    expect(parseDeepLink('?start_ms=-3')).toBeNull();
    expect(parseDeepLink('?start_ms=')).toBeNull();
  });

  it('writes the link', () => {
    expect(deepLink('d/1', 12000.4, 18000)).toBe('/demonstrations/d%2F1?start_ms=12000&end_ms=18000');
  });
});
