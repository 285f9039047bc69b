import { describe, expect, it } from 'vitest';
import { toAogGraph } from './model';
import { childOrderFix, type Box } from './order';

const n = (id: number, kind: string) => ({ id, kind, labels: [], support: 1, root: id === 0 });
const graph = toAogGraph({
  nodes: [n(0, 'and'), n(1, 'terminal'), n(2, 'terminal'), n(3, 'terminal'), n(4, 'and'), n(5, 'terminal'), n(6, 'and')],
  edges: [
    { from: 0, to: 1, order: 0 },
    { from: 0, to: 2, order: 1 },
    { from: 0, to: 3, order: 2 },
    { from: 4, to: 5, order: 0 },
    { from: 4, to: 1, order: 1 },
    { from: 6, to: 4, order: 0 },
    { from: 6, to: 0, order: 1 },
  ],
});

describe('And-children in sequence', () => {
  it('packs leaf children back in order within their span, keeping the gaps', () => {
    // Dagre put them 3, 1, 2 (widths 40, 60, 20; gaps 10 and 30).
    const boxes = new Map<number, Box>([
      [3, { x: 20, y: 100, w: 40 }],
      [1, { x: 80, y: 100, w: 60 }],
      [2, { x: 150, y: 100, w: 20 }],
    ]);
    // Node 1 has two parents (0 and 4), so nothing moves; hide 4's edge to it by hiding 4.
    expect(childOrderFix(graph, new Set(), boxes).size).toBe(0);
    const moved = childOrderFix(graph, new Set([4, 5]), boxes);
    // 1 (w 60) from 0 → 30; gap 10; 2 (w 20) → 80; gap 30; 3 (w 40) → 140.
    expect([...moved.entries()].sort()).toEqual([
      [1, 30],
      [2, 80],
      [3, 140],
    ]);
  });

  it('leaves children alone when in order, on different ranks, or not leaves', () => {
    const inOrder = new Map<number, Box>([
      [1, { x: 0, y: 0, w: 10 }],
      [2, { x: 20, y: 0, w: 10 }],
      [3, { x: 40, y: 0, w: 10 }],
    ]);
    expect(childOrderFix(graph, new Set([4, 5]), inOrder).size).toBe(0);
    const ranks = new Map<number, Box>([
      [1, { x: 40, y: 0, w: 10 }],
      [2, { x: 20, y: 50, w: 10 }],
      [3, { x: 0, y: 0, w: 10 }],
    ]);
    expect(childOrderFix(graph, new Set([4, 5]), ranks).size).toBe(0);
    // 6's children 4 and 0 have children of their own.
    const inner = new Map<number, Box>([
      [0, { x: 0, y: 0, w: 10 }],
      [4, { x: 40, y: 0, w: 10 }],
    ]);
    expect(childOrderFix(graph, new Set(), inner).size).toBe(0);
  });
});
