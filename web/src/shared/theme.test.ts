// @vitest-environment jsdom
import { afterEach, describe, expect, it, vi } from 'vitest';
import { currentColourScheme, onColourSchemeChange, themeColour, withAlpha } from './theme';

afterEach(() => {
  document.documentElement.removeAttribute('style');
  vi.unstubAllGlobals();
});

describe('theme colours', () => {
  it('reads a variable from the root, and falls back where there is none', () => {
    expect(themeColour('--fg', '#1d2330')).toBe('#1d2330');
    document.documentElement.style.setProperty('--fg', ' #e6e9ef');
    expect(themeColour('--fg', '#1d2330')).toBe('#e6e9ef');
  });

  it('puts a hex colour at an opacity, leaving other forms alone', () => {
    expect(withAlpha('#2857c5', 0.5)).toBe('rgba(40, 87, 197, 0.5)');
    expect(withAlpha('#fff', 1)).toBe('rgba(255, 255, 255, 1)');
    expect(withAlpha('rgb(1, 2, 3)', 0.5)).toBe('rgb(1, 2, 3)');
  });

  it('follows the dark preference and hears it change', () => {
    const listeners = new Set<() => void>();
    const query = {
      matches: true,
      addEventListener: (_: string, l: () => void) => listeners.add(l),
      removeEventListener: (_: string, l: () => void) => listeners.delete(l),
    };
    vi.stubGlobal('matchMedia', (q: string) => (q === '(prefers-color-scheme: dark)' ? query : null));
    expect(currentColourScheme()).toBe('dark');
    const heard = vi.fn();
    const stop = onColourSchemeChange(heard);
    for (const l of listeners) l();
    expect(heard).toHaveBeenCalledOnce();
    stop();
    expect(listeners.size).toBe(0);
  });
});
