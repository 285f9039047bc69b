// Words and times of the dialogue and the corrections list: where a label came
// from (its provenance), what an edit did, in the teacher's terms, and short
// clock times ("0:12") for spans.
import type { Label } from '../../../api/client';
import { type DialogueTurn as Turn, type TurnEdit as Edit } from '../api';

/** 12345 → "0:12"; 725000 → "12:05"; 3723000 → "1:02:03" */
export function shortClock(ms: number): string {
  const total = Math.max(0, Math.floor(ms / 1000));
  const h = Math.floor(total / 3600);
  const m = Math.floor((total % 3600) / 60);
  const s = String(total % 60).padStart(2, '0');
  return h > 0 ? `${String(h)}:${String(m).padStart(2, '0')}:${s}` : `${String(m)}:${s}`;
}

/** "0:12–0:18" */
export function spanText(span: readonly [number, number]): string {
  return `${shortClock(span[0])}–${shortClock(span[1])}`;
}

export interface Provenance {
  dialogueId: string;
  turn: number;
}

/** "dialogue:ID#3" → {dialogueId: "ID", turn: 3}; anything else → null. */
export function parseProvenance(source: string): Provenance | null {
  const m = /^dialogue:(.+)#(\d+)$/.exec(source.trim());
  if (!m?.[1] || !m[2]) return null;
  return { dialogueId: m[1], turn: Number(m[2]) };
}

/** How a label's source reads in the corrections list. */
export function provenanceText(source: string): string {
  const p = parseProvenance(source);
  return p ? `from dialogue, turn ${String(p.turn)}` : source || 'unknown source';
}

/**
 * What an edit did, e.g. "relabelled 0:12–0:18 → FOLD [PART: left sleeve]".
 * `toMs` turns the edit's state span into times; without it the states are named.
 */
export function describeEdit(edit: Edit, toMs?: (span: [number, number]) => [number, number]): string {
  if (edit.act === 'undo' || !edit.state_span) return edit.value ? `undid the last edit (${edit.value})` : 'undid the last edit';
  const span = edit.state_span;
  const where = toMs ? spanText(toMs(span)) : `states ${String(span[0])}–${String(span[1])}`;
  switch (edit.act) {
    case 'confirm':
      return `confirmed ${where}${edit.value ? ` as ${edit.value}` : ''}`;
    case 'relabel':
      return `relabelled ${where} → ${edit.value}`;
    case 'reject':
      return `rejected ${edit.value || 'the label'} for ${where}`;
    case 'split':
      return `marked ${where} as several steps`;
    case 'merge':
      return `marked ${where} as one step`;
    case 'name':
      return `named ${where} ${edit.value}`;
    default:
      return `${edit.act} ${where}${edit.value ? ` ${edit.value}` : ''}`;
  }
}

/** A correction label's meaning, by tier. */
export function correctionText(tier: string, value: string): string {
  switch (tier) {
    case 'action':
      return `is ${value}`;
    case 'not-action':
      return `is not ${value}`;
    case 'segment':
      return value === 'one-step' ? 'is one step' : value === 'several-steps' ? 'is several steps' : value;
    default:
      return value;
  }
}

/** The tiers the dialogue writes its corrections to. */
export const CORRECTION_TIERS = ['action', 'not-action', 'segment'] as const;

/**
 * The dialogue after a teacher's turn, with the edits that turn applied shown
 * under it: when the server's copy of the teacher's turn carries none, the
 * edits it answered with are put on the newest teacher turn.
 */
export function attachEdits<D extends { turns: Turn[] }>(dialogue: D, edits: readonly Edit[]): D {
  if (edits.length === 0) return dialogue;
  let last = -1;
  dialogue.turns.forEach((t, i) => {
    if (t.speaker === 'teacher') last = i;
  });
  const turn = dialogue.turns[last];
  if (!turn || turn.edits.length > 0) return dialogue;
  return { ...dialogue, turns: dialogue.turns.map((t, i) => (i === last ? { ...t, edits: [...edits] } : t)) };
}

/** The correction labels, by tier then start. */
export function corrections(labels: readonly Label[]): Label[] {
  const tiers: readonly string[] = CORRECTION_TIERS;
  return labels
    .filter((l) => tiers.includes(l.tier))
    .sort((a, b) => tiers.indexOf(a.tier) - tiers.indexOf(b.tier) || a.start - b.start || a.end - b.end);
}
