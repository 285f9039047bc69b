// A project's models (/projects/:id/models): the list with metrics, the
// Learn form (a learn-aog job followed to the end, after which the list is
// read again and the new model marked), soft delete, export links, and
// picking two models to compare.
import { useCallback, useState } from 'react';
import { Link } from 'react-router-dom';
import { api, type ModelSummary, type Project } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { LearnForm } from './LearnForm';
import { ModelTable } from './ModelTable';
import { OtherModels } from './OtherModels';
import { modelApi } from './inspector/modelApi';
import './models.css';

/** The two picked models as [newer, older] (the diff's {id} and `against`). */
function comparePair(models: ModelSummary[], picked: readonly string[]): [ModelSummary, ModelSummary] | null {
  const chosen = models.filter((m) => picked.includes(m.id)).sort((a, b) => b.version - a.version);
  const [newer, older] = chosen;
  return chosen.length === 2 && newer && older ? [newer, older] : null;
}

export function ModelsPage({ projectId }: { projectId: string }) {
  const [project, setProject] = useState<Project | null>(null);
  const [models, setModels] = useState<ModelSummary[] | null>(null);
  const [others, setOthers] = useState<ModelSummary[]>([]);
  const [error, setError] = useState<unknown>(null);
  const [actionError, setActionError] = useState<unknown>(null);
  const [newId, setNewId] = useState<string | null>(null);
  const [picked, setPicked] = useState<string[]>([]);

  useLoaded(() => api.getProject(projectId), [projectId], { onLoaded: setProject, onError: setError });

  // And-Or graphs in the table; the other methods' models listed under it.
  const { reload } = useLoaded(() => api.listAllModels(projectId), [projectId], {
    onLoaded: (all) => {
      const list = all.filter((m) => m.kind === 'aog');
      setModels(list);
      setOthers(all.filter((m) => m.kind !== 'aog').sort((a, b) => a.kind.localeCompare(b.kind) || b.version - a.version));
      setError(null);
      setPicked((p) => p.filter((id) => list.some((m) => m.id === id)));
    },
    onError: setError,
  });

  const onLearned = useCallback(
    (modelId: string | null) => {
      setNewId(modelId);
      reload();
    },
    [reload],
  );

  const deleteModel = modelApi.deleteModel;
  const onDelete = deleteModel
    ? (m: ModelSummary) => {
        if (!window.confirm(`Delete model v${m.version}? It leaves the list (a soft delete: the stored model is kept).`)) return;
        setActionError(null);
        deleteModel(m.id).then(reload, setActionError);
      }
    : null;

  const pair = models ? comparePair(models, picked) : null;
  const name = project?.name ?? projectId;
  const pid = encodeURIComponent(projectId);

  return (
    <div className="page models-page">
      <nav className="breadcrumbs" aria-label="Breadcrumbs">
        <Link to="/">Projects</Link> › <Link to={`/projects/${pid}`}>{name}</Link> › <span>Models</span>
      </nav>
      <h1 data-testid="models-title">Models of {name}</h1>
      <ErrorMessage error={error} context="Loading the models" />
      <LearnForm projectId={projectId} models={models ?? []} onLearned={onLearned} />
      <section aria-labelledby="models-heading">
        <div className="section-head">
          <h2 id="models-heading">Models</h2>
          <div className="compare-action">
            {pair ? (
              <Link
                to={`/models/${encodeURIComponent(pair[0].id)}/compare/${encodeURIComponent(pair[1].id)}`}
                data-testid="compare-link"
              >
                Compare v{pair[1].version} → v{pair[0].version}
              </Link>
            ) : (
              <span className="muted">Pick two models to compare them.</span>
            )}
          </div>
        </div>
        <ErrorMessage error={actionError} context="Deleting the model" />
        {models === null ? (
          error ? null : (
            <p className="muted">Loading…</p>
          )
        ) : (
          <ModelTable
            models={models}
            newId={newId}
            picked={picked}
            onPick={(id, on) => {
              setPicked((p) => (on ? [...p.filter((x) => x !== id), id].slice(-2) : p.filter((x) => x !== id)));
            }}
            onDelete={onDelete}
            exportUrl={modelApi.exportUrl}
          />
        )}
      </section>
      <OtherModels models={others} />
    </div>
  );
}
