// Speech jobs for one demonstration: find where someone speaks, or recognise
// the words (PocketSphinx), each proposing utterances (on their own tier)
// for the teacher to accept, edit or reject. Shows the job's place in the
// queue, its progress region by region, and how it ended.
import { useState } from 'react';
import { api, type Job, type JobRequest } from '../../api/client';
import { isFinished, useJob } from '../../shared/hooks/useJob';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { JobProgress } from '../../shared/JobProgress';
import { jobText } from '../../shared/jobText';

interface Props {
  demonstrationId: string;
  /** The job finished and may have changed the utterances. */
  onFinished: (job: Job) => void;
}

const KINDS = [
  { kind: 'detect-speech', label: 'Detect speech', hint: 'Propose an empty utterance for every stretch of speech.' },
  { kind: 'recognise-speech', label: 'Recognise speech', hint: 'Propose utterances with the recognised words.' },
] as const;

export function SpeechJobs({ demonstrationId, onFinished }: Props) {
  const [jobId, setJobId] = useState<string | null>(null);
  const [error, setError] = useState<unknown>(null);
  const job = useJob(jobId, onFinished);
  const running = jobId !== null && !isFinished(job);

  const start = async (kind: JobRequest['kind']) => {
    setError(null);
    try {
      const j = await api.createJob({ kind, demonstration_id: demonstrationId, config: {} });
      setJobId(j.id);
    } catch (e) {
      setError(e);
    }
  };

  return (
    <section className="card speech-jobs" aria-labelledby="speech-heading">
      <h2 id="speech-heading">Speech</h2>
      <div className="buttons">
        {KINDS.map((k) => (
          <button
            key={k.kind}
            type="button"
            title={k.hint}
            disabled={running}
            data-testid={`job-${k.kind}`}
            onClick={() => void start(k.kind)}
          >
            {k.label}
          </button>
        ))}
        {running && jobId ? (
          <button type="button" data-testid="job-cancel" onClick={() => void api.cancelJob(jobId).catch(setError)}>
            Cancel
          </button>
        ) : null}
      </div>
      {job ? (
        <JobProgress job={job} label={`${job.kind} progress`}>
          {job.kind}: {jobText(job)}
        </JobProgress>
      ) : null}
      <ErrorMessage error={error} context="Starting the job" />
    </section>
  );
}
