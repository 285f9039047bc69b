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

const FLAG_WORDS = ['red', 'green', 'blue', 'up', 'down', 'true', 'false', 'and', 'or'];
const BELL_WORDS = ['hit', 'point', 'red', 'green', 'blue', 'slowly', 'quickly', 'and', 'or', 'not'];

const robot = (m: ModelSummary | null, bell: ModelSummary | null = null): RobotView => ({
  model: bell ?? m,
  task: bell ? 'bell' : 'flag',
  vocabulary: bell ? BELL_WORDS : FLAG_WORDS,
  arrangements: bell ? ['red-green-blue', 'blue-red-green'] : ['red-green', 'red-blue'],
  tasks: [
    { task: 'flag', model: m, vocabulary: FLAG_WORDS, arrangements: ['red-green', 'red-blue'] },
    { task: 'bell', model: bell, vocabulary: BELL_WORDS, arrangements: ['red-green-blue', 'blue-red-green'] },
  ],
  meshcat_zmq: 'tcp://127.0.0.1:6000',
  clients_draw_here: true,
});

const run: RobotRunView = {
  model_id: 'm1',
  task: 'flag',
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
    await waitFor(() => {
      expect(pose).toHaveBeenCalledWith('p1', { flags: 'red-blue' });
    });
    const create = vi.spyOn(api, 'createJob').mockRejectedValue(new Error('queue full'));
    fireEvent.click(screen.getByTestId('robot-train'));
    await screen.findByText(/queue full/);
    expect(create.mock.calls[0]?.[0]).toMatchObject({ kind: 'train-rnn', project_id: 'p1', config: { task: 'flag', situations: 'one' } });
  });

  it('runs an instruction and steps the joint readout through the motion', async () => {
    show(robot(model));
    await screen.findByText(/Version 2: loss 0.0161, trials right: one 97 %/);
    const runRobot = vi.spyOn(rnnApi, 'runRobot').mockResolvedValue(run);
    vi.useFakeTimers({ shouldAdvanceTime: true });
    fireEvent.change(screen.getByTestId('robot-instruction'), { target: { value: 'red up true' } });
    fireEvent.click(screen.getByTestId('robot-run'));
    await waitFor(() => {
      expect(runRobot).toHaveBeenCalledWith('p1', { instruction: 'red up true', task: 'flag', flags: 'red-blue', start: undefined });
    });
    expect(screen.getByTestId('joint-left').textContent).toBe('-0.80');
    await act(async () => {
      await vi.advanceTimersByTimeAsync(350);
    });
    // The run's answer may land after the clock moved (a loaded machine): the clock
    // also follows real time, so the readout gets to the last step either way.
    await waitFor(() => {
      expect(screen.getByTestId('joint-left').textContent).toBe('0.80');
    });
    expect(screen.getByTestId('joint-right').textContent).toBe('-0.80');
    expect(screen.getByTestId('joint-traces')).toBeTruthy();
    expect(screen.getByTestId('meshcat-endpoint').textContent).toContain('tcp://127.0.0.1:6000');
    // A run belongs to its task: to the bells and back, the flag arms are DOWN again and the traces gone.
    fireEvent.click(screen.getByTestId('robot-task-bell'));
    fireEvent.click(screen.getByTestId('robot-task-flag'));
    expect(screen.getByTestId('joint-left').textContent).toBe('-0.80');
    expect(screen.queryByTestId('joint-traces')).toBeNull();
  });

  it("opens on the newest model's task: the bell robot, its bells, ten joints, and training the bell task", async () => {
    const bellModel = { ...model, id: 'm2', version: 1, config: { task: 'bell' } };
    const pose = show(robot(model, bellModel));
    await screen.findByText(/Version 1/);
    expect(screen.getByTestId('robot-task-bell')).toHaveProperty('checked', true);
    await waitFor(() => {
      expect(pose).toHaveBeenCalledWith('p1', { bells: 'red-green-blue' });
    });
    // The page waited for the task: the flag robot was never drawn first.
    expect(pose).not.toHaveBeenCalledWith('p1', { flags: 'red-blue' });
    expect(screen.getByText(/Words: hit, point/)).toBeTruthy();
    const bellRun: RobotRunView = {
      model_id: 'm2',
      task: 'bell',
      words: ['hit', 'red', 'quickly'],
      bells: 'red-green-blue',
      step_ms: 100,
      last_word_step: 5,
      action_steps: 16,
      joints: [Array<number>(10).fill(0), [0.3, 0.1, -0.2, 0.1, 0.2, 0, 0, 0, 0, 0]],
    };
    const runRobot = vi.spyOn(rnnApi, 'runRobot').mockResolvedValue(bellRun);
    vi.useFakeTimers({ shouldAdvanceTime: true });
    fireEvent.click(screen.getByTestId('robot-run'));
    await waitFor(() => {
      expect(runRobot).toHaveBeenCalledWith('p1', { instruction: 'hit red quickly', task: 'bell', bells: 'red-green-blue' });
    });
    await act(async () => {
      await vi.advanceTimersByTimeAsync(150);
    });
    await waitFor(() => {
      expect(screen.getByTestId('bell-left-0').textContent).toBe('0.30');
    });
    expect(screen.getByTestId('bell-right-0').textContent).toBe('0.00');
    expect(screen.getByTestId('joint-traces-action')).toBeTruthy();
    // Ten traces, one per joint.
    expect(screen.getByTestId('joint-traces').querySelectorAll('polyline')).toHaveLength(10);
    const create = vi.spyOn(api, 'createJob').mockRejectedValue(new Error('queue full'));
    fireEvent.click(screen.getByTestId('robot-train'));
    await screen.findByText(/queue full/);
    expect(create.mock.calls[0]?.[0]).toMatchObject({ config: { task: 'bell', situations: 'one' } });
    // Back to the flags: the flag robot and its model.
    fireEvent.click(screen.getByTestId('robot-task-flag'));
    await waitFor(() => {
      expect(pose).toHaveBeenLastCalledWith('p1', { flags: 'red-blue' });
    });
    expect(await screen.findByText(/Version 2/)).toBeTruthy();
    expect(screen.getByTestId('joint-left').textContent).toBe('-0.80');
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
    expect(jointsAt({ ...run, joints: [] }, 0)).toEqual([]);
    expect(jointsAt(run, 99)).toEqual([0.8, -0.8]);
  });
});
