// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen, within } from '@testing-library/react';
import { MemoryRouter } from 'react-router-dom';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { api, type Demonstration } from '../../../api/client';
import { GraphInspector } from './GraphInspector';
import { toAogGraph } from './model';

// Cytoscape needs a canvas; the drawn graph is stood in for by a list of what it would draw.
vi.mock('./AogGraph', () => ({
  AogGraph: (p: { selected: number | null; highlighted: readonly number[]; collapsed: ReadonlySet<number> }) => (
    <div data-testid="aog-graph" data-selected={p.selected ?? ''} data-highlighted={p.highlighted.join(',')} data-collapsed={[...p.collapsed].join(',')} />
  ),
}));
vi.mock('./cytoscape', () => ({ download: vi.fn() }));

const graph = toAogGraph({
  nodes: [
    { id: 0, kind: 'or', start_state: 0, end_state: 2, label: null, labels: [], support: 2, root: true },
    {
      id: 1,
      kind: 'and',
      start_state: 0,
      end_state: 2,
      label: 'FOLD [PART: left sleeve]',
      labels: [{ frame: { verb: 'FOLD', args: [{ role: 'PART', value: 'left sleeve' }] }, count: 2 }],
      support: 2,
      root: false,
    },
    { id: 2, kind: 'terminal', start_state: 0, end_state: 1, label: null, labels: [], support: 2, root: false },
  ],
  edges: [
    { from: 0, to: 1, probability: 1 },
    { from: 1, to: 2, order: 0 },
  ],
  occurrences: [{ node: 1, demonstration_id: 'd1', state_span: [0, 2], time_span_ms: [1500, 4200] }],
});

/** Renders the inspector and waits for its graph (drawn once it is known which demonstrations have video). */
async function renderInspector() {
  vi.spyOn(api, 'getDemonstration').mockResolvedValue({ id: 'd1', name: 'fold 1' } as Demonstration);
  render(
    <MemoryRouter>
      <GraphInspector graph={graph} fileStem="model-v1" />
    </MemoryRouter>,
  );
  await screen.findByTestId('aog-graph');
}

const listButton = (id: number) => within(screen.getByTestId('node-list')).getByText((_, el) => el?.getAttribute('data-node-id') === String(id));

afterEach(() => {
  cleanup();
  vi.restoreAllMocks();
});

describe('GraphInspector', () => {
  it('shows a node picked in the node list: kind, states, labels, support, occurrences', async () => {
    await renderInspector();
    expect(screen.queryByTestId('node-panel')).toBeNull();
    fireEvent.click(listButton(1));
    const panel = screen.getByTestId('node-panel');
    expect(screen.getByTestId('aog-graph').dataset.selected).toBe('1');
    expect(within(panel).getByTestId('node-kind').textContent).toBe('And-node');
    expect(within(panel).getByTestId('node-states').textContent).toBe('s0 → s2');
    expect(within(panel).getByTestId('node-support').textContent).toBe('2');
    expect(within(panel).getByTestId('node-labels').textContent).toContain('FOLD [PART: left sleeve]');
    const link = within(panel).getByTestId('occurrence-link');
    expect(link.getAttribute('href')).toBe('/demonstrations/d1?start_ms=1500&end_ms=4200');
    expect(await within(panel).findByText(/^fold 1: s0 → s2/)).toBeTruthy();
    const frames = within(panel).getAllByTestId('occurrence-frame');
    expect(frames.map((f) => f.getAttribute('src'))).toEqual([
      '/api/v1/demonstrations/d1/media/video/thumbnail?t_ms=1500&width=160',
      '/api/v1/demonstrations/d1/media/video/thumbnail?t_ms=4200&width=160',
    ]);
    const [first] = frames;
    if (first) fireEvent.error(first);
    expect(within(panel).getAllByTestId('occurrence-frame')).toHaveLength(1);
  });

  it('clears the selection with Escape, but not while typing in the search', async () => {
    await renderInspector();
    fireEvent.click(listButton(2));
    expect(screen.getByTestId('node-panel')).toBeTruthy();
    fireEvent.keyDown(screen.getByTestId('node-search'), { key: 'Escape' });
    expect(screen.getByTestId('node-panel')).toBeTruthy();
    fireEvent.keyDown(window, { key: 'Escape' });
    expect(screen.queryByTestId('node-panel')).toBeNull();
  });

  it('highlights search matches', async () => {
    await renderInspector();
    fireEvent.change(screen.getByTestId('node-search'), { target: { value: 'sleeve' } });
    expect(screen.getByTestId('search-count').textContent).toBe('1 match');
    expect(screen.getByTestId('aog-graph').dataset.highlighted).toBe('1');
    expect(listButton(1).className).toContain('match');
  });

  it('collapses the selected node and opens it again when a hidden node is picked', async () => {
    await renderInspector();
    fireEvent.click(listButton(0));
    fireEvent.click(screen.getByTestId('toggle-collapse'));
    expect(screen.getByTestId('aog-graph').dataset.collapsed).toBe('0');
    expect(listButton(2).className).toContain('folded');
    expect(screen.getByTestId('toggle-collapse').textContent).toBe('Expand');
    fireEvent.click(listButton(2));
    expect(screen.getByTestId('aog-graph').dataset.collapsed).toBe('');
    expect(screen.getByTestId('node-panel').dataset.nodeId).toBe('2');
  });
});
