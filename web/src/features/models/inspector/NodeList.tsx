// The graph as an outline: one button per node (depth-first from the root),
// selecting it as a tap on the graph does. Keyboard users, screen readers and
// browser tests reach every node here without hunting for pixels.
import { useMemo } from 'react';
import { outline, type GraphMarks } from './graph';
import { nodeSymbol, statesText, type AogGraph } from './model';

interface Props {
  graph: AogGraph;
  selected: number | null;
  highlighted: readonly number[];
  hidden: ReadonlySet<number>;
  marks?: GraphMarks | null;
  onSelect: (id: number) => void;
  testId?: string;
}

export function NodeList({ graph, selected, highlighted, hidden, marks, onSelect, testId = 'node-list' }: Props) {
  const rows = useMemo(() => {
    const byId = new Map(graph.nodes.map((n) => [n.id, n]));
    return outline(graph).flatMap(({ id, depth }) => {
      const n = byId.get(id);
      return n ? [{ n, depth }] : [];
    });
  }, [graph]);
  const matches = new Set(highlighted);

  return (
    <nav className="node-list" data-testid={testId} aria-label="Nodes">
      <ul>
        {rows.map(({ n, depth }) => {
          const mark = marks?.nodes.get(n.id)?.mark;
          const classes = [n.kind, matches.has(n.id) ? 'match' : '', hidden.has(n.id) ? 'folded' : '', mark ?? ''];
          return (
            <li key={n.id} style={{ paddingLeft: `${depth * 0.8}rem` }}>
              <button
                type="button"
                className={classes.filter(Boolean).join(' ')}
                data-node-id={n.id}
                data-testid="node-list-item"
                aria-pressed={selected === n.id}
                title={hidden.has(n.id) ? 'Hidden in a collapsed subtree; selecting it opens the subtree' : undefined}
                onClick={() => {
                  onSelect(n.id);
                }}
              >
                <span className="symbol">{nodeSymbol(n)}</span> {n.label ?? ''} <span className="muted">{statesText(n)}</span>
              </button>
            </li>
          );
        })}
      </ul>
    </nav>
  );
}
