import { describe, expect, it } from 'vitest';
import { isTypingTarget, playerKeyAction } from './keyboard';

const el = (tagName: string, isContentEditable = false) => ({ tagName, isContentEditable }) as unknown as EventTarget;
const key = (k: string, target: EventTarget | null = el('DIV'), mods: Partial<Record<'altKey' | 'ctrlKey' | 'metaKey', boolean>> = {}) => ({
  key: k,
  target,
  altKey: false,
  ctrlKey: false,
  metaKey: false,
  ...mods,
});

describe('player keys', () => {
  it('maps Space and the arrows outside controls', () => {
    expect(playerKeyAction(key(' '))).toEqual({ kind: 'toggle' });
    expect(playerKeyAction(key('ArrowLeft'))).toEqual({ kind: 'step', deltaMs: -1000 });
    expect(playerKeyAction(key('ArrowRight', null))).toEqual({ kind: 'step', deltaMs: 1000 });
    expect(playerKeyAction(key('a'))).toBeNull();
  });

  it('leaves keys to inputs, buttons, editable text and modified presses', () => {
    for (const tag of ['INPUT', 'TEXTAREA', 'SELECT', 'BUTTON', 'VIDEO']) {
      expect(isTypingTarget(el(tag))).toBe(true);
      expect(playerKeyAction(key(' ', el(tag)))).toBeNull();
    }
    expect(playerKeyAction(key(' ', el('DIV', true)))).toBeNull();
    expect(playerKeyAction(key('ArrowLeft', el('DIV'), { altKey: true }))).toBeNull();
    expect(isTypingTarget(null)).toBe(false);
  });
});
