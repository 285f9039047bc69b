// The theme's colours for code that draws without CSS (canvas, Cytoscape,
// wavesurfer, three.js): a variable of palette.css as the current light or
// dark scheme gives it, and the browser's colour preference as it changes.
import { useSyncExternalStore } from 'react';

const DARK = '(prefers-color-scheme: dark)';

export type ColourScheme = 'light' | 'dark';

/** The root's CSS variable `name` (e.g. '--fg'), or `fallback` where it has none (no style sheet, as in jsdom). */
export function themeColour(name: string, fallback: string): string {
  if (typeof document === 'undefined') return fallback;
  const value = getComputedStyle(document.documentElement).getPropertyValue(name).trim();
  return value || fallback;
}

function darkQuery(): MediaQueryList | null {
  return typeof window === 'undefined' || typeof window.matchMedia !== 'function' ? null : window.matchMedia(DARK);
}

/** Calls `listener` whenever the browser's colour preference changes; returns the unsubscribe. */
export function onColourSchemeChange(listener: () => void): () => void {
  const query = darkQuery();
  query?.addEventListener('change', listener);
  return () => query?.removeEventListener('change', listener);
}

export function currentColourScheme(): ColourScheme {
  return darkQuery()?.matches ? 'dark' : 'light';
}

/** The current scheme, re-rendering the component when it changes (drawing effects list it among their dependencies). */
export function useColourScheme(): ColourScheme {
  return useSyncExternalStore(onColourSchemeChange, currentColourScheme, () => 'light');
}

/** `colour` (#rgb or #rrggbb) at opacity `alpha` as rgba(); another form comes back unchanged. */
export function withAlpha(colour: string, alpha: number): string {
  const hex = /^#([0-9a-f]{3}|[0-9a-f]{6})$/i.exec(colour)?.[1];
  if (!hex) return colour;
  const full = hex.length === 3 ? hex.replace(/./g, '$&$&') : hex;
  const [r, g, b] = [0, 2, 4].map((i) => parseInt(full.slice(i, i + 2), 16));
  return `rgba(${String(r)}, ${String(g)}, ${String(b)}, ${String(alpha)})`;
}
