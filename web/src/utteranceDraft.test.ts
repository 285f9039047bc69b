import { describe, expect, it } from 'vitest';
import { newDraftAt, newUtteranceOf, validateDraft } from './utteranceDraft';

describe('utterance drafts', () => {
  it('starts a new utterance at the current time, one second long', () => {
    expect(newDraftAt(1234.6)).toEqual({ start_ms: '1235', end_ms: '2235', text: '', speaker: '' });
    expect(newDraftAt(-5).start_ms).toBe('0');
  });

  it('validates numbers, order and text', () => {
    expect(validateDraft({ start_ms: '10', end_ms: '20', text: ' hi ', speaker: ' A ' })).toEqual({
      ok: true,
      value: { start_ms: 10, end_ms: 20, text: 'hi', speaker: 'A' },
    });
    expect(validateDraft({ start_ms: '1.5', end_ms: '20', text: 'x', speaker: '' })).toMatchObject({ ok: false, field: 'start_ms' });
    expect(validateDraft({ start_ms: '30', end_ms: '20', text: 'x', speaker: '' })).toMatchObject({ ok: false, field: 'end_ms' });
    expect(validateDraft({ start_ms: '0', end_ms: '20', text: '  ', speaker: '' })).toMatchObject({ ok: false, field: 'text' });
  });

  it('omits an empty speaker from a new utterance', () => {
    expect(newUtteranceOf({ start_ms: 0, end_ms: 1, text: 't', speaker: '' })).toEqual({ start_ms: 0, end_ms: 1, text: 't', source: 'typed' });
  });
});
