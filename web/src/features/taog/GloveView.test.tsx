// @vitest-environment jsdom
import { act, cleanup, fireEvent, render, screen, waitFor } from '@testing-library/react';
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { glove, labels } from './fixtures';
import { GloveView } from './GloveView';
import { mockFetch, must, type Answer } from './testing';

// jsdom has neither a 2d nor a WebGL canvas.
beforeEach(() => {
  vi.spyOn(HTMLCanvasElement.prototype, 'getContext').mockReturnValue(null);
});
afterEach(() => {
  cleanup();
  vi.restoreAllMocks();
  vi.unstubAllGlobals();
});

const answer: Answer = (method, path, body) => {
  if (method === 'GET' && path === '/api/v1/demonstrations/d1/glove') return { body: glove };
  if (method === 'GET' && path === '/api/v1/demonstrations/d1/labels') return { body: { items: labels, next_cursor: null } };
  if (method === 'PATCH' && path === '/api/v1/labels/T2') {
    const l = labels.find((x) => x.id === 'T2');
    return { body: { ...l, ...(body as object), revision: 2 } };
  }
  return undefined;
};

function tierIds(): (string | null)[] {
  return [...document.querySelectorAll('[data-testid^="glove-tier-"]')].map((t) => t.getAttribute('data-testid'));
}

describe('GloveView', () => {
  it('renders the two heat maps, the tiers present in order and the hand, which falls back without WebGL', async () => {
    const calls = mockFetch(answer);
    const { rerender } = render(<GloveView demonstrationId="d1" currentMs={420} onSeek={vi.fn()} />);
    const view = await screen.findByTestId('glove-view');
    await screen.findByTestId('glove-pose-heatmap');
    expect(screen.getByTestId('glove-force-heatmap')).toBeTruthy();
    await waitFor(() => {
      expect(tierIds()).toEqual(['glove-tier-events_taog', 'glove-tier-events', 'glove-tier-primitive']);
    });
    const hand = screen.getByTestId('glove-hand');
    expect(hand.dataset.frame).toBe('4');
    expect(hand.textContent).toContain('WebGL');
    rerender(<GloveView demonstrationId="d1" currentMs={860} onSeek={vi.fn()} />);
    expect(screen.getByTestId('glove-hand').dataset.frame).toBe('9');
    expect(screen.getByTestId('glove-time').textContent).toBe('0.9 / 1.0 s');
    expect(view.contains(screen.getByTestId('glove-pose-heatmap'))).toBe(true);
    // One fetch of the glove data, one of the labels.
    expect(calls.map((c) => c.path)).toEqual(['/api/v1/demonstrations/d1/glove', '/api/v1/demonstrations/d1/labels']);
  });

  it('colours a value alike on every tier', async () => {
    mockFetch(answer);
    render(<GloveView demonstrationId="d1" currentMs={0} onSeek={vi.fn()} />);
    await waitFor(() => {
      expect(tierIds()).toHaveLength(3);
    });
    const colour = (tier: string, value: string) =>
      screen.getByTestId(`glove-tier-${tier}`).querySelector<HTMLElement>(`[data-value="${value}"]`)?.style.background;
    expect(colour('events', 'e0')).toBe(colour('events_taog', 'e0'));
    expect(colour('events', 'e1')).toBe(colour('events_taog', 'e1'));
    expect(colour('events', 'e0')).not.toBe(colour('events', 'e1'));
    expect(colour('primitive', 'approach')).not.toBe(colour('primitive', 'grasp'));
  });

  it('seeks from the heat maps', async () => {
    mockFetch(answer);
    const onSeek = vi.fn();
    render(<GloveView demonstrationId="d1" currentMs={0} onSeek={onSeek} />);
    const force = await screen.findByTestId('glove-force-heatmap');
    // The default axis is 640 px over 1000 ms.
    fireEvent.mouseDown(must(force.querySelector<HTMLElement>('.glove-row-body')), { clientX: 320, button: 0 });
    fireEvent.mouseUp(window);
    expect(onSeek).toHaveBeenLastCalledWith(500);
  });

  it('plays from the current time frame by frame, Space pausing and resuming, and stops at the end', async () => {
    mockFetch(answer);
    const frames: FrameRequestCallback[] = [];
    vi.stubGlobal('requestAnimationFrame', (cb: FrameRequestCallback) => frames.push(cb));
    vi.stubGlobal('cancelAnimationFrame', () => {
      frames.length = 0;
    });
    const run = (now: number) => {
      act(() => {
        frames.shift()?.(now);
      });
    };
    const onSeek = vi.fn();
    render(<GloveView demonstrationId="d1" currentMs={200} onSeek={onSeek} />);
    const play = await screen.findByTestId('glove-play');
    fireEvent.click(play);
    expect(play.textContent).toBe('Pause');
    run(5000);
    run(5100);
    run(5350);
    expect(onSeek.mock.calls.map((c) => c[0] as number)).toEqual([200, 300, 550]);
    fireEvent.keyDown(window, { key: ' ' });
    expect(play.textContent).toBe('Play');
    expect(frames).toHaveLength(0);
    // Resuming starts from the page's time (the parent here never moved it from 200).
    fireEvent.keyDown(document.body, { key: ' ' });
    expect(play.textContent).toBe('Pause');
    run(0);
    run(700);
    run(900);
    expect(onSeek.mock.calls.slice(3).map((c) => c[0] as number)).toEqual([200, 900, 1000]);
    expect(play.textContent).toBe('Play');
    expect(frames).toHaveLength(0);
  });

  it('leaves Space alone when told to (a video timeline owns it)', async () => {
    mockFetch(answer);
    render(<GloveView demonstrationId="d1" currentMs={0} onSeek={vi.fn()} spaceKey={false} />);
    const play = await screen.findByTestId('glove-play');
    const event = new KeyboardEvent('keydown', { key: ' ', cancelable: true });
    window.dispatchEvent(event);
    expect(event.defaultPrevented).toBe(false);
    expect(play.textContent).toBe('Play');
    expect(screen.queryByText(/Space plays or pauses/)).toBeNull();
  });

  it('relabels through its tier and reloads the labels; a new labelsVersion reloads them too', async () => {
    const calls = mockFetch(answer);
    const onLabelsChanged = vi.fn();
    const { rerender } = render(<GloveView demonstrationId="d1" currentMs={0} onSeek={vi.fn()} onLabelsChanged={onLabelsChanged} />);
    await waitFor(() => {
      expect(tierIds()).toHaveLength(3);
    });
    const segment = screen.getByTestId('glove-tier-events_taog').querySelectorAll<HTMLElement>('[data-testid="glove-segment"]')[1];
    fireEvent.click(must(segment));
    // One select, on the tier of the selection.
    expect(screen.getAllByLabelText('Label of the selected segment')).toHaveLength(1);
    fireEvent.change(screen.getByLabelText('Label of the selected segment'), { target: { value: 'e4' } });
    await waitFor(() => {
      expect(screen.getByTestId('glove-status').textContent).toBe('events_taog: segment 2 relabelled e1 → e4 (Ctrl+Z undoes)');
    });
    await waitFor(() => {
      expect(calls.filter((c) => c.path.endsWith('/labels'))).toHaveLength(2);
    });
    const patch = calls.find((c) => c.method === 'PATCH');
    expect(onLabelsChanged).toHaveBeenCalledTimes(1);
    expect(patch?.headers.get('If-Match')).toBe('"1"');
    expect(patch?.body).toEqual({ value: 'e4' });
    rerender(<GloveView demonstrationId="d1" currentMs={0} onSeek={vi.fn()} labelsVersion={1} />);
    await waitFor(() => {
      expect(calls.filter((c) => c.path.endsWith('/labels'))).toHaveLength(3);
    });
  });

  it('says so when the demonstration has no glove data', async () => {
    mockFetch((_, path) => (path.endsWith('/labels') ? { body: { items: [], next_cursor: null } } : undefined));
    render(<GloveView demonstrationId="d1" currentMs={0} onSeek={vi.fn()} />);
    expect((await screen.findByTestId('glove-none')).textContent).toContain('no glove pose stream');
    expect(screen.queryByTestId('glove-pose-heatmap')).toBeNull();
    expect(screen.queryByTestId('error')).toBeNull();
  });
});
