// Breadcrumbs (Projects › project › Models › vN) and the one-line facts of a
// model (metrics, parent), shared by the inspector and the compare page.
import type { ReactNode } from 'react';
import { Link } from 'react-router-dom';
import { api, type ModelSummary } from '../../../api/client';
import { plural } from '../../../shared/format';
import { useLoaded } from '../../../shared/hooks/useLoaded';
import { readMetrics, trainingCount } from './model';

export function ProjectCrumbs({ projectId, children }: { projectId: string; children: ReactNode }) {
  const name = useLoaded(() => api.getProject(projectId), [projectId]).data?.name ?? null;
  const pid = encodeURIComponent(projectId);
  return (
    <nav className="breadcrumbs" aria-label="Breadcrumbs">
      <Link to="/">Projects</Link> › <Link to={`/projects/${pid}`}>{name ?? projectId}</Link> ›{' '}
      <Link to={`/projects/${pid}/models`}>Models</Link> › {children}
    </nav>
  );
}

/** "4 states · 9 nodes · 2/3 labelled non-terminals · 3 demonstrations · refines v1" */
export function ModelFacts({ model, parentVersion }: { model: ModelSummary; parentVersion?: number | null }) {
  const m = readMetrics(model.metrics);
  const demos = trainingCount(model.training_data, m);
  const parts = [
    m.states !== null ? `${m.states} states` : null,
    m.nodes !== null ? `${m.nodes} nodes` : null,
    m.labelledNonterminals !== null
      ? `${m.labelledNonterminals}${m.nonterminals !== null ? `/${m.nonterminals}` : ''} labelled non-terminals`
      : null,
    demos !== null ? plural(demos, 'demonstration') : null,
  ].filter((p): p is string => p !== null);
  return (
    <p className="muted model-facts" data-testid="model-facts">
      {parts.join(' · ')}
      {model.parent_id ? (
        <>
          {' · refines '}
          <Link to={`/models/${encodeURIComponent(model.parent_id)}`}>{parentVersion ? `v${parentVersion}` : 'its parent'}</Link>
        </>
      ) : null}
      {' · '}created {new Date(model.created_at).toLocaleString()}
    </p>
  );
}
