// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen, waitFor, within } from '@testing-library/react';
import { MemoryRouter } from 'react-router-dom';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { api, type Demonstration, type Job, type JobOf, type JobState, type ModelSummary, type Project } from '../../api/client';
import { TaogPage } from './TaogPage';
import { jobSummary } from './taogSummary';
import { taogApi } from './api';

const state: JobState = {
  id: 'j1',
  status: 'succeeded',
  progress: 1,
  queue_position: null,
  message: '',
  log: '',
  created_at: '2026-12-14T10:00:00Z',
};

const job = (over: Partial<JobState> = {}, result: JobOf<'segment-glove'>['result'] = {}): Job => ({
  ...state,
  ...over,
  kind: 'segment-glove',
  config: {},
  result,
});

const segmented = (segments: number, demonstrations: number, accuracy: number | null) => ({
  segments,
  demonstrations,
  accuracy,
  features: 'force_vectors',
  k: 5,
  sigma: 1,
  demonstration_names: [],
});

const taog = (id: string, version: number, source: string, metrics: Record<string, number>): ModelSummary => ({
  id,
  project_id: 'p1',
  kind: 'taog',
  version,
  parent_id: null,
  config: { source },
  metrics,
  training_data: {},
  created_at: '2026-12-14T10:00:00Z',
});

afterEach(() => {
  cleanup();
  vi.restoreAllMocks();
});

describe('jobSummary', () => {
  it('says what segmentation found, with the accuracy only when there is one', () => {
    expect(jobSummary(job({}, segmented(53, 9, 0.651)))).toBe(
      '53 segments in 9 demonstrations; 65.1 % of frames match the primitive tier.',
    );
    expect(jobSummary(job({}, segmented(4, 1, null)))).toBe('4 segments in 1 demonstrations.');
  });

  it('says what learning found, and a failure as its error', () => {
    const learned: Job = {
      ...state,
      kind: 'learn-taog',
      config: {},
      result: { model_id: 'm1', fragments: 4, rules: 37, strings: 9, relabelled: 2, segments: 53, accuracy_before: 0.5, accuracy_after: 0.55 },
    };
    expect(jobSummary(learned)).toBe(
      'A T-AOG of 37 rules from 9 label strings; annealing relabelled 2 of 53 segments; frame accuracy 50.0 % → 55.0 %.',
    );
    expect(jobSummary(job({ status: 'failed', error: 'run segment-glove first' }))).toBe('run segment-glove first');
  });
});

describe('TaogPage', () => {
  const glove = (id: string, name: string) =>
    ({ id, name, streams: [{ name: 'glove_pose' }, { name: 'glove_force' }] }) as unknown as Demonstration;

  function renderPage(models: ModelSummary[]) {
    vi.spyOn(api, 'getProject').mockResolvedValue({ id: 'p1', name: 'Glove' } as Project);
    vi.spyOn(api, 'listAllDemonstrations').mockResolvedValue([
      glove('d1', 'bottle1-d00'),
      glove('d2', 'bottle2-d00'),
      glove('d3', 'bottle2-d01'),
      { id: 'v', name: 'video only', streams: [] } as unknown as Demonstration,
    ]);
    vi.spyOn(api, 'listAllModels').mockResolvedValue(models);
    render(
      <MemoryRouter>
        <TaogPage projectId="p1" />
      </MemoryRouter>,
    );
  }

  it('lists only T-AOGs, newest first, with their scores', async () => {
    renderPage([
      taog('m1', 1, 'induced', { parsed: 9, total: 9, loglik: -20.5, and_nodes: 4, or_nodes: 6, rules: 30 }),
      { ...taog('x', 7, 'x', {}), kind: 'aog' },
      taog('m2', 2, 'jaog', { parsed: 65, total: 65, loglik: -176.888, and_nodes: 12, or_nodes: 25, rules: 43 }),
    ]);
    const table = await screen.findByTestId('taog-models');
    const rows = within(table).getAllByRole('row').slice(1);
    expect(rows.map((r) => within(r).getAllByRole('cell').map((c) => c.textContent))).toEqual([
      ['v2', 'jaog', '65 of 65', '-176.888', '12 / 25', '43'],
      ['v1', 'induced', '9 of 9', '-20.500', '4 / 6', '30'],
    ]);
    const newest = rows[0];
    if (!newest) throw new Error('no row');
    expect(within(newest).getByText('v2').getAttribute('href')).toBe('/models/m2');
  });

  it('starts segmentation with the chosen features and k, then learning with refine', async () => {
    renderPage([]);
    await screen.findByText(/None yet/);
    const create = vi.spyOn(api, 'createJob').mockResolvedValue(job({ id: 'j9', status: 'queued' }));
    vi.spyOn(api, 'getJob').mockResolvedValue(job({ id: 'j9', status: 'running' }));
    fireEvent.change(screen.getByLabelText(/Features/), { target: { value: 'force' } });
    fireEvent.change(screen.getByLabelText(/Clusters k/), { target: { value: '6' } });
    fireEvent.click(screen.getByTestId('segment-glove'));
    await waitFor(() => {
      expect(create).toHaveBeenCalledTimes(1);
    });
    expect(create.mock.calls[0]?.[0]).toEqual({
      kind: 'segment-glove',
      project_id: 'p1',
      config: { features: 'force', k: 6, n_max: 200, seed: 2018 },
    });
    // While the job runs, both buttons wait.
    await waitFor(() => {
      expect(screen.getByTestId<HTMLButtonElement>('learn-taog').disabled).toBe(true);
    });
  });

  it('sends only the demonstrations the name filter keeps, and none selected disables the jobs', async () => {
    renderPage([]);
    await screen.findByText('3 of 3 glove demonstrations');
    const create = vi.spyOn(api, 'createJob').mockResolvedValue(job({ id: 'j9', status: 'queued' }));
    vi.spyOn(api, 'getJob').mockResolvedValue(job({ id: 'j9', status: 'running' }));
    const filter = screen.getByLabelText(/Only demonstrations whose name contains/);
    fireEvent.change(filter, { target: { value: 'nothing' } });
    await screen.findByText('0 of 3 glove demonstrations');
    expect(screen.getByTestId<HTMLButtonElement>('learn-taog').disabled).toBe(true);
    fireEvent.change(filter, { target: { value: 'Bottle2' } });
    await screen.findByText('2 of 3 glove demonstrations');
    fireEvent.click(screen.getByTestId('learn-taog'));
    await waitFor(() => {
      expect(create).toHaveBeenCalledTimes(1);
    });
    expect(create.mock.calls[0]?.[0]).toEqual({
      kind: 'learn-taog',
      project_id: 'p1',
      config: { features: 'force_vectors', seed: 2018, refine: true, demonstration_ids: ['d2', 'd3'] },
    });
  });

  it('refuses an import with no file, saying what to choose', async () => {
    renderPage([]);
    await screen.findByText(/None yet/);
    const imp = vi.spyOn(taogApi, 'importJaog');
    fireEvent.submit(screen.getByTestId('jaog-import'));
    await screen.findByText(/Choose a grammar file, a corpus file, or both/);
    expect(imp).not.toHaveBeenCalled();
  });
});
