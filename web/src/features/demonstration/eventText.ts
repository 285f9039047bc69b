// What one history event did, in words: which thing (by its text, value or
// name, not its id) and, for a change, which fields went from what to what.
import type { Event } from '../../api/client';

type Fields = Record<string, unknown>;

const BOOKKEEPING = new Set(['id', 'revision', 'created_at', 'updated_at', 'demonstration_id', 'project_id']);
const MAX_CHARS = 60;

const ACTIONS: Record<string, string> = { create: 'added', update: 'changed', delete: 'removed' };

function fields(v: unknown): Fields | null {
  return typeof v === 'object' && v !== null && !Array.isArray(v) ? (v as Fields) : null;
}

function short(v: unknown): string {
  const text = typeof v === 'string' ? `“${v}”` : v === null || v === undefined ? '—' : JSON.stringify(v);
  return text.length > MAX_CHARS ? `${text.slice(0, MAX_CHARS - 1)}…` : text;
}

function seconds(ms: unknown): string | null {
  return typeof ms === 'number' && Number.isFinite(ms) ? `${(ms / 1000).toFixed(1)} s` : null;
}

/** The thing by what a teacher knows it by: an utterance's text, a label's value, a span. */
function naming(entity: string, row: Fields | null): string {
  if (!row) return entity;
  const what = row.text ?? row.value ?? row.name;
  const from = seconds(row.start_ms);
  const to = seconds(row.end_ms);
  const span = from && to ? ` (${from}–${to})` : typeof row.start_index === 'number' ? ` (states ${String(row.start_index)}–${String(row.end_index)})` : '';
  return `${entity}${typeof what === 'string' && what !== '' ? ` ${short(what)}` : ''}${span}`;
}

/** The fields a change touched, as `name: before → after`. */
export function changes(before: unknown, after: unknown): string[] {
  const a = fields(before);
  const b = fields(after);
  if (!a || !b) return [];
  const keys = [...new Set([...Object.keys(a), ...Object.keys(b)])].filter((k) => !BOOKKEEPING.has(k));
  return keys.filter((k) => JSON.stringify(a[k]) !== JSON.stringify(b[k])).map((k) => `${k}: ${short(a[k])} → ${short(b[k])}`);
}

/** "added utterance “fold the sleeve” (1.0 s–2.5 s)", "changed label “FOLD” — value: “FOLD” → “GRASP”". */
export function describeEvent(e: Pick<Event, 'action' | 'entity' | 'before' | 'after'>): string {
  const verb = ACTIONS[e.action] ?? e.action;
  const row = fields(e.action === 'delete' ? e.before : e.after) ?? fields(e.before);
  const head = `${verb} ${naming(e.entity, e.action === 'update' ? fields(e.before) : row)}`;
  const diff = e.action === 'update' ? changes(e.before, e.after) : [];
  return diff.length > 0 ? `${head} — ${diff.join('; ')}` : head;
}
