// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen, waitFor } from '@testing-library/react';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { fragments } from './fixtures';
import { ParsePanel } from './ParsePanel';

const at = '2026-01-01T00:00:00Z';
const model = { id: 'm1', project_id: 'p1', kind: 'aog', version: 4, parent_id: null, config: {}, metrics: { nodes: 12 }, training_data: [], created_at: at };
const job = { id: 'j1', kind: 'parse', config: {}, log: '', message: 'parsed', created_at: at, demonstration_id: 'd1', model_id: null };
const parse = { id: 'P2', job_id: 'j1', created_at: at, demonstration_id: 'd1', model_id: 'm1', partial: true, log_score: -7.5, states: [0, 1, 2, 3, 4], trees: fragments, primitive: [], complex: [] };

function json(body: unknown, status = 200) {
  return new Response(JSON.stringify(body), { status, headers: { 'Content-Type': 'application/json' } });
}

afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

describe('ParsePanel', () => {
  it('parses with the chosen model, follows the job and draws the new parse', async () => {
    const fetchMock = vi.fn((url: string, init?: RequestInit) => {
      if (url.startsWith('/api/v1/models?')) return Promise.resolve(json({ items: [model], next_cursor: null }));
      if (url.startsWith('/api/v1/parses?')) return Promise.resolve(json({ items: [] }));
      if (url === '/api/v1/jobs' && init?.method === 'POST') return Promise.resolve(json({ ...job, status: 'queued', progress: 0, result: {} }, 202));
      if (url === '/api/v1/jobs/j1') return Promise.resolve(json({ ...job, status: 'succeeded', progress: 1, result: { parse_id: 'P2' } }));
      if (url === '/api/v1/parses/P2') return Promise.resolve(json(parse));
      return Promise.resolve(json({ detail: `unexpected ${url}` }, 500));
    });
    vi.stubGlobal('fetch', fetchMock);
    const onModelsLoaded = vi.fn();
    render(
      <ParsePanel
        demonstrationId="d1"
        projectId="p1"
        durationMs={4000}
        stateTimes={[0, 1000, 2000, 3000, 4000]}
        currentMs={0}
        modelId="m1"
        dialogueModelId={null}
        onModelChange={() => undefined}
        onModelsLoaded={onModelsLoaded}
        granularity="primitive"
        onGranularityChange={() => undefined}
        modelsVersion={0}
        dialogueParse={null}
        question={null}
        onSeek={() => undefined}
      />,
    );
    await waitFor(() => {
      expect(onModelsLoaded).toHaveBeenCalledWith('m1');
    });
    expect(screen.getByTestId('parse-model').textContent).toContain('v4 · 12 nodes');
    fireEvent.click(screen.getByTestId('parse-start'));
    await screen.findByTestId('parse-tree');
    expect(screen.getByTestId<HTMLProgressElement>('job-progress').value).toBe(1);
    expect(screen.getByTestId('parse-partial').textContent).toContain('3 fragments');
    const body = fetchMock.mock.calls.find(([u, i]) => u === '/api/v1/jobs' && i?.method === 'POST')?.[1]?.body;
    expect(JSON.parse(body as string)).toEqual({ kind: 'parse', demonstration_id: 'd1', config: { model_id: 'm1' } });
    expect(screen.getAllByTestId('parse-node').map((n) => n.dataset.kind)).toEqual(['terminal', 'terminal', 'unknown', 'terminal']);
  });
});
