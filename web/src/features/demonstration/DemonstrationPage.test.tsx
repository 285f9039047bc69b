// @vitest-environment jsdom
import { cleanup, render, screen, waitFor } from '@testing-library/react';
import { MemoryRouter } from 'react-router-dom';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { fullTree } from '../aog/parse/fixtures';
import { DemonstrationPage } from './DemonstrationPage';

const at = '2026-01-01T00:00:00Z';
const demo = {
  id: 'd1',
  project_id: 'p1',
  name: 'Folding',
  notes: '',
  teacher: 'ann',
  revision: 3,
  streams: [],
  utterance_count: 0,
  created_at: at,
  updated_at: at,
  video: { media_type: 'video/mp4', sha256: 'x', size_bytes: 1, url: '/v', probe: { duration_ms: 60000, fps: 25, has_audio: false, has_video: true } },
};
const parseBody = { demonstration_id: 'd1', model_id: 'm1', partial: false, log_score: -2, states: [0, 1, 2, 3], trees: [fullTree], primitive: [], complex: [] };
const dialogue = {
  id: 'g1',
  demonstration_id: 'd1',
  model_id: 'm1',
  status: 'open',
  granularity: 'intermediate',
  created_at: at,
  updated_at: at,
  turns: [{ seq: 1, speaker: 'studio', text: 'Was this GRASP?', edits: [], created_at: at }],
  parse: parseBody,
  steps: [],
  question: { state_span: [0, 1], time_span_ms: [0, 1000], label: 'GRASP', step: 1 },
};
const label = {
  id: 'l1',
  demonstration_id: 'd1',
  tier: 'action',
  unit: 'ms',
  start: 1000,
  end: 2000,
  value: 'FOLD [PART: left sleeve]',
  source: 'dialogue:g1#3',
  revision: 1,
  created_at: at,
  updated_at: at,
};
const model = { id: 'm1', project_id: 'p1', kind: 'aog', version: 2, parent_id: null, config: {}, metrics: { nodes: 9 }, training_data: [], created_at: at };

function answer(url: string): unknown {
  const path = url.split('?')[0];
  switch (path) {
    case '/api/v1/demonstrations/d1':
      return demo;
    case '/api/v1/demonstrations/d1/labels':
      return { items: [label], next_cursor: null };
    case '/api/v1/demonstrations/d1/utterances':
    case '/api/v1/demonstrations/d1/alignments':
      return { items: [], next_cursor: null };
    case '/api/v1/models':
      return { items: [model], next_cursor: null };
    case '/api/v1/parses':
      return { items: [{ ...parseBody, id: 'P1', job_id: null, created_at: at, trees: undefined }] };
    case '/api/v1/parses/P1':
      return { ...parseBody, id: 'P1', job_id: null, created_at: at };
    case '/api/v1/dialogues':
      return { items: [dialogue] };
    default:
      return null;
  }
}

afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

describe('DemonstrationPage', () => {
  it('opens a deep link with the span selected and the playhead at its start, and the latest dialogue again', async () => {
    vi.stubGlobal(
      'fetch',
      vi.fn((url: string) => {
        const body = answer(url);
        return Promise.resolve(new Response(JSON.stringify(body ?? { detail: `no ${url}` }), { status: body ? 200 : 404 }));
      }),
    );
    const { container } = render(
      <MemoryRouter initialEntries={['/demonstrations/d1?start_ms=12000&end_ms=18000']}>
        <DemonstrationPage demonstrationId="d1" />
      </MemoryRouter>,
    );
    const span = await screen.findByTestId('timeline-span');
    expect(span.dataset.startMs).toBe('12000');
    expect(span.dataset.endMs).toBe('18000');
    const video = container.querySelector('video');
    if (!video) throw new Error('no video');
    video.dispatchEvent(new Event('loadedmetadata'));
    expect(video.currentTime).toBe(12);

    await waitFor(() => {
      expect(screen.getAllByTestId('turn')).toHaveLength(1);
    });
    // The dialogue's question does not move the deep-linked span.
    expect(screen.getByTestId('timeline-span').dataset.startMs).toBe('12000');
    expect(screen.getByTestId('parse-tree')).toBeTruthy();
    expect(screen.getAllByTestId('parse-node').length).toBeGreaterThan(0);
    expect(screen.getByTestId('parse-source').textContent).toContain("dialogue's current reading");
    await waitFor(() => {
      expect(screen.getAllByTestId('correction')).toHaveLength(1);
    });
    expect(screen.getByTestId('correction').textContent).toContain('from dialogue, turn 3');
    expect(screen.getByTestId<HTMLSelectElement>('parse-model').value).toBe('m1');
  });
});
