// @vitest-environment jsdom
import { cleanup, render, screen } from '@testing-library/react';
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { recognition } from './fixtures';
import { RecognitionTiers } from './RecognitionTiers';

// jsdom has no 2d canvas (and says so on stderr): the tiers must draw nothing then.
beforeEach(() => {
  vi.spyOn(HTMLCanvasElement.prototype, 'getContext').mockReturnValue(null);
});
afterEach(() => {
  cleanup();
  vi.restoreAllMocks();
});

const xOf = (ms: number) => ms / 10;

describe('RecognitionTiers', () => {
  it('draws three tiers: the heat map canvas, the path and the prefix chart', () => {
    const { container } = render(<RecognitionTiers recognition={recognition} xOf={xOf} widthPx={300} />);
    expect([...container.children].map((c) => c.getAttribute('data-testid'))).toEqual(['tier-detectors', 'tier-path', 'tier-prefix']);
    expect([...container.children].every((c) => c.classList.contains('tier'))).toBe(true);
    const canvas = screen.getByTestId('tier-detectors').querySelector('canvas');
    expect(canvas?.width).toBe(300);
    expect(canvas?.style.width).toBe('300px');
    expect(screen.getByTestId('tier-detectors').textContent).toContain('contact');
    expect(screen.getByTestId('tier-detectors').title).toContain('outlined');
  });

  it('fills every cell and outlines the path cells on a 2d canvas', () => {
    const calls = { fill: 0, stroke: 0 };
    const ctx = {
      setTransform: vi.fn(),
      clearRect: vi.fn(),
      fillRect: () => { calls.fill++; },
      strokeRect: () => { calls.stroke++; },
      fillStyle: '',
      strokeStyle: '',
      lineWidth: 1,
    };
    vi.spyOn(HTMLCanvasElement.prototype, 'getContext').mockReturnValue(ctx as unknown as CanvasRenderingContext2D);
    render(<RecognitionTiers recognition={recognition} xOf={xOf} widthPx={300} />);
    expect(calls).toEqual({ fill: 12 * 7, stroke: 11 });
    expect(ctx.setTransform).toHaveBeenCalledWith(1, 0, 0, 1, 0, 0);
  });

  it('caps the canvas at 8192 px and stretches it over the timeline', () => {
    render(<RecognitionTiers recognition={recognition} xOf={xOf} widthPx={20000} />);
    const canvas = screen.getByTestId('tier-detectors').querySelector('canvas');
    expect(canvas?.width).toBe(8192);
    expect(canvas?.style.width).toBe('20000px');
  });

  it('renders the path segments with their terminal, place and time', () => {
    render(<RecognitionTiers recognition={recognition} xOf={xOf} widthPx={300} />);
    const segments = [...screen.getByTestId('tier-path').querySelectorAll<HTMLElement>('.path-segment')];
    expect(segments.map((s) => s.dataset.terminal)).toEqual(['aobj', 'SKIP', 'contact', 'abox', 'lobj', 'ogone']);
    expect(segments[0]?.title).toBe('aobj 0.0–1.5 s');
    expect(segments[2]?.style.left).toBe('175px');
    expect(segments[2]?.style.width).toBe('25px');
    expect(segments[1]?.classList.contains('skip')).toBe(true);
    expect(segments[0]?.style.background).not.toBe(segments[2]?.style.background);
  });

  it('draws one polyline per action and a legend with the recognised action bold', () => {
    render(<RecognitionTiers recognition={recognition} xOf={xOf} widthPx={300} />);
    const tier = screen.getByTestId('tier-prefix');
    const lines = [...tier.querySelectorAll('polyline')];
    expect(lines.map((l) => l.getAttribute('data-action'))).toEqual(['NEXTBOX', 'DROP', 'PLACE']);
    // 11 steps where some action has a prefix; PLACE's null prefixes are probability 0 (the bottom, y 53).
    expect(lines[1]?.getAttribute('points')?.split(' ')).toHaveLength(11);
    expect(lines[2]?.getAttribute('points')?.split(' ')[5]).toBe('150.0,53.0');
    expect(lines[1]?.getAttribute('points')?.startsWith('25.0,')).toBe(true);
    const legend = tier.querySelectorAll('.scfg-legend li');
    expect([...legend].map((l) => l.textContent)).toEqual(['NEXTBOX', 'DROP', 'PLACE']);
    expect(tier.querySelector('.scfg-legend strong')?.textContent).toBe('DROP');
  });
});
