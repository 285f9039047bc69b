import { describe, expect, it } from 'vitest';
import { editorAction, SHORTCUTS } from './shortcuts';

const key = (k: string, mods: Partial<{ shiftKey: boolean; ctrlKey: boolean; metaKey: boolean; altKey: boolean }> = {}) =>
  editorAction({ key: k, shiftKey: false, ctrlKey: false, metaKey: false, altKey: false, ...mods });

describe('editor shortcuts', () => {
  it('maps the keys the help lists', () => {
    expect(key(' ')).toBe('play');
    expect(key('.')).toBe('frame-forward');
    expect(key(',')).toBe('frame-back');
    expect(key('s')).toBe('segment');
    expect(key('z', { ctrlKey: true })).toBe('undo');
    expect(key('Z', { ctrlKey: true, shiftKey: true })).toBe('redo');
    expect(key('y', { metaKey: true })).toBe('redo');
    expect(key('Tab', { shiftKey: true })).toBe('previous-segment');
    expect(key('?')).toBe('help');
  });
  it('leaves other keys and modified letters alone', () => {
    expect(key('q')).toBeNull();
    expect(key('s', { altKey: true })).toBeNull();
    expect(key('s', { ctrlKey: true })).toBeNull();
  });
  it('documents every action exactly once', () => {
    const actions = SHORTCUTS.map((s) => s.action);
    expect(new Set(actions).size).toBe(actions.length);
  });
});
