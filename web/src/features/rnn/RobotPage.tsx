// A project's robot (/projects/:id/robot): the logic-words LSTM of the flag
// task. Train it (a train-rnn job), pick the flags, type an instruction
// ("red and blue up true") and watch the arms move in meshcat's 3D view, with
// the joint values and their traces below. meshcat clients (meshcat-python,
// Drake) may draw into the same scene over the server's ZeroMQ endpoint.
import { useCallback, useEffect, useState, type SyntheticEvent } from 'react';
import { Link } from 'react-router-dom';
import { api } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { JobProgress } from '../../shared/JobProgress';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { isFinished, useJob } from '../../shared/hooks/useJob';
import { jointsAt, rnnApi, type RobotRunView } from './api';
import { CellMap, type CellPca } from './CellMap';
import { JointTraces } from './JointTraces';
import { MeshcatRecording } from './MeshcatRecording';
import './robot.css';

/** The test-sized run: one-objective instructions learn in well under a minute. */
const QUICK = { situations: 'one', hidden_size: 48, updates: 3000, batch: 32, episodes: 3, lr: 0.02, beta1: 0.9, trials: 3 };

interface Scores {
  trial_success?: Record<string, number>;
  final_loss?: number;
}

export function RobotPage({ projectId }: { projectId: string }) {
  const [generation, setGeneration] = useState(0);
  const { data: project } = useLoaded(() => api.getProject(projectId), [projectId]);
  const { data: robot, error: loadError } = useLoaded(() => rnnApi.getRobot(projectId), [projectId, generation]);
  const [error, setError] = useState<unknown>(null);
  const [flags, setFlags] = useState('red-blue');
  const [instruction, setInstruction] = useState('red up true');
  const [run, setRun] = useState<RobotRunView | null>(null);
  const [step, setStep] = useState(0);
  const [jobId, setJobId] = useState<string | null>(null);
  const [full, setFull] = useState(false);
  const job = useJob(jobId, () => {
    setGeneration((g) => g + 1);
  });
  const training = jobId !== null && !isFinished(job);

  // The robot stands in the scene holding the chosen flags (a viewer's 403 is only a missing robot).
  useEffect(() => {
    rnnApi.poseRobot(projectId, flags).then(
      () => {
        setGeneration((g) => g + 1);
      },
      () => undefined,
    );
  }, [projectId, flags]);

  // The readout follows the scene: one step every step_ms.
  useEffect(() => {
    if (!run) return;
    const id = window.setInterval(() => {
      setStep((s) => {
        if (s + 1 >= run.joints.length) {
          window.clearInterval(id);
          return s;
        }
        return s + 1;
      });
    }, run.step_ms);
    return () => {
      window.clearInterval(id);
    };
  }, [run]);

  const onRun = async (e: SyntheticEvent<HTMLFormElement>) => {
    e.preventDefault();
    setError(null);
    try {
      const last = run ? jointsAt(run, run.joints.length - 1) : undefined;
      const start = last ? { left: clamp(last[0]), right: clamp(last[1]) } : undefined;
      const next = await rnnApi.runRobot(projectId, instruction, flags, start);
      setStep(0);
      setRun(next);
    } catch (err) {
      setError(err);
    }
  };

  const train = useCallback(async () => {
    setError(null);
    try {
      const j = await api.createJob({ kind: 'train-rnn', project_id: projectId, config: full ? {} : QUICK });
      setJobId(j.id);
    } catch (err) {
      setError(err);
    }
  }, [projectId, full]);

  const model = robot?.model ?? null;
  const { data: fullModel } = useLoaded(() => (model ? api.getModel(model.id) : Promise.resolve(null)), [model?.id]);
  const pca = ((fullModel?.body as { pca?: CellPca } | undefined)?.pca ?? null);
  const scores = (model?.metrics ?? {}) as Scores;
  const joints = run ? jointsAt(run, step) : null;
  return (
    <div className="page robot-page">
      <nav className="breadcrumbs" aria-label="Breadcrumbs">
        <Link to="/">Projects</Link> › <Link to={`/projects/${encodeURIComponent(projectId)}`}>{project?.name ?? projectId}</Link> ›{' '}
        <span>Robot</span>
      </nav>
      <h1>Robot: logic words</h1>
      <p className="muted">
        The flag task of Yamada et al. (2017): a robot holds a flag in each hand and hears an instruction of colours, a verb and
        a truth value, joined by <em>and</em> or <em>or</em>. One LSTM learns to turn the words, what it sees and its posture into
        arm motion.
      </p>
      <ErrorMessage error={loadError ?? error} context="Robot" />
      <div className="robot-layout">
      <div className="robot-controls">
      <section className="card" aria-labelledby="robot-model-heading">
        <h2 id="robot-model-heading">Model</h2>
        {model ? (
          <p data-testid="robot-model">
            Version {model.version}: loss {scores.final_loss?.toFixed(4) ?? '?'}
            {scores.trial_success
              ? ', trials right: ' +
                Object.entries(scores.trial_success)
                  .map(([k, v]) => `${k} ${(v * 100).toFixed(0)} %`)
                  .join(', ')
              : ''}
          </p>
        ) : (
          <p className="muted" data-testid="robot-model">
            No model yet: train one.
          </p>
        )}
        <div className="form-row">
          <label>
            <input
              type="checkbox"
              checked={full}
              onChange={(e) => {
                setFull(e.target.checked);
              }}
            />{' '}
            Every instruction type (64 units, 5,000 updates: minutes; otherwise one-colour instructions in under a minute)
          </label>{' '}
          <button type="button" onClick={() => void train()} disabled={training} data-testid="robot-train">
            Train
          </button>
        </div>
        {job ? <JobProgress job={job} label="Training" /> : null}
      </section>
      <section className="card" aria-labelledby="robot-run-heading">
        <h2 id="robot-run-heading">Instruct</h2>
        <form className="form-row" onSubmit={(e) => void onRun(e)}>
          <label>
            Flags (left-right){' '}
            <select
              value={flags}
              onChange={(e) => {
                setFlags(e.target.value);
                setRun(null);
              }}
              data-testid="robot-flags"
            >
              {(robot?.arrangements ?? ['red-blue']).map((a) => (
                <option key={a} value={a}>
                  {a.replace('-', ' · ')}
                </option>
              ))}
            </select>
          </label>{' '}
          <label>
            Instruction{' '}
            <input
              type="text"
              value={instruction}
              size={32}
              onChange={(e) => {
                setInstruction(e.target.value);
              }}
              placeholder="red and blue up true"
              data-testid="robot-instruction"
            />
          </label>{' '}
          <button type="submit" disabled={!model} data-testid="robot-run">
            Run
          </button>
        </form>
        <p className="muted">Words: {(robot?.vocabulary ?? []).join(', ')}</p>
        <div className="robot-joints" aria-live="polite">
          <span>
            Left arm <output data-testid="joint-left">{(joints ? joints[0] : -0.8).toFixed(2)}</output>
          </span>{' '}
          <span>
            Right arm <output data-testid="joint-right">{(joints ? joints[1] : -0.8).toFixed(2)}</output>
          </span>{' '}
          <span className="muted">(UP 0.80, DOWN −0.80)</span>
        </div>
      </section>
      {run ? <JointTraces run={run} step={step} /> : null}
      {pca ? (
        <section className="card" aria-labelledby="robot-cells-heading">
          <h2 id="robot-cells-heading">What the network heard</h2>
          <p className="muted">
            The memory cells after each instruction of {pca.points.length} fresh runs, on their first two principal components.
          </p>
          <CellMap pca={pca} />
        </section>
      ) : null}
      {robot?.meshcat_zmq ? (
        <p className="muted" data-testid="meshcat-endpoint">
          meshcat clients draw here: <code>meshcat.Visualizer(zmq_url="{robot.meshcat_zmq}")</code>
          {robot.clients_draw_here ? '' : ' (once a teacher opens this page)'}
        </p>
      ) : null}
      <MeshcatRecording projectId={projectId} />
      </div>
      <iframe
        className="robot-scene"
        title="3D scene (meshcat)"
        src={`/meshcat-embed.html?project=${encodeURIComponent(projectId)}`}
        data-testid="meshcat-frame"
      />
      </div>
    </div>
  );
}

function clamp(v: number): number {
  return Math.max(-1, Math.min(1, v));
}
