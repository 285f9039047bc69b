import { describe, expect, it } from 'vitest';
import { inspectorCommand, isTextEntry } from './keys';

const el = (tagName: string, isContentEditable = false) => ({ tagName, isContentEditable }) as unknown as EventTarget;

describe('inspector keys', () => {
  it('maps f, / and Escape', () => {
    expect(inspectorCommand({ key: 'f', target: null })).toBe('fit');
    expect(inspectorCommand({ key: '/', target: el('DIV') })).toBe('search');
    expect(inspectorCommand({ key: 'Escape', target: el('BUTTON') })).toBe('clear');
    expect(inspectorCommand({ key: 'g', target: null })).toBeNull();
  });

  it('maps + (and =) and - to zoom steps', () => {
    expect(inspectorCommand({ key: '+', target: null })).toBe('zoom-in');
    expect(inspectorCommand({ key: '=', target: null })).toBe('zoom-in');
    expect(inspectorCommand({ key: '-', target: el('DIV') })).toBe('zoom-out');
    expect(inspectorCommand({ key: '-', target: el('INPUT') })).toBeNull();
  });

  it('ignores keys typed into fields and chords', () => {
    expect(isTextEntry(el('INPUT'))).toBe(true);
    expect(isTextEntry(el('DIV', true))).toBe(true);
    expect(isTextEntry(el('BUTTON'))).toBe(false);
    expect(inspectorCommand({ key: 'f', target: el('INPUT') })).toBeNull();
    expect(inspectorCommand({ key: 'Escape', target: el('TEXTAREA') })).toBeNull();
    expect(inspectorCommand({ key: 'f', target: null, ctrlKey: true })).toBeNull();
  });
});
