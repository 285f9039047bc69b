import type { Body, NewUtterance, Utterance } from '../../api/client';
import { formatFrame, parseFrame, type VerbFrame } from '../frames/verbFrame';

/** What the inline utterance form edits: strings, as the inputs hold them. */
export interface UtteranceDraft {
  start_ms: string;
  end_ms: string;
  text: string;
  speaker: string;
  /** The verb frame in its text form; empty for none (the server then parses the text). */
  frame: string;
}

export function draftOf(u: Pick<Utterance, 'start_ms' | 'end_ms' | 'text' | 'speaker' | 'verb_frame'>): UtteranceDraft {
  return { start_ms: String(u.start_ms), end_ms: String(u.end_ms), text: u.text, speaker: u.speaker, frame: formatFrame(u.verb_frame) };
}

export function newDraftAt(ms: number): UtteranceDraft {
  const start = Math.max(0, Math.round(ms));
  return { start_ms: String(start), end_ms: String(start + 1000), text: '', speaker: '', frame: '' };
}

export type DraftResult =
  | { ok: true; value: { start_ms: number; end_ms: number; text: string; speaker: string; frame: VerbFrame | null } }
  | { ok: false; field: keyof UtteranceDraft; message: string };

export function validateDraft(d: UtteranceDraft): DraftResult {
  const ms = (field: 'start_ms' | 'end_ms', label: string): number | DraftResult => {
    const v = d[field].trim();
    if (!/^\d+$/.test(v)) return { ok: false, field, message: `${label} must be a whole number of milliseconds` };
    return Number(v);
  };
  const start = ms('start_ms', 'Start');
  if (typeof start !== 'number') return start;
  const end = ms('end_ms', 'End');
  if (typeof end !== 'number') return end;
  if (end < start) return { ok: false, field: 'end_ms', message: 'End must not be before start' };
  const text = d.text.trim();
  if (text === '') return { ok: false, field: 'text', message: 'Text must not be empty' };
  let frame: VerbFrame | null = null;
  if (d.frame.trim() !== '') {
    const parsed = parseFrame(d.frame);
    if (!parsed.ok) return { ok: false, field: 'frame', message: `Verb frame: ${parsed.message}` };
    frame = parsed.frame;
  }
  return { ok: true, value: { start_ms: start, end_ms: end, text, speaker: d.speaker.trim(), frame } };
}

export function newUtteranceOf(v: {
  start_ms: number;
  end_ms: number;
  text: string;
  speaker: string;
  frame?: VerbFrame | null;
}): Body<NewUtterance> {
  const body: Body<NewUtterance> = { start_ms: v.start_ms, end_ms: v.end_ms, text: v.text, source: 'typed' };
  if (v.speaker) body.speaker = v.speaker;
  // No frame: the server reads one from the text with the project's grammar.
  if (v.frame) body.verb_frame = v.frame;
  return body;
}

export function byStart(a: Utterance, b: Utterance): number {
  return a.start_ms - b.start_ms || a.end_ms - b.end_ms || a.id.localeCompare(b.id);
}
