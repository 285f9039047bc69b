// The side panel of the selected node: kind, state change, linguistic labels
// with counts, support, its parents and children, and where it occurs in the
// training data — each occurrence a link into the demonstration's editor at
// that span, with video frames at its start and end where there is video.
import { useState } from 'react';
import { Link } from 'react-router-dom';
import { api } from '../../../api/client';
import { formatClock } from '../../../shared/format';
import { formatProbability } from './graph';
import { KIND_NAMES, nodeSymbol, occurrenceHref, statesText, type AogGraph, type AogNode } from './model';
import { useDemonstrationNames } from './useDemonstrationNames';

interface Props {
  graph: AogGraph;
  node: AogNode;
  onSelect: (id: number | null) => void;
}

const SHOWN = 12;

/** A video frame that removes itself when there is none (no video, or no such time). */
function Frame({ demonstrationId, tMs, alt }: { demonstrationId: string; tMs: number; alt: string }) {
  const [failed, setFailed] = useState(false);
  if (failed) return null;
  return (
    <img
      className="occurrence-frame"
      data-testid="occurrence-frame"
      src={api.thumbnailUrl(demonstrationId, tMs, 160)}
      width={160}
      alt={alt}
      loading="lazy"
      onError={() => {
        setFailed(true);
      }}
    />
  );
}

function NodeButton({ graph, id, note, onSelect }: { graph: AogGraph; id: number; note?: string; onSelect: (id: number) => void }) {
  const n = graph.nodes.find((x) => x.id === id);
  const text = n ? `${nodeSymbol(n)}${n.label ? ` ${n.label}` : ''}` : `#${id}`;
  return (
    <button
      type="button"
      className="link"
      onClick={() => {
        onSelect(id);
      }}
    >
      {text}
      {note ? ` (${note})` : ''}
    </button>
  );
}

export function NodePanel({ graph, node, onSelect }: Props) {
  const [showAll, setShowAll] = useState(false);
  const occurrences = graph.occurrences.filter((o) => o.node === node.id);
  const names = useDemonstrationNames(occurrences.map((o) => o.demonstration_id));
  const children = graph.edges.filter((e) => e.from === node.id).sort((a, b) => (a.order ?? 0) - (b.order ?? 0));
  const parents = graph.edges.filter((e) => e.to === node.id);
  const shown = showAll ? occurrences : occurrences.slice(0, SHOWN);
  const states = statesText(node);

  return (
    <aside className="card node-panel" data-testid="node-panel" data-node-id={node.id} aria-label="Selected node">
      <div className="section-head">
        <h2>
          {nodeSymbol(node)} {node.root ? <span className="badge">root</span> : null}
        </h2>
        <button type="button" onClick={() => {
            onSelect(null);
          }} aria-label="Close the panel">
          ×
        </button>
      </div>
      <dl className="node-facts">
        <dt>Kind</dt>
        <dd data-testid="node-kind">{KIND_NAMES[node.kind]}</dd>
        <dt>State change</dt>
        <dd data-testid="node-states">{states ? states.replace('→', ' → ') : '—'}</dd>
        <dt>Support</dt>
        <dd data-testid="node-support">{node.support}</dd>
      </dl>
      <h3>Labels</h3>
      {node.labels.length ? (
        <ul className="node-labels" data-testid="node-labels">
          {node.labels.map((l) => (
            <li key={l.frame}>
              <span className="frame">{l.frame}</span> <span className="muted">×{l.count}</span>
            </li>
          ))}
        </ul>
      ) : (
        <p className="muted">No linguistic label.</p>
      )}
      {parents.length ? (
        <>
          <h3>Parents</h3>
          <ul className="node-links">
            {parents.map((e) => (
              <li key={`p${e.from}`}>
                <NodeButton graph={graph} id={e.from} onSelect={onSelect} note={e.probability !== null ? formatProbability(e.probability) : undefined} />
              </li>
            ))}
          </ul>
        </>
      ) : null}
      {children.length ? (
        <>
          <h3>{node.kind === 'or' ? 'Branches' : 'Children'}</h3>
          <ol className="node-links">
            {children.map((e) => (
              <li key={`c${e.to}`}>
                <NodeButton graph={graph} id={e.to} onSelect={onSelect} note={e.probability !== null ? formatProbability(e.probability) : undefined} />
              </li>
            ))}
          </ol>
        </>
      ) : null}
      <h3>Occurrences ({occurrences.length})</h3>
      {occurrences.length === 0 ? <p className="muted">No occurrences recorded for this node.</p> : null}
      <ul className="occurrences" data-testid="occurrences">
        {shown.map((o, i) => {
          const [a, b] = o.time_span_ms;
          const name = names.get(o.demonstration_id) ?? o.demonstration_id;
          return (
            <li key={`${o.demonstration_id}-${o.state_span[0]}-${i}`} data-testid="occurrence">
              <Link to={occurrenceHref(o)} data-testid="occurrence-link">
                {name}: s{o.state_span[0]} → s{o.state_span[1]}, {formatClock(a)}–{formatClock(b)}
              </Link>
              <div className="occurrence-frames">
                <Frame demonstrationId={o.demonstration_id} tMs={a} alt={`${name} at ${formatClock(a)}`} />
                <Frame demonstrationId={o.demonstration_id} tMs={b} alt={`${name} at ${formatClock(b)}`} />
              </div>
            </li>
          );
        })}
      </ul>
      {occurrences.length > SHOWN ? (
        <button type="button" onClick={() => {
            setShowAll((v) => !v);
          }}>
          {showAll ? 'Show fewer' : `Show all ${occurrences.length}`}
        </button>
      ) : null}
    </aside>
  );
}
