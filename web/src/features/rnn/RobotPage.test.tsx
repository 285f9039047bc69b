// @vitest-environment jsdom
import { act, cleanup, fireEvent, render, screen, waitFor } from '@testing-library/react';
import { MemoryRouter } from 'react-router-dom';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { api, ApiError, type ModelSummary, type Project } from '../../api/client';
import { RobotPage } from './RobotPage';
import { jointsAt, rnnApi, type RobotRunView, type RobotView } from './api';

const model: ModelSummary = {
  id: 'm1',
  project_id: 'p1',
  kind: 'rnn',
  version: 2,
  parent_id: null,
  config: {},
  metrics: { final_loss: 0.0161, trial_success: { one: 0.97 } },
  training_data: {},
  created_at: '2026-12-21T10:00:00Z',
};

const robot = (m: ModelSummary | null): RobotView => ({
  model: m,
  vocabulary: ['red', 'green', 'blue', 'up', 'down', 'true', 'false', 'and', 'or'],
  arrangements: ['red-green', 'red-blue'],
  meshcat_zmq: 'tcp://127.0.0.1:6000',
  clients_draw_here: true,
});

const run: RobotRunView = {
  model_id: 'm1',
  words: ['red', 'up', 'true'],
  flags: 'red-blue',
  step_ms: 100,
  last_word_step: 5,
  joints: [
    [-0.8, -0.8],
    [-0.8, -0.8],
    [0.0, -0.8],
    [0.8, -0.8],
  ],
};

function show(view: RobotView) {
  vi.spyOn(api, 'getProject').mockResolvedValue({ id: 'p1', name: 'Flags' } as Project);
  vi.spyOn(rnnApi, 'getRobot').mockResolvedValue(view);
  const pose = vi.spyOn(rnnApi, 'poseRobot').mockResolvedValue(undefined);
  vi.spyOn(api, 'listAllDemonstrations').mockResolvedValue([]);
  vi.spyOn(rnnApi, 'getRecording').mockRejectedValue(new ApiError(404, { detail: 'the scene is not recording' } as never, 'Not Found'));
  render(
    <MemoryRouter>
      <RobotPage projectId="p1" />
    </MemoryRouter>,
  );
  return pose;
}

afterEach(() => {
  cleanup();
  vi.restoreAllMocks();
  vi.useRealTimers();
});

describe('RobotPage', () => {
  it('without a model offers training and cannot run', async () => {
    const pose = show(robot(null));
    await screen.findByText('No model yet: train one.');
    expect(screen.getByTestId('robot-run')).toHaveProperty('disabled', true);
    // The robot is drawn holding the default flags.
    expect(pose).toHaveBeenCalledWith('p1', 'red-blue');
    const create = vi.spyOn(api, 'createJob').mockRejectedValue(new Error('queue full'));
    fireEvent.click(screen.getByTestId('robot-train'));
    await screen.findByText(/queue full/);
    expect(create.mock.calls[0]?.[0]).toMatchObject({ kind: 'train-rnn', project_id: 'p1', config: { situations: 'one' } });
  });

  it('runs an instruction and steps the joint readout through the motion', async () => {
    show(robot(model));
    await screen.findByText(/Version 2: loss 0.0161, trials right: one 97 %/);
    const runRobot = vi.spyOn(rnnApi, 'runRobot').mockResolvedValue(run);
    vi.useFakeTimers({ shouldAdvanceTime: true });
    fireEvent.change(screen.getByTestId('robot-instruction'), { target: { value: 'red up true' } });
    fireEvent.click(screen.getByTestId('robot-run'));
    await waitFor(() => {
      expect(runRobot).toHaveBeenCalledWith('p1', 'red up true', 'red-blue', undefined);
    });
    expect(screen.getByTestId('joint-left').textContent).toBe('-0.80');
    await act(async () => {
      await vi.advanceTimersByTimeAsync(350);
    });
    expect(screen.getByTestId('joint-left').textContent).toBe('0.80');
    expect(screen.getByTestId('joint-right').textContent).toBe('-0.80');
    expect(screen.getByTestId('joint-traces')).toBeTruthy();
    expect(screen.getByTestId('meshcat-endpoint').textContent).toContain('tcp://127.0.0.1:6000');
  });

  it('shows the server refusing an unknown word', async () => {
    show(robot(model));
    await screen.findByText(/Version 2/);
    vi.spyOn(rnnApi, 'runRobot').mockRejectedValue(
      new ApiError(400, { detail: 'unknown word "sideways"; the flag task\'s words are: red, green' } as never, 'Bad Request'),
    );
    fireEvent.change(screen.getByTestId('robot-instruction'), { target: { value: 'red sideways true' } });
    fireEvent.click(screen.getByTestId('robot-run'));
    expect((await screen.findByRole('alert')).textContent).toContain('unknown word "sideways"');
  });
});

describe('jointsAt', () => {
  it('holds the last step past the end', () => {
    expect(jointsAt(run, 2)).toEqual([0, -0.8]);
    expect(jointsAt(run, 99)).toEqual([0.8, -0.8]);
  });
});
