// A project's stochastic action grammar (/projects/:id/grammar): edit the
// text with highlighting and live errors, save it as the next version, run
// recognition over every demonstration with a detectors stream, re-estimate
// the rule probabilities by EM, and see what the studio has learned.
import { useCallback, useEffect, useState } from 'react';
import { Link, useSearchParams } from 'react-router-dom';
import { api, type Job, type ModelSummary, type Project } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { JobProgress } from '../../shared/JobProgress';
import { isFinished, useJob } from '../../shared/hooks/useJob';
import { AssociationList } from './AssociationList';
import { GrammarTextArea } from './GrammarTextArea';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { type Association, type ScfgCheck, scfgApi } from './api';

/** A starting point for a project that has no grammar yet: Table I's DROP. */
export const TEMPLATE = `# One top-level action per alternative of the start symbol.
BEGIN -> DROP [1.0]
DROP -> AOBJ CONTACT ABOX LOBJ OGONE [1.0]
AOBJ -> AOBJ aobj [0.5] | aobj [0.4] | SKIP aobj [0.1]
CONTACT -> CONTACT contact [0.5] | contact [0.4] | SKIP contact [0.1]
ABOX -> ABOX abox [0.5] | abox [0.4] | SKIP abox [0.1]
LOBJ -> LOBJ lobj [0.5] | lobj [0.4] | SKIP lobj [0.1]
OGONE -> OGONE ogone [0.5] | ogone [0.4] | SKIP ogone [0.1]
`;

function grammarText(model: { body: unknown }): string {
  const body = model.body as { text?: unknown } | null;
  return typeof body?.text === 'string' ? body.text : '';
}

/** Follows one job of the page; reports when it ends. */
function useFollowed(onDone: (job: Job) => void) {
  const [jobId, setJobId] = useState<string | null>(null);
  const job = useJob(jobId, onDone);
  return { job, running: jobId !== null && !isFinished(job), follow: setJobId };
}

export function GrammarPage({ projectId }: { projectId: string }) {
  const [search, setSearch] = useSearchParams();
  const [project, setProject] = useState<Project | null>(null);
  const [versions, setVersions] = useState<ModelSummary[] | null>(null);
  const [text, setText] = useState('');
  const [loadedText, setLoadedText] = useState<string | null>(null);
  const [check, setCheck] = useState<ScfgCheck | null>(null);
  const [associations, setAssociations] = useState<Association[] | null>(null);
  const [saved, setSaved] = useState<string | null>(null);
  const [error, setError] = useState<unknown>(null);
  const [generation, setGeneration] = useState(0);
  const selected = search.get('model') ?? versions?.[0]?.id ?? null;

  const select = useCallback(
    (id: string) => {
      setSearch((s) => {
        s.set('model', id);
        return s;
      });
    },
    [setSearch],
  );
  const recognition = useFollowed(() => {
    setGeneration((g) => g + 1);
  });
  const estimation = useFollowed((j) => {
    if (j.status === 'succeeded' && j.model_id) {
      setGeneration((g) => g + 1);
      select(j.model_id);
    }
  });

  useEffect(() => {
    api.getProject(projectId).then(setProject, setError);
  }, [projectId]);

  useLoaded(() => api.listModelsOfKind(projectId, 'scfg'), [projectId, generation], {
    onLoaded: (list) => {
      setVersions(list);
      if (list.length === 0) {
        setText(TEMPLATE);
        setLoadedText(TEMPLATE);
      }
    },
    onError: setError,
  });

  // The selected version's text goes into the editor (with no version: the template).
  useLoaded(versions !== null && selected ? () => api.getModel(selected) : null, [selected, versions], {
    onLoaded: (m) => {
      setText(grammarText(m));
      setLoadedText(grammarText(m));
    },
    onError: setError,
  });

  useLoaded(selected ? () => scfgApi.getAssociations(projectId, selected) : null, [projectId, selected, generation], {
    onLoaded: setAssociations,
    onError: () => {
      setAssociations(null);
    },
  });

  // Live errors a moment after typing stops.
  useEffect(() => {
    const timer = setTimeout(() => {
      scfgApi.checkScfg(text).then(setCheck, setError);
    }, 250);
    return () => {
      clearTimeout(timer);
    };
  }, [text]);

  const save = async () => {
    setError(null);
    setSaved(null);
    try {
      const m = await scfgApi.createGrammar(projectId, text, selected);
      setSaved(`Saved as version ${String(m.version)}.`);
      setGeneration((g) => g + 1);
      select(m.id);
    } catch (e) {
      setError(e);
    }
  };

  const start = async (kind: 'recognise-actions' | 'estimate-scfg', follow: (id: string) => void) => {
    if (!selected) return;
    setError(null);
    try {
      follow((await api.createJob({ kind, project_id: projectId, config: { model_id: selected } })).id);
    } catch (e) {
      setError(e);
    }
  };

  const dirty = loadedText !== null && text !== loadedText;
  const version = versions?.find((v) => v.id === selected);
  // Unsaved text is lost on a reload or when the tab closes: the browser asks first.
  useEffect(() => {
    if (!dirty) return;
    const warn = (e: BeforeUnloadEvent) => {
      e.preventDefault();
    };
    window.addEventListener('beforeunload', warn);
    return () => {
      window.removeEventListener('beforeunload', warn);
    };
  }, [dirty]);
  const saveWhy = !check ? 'Checking the grammar…' : !check.ok ? 'Fix the errors first.' : !dirty ? 'No changes to save.' : null;
  const runWhy = dirty
    ? 'The text has unsaved changes: save it as a new version first (Ctrl+S) — recognition and EM use a saved version.'
    : !selected
      ? 'Save the grammar first.'
      : null;
  return (
    <div className="page grammar-page">
      <nav className="breadcrumbs" aria-label="Breadcrumbs">
        <Link to="/">Projects</Link> › <Link to={`/projects/${encodeURIComponent(projectId)}`}>{project?.name ?? projectId}</Link> ›{' '}
        <span>Action grammar</span>
      </nav>
      <h1>Action grammar</h1>
      <p className="muted">
        Mid-level actions as stochastic context-free rules over the detectors' names (upper case: nonterminals, lower case:
        detectors, SKIP: any one observation). The start symbol's alternatives are the actions recognition tells apart.
      </p>
      <div className="buttons">
        {versions && versions.length > 0 ? (
          <label>
            Version{' '}
            <select
              data-testid="grammar-version"
              value={selected ?? ''}
              onChange={(e) => {
                select(e.target.value);
              }}
            >
              {versions.map((v) => (
                <option key={v.id} value={v.id}>
                  v{v.version}
                  {v.parent_id ? ' (revised)' : ''} · {new Date(v.created_at).toLocaleString()}
                </option>
              ))}
            </select>
          </label>
        ) : (
          <span className="muted" data-testid="grammar-none">
            No grammar saved yet: start from Table I's DROP.
          </span>
        )}
        <Link to={`/projects/${encodeURIComponent(projectId)}/confusion${selected ? `?model=${encodeURIComponent(selected)}` : ''}`} data-testid="confusion-link">
          Confusion matrix
        </Link>
        {selected ? (
          <Link to={`/models/${encodeURIComponent(selected)}`} data-testid="grammar-graph-link">
            Draw as an And-Or graph
          </Link>
        ) : null}
      </div>
      <GrammarTextArea label="Grammar" value={text} onChange={setText} diagnostics={check?.diagnostics ?? []} onSave={() => void save()} />
      <div className="buttons">
        <button type="button" data-testid="grammar-save" disabled={saveWhy !== null} onClick={() => void save()} title={saveWhy ?? 'Ctrl+S'}>
          Save as a new version
        </button>
        <button
          type="button"
          data-testid="grammar-format"
          disabled={!check?.formatted || check.formatted === text}
          onClick={() => {
            if (check?.formatted) setText(check.formatted);
          }}
        >
          Format
        </button>
        {check?.ok ? (
          <span className="muted" data-testid="grammar-summary">
            {check.rules} rules; actions {check.actions.join(', ')}; detectors {check.terminals.join(', ')}
          </span>
        ) : null}
        {saved ? <span data-testid="grammar-saved">{saved}</span> : null}
        {saveWhy && !saved ? (
          <span className="muted" data-testid="grammar-save-why">
            {saveWhy}
          </span>
        ) : null}
      </div>
      <ErrorMessage error={error} context="The grammar" />
      <section className="card" aria-labelledby="recognise-heading">
        <h2 id="recognise-heading">Recognise and learn</h2>
        <p className="muted">
          {version ? `With version ${String(version.version)}: ` : 'Save the grammar first. '}
          recognition parses each demonstration's <code>detectors</code> stream; re-estimation runs EM (inside–outside on
          the Earley chart) over them and saves the result as the next version.
        </p>
        <div className="buttons">
          <button type="button" data-testid="recognise-start" disabled={runWhy !== null || recognition.running} title={runWhy ?? undefined} onClick={() => void start('recognise-actions', recognition.follow)}>
            Recognise all demonstrations
          </button>
          <button type="button" data-testid="estimate-start" disabled={runWhy !== null || estimation.running} title={runWhy ?? undefined} onClick={() => void start('estimate-scfg', estimation.follow)}>
            Re-estimate probabilities (EM)
          </button>
        </div>
        {runWhy ? (
          <p className="notice" role="status" data-testid="grammar-run-why">
            {runWhy}
          </p>
        ) : null}
        {recognition.job ? <JobProgress job={recognition.job} testId="recognise-status" label="Recognition progress" /> : null}
        {estimation.job ? <JobProgress job={estimation.job} testId="estimate-status" label="Re-estimation progress" /> : null}
      </section>
      {selected && associations ? (
        <section className="card" aria-labelledby="learned-heading">
          <h2 id="learned-heading">What the studio has learned</h2>
          <AssociationList associations={associations} />
        </section>
      ) : null}
    </div>
  );
}
