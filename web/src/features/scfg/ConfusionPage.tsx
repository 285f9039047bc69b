// A project's confusion matrix (/projects/:id/confusion?model=…): the newest
// recognition of each demonstration against its true action (the `action`
// label tier), with the failure column X, as the paper's Tables III and IV;
// and what the studio has associated with each object.
import { useEffect, useState } from 'react';
import { Link, useSearchParams } from 'react-router-dom';
import { api, type ModelSummary, type Project } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { AssociationList } from './AssociationList';
import { ConfusionTable } from './ConfusionTable';
import { type Association, type Confusion, scfgApi } from './api';

export function ConfusionPage({ projectId }: { projectId: string }) {
  const [search, setSearch] = useSearchParams();
  const [project, setProject] = useState<Project | null>(null);
  const [versions, setVersions] = useState<ModelSummary[] | null>(null);
  const [confusion, setConfusion] = useState<Confusion | null>(null);
  const [associations, setAssociations] = useState<Association[] | null>(null);
  const [error, setError] = useState<unknown>(null);
  const selected = search.get('model') ?? versions?.[0]?.id ?? null;

  useEffect(() => {
    api.getProject(projectId).then(setProject, setError);
    api.listModelsOfKind(projectId, 'scfg').then(setVersions, setError);
  }, [projectId]);

  useLoaded(selected ? () => Promise.all([scfgApi.getConfusion(projectId, selected), scfgApi.getAssociations(projectId, selected)]) : null, [projectId, selected], {
    onLoaded: ([c, a]) => {
      setError(null);
      setConfusion(c);
      setAssociations(a);
    },
    onError: setError,
  });

  return (
    <div className="page confusion-page">
      <nav className="breadcrumbs" aria-label="Breadcrumbs">
        <Link to="/">Projects</Link> › <Link to={`/projects/${encodeURIComponent(projectId)}`}>{project?.name ?? projectId}</Link> ›{' '}
        <Link to={`/projects/${encodeURIComponent(projectId)}/grammar`}>Action grammar</Link> › <span>Confusion matrix</span>
      </nav>
      <h1>Confusion matrix</h1>
      {versions?.length === 0 ? (
        <p className="muted">
          No grammar yet: write one on the <Link to={`/projects/${encodeURIComponent(projectId)}/grammar`}>grammar page</Link> and run recognition.
        </p>
      ) : null}
      {versions && versions.length > 0 ? (
        <label>
          Grammar{' '}
          <select
            data-testid="confusion-version"
            value={selected ?? ''}
            onChange={(e) => {
              setSearch({ model: e.target.value });
            }}
          >
            {versions.map((v) => (
              <option key={v.id} value={v.id}>
                v{v.version}
              </option>
            ))}
          </select>
        </label>
      ) : null}
      <ErrorMessage error={error} context="Loading the recognitions" />
      {confusion ? <ConfusionTable confusion={confusion} /> : null}
      {associations ? (
        <section className="card" aria-labelledby="learned-heading">
          <h2 id="learned-heading">What the studio has learned</h2>
          <AssociationList associations={associations} />
        </section>
      ) : null}
    </div>
  );
}
