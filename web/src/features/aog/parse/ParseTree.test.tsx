// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen } from '@testing-library/react';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { fragments, fullTree } from './fixtures';
import { ParseTree } from './ParseTree';

afterEach(cleanup);

const times = [0, 1000, 2000, 3000, 4000];

describe('ParseTree', () => {
  it('draws one bracket per shown node with its kind, state span, label and confidence', () => {
    const onSeek = vi.fn();
    render(
      <ParseTree parse={{ trees: [fullTree], partial: false, states: [0, 1, 2, 3] }} granularity="primitive" durationMs={4000} stateTimes={times} currentMs={0} onSeek={onSeek} />,
    );
    const nodes = screen.getAllByTestId('parse-node');
    expect(nodes.map((n) => n.dataset.stateSpan)).toEqual(['0-1', '1-2', '2-3']);
    expect(nodes.every((n) => n.dataset.kind === 'terminal')).toBe(true);
    expect(nodes[2]?.textContent).toContain('?');
    expect(nodes[2]?.title).toContain('40% confident');
    expect(nodes[1]?.style.left).toBe('25%');
    expect(screen.queryByTestId('parse-partial')).toBeNull();
    const second = nodes[1];
    if (!second) throw new Error('no second bracket');
    fireEvent.click(second);
    expect(onSeek).toHaveBeenCalledWith(1000, 2000);
  });

  it('marks a partial parse and its unexplained stretch, and the question', () => {
    render(
      <ParseTree
        parse={{ trees: fragments, partial: true, states: [0, 1, 2, 3, 4] }}
        granularity="task"
        durationMs={4000}
        stateTimes={times}
        currentMs={0}
        question={{ state_span: [2, 3], time_span_ms: [2000, 3000], label: null, step: 2 }}
        onSeek={() => undefined}
      />,
    );
    expect(screen.getByTestId('parse-partial').textContent).toContain('partial parse: 3 fragments');
    const unknown = screen.getAllByTestId('parse-node').find((n) => n.dataset.kind === 'unknown');
    expect(unknown?.textContent).toContain('unexplained');
    expect(unknown?.className).toContain('asked');
    expect(screen.getByTestId('parse-question').dataset.stateSpan).toBe('2-3');
  });
});
