// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen } from '@testing-library/react';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { activeRecordingId, RerunViewer, statusText, viewerInstalled, viewerSrc, watchRecording } from './RerunViewer';

afterEach(() => {
  cleanup();
  vi.useRealTimers();
  vi.unstubAllGlobals();
});

describe('viewerSrc', () => {
  it("opens the demonstration's recording by its absolute .rrd URL in the server's embed page", () => {
    const src = viewerSrc('http://127.0.0.1:8080', 'd/1');
    expect(src).toBe(`/rerun-embed.html?url=${encodeURIComponent('http://127.0.0.1:8080/api/v1/demonstrations/d%2F1/recording.rrd')}`);
    const url = new URL(src, 'http://127.0.0.1:8080');
    expect(url.searchParams.get('url')).toBe('http://127.0.0.1:8080/api/v1/demonstrations/d%2F1/recording.rrd');
  });
});

describe('activeRecordingId', () => {
  it('reads the viewer handle, and is null until a recording is open', () => {
    expect(activeRecordingId(undefined)).toBeNull();
    expect(activeRecordingId({})).toBeNull();
    expect(activeRecordingId({ rerunHandle: {} })).toBeNull();
    expect(activeRecordingId({ rerunHandle: { get_active_recording_id: () => undefined } })).toBeNull();
    expect(activeRecordingId({ rerunHandle: { get_active_recording_id: () => null } })).toBeNull();
    expect(activeRecordingId({ rerunHandle: { get_active_recording_id: () => '' } })).toBeNull();
    expect(activeRecordingId({ rerunHandle: { get_active_recording_id: () => 'rec-1' } })).toBe('rec-1');
  });

  it('calls the getter on the handle, and survives one that throws', () => {
    const handle = {
      id: 'rec-2',
      get_active_recording_id(this: { id: string }) {
        return this.id;
      },
    };
    expect(activeRecordingId({ rerunHandle: handle })).toBe('rec-2');
    const blocked = {
      get rerunHandle(): never {
        throw new DOMException('Blocked a frame', 'SecurityError');
      },
    };
    expect(activeRecordingId(blocked)).toBeNull();
  });
});

describe('statusText', () => {
  it('says what the viewer is doing', () => {
    expect(statusText('checking')).toBe('Loading the viewer…');
    expect(statusText('loading')).toBe('Loading the viewer…');
    expect(statusText('open')).toBe('Recording open');
    expect(statusText('missing')).toBe('The Rerun viewer is not installed here (run make rerun-viewer)');
  });
});

describe('watchRecording', () => {
  it('polls every 500 ms until a recording is open, then stops', () => {
    vi.useFakeTimers();
    let id: string | null = null;
    const read = vi.fn(() => ({ rerunHandle: { get_active_recording_id: () => id } }));
    const onOpen = vi.fn();
    watchRecording(read, onOpen);
    expect(read).toHaveBeenCalledTimes(1);
    vi.advanceTimersByTime(499);
    expect(read).toHaveBeenCalledTimes(1);
    vi.advanceTimersByTime(1);
    expect(read).toHaveBeenCalledTimes(2);
    id = 'rec';
    vi.advanceTimersByTime(500);
    expect(onOpen).toHaveBeenCalledExactlyOnceWith('rec');
    vi.advanceTimersByTime(5000);
    expect(read).toHaveBeenCalledTimes(3);
  });

  it('stops when told to', () => {
    vi.useFakeTimers();
    const read = vi.fn(() => undefined);
    const stop = watchRecording(read, vi.fn());
    vi.advanceTimersByTime(1000);
    expect(read).toHaveBeenCalledTimes(3);
    stop();
    vi.advanceTimersByTime(5000);
    expect(read).toHaveBeenCalledTimes(3);
  });
});

describe('viewerInstalled', () => {
  it('is false only on a 404, and asks with GET when HEAD is not allowed', async () => {
    const answer = (...statuses: number[]) => {
      const f = vi.fn<typeof fetch>();
      for (const s of statuses) f.mockResolvedValueOnce(new Response(null, { status: s }));
      return f;
    };
    expect(await viewerInstalled(answer(200))).toBe(true);
    expect(await viewerInstalled(answer(404))).toBe(false);
    const f = answer(405, 404);
    expect(await viewerInstalled(f)).toBe(false);
    expect(f.mock.calls.map((c) => [c[0], c[1]?.method])).toEqual([
      ['/rerun/index.html', 'HEAD'],
      ['/rerun/index.html', 'GET'],
    ]);
  });
});

describe('RerunViewer', () => {
  it('loads nothing until asked, then mounts the viewer once it is installed', async () => {
    const fetchMock = vi.fn<typeof fetch>(() => Promise.resolve(new Response(null, { status: 200 })));
    vi.stubGlobal('fetch', fetchMock);
    render(<RerunViewer demonstrationId="d1" />);
    expect(screen.queryByTestId('rerun-viewer')).toBeNull();
    expect(fetchMock).not.toHaveBeenCalled();
    fireEvent.click(screen.getByRole('button', { name: 'Show recording' }));
    expect(screen.getByTestId('rerun-status').textContent).toBe('Loading the viewer…');
    const frame = await screen.findByTestId('rerun-viewer');
    expect(frame.getAttribute('src')).toBe(viewerSrc(window.location.origin, 'd1'));
    fireEvent.click(screen.getByRole('button', { name: 'Hide recording' }));
    expect(screen.queryByTestId('rerun-viewer')).toBeNull();
    expect(screen.getByRole('button', { name: 'Show recording' })).toBeTruthy();
  });

  it('says so, and mounts no iframe, when the viewer is not installed', async () => {
    vi.stubGlobal('fetch', vi.fn<typeof fetch>(() => Promise.resolve(new Response(null, { status: 404 }))));
    render(<RerunViewer demonstrationId="d1" />);
    fireEvent.click(screen.getByRole('button', { name: 'Show recording' }));
    expect((await screen.findByText(/not installed/)).getAttribute('data-testid')).toBe('rerun-status');
    expect(screen.queryByTestId('rerun-viewer')).toBeNull();
  });
});
