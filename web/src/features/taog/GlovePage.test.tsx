// @vitest-environment jsdom
// The demonstration page with a glove_pose stream and no video: the glove view takes the video's place and drives the time.
import { cleanup, fireEvent, render, screen, waitFor } from '@testing-library/react';
import { MemoryRouter } from 'react-router-dom';
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { DemonstrationPage } from '../demonstration/DemonstrationPage';
import { glove, labels } from './fixtures';
import { mockFetch, must } from './testing';

const at = '2026-01-01T00:00:00Z';
const demo = (streams: { name: string; kind: string; dim: number; n_samples: number }[]) => ({
  id: 'd1',
  project_id: 'p1',
  name: 'Bottle 2',
  notes: '',
  teacher: 'sim',
  revision: 1,
  streams,
  utterance_count: 0,
  created_at: at,
  updated_at: at,
  video: null,
});

beforeEach(() => {
  vi.spyOn(HTMLCanvasElement.prototype, 'getContext').mockReturnValue(null);
});
afterEach(() => {
  cleanup();
  vi.restoreAllMocks();
  vi.unstubAllGlobals();
});

function serve(streams: { name: string; kind: string; dim: number; n_samples: number }[]) {
  return mockFetch((method, path) => {
    if (method !== 'GET') return undefined;
    if (path === '/api/v1/demonstrations/d1') return { body: demo(streams) };
    if (path === '/api/v1/demonstrations/d1/glove') return { body: glove };
    if (path === '/api/v1/demonstrations/d1/labels') return { body: { items: labels, next_cursor: null } };
    if (path.endsWith('/utterances') || path.endsWith('/alignments') || path.endsWith('/events')) return { body: { items: [], next_cursor: null } };
    return undefined;
  });
}

describe('DemonstrationPage with glove data', () => {
  it('shows the glove view instead of the missing video, and seeking moves the hand', async () => {
    serve([{ name: 'glove_pose', kind: 'glove_pose', dim: 48, n_samples: 10 }]);
    render(
      <MemoryRouter>
        <DemonstrationPage demonstrationId="d1" />
      </MemoryRouter>,
    );
    const force = await screen.findByTestId('glove-force-heatmap');
    expect(screen.queryByText('No video uploaded.')).toBeNull();
    expect(screen.getByTestId('glove-hand').dataset.frame).toBe('0');
    fireEvent.mouseDown(must(force.querySelector<HTMLElement>('.glove-row-body')), { clientX: 448, button: 0 });
    fireEvent.mouseUp(window);
    await waitFor(() => {
      expect(screen.getByTestId('glove-hand').dataset.frame).toBe('7');
    });
    expect(screen.getByTestId('glove-time').textContent).toBe('0.7 / 1.0 s');
  });

  it('has no glove view without a glove_pose stream', async () => {
    const calls = serve([{ name: 'glove_force', kind: 'glove_force', dim: 26, n_samples: 10 }]);
    render(
      <MemoryRouter>
        <DemonstrationPage demonstrationId="d1" />
      </MemoryRouter>,
    );
    await screen.findByText('No video uploaded.');
    expect(screen.queryByTestId('glove-view')).toBeNull();
    expect(calls.some((c) => c.path.endsWith('/glove'))).toBe(false);
  });
});
