// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen, waitFor } from '@testing-library/react';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { fullTree } from '../parse/fixtures';
import { DialoguePanel } from './DialoguePanel';
import { type DialogueTurn as Turn, type DialogueView } from '../api';

const turn = (seq: number, speaker: Turn['speaker'], text: string): Turn => ({ seq, speaker, text, edits: [], created_at: '2026-01-01T00:00:00Z' });

const dialogue: DialogueView = {
  id: 'g1',
  demonstration_id: 'd1',
  model_id: 'm1',
  status: 'open',
  granularity: 'intermediate',
  created_at: '2026-01-01T00:00:00Z',
  updated_at: '2026-01-01T00:00:00Z',
  turns: [turn(1, 'studio', 'Was 0:01–0:02 fold the left sleeve?')],
  parse: { partial: false, log_score: -3, states: [0, 1, 2, 3], trees: [fullTree], primitive: [], complex: [] },
  steps: [
    { index: 1, node: 1, name: 'GRASP', state_span: [0, 1], time_span_ms: [0, 1000], confidence: 0.8, label_confidence: 0.8, corrected: false },
    { index: 2, node: null, name: null, state_span: [1, 2], time_span_ms: [1000, 2000], confidence: 0.5, label_confidence: 1, corrected: true },
  ],
  question: { state_span: [1, 2], time_span_ms: [1000, 2000], label: 'FOLD', step: 2 },
};

function json(body: unknown, status = 200) {
  return new Response(JSON.stringify(body), { status, headers: { 'Content-Type': 'application/json' } });
}

afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

describe('DialoguePanel', () => {
  it('reopens the newest dialogue, sends an answer with Enter and shows the edits under it', async () => {
    const relabel = { act: 'relabel', label_id: 'l1', tier: 'action', value: 'FOLD [PART: left sleeve]', state_span: [1, 2], event_seq: 4 };
    const after: DialogueView = {
      ...dialogue,
      turns: [...dialogue.turns, turn(2, 'teacher', 'no, that was fold the left sleeve'), turn(3, 'studio', 'Thanks. And 0:02–0:03?')],
    };
    const fetchMock = vi.fn((url: string, init?: RequestInit) => {
      if (url.startsWith('/api/v1/dialogues?')) return Promise.resolve(json({ items: [dialogue] }));
      if (url === '/api/v1/dialogues/g1/turns' && init?.method === 'POST') {
        return Promise.resolve(json({ dialogue: after, reply: after.turns[2], edits: [relabel] }));
      }
      return Promise.resolve(json({ detail: 'unexpected' }, 500));
    });
    vi.stubGlobal('fetch', fetchMock);
    let current: DialogueView | null = null;
    const onEdited = vi.fn();
    const props = {
      demonstrationId: 'd1',
      projectId: 'p1',
      modelId: 'm1',
      granularity: 'intermediate' as const,
      onEdited,
      onLearned: () => undefined,
      onSeek: () => undefined,
      toMs: (s: [number, number]): [number, number] => [s[0] * 6000, s[1] * 6000],
    };
    const onDialogue = (d: DialogueView | null) => {
      current = d;
      view.rerender(<DialoguePanel {...props} dialogue={current} onDialogue={onDialogue} />);
    };
    const view = render(<DialoguePanel {...props} dialogue={current} onDialogue={onDialogue} />);
    await waitFor(() => {
      expect(screen.getAllByTestId('turn')).toHaveLength(1);
    });
    expect(screen.getByTestId('turn').dataset.speaker).toBe('studio');
    expect(screen.getAllByTestId('step')[1]?.textContent).toContain('✓');
    expect(screen.getByTestId('dialogue-question').textContent).toContain('0:01–0:02');

    const input = screen.getByTestId('dialogue-input');
    fireEvent.change(input, { target: { value: 'no, that was fold the left sleeve' } });
    fireEvent.keyDown(input, { key: 'Enter' });
    await waitFor(() => {
      expect(screen.getAllByTestId('turn')).toHaveLength(3);
    });
    const [, teacher] = screen.getAllByTestId('turn');
    expect(teacher?.dataset.speaker).toBe('teacher');
    expect(teacher?.textContent).toContain('relabelled 0:06–0:12 → FOLD [PART: left sleeve]');
    expect(onEdited).toHaveBeenCalled();
    const sent = fetchMock.mock.calls.find(([u]) => u === '/api/v1/dialogues/g1/turns');
    expect(sent?.[1]?.body).toBe('{"text":"no, that was fold the left sleeve"}');
    expect((input as HTMLInputElement).value).toBe('');
  });
});
