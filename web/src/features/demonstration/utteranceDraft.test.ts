import { describe, expect, it } from 'vitest';
import { newDraftAt, newUtteranceOf, validateDraft } from './utteranceDraft';

const draft = (d: Partial<{ start_ms: string; end_ms: string; text: string; speaker: string; frame: string }>) => ({
  start_ms: '0',
  end_ms: '20',
  text: 'x',
  speaker: '',
  frame: '',
  ...d,
});

describe('utterance drafts', () => {
  it('starts a new utterance at the current time, one second long', () => {
    expect(newDraftAt(1234.6)).toEqual({ start_ms: '1235', end_ms: '2235', text: '', speaker: '', frame: '' });
    expect(newDraftAt(-5).start_ms).toBe('0');
  });

  it('validates numbers, order, text and the frame', () => {
    expect(validateDraft(draft({ start_ms: '10', text: ' hi ', speaker: ' A ' }))).toEqual({
      ok: true,
      value: { start_ms: 10, end_ms: 20, text: 'hi', speaker: 'A', frame: null },
    });
    expect(validateDraft(draft({ start_ms: '1.5' }))).toMatchObject({ ok: false, field: 'start_ms' });
    expect(validateDraft(draft({ start_ms: '30' }))).toMatchObject({ ok: false, field: 'end_ms' });
    expect(validateDraft(draft({ text: '  ' }))).toMatchObject({ ok: false, field: 'text' });
    expect(validateDraft(draft({ frame: 'FOLD [PART' }))).toMatchObject({ ok: false, field: 'frame' });
    expect(validateDraft(draft({ frame: 'fold [part: sleeve]' }))).toMatchObject({
      ok: true,
      value: { frame: { verb: 'FOLD', args: [{ role: 'PART', value: 'sleeve' }] } },
    });
  });

  it('omits an empty speaker and frame from a new utterance', () => {
    expect(newUtteranceOf({ start_ms: 0, end_ms: 1, text: 't', speaker: '' })).toEqual({ start_ms: 0, end_ms: 1, text: 't', source: 'typed' });
    expect(newUtteranceOf({ start_ms: 0, end_ms: 1, text: 't', speaker: '', frame: { verb: 'FOLD', args: [] } }).verb_frame).toEqual({
      verb: 'FOLD',
      args: [],
    });
  });
});
