// @vitest-environment jsdom
import { act, cleanup, fireEvent, render, screen, waitFor } from '@testing-library/react';
import { MemoryRouter } from 'react-router-dom';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { api, ApiError, type Demonstration } from '../../api/client';
import { rnnApi, type RecordingView } from './api';
import { MeshcatRecording } from './MeshcatRecording';

const recording: RecordingView = {
  demonstration_id: 'd1',
  stream: 'meshcat',
  started_at: '2026-12-21T10:00:00Z',
  elapsed_ms: 3200,
  transforms: 42,
  dropped: 0,
};

afterEach(() => {
  cleanup();
  vi.restoreAllMocks();
  vi.useRealTimers();
});

function show() {
  vi.spyOn(api, 'listAllDemonstrations').mockResolvedValue([{ id: 'd1', name: 'wave' } as Demonstration]);
  const look = vi.spyOn(rnnApi, 'getRecording').mockRejectedValue(new ApiError(404, { detail: 'not recording' } as never, 'Not Found'));
  render(
    <MemoryRouter>
      <MeshcatRecording projectId="p1" />
    </MemoryRouter>,
  );
  return look;
}

describe('MeshcatRecording', () => {
  it('records into a chosen demonstration and links the stored stream', async () => {
    show();
    await screen.findByRole('option', { name: 'wave' });
    const start = vi.spyOn(rnnApi, 'startRecording').mockResolvedValue(recording);
    vi.spyOn(rnnApi, 'getRecording').mockResolvedValue(recording);
    fireEvent.change(screen.getByTestId('recording-demo'), { target: { value: 'd1' } });
    fireEvent.click(screen.getByTestId('recording-start'));
    expect((await screen.findByTestId('recording-status')).textContent).toContain('Recording into wave: 3 s, 42 transforms');
    expect(start).toHaveBeenCalledWith('p1', 'd1');
    vi.spyOn(rnnApi, 'stopRecording').mockResolvedValue({
      name: 'meshcat',
      kind: 'meshcat_poses',
      dim: 32,
      n_samples: 40,
      schema: null,
      start_ms: 0,
      end_ms: 3200,
    });
    vi.spyOn(rnnApi, 'getRecording').mockRejectedValue(new ApiError(404, { detail: 'not recording' } as never, 'Not Found'));
    fireEvent.click(screen.getByTestId('recording-stop'));
    const stored = await screen.findByTestId('recording-stored');
    expect(stored.textContent).toContain('Stored 40 samples of 2 moving parts as stream meshcat of wave');
    expect(stored.querySelector('a')?.getAttribute('href')).toBe('/demonstrations/d1');
    await waitFor(() => {
      expect(screen.queryByTestId('recording-status')).toBeNull();
    });
  });

  it('makes a new demonstration by default and shows why a stop stored nothing', async () => {
    show();
    const create = vi.spyOn(api, 'createDemonstration').mockResolvedValue({ id: 'd9', name: 'meshcat recording' } as Demonstration);
    vi.spyOn(rnnApi, 'startRecording').mockResolvedValue({ ...recording, demonstration_id: 'd9' });
    vi.spyOn(rnnApi, 'getRecording').mockResolvedValue({ ...recording, demonstration_id: 'd9' });
    fireEvent.click(await screen.findByTestId('recording-start'));
    expect((await screen.findByTestId('recording-status')).textContent).toContain('Recording into meshcat recording');
    expect(create.mock.calls[0]?.[1].name).toMatch(/^meshcat recording /);
    vi.spyOn(rnnApi, 'stopRecording').mockRejectedValue(new ApiError(400, { detail: 'nothing moved while recording' } as never, 'Bad Request'));
    // The server ends the recording either way.
    vi.spyOn(rnnApi, 'getRecording').mockRejectedValue(new ApiError(404, { detail: 'not recording' } as never, 'Not Found'));
    fireEvent.click(screen.getByTestId('recording-stop'));
    expect((await screen.findByRole('alert')).textContent).toContain('nothing moved');
    await waitFor(() => {
      expect(screen.queryByTestId('recording-status')).toBeNull();
    });
  });

  it('notices a recording started elsewhere within five seconds', async () => {
    vi.useFakeTimers({ shouldAdvanceTime: true });
    const look = show();
    await screen.findByTestId('recording-start');
    look.mockResolvedValue(recording);
    await act(async () => {
      await vi.advanceTimersByTimeAsync(5100);
    });
    expect((await screen.findByTestId('recording-status')).textContent).toContain('Recording into wave');
  });
});
