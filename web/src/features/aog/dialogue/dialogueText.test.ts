import { describe, expect, it } from 'vitest';
import type { Label } from '../../../api/client';
import { attachEdits, correctionText, corrections, describeEdit, parseProvenance, provenanceText, shortClock, spanText } from './dialogueText';
import { type DialogueTurn as Turn, type TurnEdit as Edit } from '../api';

const edit = (act: Edit['act'], value: string, tier = 'action'): Edit => ({ act, label_id: 'l1', tier, value, state_span: [2, 3], event_seq: 7 });
const toMs = (s: [number, number]): [number, number] => [s[0] * 6000, s[1] * 6000];

describe('times', () => {
  it('writes short clock times and spans', () => {
    expect(shortClock(12345)).toBe('0:12');
    expect(shortClock(725000)).toBe('12:05');
    expect(shortClock(3723000)).toBe('1:02:03');
    expect(shortClock(-5)).toBe('0:00');
    expect(spanText([12000, 18000])).toBe('0:12–0:18');
  });
});

describe('provenance', () => {
  it('reads "dialogue:ID#3"', () => {
    expect(parseProvenance('dialogue:01HZX#3')).toEqual({ dialogueId: '01HZX', turn: 3 });
    expect(parseProvenance('dialogue:a#b')).toBeNull();
    expect(parseProvenance('teacher')).toBeNull();
    expect(provenanceText('dialogue:01HZX#3')).toBe('from dialogue, turn 3');
    expect(provenanceText('imported')).toBe('imported');
    expect(provenanceText('')).toBe('unknown source');
  });
});

describe('edits', () => {
  it('says what each act did, with times', () => {
    expect(describeEdit(edit('relabel', 'FOLD [PART: left sleeve]'), toMs)).toBe('relabelled 0:12–0:18 → FOLD [PART: left sleeve]');
    expect(describeEdit(edit('confirm', 'GRASP'), toMs)).toBe('confirmed 0:12–0:18 as GRASP');
    expect(describeEdit(edit('reject', 'GRASP', 'not-action'), toMs)).toBe('rejected GRASP for 0:12–0:18');
    expect(describeEdit(edit('split', 'several-steps', 'segment'), toMs)).toBe('marked 0:12–0:18 as several steps');
    expect(describeEdit(edit('merge', 'one-step', 'segment'), toMs)).toBe('marked 0:12–0:18 as one step');
    expect(describeEdit(edit('name', 'FOLD [OBJ: sleeves]'), toMs)).toBe('named 0:12–0:18 FOLD [OBJ: sleeves]');
    expect(describeEdit(edit('undo', ''), toMs)).toBe('undid the last edit');
    // The server sends an undo without a span.
    expect(describeEdit({ act: 'undo', label_id: 'l1', tier: 'label', value: '', state_span: null, event_seq: 9 }, toMs)).toBe('undid the last edit');
  });

  it('names the states when there are no times', () => {
    expect(describeEdit(edit('relabel', 'X'))).toBe('relabelled states 2–3 → X');
  });

  it('puts the answered edits on the newest teacher turn when it carries none', () => {
    const turn = (seq: number, speaker: Turn['speaker'], edits: Edit[] = []): Turn => ({ seq, speaker, text: 't', edits, created_at: '' });
    const d = { turns: [turn(1, 'studio'), turn(2, 'teacher'), turn(3, 'studio')] };
    const withEdits = attachEdits(d, [edit('relabel', 'X')]);
    expect(withEdits.turns[1]?.edits).toHaveLength(1);
    expect(d.turns[1]?.edits).toHaveLength(0);
    const already = { turns: [turn(1, 'teacher', [edit('confirm', 'Y')])] };
    expect(attachEdits(already, [edit('relabel', 'X')])).toBe(already);
    expect(attachEdits(d, [])).toBe(d);
  });
});

describe('corrections', () => {
  const label = (id: string, tier: string, start: number, value = 'v'): Label => ({
    id,
    demonstration_id: 'd1',
    tier,
    unit: 'state',
    start,
    end: start + 1,
    value,
    source: 'dialogue:x#1',
    revision: 1,
    created_at: '',
    updated_at: '',
  });

  it('keeps the dialogue tiers, by tier then start', () => {
    const got = corrections([label('a', 'segment', 0), label('b', 'gesture', 0), label('c', 'action', 5), label('d', 'action', 1), label('e', 'not-action', 0)]);
    expect(got.map((l) => l.id)).toEqual(['d', 'c', 'e', 'a']);
  });

  it('says what a correction means', () => {
    expect(correctionText('action', 'FOLD')).toBe('is FOLD');
    expect(correctionText('not-action', 'FOLD')).toBe('is not FOLD');
    expect(correctionText('segment', 'one-step')).toBe('is one step');
    expect(correctionText('segment', 'several-steps')).toBe('is several steps');
  });
});
