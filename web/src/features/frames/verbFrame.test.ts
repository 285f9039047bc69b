import { describe, expect, it } from 'vitest';
import { formatFrame, parseFrame } from './verbFrame';

describe('verb frames as text', () => {
  it('round-trips the text form', () => {
    const text = 'FOLD [PART: left sleeve] [POSITION: middle]';
    const r = parseFrame(text);
    expect(r.ok).toBe(true);
    if (r.ok) expect(formatFrame(r.frame)).toBe(text);
    expect(formatFrame(null)).toBe('');
  });
  it('upper-cases verb and roles, keeps values', () => {
    const r = parseFrame('  fold [part: Left Sleeve]');
    expect(r).toEqual({ ok: true, frame: { verb: 'FOLD', args: [{ role: 'PART', value: 'Left Sleeve' }] } });
  });
  it('says what is wrong', () => {
    expect(parseFrame('').ok).toBe(false);
    const unclosed = parseFrame('FOLD [PART: x');
    expect(!unclosed.ok && unclosed.message).toMatch(/column 6/);
    const noValue = parseFrame('FOLD [PART:]');
    expect(!noValue.ok && noValue.message).toMatch(/ROLE: value/);
    const junk = parseFrame('FOLD part');
    expect(!junk.ok && junk.message).toMatch(/column 6/);
  });
});
