// The inspector's graph tab: toolbar (search, fit, collapse/expand, PNG and
// SVG export), the drawn graph, the selected node's panel and the node list.
// Keys: "f" fits, "+" and "-" zoom, "/" focuses the search, Escape clears
// the selection.
import { useEffect, useMemo, useRef } from 'react';
import { api } from '../../../api/client';
import { AogGraph, type AogGraphHandle } from './AogGraph';
import { plural } from '../../../shared/format';
import { download } from './cytoscape';
import { inspectorCommand } from './keys';
import type { AogGraph as Graph } from './model';
import { NodeList } from './NodeList';
import { NodePanel } from './NodePanel';
import { terminalFrames } from './graph';
import { useDemonstrationsWithVideo } from './useDemonstrationNames';
import { useGraphState } from './useGraphState';
import { ViewButtons, ZOOM_STEP } from './ViewButtons';

interface Props {
  graph: Graph;
  /** The stem of exported file names, e.g. "model-v3". */
  fileStem: string;
}

export function GraphInspector({ graph, fileStem }: Props) {
  const state = useGraphState(graph);
  const { selected, select, matches, query, setQuery, collapsed, hidden, toggle, reveal, expandAll } = state;
  const graphRef = useRef<AogGraphHandle>(null);
  const searchRef = useRef<HTMLInputElement>(null);
  const node = selected === null ? undefined : graph.nodes.find((n) => n.id === selected);
  const hasChildren = selected !== null && graph.edges.some((e) => e.from === selected);
  const withVideo = useDemonstrationsWithVideo(graph.occurrences.map((o) => o.demonstration_id));
  // Drawn once it is known which terminals have a picture, so the layout
  // (and the teacher's zoom) is not redone when the pictures arrive.
  const thumbnails = useMemo(
    () => (withVideo ? terminalFrames(graph, withVideo, (d, ms) => api.thumbnailUrl(d, ms, 128)) : null),
    [graph, withVideo],
  );

  useEffect(() => {
    const onKey = (e: KeyboardEvent) => {
      const command = inspectorCommand(e);
      if (!command) return;
      e.preventDefault();
      if (command === 'fit') graphRef.current?.fit();
      else if (command === 'zoom-in') graphRef.current?.zoomBy(ZOOM_STEP);
      else if (command === 'zoom-out') graphRef.current?.zoomBy(1 / ZOOM_STEP);
      else if (command === 'search') searchRef.current?.focus();
      else select(null);
    };
    window.addEventListener('keydown', onKey);
    return () => {
      window.removeEventListener('keydown', onKey);
    };
  }, [select]);

  const fitToMatches = () => {
    if (!matches.length) return;
    reveal(matches);
    // After the reveal has been drawn (and laid out) again.
    setTimeout(() => graphRef.current?.fitTo(matches), 0);
  };

  const exportPng = () => {
    const blob = graphRef.current?.png();
    if (blob) download(blob, `${fileStem}.png`);
  };
  const exportSvg = () => {
    const svg = graphRef.current?.svg();
    if (svg) download(new Blob([svg], { type: 'image/svg+xml' }), `${fileStem}.svg`);
  };

  return (
    <div className="graph-inspector">
      <div className="inspector-toolbar" role="toolbar" aria-label="Graph">
        <input
          ref={searchRef}
          type="search"
          placeholder="Search labels (/)"
          aria-label="Search nodes"
          data-testid="node-search"
          value={query}
          onChange={(e) => {
            setQuery(e.target.value);
          }}
          onKeyDown={(e) => {
            if (e.key === 'Enter') fitToMatches();
            else if (e.key === 'Escape') {
              setQuery('');
              e.currentTarget.blur();
            }
          }}
        />
        <span className="muted" data-testid="search-count" aria-live="polite">
          {query.trim() ? plural(matches.length, 'match', 'matches') : ''}
        </span>
        <ViewButtons graph={graphRef} />
        <button
          type="button"
          data-testid="toggle-collapse"
          disabled={!hasChildren}
          title="Collapse or expand the selected node’s subtree (or double-click it)"
          onClick={() => {
            if (selected !== null) toggle(selected);
          }}
        >
          {selected !== null && collapsed.has(selected) ? 'Expand' : 'Collapse'}
        </button>
        <button type="button" data-testid="expand-all" disabled={collapsed.size === 0} onClick={expandAll}>
          Expand all
        </button>
        <button type="button" data-testid="export-png" onClick={exportPng}>
          PNG
        </button>
        <button type="button" data-testid="export-svg" onClick={exportSvg}>
          SVG
        </button>
      </div>
      <div className="inspector-layout">
        {thumbnails ? (
          <AogGraph
            ref={graphRef}
            graph={graph}
            collapsed={collapsed}
            selected={selected}
            highlighted={matches}
            onSelect={select}
            onToggle={toggle}
            thumbnails={thumbnails}
          />
        ) : (
          <p className="muted aog-graph-loading">Drawing the graph…</p>
        )}
        <div className="inspector-side">
          {node ? <NodePanel key={node.id} graph={graph} node={node} onSelect={select} /> : <p className="muted">Click a node to see its labels and occurrences. Double-click collapses it.</p>}
          <details open className="card">
            <summary>Nodes ({graph.nodes.length})</summary>
            <NodeList graph={graph} selected={selected} highlighted={matches} hidden={hidden} onSelect={select} />
          </details>
        </div>
      </div>
    </div>
  );
}
