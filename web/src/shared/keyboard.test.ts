import { describe, expect, it } from 'vitest';
import { isTypingTarget } from './keyboard';

const el = (tagName: string, isContentEditable = false) => ({ tagName, isContentEditable }) as unknown as EventTarget;

describe('typing targets', () => {
  it('leaves keys to inputs, buttons, editable text and the media controls', () => {
    for (const tag of ['INPUT', 'TEXTAREA', 'SELECT', 'BUTTON', 'VIDEO']) {
      expect(isTypingTarget(el(tag))).toBe(true);
    }
    expect(isTypingTarget(el('DIV', true))).toBe(true);
    expect(isTypingTarget(el('DIV'))).toBe(false);
    expect(isTypingTarget(null)).toBe(false);
  });
});
