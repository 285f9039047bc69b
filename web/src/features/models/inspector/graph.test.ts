import { describe, expect, it } from 'vitest';
import {
  childrenOf,
  descendantCount,
  hiddenNodes,
  matchNodes,
  nodeIdOf,
  outline,
  revealNode,
  rootsOf,
  terminalFrames,
  toElements,
  toggleCollapsed,
  type GraphMarks,
} from './graph';
import { nodeCaption, nodeSymbol, occurrenceHref, readMetrics, statesText, toAogGraph, trainingCount, type AogGraph } from './model';

// O0 → {A1 (p .75), T4 (p .25)}; A1 → [T3, T2]; A1's T2 is shared with O5 → T2; T4 alone.
const raw = {
  nodes: [
    { id: 0, kind: 'or', start_state: 0, end_state: 3, label: null, labels: [], support: 4, root: true },
    {
      id: 1,
      kind: 'and',
      start_state: 0,
      end_state: 3,
      label: 'FOLD [PART: left sleeve]',
      labels: [
        { frame: { verb: 'FOLD', args: [{ role: 'PART', value: 'left sleeve' }] }, count: 3 },
        { frame: { verb: 'TUCK', args: [] }, count: 1 },
      ],
      support: 3,
      root: false,
    },
    { id: 2, kind: 'terminal', start_state: 1, end_state: 3, label: null, labels: [], support: 3, root: false },
    { id: 3, kind: 'terminal', start_state: 0, end_state: 1, label: null, labels: [], support: 3, root: false },
    { id: 4, kind: 'terminal', start_state: 0, end_state: 3, label: null, labels: [], support: 1, root: false },
    { id: 5, kind: 'or', start_state: null, end_state: null, label: null, labels: [], support: 0, root: false },
    'junk',
  ],
  edges: [
    { from: 0, to: 1, order: null, probability: 0.75 },
    { from: 0, to: 4, order: null, probability: 0.25 },
    { from: 1, to: 2, order: 1, probability: null },
    { from: 1, to: 3, order: 0, probability: null },
    { from: 5, to: 2, order: null, probability: 1 },
    { from: 'x' },
  ],
  occurrences: [
    { node: 1, demonstration_id: 'd1', state_span: [0, 3], time_span_ms: [0, 5200] },
    { node: 1, demonstration_id: 'd2' },
  ],
};

const graph: AogGraph = toAogGraph(raw);

describe('reading the graph view', () => {
  it('keeps the well-formed nodes, edges and occurrences', () => {
    expect(graph.nodes.map((n) => n.id)).toEqual([0, 1, 2, 3, 4, 5]);
    expect(graph.edges).toHaveLength(5);
    expect(graph.occurrences).toEqual([{ node: 1, demonstration_id: 'd1', state_span: [0, 3], time_span_ms: [0, 5200] }]);
    expect(graph.nodes[1]?.labels).toEqual([
      { frame: 'FOLD [PART: left sleeve]', count: 3 },
      { frame: 'TUCK', count: 1 },
    ]);
    expect(toAogGraph({})).toEqual({ nodes: [], edges: [], occurrences: [] });
  });

  it('links an occurrence to its span in the editor', () => {
    expect(occurrenceHref({ node: 1, demonstration_id: 'd 1', state_span: [0, 3], time_span_ms: [120.4, 5200] })).toBe(
      '/demonstrations/d%201?start_ms=120&end_ms=5200',
    );
  });

  it('names nodes by label or symbol, with their states', () => {
    const [o0, a1, t2, , , o5] = graph.nodes;
    if (!o0 || !a1 || !t2 || !o5) throw new Error('missing nodes');
    expect(nodeSymbol(o0)).toBe('O0');
    expect(nodeSymbol(t2)).toBe('T2');
    expect(statesText(t2)).toBe('s1→s3');
    expect(statesText(o5)).toBe('');
    expect(nodeCaption(a1)).toBe('FOLD [PART: left sleeve]\ns0→s3');
    expect(nodeCaption(o0)).toBe('O0\ns0→s3');
    expect(nodeCaption(o5)).toBe('O5');
  });

  it('reads metrics and the training data size', () => {
    const m = readMetrics({ states: 4, nodes: 6, labelled_nonterminals: 1, nonterminals: 3, demonstrations: 2 });
    expect(m).toEqual({ states: 4, nodes: 6, labelledNonterminals: 1, nonterminals: 3, demonstrations: 2 });
    expect(readMetrics(null).states).toBeNull();
    expect(trainingCount([{}, {}, {}], m)).toBe(3);
    expect(trainingCount(undefined, m)).toBe(2);
  });
});

describe('structure and collapsing', () => {
  it('orders an And-node’s children by position', () => {
    expect(childrenOf(graph).get(1)).toEqual([3, 2]);
  });

  it('starts from the root and the nodes nothing points to', () => {
    expect(rootsOf(graph)).toEqual([0, 5]);
  });

  it('hides what only a collapsed node reaches, keeping shared nodes', () => {
    expect(hiddenNodes(graph, new Set())).toEqual(new Set());
    // T2 is also reached through O5, so only T3 disappears.
    expect(hiddenNodes(graph, new Set([1]))).toEqual(new Set([3]));
    expect(hiddenNodes(graph, new Set([0]))).toEqual(new Set([1, 3, 4]));
    expect(hiddenNodes(graph, new Set([0, 5]))).toEqual(new Set([1, 2, 3, 4]));
  });

  it('counts descendants and toggles only nodes with children', () => {
    expect(descendantCount(graph, 0)).toBe(4);
    expect(descendantCount(graph, 3)).toBe(0);
    const once = toggleCollapsed(graph, new Set(), 1);
    expect(once).toEqual(new Set([1]));
    expect(toggleCollapsed(graph, once, 1)).toEqual(new Set());
    expect(toggleCollapsed(graph, new Set(), 3)).toEqual(new Set());
  });
});

describe('the outline and revealing', () => {
  it('lists every node once, depth first, children in order', () => {
    expect(outline(graph)).toEqual([
      { id: 0, depth: 0 },
      { id: 1, depth: 1 },
      { id: 3, depth: 2 },
      { id: 2, depth: 2 },
      { id: 4, depth: 1 },
      { id: 5, depth: 0 },
    ]);
  });

  it('opens the collapsed ancestors of a node', () => {
    expect(revealNode(graph, new Set([0, 1, 5]), 3)).toEqual(new Set([5]));
    expect(revealNode(graph, new Set([0, 1, 5]), 2)).toEqual(new Set());
    expect(revealNode(graph, new Set([1]), 4)).toEqual(new Set([1]));
  });
});

describe('search', () => {
  it('matches labels, secondary labels, symbols and states, every word', () => {
    expect(matchNodes(graph, 'fold')).toEqual([1]);
    expect(matchNodes(graph, 'TUCK')).toEqual([1]);
    expect(matchNodes(graph, 'sleeve left')).toEqual([1]);
    expect(matchNodes(graph, 'o5')).toEqual([5]);
    expect(matchNodes(graph, 's1→s3')).toEqual([2]);
    expect(matchNodes(graph, '  ')).toEqual([]);
    expect(matchNodes(graph, 'unfold')).toEqual([]);
  });
});

describe('terminal thumbnails', () => {
  const withTimes = toAogGraph({
    ...raw,
    occurrences: [
      { node: 1, demonstration_id: 'd1', state_span: [0, 3], time_span_ms: [0, 5200] },
      { node: 3, demonstration_id: 'silent', state_span: [0, 1], time_span_ms: [0, 900] },
      { node: 3, demonstration_id: 'd1', state_span: [0, 1], time_span_ms: [0, 1200] },
      { node: 3, demonstration_id: 'd2', state_span: [0, 1], time_span_ms: [0, 1500] },
      { node: 2, demonstration_id: 'd1', state_span: [1, 3], time_span_ms: [1200, 5200] },
    ],
  });
  const url = (d: string, ms: number) => `${d}@${String(ms)}`;

  it('shows each terminal at the state it reaches, first occurrence with video', () => {
    const frames = terminalFrames(withTimes, new Set(['d1', 'd2']), url);
    // And-node 1 is no terminal; terminal 4 never occurs.
    expect([...frames.entries()].sort()).toEqual([
      [2, 'd1@5200'],
      [3, 'd1@1200'],
    ]);
    expect(terminalFrames(withTimes, new Set(), url).size).toBe(0);
  });

  it('draws a terminal with a picture as a captioned thumbnail', () => {
    const els = toElements(withTimes, { thumbnails: new Map([[3, 'd1@1200']]) });
    const t3 = els.find((e) => e.data.id === 'n3');
    expect(t3?.classes).toBe('terminal thumbnail');
    expect(t3?.data.thumbnail).toBe('d1@1200');
    expect(els.find((e) => e.data.id === 'n2')?.classes).toBe('terminal');
  });
});

describe('cytoscape elements', () => {
  it('draws every node and edge, probabilities on branches', () => {
    const els = toElements(graph);
    const nodes = els.filter((e) => e.group === 'nodes');
    const edges = els.filter((e) => e.group === 'edges');
    expect(nodes).toHaveLength(6);
    expect(edges).toHaveLength(5);
    const o0 = nodes.find((n) => n.data.id === 'n0');
    expect(o0?.classes).toBe('or root');
    expect(o0?.data.label).toBe('O0\ns0→s3');
    const branch = edges.find((e) => e.data.source === 'n0' && e.data.target === 'n1');
    expect(branch?.data.label).toBe('0.75');
    expect(branch?.classes).toBe('branch');
    const child = edges.find((e) => e.data.source === 'n1' && e.data.target === 'n3');
    expect(child?.data.label).toBe('1');
    expect(edges.find((e) => e.data.source === 'n1' && e.data.target === 'n2')?.data.label).toBe('2');
    expect(edges.find((e) => e.data.source === 'n5')?.data.label).toBe('1.00');
    expect(child?.classes).toBe('child');
    expect(nodeIdOf('n12')).toBe(12);
    expect(nodeIdOf('e1')).toBeNull();
  });

  it('leaves out collapsed subtrees and badges the collapsed node', () => {
    const els = toElements(graph, { collapsed: new Set([0]) });
    expect(els.filter((e) => e.group === 'nodes').map((n) => n.data.id)).toEqual(['n0', 'n2', 'n5']);
    expect(els.filter((e) => e.group === 'edges').map((e) => `${String(e.data.source)}->${String(e.data.target)}`)).toEqual(['n5->n2']);
    const o0 = els.find((e) => e.data.id === 'n0');
    expect(o0?.classes).toContain('collapsed');
    expect(o0?.data.label).toBe('O0\ns0→s3\n(+4)');
  });

  it('puts diff marks on nodes and changed probabilities on edges', () => {
    const marks: GraphMarks = {
      nodes: new Map([
        [4, { mark: 'added' as const }],
        [1, { mark: 'relabelled' as const, note: 'TUCK → FOLD [PART: left sleeve]' }],
      ]),
      edges: new Map([['0->1', '0.50 → 0.75']]),
    };
    const els = toElements(graph, { marks });
    expect(els.find((e) => e.data.id === 'n4')?.classes).toBe('terminal added');
    const a1 = els.find((e) => e.data.id === 'n1');
    expect(a1?.classes).toBe('and relabelled');
    expect(a1?.data.label).toContain('\nTUCK → FOLD [PART: left sleeve]');
    const e = els.find((x) => x.data.source === 'n0' && x.data.target === 'n1');
    expect(e?.data.label).toBe('0.50 → 0.75');
    expect(e?.classes).toBe('branch changed');
  });
});
