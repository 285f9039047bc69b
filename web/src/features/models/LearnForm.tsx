// The "Learn" form of a project's models page: λ (tight/loose or a value),
// threshold, min support, beam and optionally the model it refines; queues a
// learn-aog job and follows it with a progress bar until the model is made.
import { useState, type SubmitEvent } from 'react';
import { api, type Job, type ModelSummary } from '../../api/client';
import { isFinished, useJob } from '../../shared/hooks/useJob';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { JobProgress } from '../../shared/JobProgress';
import { jobText } from '../../shared/jobText';
import { checkLearnFields, DEFAULT_FIELDS, LAMBDA_PRESETS, presetOf, type LearnFields } from './learnConfig';

interface Props {
  projectId: string;
  /** Models the new one may refine. */
  models: ModelSummary[];
  /** The job succeeded and made the model `modelId`. */
  onLearned: (modelId: string | null, job: Job) => void;
}

export function LearnForm({ projectId, models, onLearned }: Props) {
  const [fields, setFields] = useState<LearnFields>(DEFAULT_FIELDS);
  const [invalid, setInvalid] = useState<{ field: keyof LearnFields; message: string } | null>(null);
  const [error, setError] = useState<unknown>(null);
  const [jobId, setJobId] = useState<string | null>(null);
  const job = useJob(jobId, (j) => {
    if (j.status === 'succeeded') onLearned(j.model_id ?? null, j);
  });
  const running = jobId !== null && !isFinished(job);

  // A learning job already under way (started before this page was opened) is followed too.
  useLoaded(() => api.listJobs({ project_id: projectId, limit: 20 }), [projectId], {
    onLoaded: (list) => {
      const busy = list.items.find((j) => j.kind === 'learn-aog' && !isFinished(j));
      if (busy) setJobId((current) => current ?? busy.id);
    },
  });

  const set = (field: keyof LearnFields, value: string) => {
    setFields((f) => ({ ...f, [field]: value }));
    if (invalid?.field === field) setInvalid(null);
  };

  const submit = async (e: SubmitEvent<HTMLFormElement>) => {
    e.preventDefault();
    const checked = checkLearnFields(fields);
    if (!checked.ok) {
      setInvalid(checked);
      return;
    }
    setError(null);
    try {
      const j = await api.createJob({ kind: 'learn-aog', project_id: projectId, config: checked.config });
      setJobId(j.id);
    } catch (err) {
      setError(err);
    }
  };

  const numberField = (field: keyof LearnFields, label: string, testId: string, step: string, hint: string) => (
    <div className="learn-field">
      <label htmlFor={`learn-${field}`}>{label}</label>
      <input
        id={`learn-${field}`}
        type="number"
        step={step}
        min={0}
        data-testid={testId}
        value={fields[field]}
        aria-invalid={invalid?.field === field}
        title={hint}
        onChange={(e) => {
          set(field, e.target.value);
        }}
      />
    </div>
  );

  const preset = presetOf(fields.lambda);
  return (
    <section className="card learn-form" aria-labelledby="learn-heading">
      <h2 id="learn-heading">Learn a model</h2>
      <form onSubmit={(e) => void submit(e)} noValidate>
        <div className="learn-fields">
          <div className="learn-field">
            <label htmlFor="learn-preset">Language integration</label>
            <select
              id="learn-preset"
              data-testid="learn-lambda-preset"
              value={preset}
              onChange={(e) => {
                const p = LAMBDA_PRESETS.find((x) => x.name === e.target.value);
                if (p) set('lambda', String(p.lambda));
              }}
            >
              {LAMBDA_PRESETS.map((p) => (
                <option key={p.name} value={p.name} title={p.hint}>
                  {p.name} (λ {p.lambda})
                </option>
              ))}
              {preset === 'custom' ? <option value="custom">custom</option> : null}
            </select>
          </div>
          {numberField('lambda', 'λ', 'learn-lambda', '0.05', 'Weight of the language term of h(A): 0.5 tight, 0 loose')}
          {numberField('threshold', 'Threshold', 'learn-threshold', '0.05', 'Stop when no candidate’s h(A) reaches this')}
          {numberField('minSupport', 'Min support', 'learn-min-support', '1', 'A candidate must occur at least this often')}
          {numberField('beam', 'Beam', 'learn-beam', '1', 'Partial grammars kept by the search (1 = greedy)')}
          <div className="learn-field">
            <label htmlFor="learn-parent">Refines</label>
            <select
              id="learn-parent"
              data-testid="learn-parent"
              value={fields.parentModelId}
              onChange={(e) => {
                set('parentModelId', e.target.value);
              }}
            >
              <option value="">(nothing)</option>
              {models.map((m) => (
                <option key={m.id} value={m.id}>
                  v{m.version}
                </option>
              ))}
            </select>
          </div>
        </div>
        {invalid ? (
          <p className="error" role="alert" data-testid="learn-invalid">
            {invalid.message}
          </p>
        ) : null}
        <div className="actions">
          <button type="submit" data-testid="learn-submit" disabled={running}>
            {running ? 'Learning…' : 'Learn'}
          </button>
          {running && jobId ? (
            <button type="button" data-testid="learn-cancel" onClick={() => void api.cancelJob(jobId).catch(setError)}>
              Cancel
            </button>
          ) : null}
        </div>
      </form>
      {job ? (
        <JobProgress job={job} label="Learning progress" messageTestId="job-message">
          {job.status === 'failed' ? `failed: ${job.error ?? job.message}` : jobText(job)}
        </JobProgress>
      ) : null}
      <ErrorMessage error={error} context="Starting the learning job" />
    </section>
  );
}
