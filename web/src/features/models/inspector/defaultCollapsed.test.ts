import { describe, expect, it } from 'vitest';
import { defaultCollapsed, FIRST_VIEW_NODES, hiddenNodes, rootsOf } from './graph';
import type { AogEdge, AogGraph, AogNode } from './model';

/** A generated And-Or graph like the learned ones: a root Or over `branches` And-sequences, each of And-pairs down to terminals. */
function generated(total: number, branches: number): AogGraph {
  const nodes: AogNode[] = [];
  const edges: AogEdge[] = [];
  const add = (kind: AogNode['kind'], root = false) => {
    const id = nodes.length;
    nodes.push({ id, kind, start: 0, end: 1, label: null, labels: [], support: 1, root });
    return id;
  };
  const root = add('or', true);
  // Binary And-trees under each branch until the node budget is spent.
  const open: number[] = [];
  for (let b = 0; b < branches && nodes.length < total; b++) {
    const and = add('and');
    edges.push({ from: root, to: and, order: b, probability: 1 / branches });
    open.push(and);
  }
  while (open.length && nodes.length + 2 <= total) {
    const parent = open.shift();
    if (parent === undefined) break;
    for (let k = 0; k < 2; k++) {
      const child = add(nodes.length + 2 < total ? 'and' : 'terminal');
      edges.push({ from: parent, to: child, order: k, probability: null });
      open.push(child);
    }
  }
  for (const n of nodes) if (!edges.some((e) => e.from === n.id) && n.kind === 'and') n.kind = 'terminal';
  return { nodes, edges, occurrences: [] };
}

const visible = (g: AogGraph, collapsed: ReadonlySet<number>) => g.nodes.length - hiddenNodes(g, collapsed).size;

describe('defaultCollapsed', () => {
  it('opens a small graph whole', () => {
    const g = generated(10, 3);
    expect(defaultCollapsed(g).size).toBe(0);
  });

  it.each([
    [50, 4],
    [200, 6],
    [1000, 12],
    [1000, 80],
  ])('shows at most %i nodes of a %i-node graph with %i branches, the root among them', (total, branches) => {
    const g = generated(total, branches);
    expect(g.nodes.length).toBeGreaterThan(total - 3);
    const folded = defaultCollapsed(g);
    expect(visible(g, folded)).toBeLessThanOrEqual(FIRST_VIEW_NODES);
    for (const r of rootsOf(g)) expect(hiddenNodes(g, folded).has(r)).toBe(false);
  });

  it('folds at depth 2 when that is few enough: the root, its branches and their children show', () => {
    const g = generated(200, 6);
    const folded = defaultCollapsed(g);
    // root + 6 branches + 12 grandchildren
    expect(visible(g, folded)).toBe(19);
  });
});
