// A project's robot (/projects/:id/robot): the logic-words LSTM of the flag
// or the bell task. Pick the task, train it (a train-rnn job), pick the flags
// or bells, type an instruction ("red and blue up true", "hit not green
// slowly") and watch the arms move in meshcat's 3D view, with the joint
// values and their traces below. meshcat clients (meshcat-python, Drake) may
// draw into the same scene over the server's ZeroMQ endpoint.
import { useCallback, useEffect, useRef, useState, type SyntheticEvent } from 'react';
import { Link } from 'react-router-dom';
import { api } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { JobProgress } from '../../shared/JobProgress';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { isFinished, useJob } from '../../shared/hooks/useJob';
import { BELL_JOINTS, jointsAt, rnnApi, type RobotRunView } from './api';
import { CellMap, type CellPca } from './CellMap';
import { JointTraces } from './JointTraces';
import { MeshcatRecording } from './MeshcatRecording';
import './robot.css';

type Task = 'flag' | 'bell';

/** What the page says and sets per task. */
const TASKS: Record<Task, { label: string; about: string; arrangement: string; arrangementLabel: string; example: string; quick: object; full: string }> = {
  flag: {
    label: 'Flags',
    about:
      'a robot holds a flag in each hand and hears an instruction of colours, a verb and a truth value, joined by “and” or “or”.',
    arrangement: 'red-blue',
    arrangementLabel: 'Flags (left-right)',
    example: 'red up true',
    // The test-sized run: one-objective instructions learn in well under a minute.
    quick: { task: 'flag', situations: 'one', hidden_size: 48, updates: 3000, batch: 32, episodes: 3, lr: 0.02, beta1: 0.9, trials: 3 },
    full: 'Every instruction type (64 units, 5,000 updates: minutes; otherwise one-colour instructions in under a minute)',
  },
  bell: {
    label: 'Bells',
    about:
      'three bells stand before a robot, which hears a verb (hit, point), an objective (a colour, two joined by “and” or “or”, or “not” and a colour) and an adverb (slowly, quickly). Its arm motions are synthesised: the paper’s were recorded on a real robot.',
    arrangement: 'red-green-blue',
    arrangementLabel: 'Bells (left-centre-right)',
    example: 'hit red quickly',
    quick: { task: 'bell', situations: 'one', hidden_size: 64, updates: 2000, batch: 16, episodes: 4, lr: 0.01, beta1: 0.9, trials: 3 },
    full: 'Every instruction type (100 units, 3,000 updates: several minutes; otherwise one-colour instructions in under two minutes)',
  },
};

interface Scores {
  trial_success?: Record<string, number>;
  final_loss?: number;
}

export function RobotPage({ projectId }: { projectId: string }) {
  const [generation, setGeneration] = useState(0);
  const { data: project } = useLoaded(() => api.getProject(projectId), [projectId]);
  const { data: robot, error: loadError } = useLoaded(() => rnnApi.getRobot(projectId), [projectId, generation]);
  const [error, setError] = useState<unknown>(null);
  const [chosenTask, setTask] = useState<Task | null>(null);
  // Until the teacher picks one, the task of the project's newest model.
  const task: Task = chosenTask ?? (robot?.task === 'bell' ? 'bell' : 'flag');
  const [arrangements, setArrangements] = useState<Record<Task, string>>({ flag: TASKS.flag.arrangement, bell: TASKS.bell.arrangement });
  const arrangement = arrangements[task];
  const [instructions, setInstructions] = useState<Record<Task, string>>({ flag: TASKS.flag.example, bell: TASKS.bell.example });
  const instruction = instructions[task];
  const [run, setRun] = useState<RobotRunView | null>(null);
  const [step, setStep] = useState(0);
  const [jobId, setJobId] = useState<string | null>(null);
  const [full, setFull] = useState(false);
  const job = useJob(jobId, () => {
    setGeneration((g) => g + 1);
  });
  const training = jobId !== null && !isFinished(job);

  // The robot stands in the scene holding the chosen flags, or before the
  // chosen bells (a viewer's 403 is only a missing robot): once the page
  // knows the task, and one pose after another, so the last one chosen is
  // the one drawn.
  const poses = useRef<Promise<unknown>>(Promise.resolve());
  const known = chosenTask !== null || robot !== null;
  useEffect(() => {
    if (!known) return;
    const pose = task === 'bell' ? { bells: arrangement } : { flags: arrangement };
    poses.current = poses.current
      .then(() => rnnApi.poseRobot(projectId, pose))
      .then(
        () => {
          setGeneration((g) => g + 1);
        },
        () => undefined,
      );
  }, [projectId, task, arrangement, known]);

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
      // The flag arms go on from where the last run left them; the bell arms start at home.
      const last = run?.task === 'flag' && task === 'flag' ? jointsAt(run, run.joints.length - 1) : undefined;
      const start = last ? { left: clamp(last[0] ?? -0.8), right: clamp(last[1] ?? -0.8) } : undefined;
      const next = await rnnApi.runRobot(
        projectId,
        task === 'bell' ? { instruction, task, bells: arrangement } : { instruction, task, flags: arrangement, start },
      );
      setStep(0);
      setRun(next);
    } catch (err) {
      setError(err);
    }
  };

  const train = useCallback(async () => {
    setError(null);
    try {
      const j = await api.createJob({ kind: 'train-rnn', project_id: projectId, config: full ? { task } : TASKS[task].quick });
      setJobId(j.id);
    } catch (err) {
      setError(err);
    }
  }, [projectId, full, task]);

  const view = robot?.tasks.find((t) => t.task === task);
  const model = view?.model ?? null;
  const { data: fullModel } = useLoaded(() => (model ? api.getModel(model.id) : Promise.resolve(null)), [model?.id]);
  // Only the shown task's model: the other's stays loaded until this one comes.
  const pca = fullModel && fullModel.id === model?.id ? ((fullModel.body as { pca?: CellPca }).pca ?? null) : null;
  const scores = (model?.metrics ?? {}) as Scores;
  const shown = run?.task === task ? run : null;
  const joints = shown ? jointsAt(shown, step) : null;
  const about = TASKS[task];
  return (
    <div className="page robot-page">
      <nav className="breadcrumbs" aria-label="Breadcrumbs">
        <Link to="/">Projects</Link> › <Link to={`/projects/${encodeURIComponent(projectId)}`}>{project?.name ?? projectId}</Link> ›{' '}
        <span>Robot</span>
      </nav>
      <h1>Robot: logic words</h1>
      <p className="muted">
        The {task} task of Yamada et al. (2017): {about.about} One LSTM learns to turn the words, what it sees and its posture into
        arm motion.
      </p>
      <ErrorMessage error={loadError ?? error} context="Robot" />
      <div className="robot-layout">
      <div className="robot-controls">
      <section className="card" aria-labelledby="robot-model-heading">
        <h2 id="robot-model-heading">Model</h2>
        <div className="form-row" role="radiogroup" aria-label="Task">
          {(['flag', 'bell'] as const).map((t) => (
            <label key={t}>
              <input
                type="radio"
                name="robot-task"
                value={t}
                checked={task === t}
                onChange={() => {
                  // A run, and an error, belong to the task they came from.
                  setTask(t);
                  setRun(null);
                  setStep(0);
                  setError(null);
                }}
                data-testid={`robot-task-${t}`}
              />{' '}
              {TASKS[t].label}
            </label>
          ))}
        </div>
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
            {about.full}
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
            {about.arrangementLabel}{' '}
            <select
              value={arrangement}
              onChange={(e) => {
                const chosen = e.target.value;
                setArrangements((a) => ({ ...a, [task]: chosen }));
                setRun(null);
              }}
              data-testid={task === 'bell' ? 'robot-bells' : 'robot-flags'}
            >
              {(view?.arrangements ?? [about.arrangement]).map((a) => (
                <option key={a} value={a}>
                  {a.replaceAll('-', ' · ')}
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
                const typed = e.target.value;
                setInstructions((i) => ({ ...i, [task]: typed }));
              }}
              placeholder={task === 'bell' ? 'hit not green slowly' : 'red and blue up true'}
              data-testid="robot-instruction"
            />
          </label>{' '}
          <button type="submit" disabled={!model} data-testid="robot-run">
            Run
          </button>
        </form>
        <p className="muted">Words: {(view?.vocabulary ?? []).join(', ')}</p>
        {task === 'bell' ? (
          <BellReadout joints={joints} />
        ) : (
          <div className="robot-joints" aria-live="polite">
            <span>
              Left arm <output data-testid="joint-left">{(joints?.[0] ?? -0.8).toFixed(2)}</output>
            </span>{' '}
            <span>
              Right arm <output data-testid="joint-right">{(joints?.[1] ?? -0.8).toFixed(2)}</output>
            </span>{' '}
            <span className="muted">(UP 0.80, DOWN −0.80)</span>
          </div>
        )}
      </section>
      {shown ? <JointTraces run={shown} step={step} /> : null}
      {pca ? (
        <section className="card" aria-labelledby="robot-cells-heading">
          <h2 id="robot-cells-heading">What the network heard</h2>
          <p className="muted">
            The memory cells after each instruction of {pca.points.length} fresh runs, on their first two principal components.
          </p>
          <CellMap key={model?.id} pca={pca} />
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

/** The bell robot's ten joints at the step shown (home, all 0, before a run). */
function BellReadout({ joints }: { joints: number[] | null }) {
  return (
    <table className="robot-joints bell-joints" data-testid="bell-joints">
      <caption className="muted">The joints at the step shown (0 is home)</caption>
      <thead>
        <tr>
          <th scope="col">Joint</th>
          <th scope="col">Left arm</th>
          <th scope="col">Right arm</th>
        </tr>
      </thead>
      <tbody>
        {BELL_JOINTS.map((name, k) => (
          <tr key={name}>
            <th scope="row">{name}</th>
            <td>
              <output data-testid={`bell-left-${String(k)}`}>{(joints?.[k] ?? 0).toFixed(2)}</output>
            </td>
            <td>
              <output data-testid={`bell-right-${String(k)}`}>{(joints?.[k + BELL_JOINTS.length] ?? 0).toFixed(2)}</output>
            </td>
          </tr>
        ))}
      </tbody>
    </table>
  );
}

function clamp(v: number): number {
  return Math.max(-1, Math.min(1, v));
}
