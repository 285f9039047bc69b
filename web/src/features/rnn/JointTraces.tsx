// The joints over a run's steps, as a small chart: the words under the steps
// that heard them, a cursor at the step shown, and where the paper scores the
// arms — six steps after the last word for the flag task (§3.3), the whole
// action for the bell task (§4.3, shaded). The flag task has one shoulder
// per arm; the bell task five joints per arm, the shoulder pitch drawn bold.
import { BELL_JOINTS, jointsAt, type RobotRunView } from './api';

const W = 640;
const H = 150;
const PAD = { left: 36, right: 8, top: 8, bottom: 34 };

export function JointTraces({ run, step }: { run: RobotRunView; step: number }) {
  const n = run.joints.length;
  const perArm = Math.max(1, Math.floor((run.joints[0]?.length ?? 2) / 2));
  const x = (i: number) => PAD.left + ((W - PAD.left - PAD.right) * i) / Math.max(1, n - 1);
  const y = (v: number) => PAD.top + ((H - PAD.top - PAD.bottom) * (1 - v)) / 2;
  const line = (joint: number) => run.joints.map((_, i) => `${x(i).toFixed(1)},${y(jointsAt(run, i)[joint] ?? 0).toFixed(1)}`).join(' ');
  const firstWord = run.last_word_step - run.words.length + 1;
  const bell = run.task === 'bell';
  const scored = run.last_word_step + 6;
  const actionEnd = Math.min(n - 1, run.last_word_step + (run.action_steps ?? 0));
  const grid = bell ? [0.5, 0, -0.5] : [0.8, 0, -0.8];
  return (
    <figure className="joint-traces">
      <svg viewBox={`0 0 ${String(W)} ${String(H)}`} role="img" aria-label="Joint values over the run's steps" data-testid="joint-traces">
        {grid.map((v) => (
          <g key={v}>
            <line x1={PAD.left} x2={W - PAD.right} y1={y(v)} y2={y(v)} className="grid" />
            <text x={PAD.left - 4} y={y(v) + 4} textAnchor="end">
              {v.toFixed(1)}
            </text>
          </g>
        ))}
        {bell && run.action_steps ? (
          <rect
            x={x(run.last_word_step)}
            width={Math.max(0, x(actionEnd) - x(run.last_word_step))}
            y={PAD.top}
            height={H - PAD.top - PAD.bottom}
            className="action"
            data-testid="joint-traces-action"
          />
        ) : null}
        {!bell && scored < n ? <line x1={x(scored)} x2={x(scored)} y1={PAD.top} y2={H - PAD.bottom} className="scored" /> : null}
        {Array.from({ length: 2 * perArm }, (_, joint) => (
          <polyline
            key={joint}
            points={line(joint)}
            className={`${joint < perArm ? 'left' : 'right'}${joint % perArm === 0 ? '' : ' minor'}`}
          />
        ))}
        <line x1={x(step)} x2={x(step)} y1={PAD.top} y2={H - PAD.bottom} className="cursor" />
        {run.words.map((w, k) => (
          <text key={k} x={x(firstWord + k)} y={H - PAD.bottom + 16} textAnchor="middle" className="word">
            {w}
          </text>
        ))}
      </svg>
      <figcaption className="muted">
        <span className="key left">left arm</span> <span className="key right">right arm</span>
        {bell
          ? `; bold: the ${BELL_JOINTS[0] ?? ''}, thin: the other joints; shaded: the action the paper scores (RMSE < 0.04 over it).`
          : '; the dashed line is where the paper scores the posture (six steps after the last word).'}
      </figcaption>
    </figure>
  );
}
