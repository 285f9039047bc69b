// A demonstration's action recognition: the verdict and parsed path, and —
// when the demonstration has no video, so no timeline to draw them in — the
// detector heat map, the path and the actions' prefix probabilities on a
// time axis of their own. Recognises the demonstration with the project's
// newest grammar on request.
import { useRef, useState } from 'react';
import { Link } from 'react-router-dom';
import { api, ApiError } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { JobProgress } from '../../shared/JobProgress';
import { useElementWidth } from '../../shared/hooks/useElementWidth';
import { isFinished, useJob } from '../../shared/hooks/useJob';
import { ActionSummary } from './ActionSummary';
import { RecognitionTiers } from './RecognitionTiers';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { type Recognition, scfgApi } from './api';

interface Props {
  demonstrationId: string;
  projectId: string;
  /** The demonstration's timeline draws the tiers (it has a video). */
  inTimeline: boolean;
  onRecognition: (r: Recognition | null) => void;
}

export function RecognitionPanel({ demonstrationId, projectId, inTimeline, onRecognition }: Props) {
  const [recognition, setRecognition] = useState<Recognition | null | undefined>(undefined);
  const [error, setError] = useState<unknown>(null);
  const [jobId, setJobId] = useState<string | null>(null);
  const [generation, setGeneration] = useState(0);
  const axis = useRef<HTMLDivElement>(null);
  const job = useJob(jobId, () => {
    setGeneration((g) => g + 1);
  });

  useLoaded(() => scfgApi.getRecognition(demonstrationId), [demonstrationId, generation, onRecognition], {
    onLoaded: (r) => {
      setRecognition(r);
      onRecognition(r);
    },
    onError: (e) => {
      setRecognition(null);
      onRecognition(null);
      if (!(e instanceof ApiError && e.status === 404)) setError(e);
    },
  });

  // The panel's own axis spans its width.
  const width = useElementWidth(axis, 640, [recognition]);

  const recognise = async () => {
    setError(null);
    try {
      const grammars = await api.listModelsOfKind(projectId, 'scfg');
      const newest = grammars[0];
      if (!newest) throw new Error('This project has no action grammar yet: write one on the grammar page.');
      setJobId((await api.createJob({ kind: 'recognise-actions', demonstration_id: demonstrationId, config: { model_id: newest.id } })).id);
    } catch (e) {
      setError(e);
    }
  };

  const r = recognition;
  const endMs = r ? (r.t_ms.at(-1) ?? 0) + r.step_ms : 1;
  return (
    <section className="card recognition-panel" aria-labelledby="recognition-heading" data-testid="recognition-panel">
      <h2 id="recognition-heading">Action recognition</h2>
      {r ? <ActionSummary recognition={r} /> : null}
      {r === null ? (
        <p className="muted" data-testid="recognition-none">
          Not recognised yet. Run recognition here or from the <Link to={`/projects/${encodeURIComponent(projectId)}/grammar`}>grammar page</Link>.
        </p>
      ) : null}
      {r && !inTimeline ? (
        <div className="tracks recognition-axis" ref={axis} data-testid="recognition-axis">
          <RecognitionTiers recognition={r} xOf={(ms) => (ms / endMs) * width} widthPx={width} />
        </div>
      ) : null}
      <div className="buttons">
        <button type="button" data-testid="recognise-demonstration" disabled={jobId !== null && !isFinished(job)} onClick={() => void recognise()}>
          {r ? 'Recognise again' : 'Recognise'}
        </button>
        {r ? (
          <Link to={`/projects/${encodeURIComponent(projectId)}/grammar?model=${encodeURIComponent(r.model_id)}`}>The grammar used</Link>
        ) : null}
      </div>
      {job ? <JobProgress job={job} testId="recognition-job" label="Recognition progress" /> : null}
      <ErrorMessage error={error} context="Recognition" />
    </section>
  );
}
