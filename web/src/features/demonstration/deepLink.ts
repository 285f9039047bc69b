// The deep link into a demonstration: `?start_ms=A&end_ms=B` opens the editor
// with the playhead at A and the span A..B selected (the models inspector links
// every occurrence of a node this way).

/** The span a page's query asks for, ordered; a lone start is a point; nothing valid → null. */
export function parseDeepLink(search: string): [number, number] | null {
  const q = new URLSearchParams(search);
  const read = (name: string) => {
    const raw = q.get(name);
    if (raw === null || raw.trim() === '') return null;
    const n = Number(raw);
    return Number.isFinite(n) && n >= 0 ? Math.round(n) : null;
  };
  const a = read('start_ms');
  if (a === null) return null;
  const b = read('end_ms') ?? a;
  return a <= b ? [a, b] : [b, a];
}

/** The link to a span of a demonstration. */
export function deepLink(demonstrationId: string, startMs: number, endMs: number): string {
  return `/demonstrations/${encodeURIComponent(demonstrationId)}?start_ms=${String(Math.round(startMs))}&end_ms=${String(Math.round(endMs))}`;
}
