import { describe, expect, it } from 'vitest';
import { changes, describeEvent } from './eventText';

const utterance = { id: '01a2935a', demonstration_id: 'd', start_ms: 1000, end_ms: 2500, text: 'fold the sleeve', revision: 1, updated_at: 'x' };

describe('describeEvent', () => {
  it('names what was added by its text and span, not its id', () => {
    const text = describeEvent({ action: 'create', entity: 'utterance', before: null, after: utterance });
    expect(text).toBe('added utterance “fold the sleeve” (1.0 s–2.5 s)');
    expect(text).not.toContain('01a2935a');
  });

  it('says which fields a change touched, leaving out the bookkeeping', () => {
    const after = { ...utterance, text: 'fold the left sleeve', end_ms: 3000, revision: 2, updated_at: 'y' };
    expect(describeEvent({ action: 'update', entity: 'utterance', before: utterance, after })).toBe(
      'changed utterance “fold the sleeve” (1.0 s–2.5 s) — end_ms: 2500 → 3000; text: “fold the sleeve” → “fold the left sleeve”',
    );
  });

  it('names a removed label by its value and an alignment by its states', () => {
    expect(describeEvent({ action: 'delete', entity: 'label', before: { id: 'l', value: 'GRASP', tier: 'action' }, after: null })).toBe('removed label “GRASP”');
    expect(describeEvent({ action: 'create', entity: 'alignment', before: null, after: { id: 'a', start_index: 2, end_index: 4 } })).toBe(
      'added alignment (states 2–4)',
    );
  });

  it('shortens long values', () => {
    const [line] = changes({ notes: 'a' }, { notes: 'b'.repeat(200) });
    expect(line?.length).toBeLessThan(80);
    expect(line?.endsWith('…')).toBe(true);
  });
});
