// Comparing two models (/models/:id/compare/:other): the other (older) model
// on the left, this one on the right, marked from GET /models/{id}/diff —
// added green, removed red, relabelled orange (before → after), changed
// branch probabilities on the edges — and the differences as a list.
// Loaded lazily, like the inspector.
import { useMemo, useRef, type RefObject } from 'react';
import { Link } from 'react-router-dom';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { AogGraph, type AogGraphHandle } from './inspector/AogGraph';
import { diffLines, marksForModel, marksForOther, toModelDiff, type ModelDiff } from './inspector/diff';
import type { GraphMarks } from './inspector/graph';
import { ProjectCrumbs } from './inspector/ModelHeader';
import type { AogGraph as Graph } from './inspector/model';
import { modelApi } from './inspector/modelApi';
import { NodePanel } from './inspector/NodePanel';
import { useGraphState, type GraphState } from './inspector/useGraphState';
import { useModel } from './inspector/useModel';
import { ViewButtons } from './inspector/ViewButtons';
import './models.css';

interface SideProps {
  title: string;
  graph: Graph;
  marks: GraphMarks | null;
  state: GraphState;
  handle: RefObject<AogGraphHandle | null>;
  testId: string;
}

function CompareSide({ title, graph, marks, state, handle, testId }: SideProps) {
  const node = state.selected === null ? undefined : graph.nodes.find((n) => n.id === state.selected);
  return (
    <section className="compare-side" aria-label={title}>
      <div className="section-head">
        <h2>{title}</h2>
        <div className="buttons">
          <ViewButtons graph={handle} testIdPrefix={`${testId}-`} name={title} />
        </div>
      </div>
      <AogGraph
        ref={handle}
        testId={testId}
        label={title}
        graph={graph}
        collapsed={state.collapsed}
        marks={marks}
        selected={state.selected}
        highlighted={[]}
        onSelect={state.select}
        onToggle={state.toggle}
      />
      {node ? <NodePanel key={node.id} graph={graph} node={node} onSelect={state.select} /> : null}
    </section>
  );
}

export function ModelComparePage({ modelId, otherId }: { modelId: string; otherId: string }) {
  const after = useModel(modelId);
  const before = useModel(otherId);

  const afterState = useGraphState(after.graph);
  const beforeState = useGraphState(before.graph);
  const afterRef = useRef<AogGraphHandle>(null);
  const beforeRef = useRef<AogGraphHandle>(null);
  const loadDiff = modelApi.diff;

  const { data: diff, error: diffError } = useLoaded<ModelDiff>(
    loadDiff ? async () => toModelDiff(await loadDiff(modelId, otherId)) : null,
    [modelId, otherId, loadDiff],
  );

  const afterMarks = useMemo(() => (diff ? marksForModel(diff) : null), [diff]);
  const beforeMarks = useMemo(() => (diff ? marksForOther(diff) : null), [diff]);
  const lines = useMemo(() => (diff ? diffLines(diff, after.graph, before.graph) : []), [diff, after.graph, before.graph]);

  const error = after.error ?? before.error;
  if (error) return <ErrorMessage error={error} context="Loading the models" />;
  if (!after.model || !after.graph || !before.model || !before.graph) return <p className="muted">Loading the models…</p>;

  const show = (node: number | null, otherNode: number | null) => {
    afterState.select(node);
    beforeState.select(otherNode);
    setTimeout(() => {
      if (node !== null) afterRef.current?.fitTo([node]);
      if (otherNode !== null) beforeRef.current?.fitTo([otherNode]);
    }, 0);
  };

  const a = after.model;
  const b = before.model;
  return (
    <div className="page compare-page">
      <ProjectCrumbs projectId={a.project_id}>
        <span>
          v{b.version} → v{a.version}
        </span>
      </ProjectCrumbs>
      <h1 data-testid="compare-title">
        <Link to={`/models/${encodeURIComponent(b.id)}`}>v{b.version}</Link> →{' '}
        <Link to={`/models/${encodeURIComponent(a.id)}`}>v{a.version}</Link>
      </h1>
      <p className="legend">
        <span className="swatch added" /> added <span className="swatch removed" /> removed <span className="swatch relabelled" />{' '}
        relabelled <span className="swatch changed" /> branch probability changed (before → after)
      </p>
      {!loadDiff ? <p className="muted">This server cannot compare models yet; the two graphs are shown unmarked.</p> : null}
      <ErrorMessage error={diffError} context="Comparing the models" />
      <div className="compare-layout">
        <CompareSide title={`Before: v${b.version}`} graph={before.graph} marks={beforeMarks} state={beforeState} handle={beforeRef} testId="aog-graph-before" />
        <CompareSide title={`After: v${a.version}`} graph={after.graph} marks={afterMarks} state={afterState} handle={afterRef} testId="aog-graph-after" />
      </div>
      {diff ? (
        <section className="card" aria-labelledby="diff-heading">
          <h2 id="diff-heading">Differences ({lines.length})</h2>
          {lines.length === 0 ? <p className="muted">The two models have the same structure, labels and probabilities.</p> : null}
          <ul className="diff-list" data-testid="diff-list">
            {lines.map((l, i) => (
              <li key={i} className={l.kind} data-testid="diff-item" data-kind={l.kind}>
                <button
                  type="button"
                  className="link"
                  onClick={() => {
                    show(l.node, l.otherNode);
                  }}
                >
                  {l.text}
                </button>
              </li>
            ))}
          </ul>
        </section>
      ) : null}
    </div>
  );
}
