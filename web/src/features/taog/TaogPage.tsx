// A project's temporal And-Or grammars (/projects/:id/taog): unsupervised
// segmentation of its glove demonstrations (the `events` tier), T-AOG
// learning from those labels with annealed refinement (the `events_taog`
// tier), the learned and imported grammars with links to the inspector, and
// importing jAOG's grammar and corpus files.
import { useCallback, useEffect, useMemo, useState, type SyntheticEvent } from 'react';
import { Link } from 'react-router-dom';
import { api, type Demonstration, type JobRequest, type ModelSummary, type Project } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { JobProgress } from '../../shared/JobProgress';
import { isFinished, useJob } from '../../shared/hooks/useJob';
import { jobSummary } from './taogSummary';
import { taogApi } from './api';

type Features = 'force_vectors' | 'pose' | 'force';

const FEATURES: { value: Features; label: string }[] = [
  { value: 'force_vectors', label: 'pose and force (force vectors)' },
  { value: 'force', label: 'force only' },
  { value: 'pose', label: 'pose only' },
];

interface TaogMetrics {
  loglik?: number;
  parsed?: number;
  total?: number;
  and_nodes?: number;
  or_nodes?: number;
  rules?: number;
}

async function readFile(input: HTMLInputElement | null): Promise<string | undefined> {
  const file = input?.files?.[0];
  return file ? file.text() : undefined;
}

export function TaogPage({ projectId }: { projectId: string }) {
  const [project, setProject] = useState<Project | null>(null);
  const [models, setModels] = useState<ModelSummary[] | null>(null);
  const [error, setError] = useState<unknown>(null);
  const [features, setFeatures] = useState<Features>('force_vectors');
  const [k, setK] = useState(5);
  const [nMax, setNMax] = useState(200);
  const [seed, setSeed] = useState(2018);
  const [refine, setRefine] = useState(true);
  const [jobId, setJobId] = useState<string | null>(null);
  const [imported, setImported] = useState<string | null>(null);
  const [generation, setGeneration] = useState(0);
  const [gloves, setGloves] = useState<Demonstration[] | null>(null);
  const [only, setOnly] = useState('');
  const job = useJob(jobId, () => {
    setGeneration((g) => g + 1);
  });
  const running = jobId !== null && !isFinished(job);

  useEffect(() => {
    api.getProject(projectId).then(setProject, setError);
    api.listAllDemonstrations(projectId).then((all) => {
      setGloves(all.filter((d) => d.streams.some((s) => s.name === 'glove_pose')));
    }, setError);
  }, [projectId]);
  // The paper learns per bottle: a name filter picks the demonstrations the jobs use.
  const selected = useMemo(() => {
    const needle = only.trim().toLowerCase();
    return (gloves ?? []).filter((d) => !needle || d.name.toLowerCase().includes(needle));
  }, [gloves, only]);
  useEffect(() => {
    api.listModelsOfKind(projectId, 'taog').then(setModels, setError);
  }, [projectId, generation]);

  const start = useCallback(
    async (kind: 'segment-glove' | 'learn-taog') => {
      setError(null);
      const common = only.trim() ? { demonstration_ids: selected.map((d) => d.id) } : {};
      const request: JobRequest =
        kind === 'segment-glove'
          ? { kind, project_id: projectId, config: { features, k, n_max: nMax, seed, ...common } }
          : { kind, project_id: projectId, config: { features, seed, refine, ...common } };
      try {
        const j = await api.createJob(request);
        setJobId(j.id);
      } catch (e) {
        setError(e);
      }
    },
    [features, k, nMax, seed, refine, projectId, only, selected],
  );

  const onImport = async (e: SyntheticEvent<HTMLFormElement>) => {
    e.preventDefault();
    const form = e.currentTarget;
    setError(null);
    setImported(null);
    try {
      const field = (name: string) => form.elements.namedItem(name) as HTMLInputElement | null;
      const files = {
        grammar: await readFile(field('grammar')),
        corpus: await readFile(field('corpus')),
        names: await readFile(field('names')),
      };
      if (!files.grammar && !files.corpus) {
        setError(new Error('Choose a grammar file, a corpus file, or both.'));
        return;
      }
      const m = await taogApi.importJaog(projectId, files);
      setImported(`Imported as version ${String(m.version)}.`);
      setGeneration((g) => g + 1);
      form.reset();
    } catch (err) {
      setError(err);
    }
  };

  const learned = job?.status === 'succeeded' && job.model_id ? job.model_id : null;
  return (
    <div className="page taog-page">
      <nav className="breadcrumbs" aria-label="Breadcrumbs">
        <Link to="/">Projects</Link> › <Link to={`/projects/${encodeURIComponent(projectId)}`}>{project?.name ?? projectId}</Link> ›{' '}
        <span>Temporal grammar</span>
      </nav>
      <h1>Temporal And-Or grammar</h1>
      <p className="muted">
        Glove demonstrations are cut into motion primitives and labelled without supervision (Ward clustering, aligned cluster
        analysis, then k-means over the segments of every demonstration), written as the <code>events</code> tier. A T-AOG is
        induced from those label strings — correct a label there first and the grammar learns from your correction — and each
        demonstration's labels are refined under it, written as the <code>events_taog</code>{' '}
        tier. Open a demonstration to see both tiers beside the glove's pose and force.
      </p>
      <ErrorMessage error={error} context="T-AOG" />
      <section className="card">
        <h2>Learn</h2>
        <div className="form-row">
          <label>
            Features{' '}
            <select
              value={features}
              onChange={(e) => {
                setFeatures(e.target.value as Features);
              }}
            >
              {FEATURES.map((f) => (
                <option key={f.value} value={f.value}>
                  {f.label}
                </option>
              ))}
            </select>
          </label>{' '}
          <label>
            Clusters k{' '}
            <input
              type="number"
              min={2}
              max={12}
              value={k}
              onChange={(e) => {
                setK(Number(e.target.value));
              }}
            />
          </label>{' '}
          <label>
            Longest segment n<sub>max</sub> (windows of 100 ms){' '}
            <input
              type="number"
              min={2}
              max={1000}
              value={nMax}
              onChange={(e) => {
                setNMax(Number(e.target.value));
              }}
            />
          </label>{' '}
          <label>
            Seed{' '}
            <input
              type="number"
              value={seed}
              onChange={(e) => {
                setSeed(Number(e.target.value));
              }}
            />
          </label>{' '}
          <label>
            <input
              type="checkbox"
              checked={refine}
              onChange={(e) => {
                setRefine(e.target.checked);
              }}
            />{' '}
            Refine the labels with the grammar
          </label>
        </div>
        <div className="form-row">
          <label>
            Only demonstrations whose name contains{' '}
            <input
              type="search"
              placeholder="e.g. bottle2"
              value={only}
              onChange={(e) => {
                setOnly(e.target.value);
              }}
            />
          </label>{' '}
          <span className="muted" data-testid="taog-selection">
            {gloves === null
              ? 'Loading the demonstrations…'
              : `${String(selected.length)} of ${String(gloves.length)} glove demonstrations`}
          </span>
        </div>
        <p>
          <button type="button" data-testid="segment-glove" disabled={running || selected.length === 0} onClick={() => void start('segment-glove')}>
            1. Segment demonstrations
          </button>{' '}
          <button type="button" data-testid="learn-taog" disabled={running || selected.length === 0} onClick={() => void start('learn-taog')}>
            2. Learn T-AOG
          </button>
        </p>
        {job ? (
          <JobProgress job={job} testId="taog-job" label={`${job.kind} progress`} messageTestId="taog-job-message">
            {isFinished(job) ? jobSummary(job) : undefined}
          </JobProgress>
        ) : null}
        {learned ? (
          <p>
            <Link to={`/models/${encodeURIComponent(learned)}`} data-testid="open-learned">
              Open the learned grammar in the inspector
            </Link>
          </p>
        ) : null}
      </section>
      <section className="card">
        <h2>Grammars</h2>
        {models === null ? <p className="muted">Loading…</p> : null}
        {models?.length === 0 ? <p className="muted">None yet: learn one above or import jAOG's files below.</p> : null}
        {models?.length ? (
          <table className="data-table" data-testid="taog-models">
            <thead>
              <tr>
                <th>Version</th>
                <th>Source</th>
                <th>Sequences parsed</th>
                <th>ln likelihood</th>
                <th>And / Or nodes</th>
                <th>Rules</th>
              </tr>
            </thead>
            <tbody>
              {models.map((m) => {
                const metrics = m.metrics as TaogMetrics;
                const config = m.config as { source?: string };
                return (
                  <tr key={m.id}>
                    <td>
                      <Link to={`/models/${encodeURIComponent(m.id)}`}>v{m.version}</Link>
                    </td>
                    <td>{config.source ?? '—'}</td>
                    <td>
                      {String(metrics.parsed ?? '—')} of {String(metrics.total ?? '—')}
                    </td>
                    <td>{typeof metrics.loglik === 'number' ? metrics.loglik.toFixed(3) : '—'}</td>
                    <td>
                      {String(metrics.and_nodes ?? '—')} / {String(metrics.or_nodes ?? '—')}
                    </td>
                    <td>{String(metrics.rules ?? '—')}</td>
                  </tr>
                );
              })}
            </tbody>
          </table>
        ) : null}
      </section>
      <section className="card">
        <h2>Import from jAOG</h2>
        <p className="muted">
          Tu et al.'s learner's files: <code>grammar.txt</code> (imported as it is, scored on the corpus), <code>sentences.txt</code>{' '}
          (without a grammar, one is induced from it), and optionally names for the ids (<code>name,id</code> lines).
        </p>
        <form onSubmit={(e) => void onImport(e)} data-testid="jaog-import">
          <label>
            Grammar <input type="file" name="grammar" accept=".txt" />
          </label>{' '}
          <label>
            Corpus <input type="file" name="corpus" accept=".txt" />
          </label>{' '}
          <label>
            Names <input type="file" name="names" accept=".txt,.csv" />
          </label>{' '}
          <button type="submit">Import</button>
        </form>
        {imported ? <p data-testid="jaog-imported">{imported}</p> : null}
      </section>
    </div>
  );
}
