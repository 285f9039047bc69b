// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen, waitFor, within } from '@testing-library/react';
import { MemoryRouter } from 'react-router-dom';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { api, type Job, type JobState, type ModelSummary, type Project } from '../../api/client';
import { ModelsPage } from './ModelsPage';

const model = (id: string, version: number, parent: string | null = null): ModelSummary => ({
  id,
  project_id: 'p1',
  kind: 'aog',
  version,
  parent_id: parent,
  config: { lambda: 0.5 },
  metrics: { states: 5, nodes: 9, labelled_nonterminals: 2, nonterminals: 4, demonstrations: 3 },
  training_data: [{}, {}, {}],
  created_at: '2026-12-13T10:00:00Z',
});

const state: JobState = {
  id: 'j1',
  status: 'queued',
  progress: 0,
  queue_position: null,
  message: 'queued',
  log: '',
  created_at: '2026-12-13T10:00:00Z',
};

const job = (over: Partial<JobState> = {}): Job => ({ ...state, ...over, kind: 'learn-aog', config: {}, result: {} });

afterEach(() => {
  cleanup();
  vi.restoreAllMocks();
});

function renderPage(jobs: Job[] = []) {
  vi.spyOn(api, 'getProject').mockResolvedValue({ id: 'p1', name: 'Folding' } as Project);
  vi.spyOn(api, 'listJobs').mockResolvedValue({ items: jobs });
  render(
    <MemoryRouter>
      <ModelsPage projectId="p1" />
    </MemoryRouter>,
  );
}

describe('ModelsPage', () => {
  it('lists the models with their metrics and parent', async () => {
    vi.spyOn(api, 'listModels').mockResolvedValue({ items: [model('m2', 2, 'm1'), model('m1', 1)], next_cursor: null });
    renderPage();
    const rows = await screen.findAllByTestId('model-item');
    expect(rows.map((r) => r.dataset.version)).toEqual(['2', '1']);
    const [v2] = rows;
    if (!v2) throw new Error('no row');
    expect(within(v2).getByTestId('model-states').textContent).toBe('5');
    expect(within(v2).getByTestId('model-nodes').textContent).toBe('9');
    expect(within(v2).getByTestId('model-labelled').textContent).toBe('2 / 4');
    expect(within(v2).getByTestId('model-demonstrations').textContent).toBe('3');
    expect(within(v2).getByText('v1').getAttribute('href')).toBe('/models/m1');
    expect(within(v2).getByTestId('model-link').getAttribute('href')).toBe('/models/m2');
    expect(await screen.findByTestId('models-title')).toBeTruthy();
  });

  it('links two picked models to the comparison, newer first', async () => {
    vi.spyOn(api, 'listModels').mockResolvedValue({ items: [model('m2', 2), model('m1', 1)], next_cursor: null });
    renderPage();
    const picks = await screen.findAllByTestId('compare-pick');
    expect(screen.queryByTestId('compare-link')).toBeNull();
    for (const p of picks.reverse()) fireEvent.click(p);
    expect(screen.getByTestId('compare-link').getAttribute('href')).toBe('/models/m2/compare/m1');
  });

  it('learns with the chosen settings, shows the progress and then the new model', async () => {
    const list = vi
      .spyOn(api, 'listModels')
      .mockResolvedValueOnce({ items: [model('m1', 1)], next_cursor: null })
      .mockResolvedValue({ items: [model('m2', 2), model('m1', 1)], next_cursor: null });
    const create = vi.spyOn(api, 'createJob').mockResolvedValue(job({}));
    vi.spyOn(api, 'getJob')
      .mockResolvedValueOnce(job({ status: 'running', progress: 0.4, message: 'inducing the grammar' }))
      .mockResolvedValue(job({ status: 'succeeded', progress: 1, message: 'done', model_id: 'm2' }));
    renderPage();
    await screen.findAllByTestId('model-item');
    fireEvent.change(screen.getByTestId('learn-lambda-preset'), { target: { value: 'loose' } });
    fireEvent.change(screen.getByTestId('learn-beam'), { target: { value: '3' } });
    fireEvent.click(screen.getByTestId('learn-submit'));
    expect((await screen.findByTestId('job-message')).textContent).toBe('inducing the grammar');
    expect(screen.getByTestId<HTMLProgressElement>('job-progress').value).toBe(0.4);
    expect(create).toHaveBeenCalledWith({
      kind: 'learn-aog',
      project_id: 'p1',
      config: { lambda: 0, threshold: 0.25, min_support: 2, beam: 3 },
    });
    const badge = await screen.findByTestId('model-new', {}, { timeout: 3000 });
    expect(badge.closest('tr')?.dataset.modelId).toBe('m2');
    expect(list).toHaveBeenCalledTimes(2);
  });

  it('follows a learning job that was already running', async () => {
    vi.spyOn(api, 'listModels').mockResolvedValue({ items: [], next_cursor: null });
    vi.spyOn(api, 'getJob').mockResolvedValue(job({ id: 'j0', status: 'running', progress: 0.7, message: 'clustering' }));
    renderPage([{ ...state, id: 'j9', status: 'running', kind: 'detect-speech', config: {}, result: {} }, job({ id: 'j0', status: 'running' })]);
    expect((await screen.findByTestId('job-message')).textContent).toBe('clustering');
    expect(screen.getByTestId<HTMLButtonElement>('learn-submit').disabled).toBe(true);
  });

  it('offers the exports and deletes a model after confirming', async () => {
    const list = vi
      .spyOn(api, 'listModels')
      .mockResolvedValueOnce({ items: [model('m2', 2), model('m1', 1)], next_cursor: null })
      .mockResolvedValue({ items: [model('m1', 1)], next_cursor: null });
    const del = vi.spyOn(api, 'deleteModel').mockResolvedValue(undefined);
    const confirm = vi.spyOn(window, 'confirm').mockReturnValueOnce(false).mockReturnValue(true);
    renderPage();
    const [v2] = await screen.findAllByTestId('model-item');
    if (!v2) throw new Error('no row');
    expect(within(v2).getByTestId('export-pcfg').getAttribute('href')).toBe('/api/v1/models/m2/export?format=pcfg');
    expect(within(v2).getByTestId('export-dot').getAttribute('href')).toBe('/api/v1/models/m2/export?format=dot');
    fireEvent.click(within(v2).getByTestId('model-delete'));
    expect(del).not.toHaveBeenCalled();
    fireEvent.click(within(v2).getByTestId('model-delete'));
    expect(confirm).toHaveBeenCalledTimes(2);
    expect(del).toHaveBeenCalledWith('m2');
    await waitFor(() => {
      expect(screen.getAllByTestId('model-item').map((r) => r.dataset.modelId)).toEqual(['m1']);
    });
    expect(list).toHaveBeenCalledTimes(2);
  });

  it('says what is wrong with a setting before starting a job', async () => {
    vi.spyOn(api, 'listModels').mockResolvedValue({ items: [], next_cursor: null });
    const create = vi.spyOn(api, 'createJob');
    renderPage();
    fireEvent.change(screen.getByTestId('learn-min-support'), { target: { value: '0' } });
    fireEvent.click(screen.getByTestId('learn-submit'));
    expect((await screen.findByTestId('learn-invalid')).textContent).toMatch(/min support/);
    await waitFor(() => {
      expect(screen.getByText(/No models yet/)).toBeTruthy();
    });
    expect(create).not.toHaveBeenCalled();
  });
});
