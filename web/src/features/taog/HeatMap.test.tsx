// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen } from '@testing-library/react';
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { glove } from './fixtures';
import { HeatMap } from './HeatMap';

beforeEach(() => {
  vi.spyOn(HTMLCanvasElement.prototype, 'getContext').mockReturnValue(null);
});
afterEach(() => {
  cleanup();
  vi.restoreAllMocks();
});

const axis = { endMs: 1000, widthPx: 200 };

function body(testId: string): HTMLElement {
  const el = screen.getByTestId(testId).querySelector<HTMLElement>('.glove-row-body');
  if (!el) throw new Error('no body');
  return el;
}

describe('HeatMap', () => {
  it('seeks where it is clicked and follows a drag until the button is released', () => {
    const onSeek = vi.fn();
    render(<HeatMap testId="hm" kind="pose" title="Pose" channels={glove.pose} tMs={glove.t_ms} axis={axis} currentMs={0} onSeek={onSeek} />);
    fireEvent.mouseDown(body('hm'), { clientX: 50, button: 0 });
    expect(onSeek).toHaveBeenLastCalledWith(250);
    fireEvent.mouseMove(window, { clientX: 100 });
    expect(onSeek).toHaveBeenLastCalledWith(500);
    fireEvent.mouseMove(window, { clientX: 500 });
    expect(onSeek).toHaveBeenLastCalledWith(1000);
    fireEvent.mouseUp(window);
    fireEvent.mouseMove(window, { clientX: 20 });
    expect(onSeek).toHaveBeenCalledTimes(3);
    fireEvent.mouseDown(body('hm'), { clientX: 20, button: 2 });
    expect(onSeek).toHaveBeenCalledTimes(3);
  });

  it('puts the cursor at the current time and names the channel under the pointer', () => {
    render(<HeatMap testId="hm" kind="pose" title="Pose" channels={glove.pose} tMs={glove.t_ms} axis={axis} currentMs={300} onSeek={vi.fn()} />);
    expect(screen.getByTestId('glove-cursor').style.left).toBe('60px');
    expect(body('hm').title).toContain('6 channels');
    // Pose rows are 4 px: y 13 is the fourth channel; x 40 is 200 ms, frame 2.
    fireEvent.mouseMove(body('hm'), { clientX: 40, clientY: 13 });
    expect(body('hm').title).toBe(`thumb_prox_roll: ${Math.sin(2 + 3).toFixed(2)} rad at 0.2 s`);
    expect(screen.getByTestId('hm-readout').textContent).toBe(body('hm').title);
    expect(screen.getByTestId('hm').querySelector('.glove-row-name')?.textContent).toBe('Posewristthumb');
  });

  it('fills one cell per channel and frame on a 2d canvas', () => {
    const fills: { style: string; x: number; y: number }[] = [];
    const ctx = {
      setTransform: vi.fn(),
      clearRect: vi.fn(),
      fillStyle: '',
      fillRect(x: number, y: number) {
        fills.push({ style: this.fillStyle, x, y });
      },
    };
    vi.spyOn(HTMLCanvasElement.prototype, 'getContext').mockReturnValue(ctx as unknown as CanvasRenderingContext2D);
    render(<HeatMap testId="hf" kind="force" title="Force" channels={glove.force} tMs={glove.t_ms} axis={axis} currentMs={0} onSeek={vi.fn()} />);
    expect(fills).toHaveLength(4 * 10);
    // Force rows are 5 px; channel 3 is all 1 (the darkest colour), channel 1 all 0 (white).
    expect(fills.filter((f) => f.y === 15).every((f) => f.style === 'rgb(60, 0, 20)')).toBe(true);
    expect(fills.filter((f) => f.y === 5).every((f) => f.style === 'rgb(255, 255, 255)')).toBe(true);
    expect(fills.filter((f) => f.y === 0).map((f) => f.x)).toEqual([0, 20, 40, 60, 80, 100, 120, 140, 160, 180]);
  });
});
