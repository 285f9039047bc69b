// The text form of a verb frame, as the server and the paper print it:
// `FOLD [PART: left sleeve] [POSITION: middle]`.
import type { components } from '../../api/schema';

export type VerbFrame = components['schemas']['VerbFrame'];

export function formatFrame(f: VerbFrame | null | undefined): string {
  if (!f) return '';
  return [f.verb, ...f.args.map((a) => `[${a.role}: ${a.value}]`)].join(' ');
}

/** Parses the text form; an error says what is wrong and at which column. */
export function parseFrame(text: string): { ok: true; frame: VerbFrame } | { ok: false; message: string } {
  const s = text.trim();
  const verb = /^[A-Za-z][A-Za-z0-9_-]*/.exec(s);
  if (!verb) return { ok: false, message: 'a frame starts with its verb, e.g. FOLD [PART: left sleeve]' };
  const args: VerbFrame['args'] = [];
  let i = verb[0].length;
  while (i < s.length) {
    while (s[i] === ' ') i++;
    if (i >= s.length) break;
    if (s[i] !== '[') return { ok: false, message: `expected “[ROLE: value]” at column ${String(i + 1)}` };
    const close = s.indexOf(']', i);
    if (close < 0) return { ok: false, message: `the “[” at column ${String(i + 1)} is not closed` };
    const inner = s.slice(i + 1, close);
    const colon = inner.indexOf(':');
    const role = colon < 0 ? '' : inner.slice(0, colon).trim();
    const value = colon < 0 ? '' : inner.slice(colon + 1).trim();
    if (!/^[A-Za-z][A-Za-z0-9_-]*$/.test(role) || value === '') {
      return { ok: false, message: `“[${inner}]” at column ${String(i + 1)} should be [ROLE: value]` };
    }
    args.push({ role: role.toUpperCase(), value });
    i = close + 1;
  }
  return { ok: true, frame: { verb: verb[0].toUpperCase(), args } };
}
