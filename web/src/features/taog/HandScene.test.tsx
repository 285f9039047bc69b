// @vitest-environment jsdom
import { cleanup, render, screen, waitFor } from '@testing-library/react';
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { glove } from './fixtures';
import { HandScene } from './HandScene';

// The three.js module, replaced: jsdom cannot run WebGL, the test checks what the scene is told.
const three = vi.hoisted(() => ({ show: vi.fn(), dispose: vi.fn(), create: vi.fn() }));
vi.mock('./handThree', () => ({ createHandRenderer: three.create }));

beforeEach(() => {
  three.show.mockReset();
  three.dispose.mockReset();
  three.create.mockReset().mockImplementation(() => ({ show: three.show, dispose: three.dispose }));
});
afterEach(() => {
  cleanup();
  vi.restoreAllMocks();
});

function withWebGL() {
  vi.spyOn(HTMLCanvasElement.prototype, 'getContext').mockImplementation(((kind: string) =>
    kind === 'webgl2' ? ({} as WebGL2RenderingContext) : null) as typeof HTMLCanvasElement.prototype.getContext);
}

describe('HandScene', () => {
  it('shows the frame nearest the current time with bones coloured by force, and disposes the scene', async () => {
    withWebGL();
    const { rerender, unmount } = render(<HandScene hand={glove.hand} force={glove.force} tMs={glove.t_ms} currentMs={0} />);
    await waitFor(() => {
      expect(three.show).toHaveBeenCalledTimes(1);
    });
    expect(three.create).toHaveBeenCalledWith(screen.getByTestId('glove-hand'), glove.hand);
    expect(three.show).toHaveBeenLastCalledWith(glove.hand.points[0], ['rgb(150, 158, 168)', 'rgb(150, 158, 168)'], expect.any(String));
    rerender(<HandScene hand={glove.hand} force={glove.force} tMs={glove.t_ms} currentMs={880} />);
    expect(screen.getByTestId('glove-hand').dataset.frame).toBe('9');
    expect(three.show).toHaveBeenLastCalledWith(glove.hand.points[9], ['rgb(150, 158, 168)', 'rgb(165, 0, 38)'], expect.any(String));
    unmount();
    expect(three.dispose).toHaveBeenCalledTimes(1);
  });

  it('says why when the scene cannot start, and does not load three.js without WebGL', async () => {
    withWebGL();
    three.create.mockImplementation(() => {
      throw new Error('Error creating WebGL context.');
    });
    render(<HandScene hand={glove.hand} force={glove.force} tMs={glove.t_ms} currentMs={0} />);
    expect((await screen.findByText(/could not start/)).textContent).toContain('Error creating WebGL context.');
    cleanup();
    three.create.mockClear();
    vi.spyOn(HTMLCanvasElement.prototype, 'getContext').mockReturnValue(null);
    render(<HandScene hand={glove.hand} force={glove.force} tMs={glove.t_ms} currentMs={0} />);
    expect(screen.getByTestId('glove-hand').textContent).toContain('needs WebGL');
    await new Promise((r) => setTimeout(r, 20));
    expect(three.create).not.toHaveBeenCalled();
  });
});
