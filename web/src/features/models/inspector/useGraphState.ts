// The view state of one drawn graph: collapsed nodes, the selection and the
// search, with what follows from them (hidden nodes, matches). A graph opens
// folded below depth 2 (`defaultCollapsed`); selecting a node inside a
// collapsed subtree opens the subtree.
import { useCallback, useMemo, useState } from 'react';
import { defaultCollapsed, hiddenNodes, matchNodes, revealNode, toggleCollapsed } from './graph';
import type { AogGraph } from './model';

const EMPTY: AogGraph = { nodes: [], edges: [], occurrences: [] };

export interface GraphState {
  collapsed: ReadonlySet<number>;
  hidden: ReadonlySet<number>;
  selected: number | null;
  query: string;
  matches: number[];
  select: (id: number | null) => void;
  toggle: (id: number) => void;
  /** Opens whatever hides these nodes. */
  reveal: (ids: readonly number[]) => void;
  expandAll: () => void;
  setQuery: (q: string) => void;
}

export function useGraphState(graph: AogGraph | null): GraphState {
  const g = graph ?? EMPTY;
  const [collapsed, setCollapsed] = useState<ReadonlySet<number>>(() => (graph ? defaultCollapsed(graph) : new Set()));
  // A graph that arrives (or changes) opens folded as a new one does.
  const [foldedFor, setFoldedFor] = useState(graph);
  if (graph !== foldedFor) {
    setFoldedFor(graph);
    setCollapsed(graph ? defaultCollapsed(graph) : new Set());
  }
  const [selected, setSelected] = useState<number | null>(null);
  const [query, setQuery] = useState('');
  const hidden = useMemo(() => hiddenNodes(g, collapsed), [g, collapsed]);
  const matches = useMemo(() => matchNodes(g, query), [g, query]);

  const reveal = useCallback(
    (ids: readonly number[]) => {
      setCollapsed((c) => {
        const stillHidden = hiddenNodes(g, c);
        if (!ids.some((id) => stillHidden.has(id))) return c;
        return ids.reduce<ReadonlySet<number>>((acc, id) => (stillHidden.has(id) ? revealNode(g, acc, id) : acc), c);
      });
    },
    [g],
  );
  const select = useCallback(
    (id: number | null) => {
      if (id !== null) reveal([id]);
      setSelected(id);
    },
    [reveal],
  );
  const toggle = useCallback(
    (id: number) => {
      setCollapsed((c) => toggleCollapsed(g, c, id));
    },
    [g],
  );
  const expandAll = useCallback(() => {
    setCollapsed(new Set());
  }, []);

  return { collapsed, hidden, selected, query, matches, select, toggle, reveal, expandAll, setQuery };
}
