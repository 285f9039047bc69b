// The AoG inspector (/models/:id): the learned And-Or graph drawn
// interactively, with a PCFG text tab. Loaded lazily (React.lazy in App) so
// Cytoscape is not part of the main bundle.
import { useState } from 'react';
import { Link } from 'react-router-dom';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { GraphInspector } from './inspector/GraphInspector';
import { ModelFacts, ProjectCrumbs } from './inspector/ModelHeader';
import { PcfgView } from './inspector/PcfgView';
import { useModel } from './inspector/useModel';
import './models.css';

type Tab = 'graph' | 'pcfg';

const TABS: { tab: Tab; label: string }[] = [
  { tab: 'graph', label: 'Graph' },
  { tab: 'pcfg', label: 'PCFG' },
];

export function ModelInspectorPage({ modelId }: { modelId: string }) {
  const { model, graph, error } = useModel(modelId);
  const [tab, setTab] = useState<Tab>('graph');

  if (error) {
    return (
      <div className="page">
        <ErrorMessage error={error} context="Loading the model" />
        <Link to="/">Back to the projects</Link>
      </div>
    );
  }
  if (!model || !graph) return <p className="muted">Loading the model…</p>;

  return (
    <div className="page inspector-page">
      <ProjectCrumbs projectId={model.project_id}>
        <span>v{model.version}</span>
      </ProjectCrumbs>
      <h1 data-testid="model-title">
        Model v{model.version} <span className="muted">({model.kind})</span>
      </h1>
      <ModelFacts model={model} />
      <div className="tabs" role="tablist" aria-label="Views">
        {TABS.map((t) => (
          <button
            key={t.tab}
            type="button"
            role="tab"
            aria-selected={tab === t.tab}
            data-testid={`tab-${t.tab}`}
            className={tab === t.tab ? 'active' : ''}
            onClick={() => {
              setTab(t.tab);
            }}
          >
            {t.label}
          </button>
        ))}
      </div>
      <div role="tabpanel">
        {tab === 'graph' ? (
          graph.nodes.length ? (
            <GraphInspector graph={graph} fileStem={`model-v${model.version}`} />
          ) : (
            <p className="muted">This model has no graph to draw.</p>
          )
        ) : (
          <PcfgView modelId={modelId} />
        )}
      </div>
    </div>
  );
}
