// @vitest-environment jsdom
import { act, cleanup, fireEvent, render, screen, waitFor } from '@testing-library/react';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { api, type Demonstration, type StreamData } from '../../api/client';
import { rnnMethod } from './method';
import { replayStream, sampleAt, valuesAt } from './replay';
import { SceneReplay } from './SceneReplay';

const joints = { name: 'joints', kind: 'joints', dim: 2, n_samples: 3, schema: null, start_ms: 0, end_ms: 1000 };
const demo = (streams: Demonstration['streams'], video = false) =>
  ({ id: 'd1', project_id: 'p1', name: 'red up true', streams, video: video ? { type: 'video/mp4' } : null }) as unknown as Demonstration;
const data: StreamData = { t_ms: [0, 500, 1000], values: [[-0.8, -0.8], [0.1, -0.8], [0.8, -0.8]] } as StreamData;

afterEach(() => {
  cleanup();
  vi.restoreAllMocks();
});

/** Tells the view its viewer has loaded the replay, and spies on what it posts to the viewer. */
function viewerReady() {
  const frame = screen.getByTestId<HTMLIFrameElement>('replay-frame');
  const win = frame.contentWindow;
  if (!win) throw new Error('no frame window');
  const post = vi.spyOn(win, 'postMessage').mockImplementation(() => undefined);
  act(() => {
    window.dispatchEvent(new MessageEvent('message', { source: win, data: { source: 'meshcat-embed', state: 'replay-ready' } }));
  });
  return post;
}

describe('SceneReplay', () => {
  it('seeks the viewer to the page time once it is ready, and reads the joints there', async () => {
    vi.spyOn(api, 'getStream').mockResolvedValue(data);
    const seek = vi.fn();
    const { rerender } = render(<SceneReplay demo={demo([joints])} currentMs={0} onSeek={seek} controls={false} />);
    expect(screen.queryByTestId('replay-play')).toBeNull();
    await waitFor(() => {
      expect(screen.getByTestId('replay-left').textContent).toBe('-0.80');
    });
    const post = viewerReady();
    expect(post).toHaveBeenLastCalledWith({ source: 'taskstudio', seekMs: 0 }, window.location.origin);
    rerender(<SceneReplay demo={demo([joints])} currentMs={600} onSeek={seek} controls={false} />);
    expect(post).toHaveBeenLastCalledWith({ source: 'taskstudio', seekMs: 600 }, window.location.origin);
    // Between samples, interpolated as the 3D view is: 0.1 + 0.2 · 0.7.
    expect(screen.getByTestId('replay-left').textContent).toBe('0.24');
    expect(screen.getByTestId<HTMLIFrameElement>('replay-frame').src).toContain('/meshcat-embed.html?demonstration=d1');
  });

  it("reads a bell demonstration's shoulders from its ten joints", async () => {
    const ten = { ...joints, dim: 10 };
    const row = (left: number, right: number) => [left, 0, 0, 0, 0, right, 0, 0, 0, 0];
    vi.spyOn(api, 'getStream').mockResolvedValue({ t_ms: [0, 1000], values: [row(0, 0), row(0.5, -0.2)] } as StreamData);
    render(<SceneReplay demo={demo([ten])} currentMs={1000} onSeek={vi.fn()} controls={false} />);
    await waitFor(() => {
      expect(screen.getByTestId('replay-left').textContent).toBe('0.50');
    });
    expect(screen.getByTestId('replay-right').textContent).toBe('-0.20');
    expect(screen.getByTestId('replay-readout').textContent).toContain('left shoulder pitch');
  });

  it('without a video its slider and Space move the page time', () => {
    vi.spyOn(api, 'getStream').mockResolvedValue(data);
    const seek = vi.fn();
    render(<SceneReplay demo={demo([joints])} currentMs={0} onSeek={seek} controls />);
    fireEvent.change(screen.getByTestId('replay-time'), { target: { value: '400' } });
    expect(seek).toHaveBeenLastCalledWith(400);
    fireEvent.keyDown(window, { key: ' ' });
    expect(screen.getByTestId('replay-play').getAttribute('aria-pressed')).toBe('true');
  });

  it('describes a recorded meshcat stream instead of joint values', () => {
    const get = vi.spyOn(api, 'getStream');
    const recorded = { ...joints, name: 'meshcat', kind: 'meshcat_poses', dim: 48 };
    render(<SceneReplay demo={demo([joints, recorded])} currentMs={0} onSeek={vi.fn()} controls={false} />);
    expect(screen.getByTestId('replay-readout').textContent).toContain('3 moving parts');
    expect(get).not.toHaveBeenCalled();
  });
});

describe('the replay stream', () => {
  it('is a recorded scene first, else the joints, and the method applies only then', () => {
    const recorded = { ...joints, name: 'meshcat', kind: 'meshcat_poses' };
    expect(replayStream(demo([joints, recorded]))?.name).toBe('meshcat');
    expect(replayStream(demo([joints]))?.name).toBe('joints');
    expect(replayStream(demo([{ ...joints, name: 'glove_pose', kind: 'glove_pose' }]))).toBeNull();
    expect(rnnMethod.appliesTo(demo([joints]))).toBe(true);
    expect(rnnMethod.appliesTo(demo([]))).toBe(false);
  });

  it('finds the sample at or before a time', () => {
    expect(sampleAt(data, -5)).toBe(0);
    expect(sampleAt(data, 499)).toBe(0);
    expect(sampleAt(data, 500)).toBe(1);
    expect(sampleAt(data, 5000)).toBe(2);
    expect(valuesAt(data, -5)).toEqual([-0.8, -0.8]);
    expect(valuesAt(data, 250)[0]).toBeCloseTo(-0.35);
    expect(valuesAt(data, 5000)).toEqual([0.8, -0.8]);
  });
});
