// The parse panel under the timeline: choose a model of the project, parse the
// demonstration with it (a job, with its progress), and see the latest parse —
// or, while a dialogue is open, the studio's current reading — as a tree of
// brackets on the timeline's time axis, at the chosen granularity.
import { useState } from 'react';
import type { Job } from '../../../api/client';
import { ErrorMessage } from '../../../shared/ErrorMessage';
import { JobProgress } from '../../../shared/JobProgress';
import { loopApi, modelText, parseIdOf, type ModelSummary } from '../dialogue/loopApi';
import { isFinished, useJob } from '../../../shared/hooks/useJob';
import { GRANULARITIES } from './parseTree';
import { ParseTree } from './ParseTree';
import { useLoaded } from '../../../shared/hooks/useLoaded';
import { type AogParse as ParseBody, type AogParseView as ParseView, type Granularity, type QuestionView as Question } from '../api';

interface Props {
  demonstrationId: string;
  projectId: string;
  durationMs: number;
  stateTimes: readonly number[];
  currentMs: number;
  modelId: string | null;
  onModelChange: (id: string | null) => void;
  /** The project's models were loaded: the newest one's id (to choose it when none is chosen). */
  onModelsLoaded: (newestId: string) => void;
  granularity: Granularity;
  onGranularityChange: (g: Granularity) => void;
  /** Bumped when a model was learned, so the list reloads. */
  modelsVersion: number;
  /** The open dialogue's reading of the demonstration (re-parsed under its corrections). */
  dialogueParse: ParseBody | null;
  /** The model the dialogue parses with. */
  dialogueModelId: string | null;
  question: Question | null;
  onSeek: (startMs: number, endMs: number) => void;
}

export function ParsePanel(p: Props) {
  const { onModelsLoaded, modelId } = p;
  const [models, setModels] = useState<ModelSummary[] | null>(null);
  const [saved, setSaved] = useState<ParseView | null>(null);
  const [showSaved, setShowSaved] = useState(false);
  const [jobId, setJobId] = useState<string | null>(null);
  const [error, setError] = useState<unknown>(null);
  const [context, setContext] = useState('Loading the parse');

  const failed = (what: string) => (e: unknown) => {
    setContext(what);
    setError(e);
  };

  // Only a new project or a newly learned model reloads the list.
  useLoaded(() => loopApi.listModels(p.projectId), [p.projectId, p.modelsVersion], {
    onLoaded: (list) => {
      setModels(list);
      if (list[0]) onModelsLoaded(list[0].id);
    },
    onError: failed('Loading the models'),
  });

  useLoaded(
    async () => {
      const list = await loopApi.listParses(p.demonstrationId);
      return list[0] ? loopApi.getParse(list[0].id) : null;
    },
    [p.demonstrationId],
    { onLoaded: setSaved, onError: failed('Loading the latest parse') },
  );

  const finished = (job: Job) => {
    const id = job.status === 'succeeded' ? parseIdOf(job) : null;
    if (!id) return;
    loopApi.getParse(id).then(
      (parse) => {
        setSaved(parse);
        setShowSaved(true);
      },
      (e: unknown) => {
        setContext('Loading the new parse');
        setError(e);
      },
    );
  };
  const job = useJob(jobId, finished);
  const running = jobId !== null && !isFinished(job);

  const parse = async () => {
    if (!modelId) return;
    setError(null);
    try {
      const j = await loopApi.startParse(p.demonstrationId, modelId);
      setJobId(j.id);
    } catch (e) {
      setContext('Starting the parse');
      setError(e);
    }
  };

  const showingDialogue = p.dialogueParse !== null && !showSaved;
  const shown = showingDialogue ? p.dialogueParse : saved;
  const shownModelId = showingDialogue ? p.dialogueModelId : saved?.model_id;
  const shownModel = shownModelId ? models?.find((m) => m.id === shownModelId) : undefined;

  return (
    <section className="card parse-panel" aria-labelledby="parse-heading" data-testid="parse-panel">
      <h2 id="parse-heading">Parse</h2>
      <div className="parse-bar">
        <label>
          Model{' '}
          <select
            data-testid="parse-model"
            value={modelId ?? ''}
            onChange={(e) => {
              p.onModelChange(e.target.value || null);
            }}
          >
            {models?.length ? null : <option value="">{models ? 'no models yet' : 'loading…'}</option>}
            {models?.map((m) => (
              <option key={m.id} value={m.id}>
                {modelText(m)}
              </option>
            ))}
          </select>
        </label>
        <button type="button" data-testid="parse-start" disabled={!modelId || running} onClick={() => void parse()}>
          Parse
        </button>
        <label>
          Show{' '}
          <select
            data-testid="parse-granularity"
            value={p.granularity}
            onChange={(e) => {
              p.onGranularityChange(e.target.value as Granularity);
            }}
          >
            {GRANULARITIES.map((g) => (
              <option key={g.value} value={g.value}>
                {g.label}
              </option>
            ))}
          </select>
        </label>
        {p.dialogueParse && saved ? (
          <button type="button" data-testid="parse-toggle" onClick={() => { setShowSaved(!showSaved); }}>
            {showingDialogue ? 'Show the saved parse' : "Show the dialogue's reading"}
          </button>
        ) : null}
      </div>
      {job ? <JobProgress job={job} testId="parse-job" label="parse progress" /> : null}
      {shown ? (
        <>
          <p className="muted parse-source" data-testid="parse-source">
            {showingDialogue ? "The dialogue's current reading" : 'Latest parse'}
            {shownModel ? ` · model ${modelText(shownModel)}` : ''}
            {!showingDialogue && saved ? ` · ${new Date(saved.created_at).toLocaleString()}` : ''} · log score {shown.log_score.toFixed(2)}
          </p>
          <ParseTree
            parse={shown}
            granularity={p.granularity}
            durationMs={p.durationMs}
            stateTimes={p.stateTimes}
            currentMs={p.currentMs}
            question={showingDialogue ? p.question : null}
            onSeek={p.onSeek}
          />
        </>
      ) : (
        <p className="muted">No parse yet: choose a model and press Parse.</p>
      )}
      <ErrorMessage error={error} context={context} testId="parse-error" />
    </section>
  );
}
