// The two shoulder joints over a run's steps, as a small chart: the words
// under the steps that heard them, a mark where the paper scores the arms
// (six steps after the last word, §3.3) and a cursor at the step shown.
import { jointsAt, type RobotRunView } from './api';

const W = 640;
const H = 150;
const PAD = { left: 36, right: 8, top: 8, bottom: 34 };

export function JointTraces({ run, step }: { run: RobotRunView; step: number }) {
  const n = run.joints.length;
  const x = (i: number) => PAD.left + ((W - PAD.left - PAD.right) * i) / Math.max(1, n - 1);
  const y = (v: number) => PAD.top + ((H - PAD.top - PAD.bottom) * (1 - v)) / 2;
  const line = (arm: 0 | 1) => run.joints.map((_, i) => `${x(i).toFixed(1)},${y(jointsAt(run, i)[arm]).toFixed(1)}`).join(' ');
  const firstWord = run.last_word_step - run.words.length + 1;
  const scored = run.last_word_step + 6;
  return (
    <figure className="joint-traces">
      <svg viewBox={`0 0 ${W} ${H}`} role="img" aria-label="Joint values over the run's steps" data-testid="joint-traces">
        {[0.8, 0, -0.8].map((v) => (
          <g key={v}>
            <line x1={PAD.left} x2={W - PAD.right} y1={y(v)} y2={y(v)} className="grid" />
            <text x={PAD.left - 4} y={y(v) + 4} textAnchor="end">
              {v.toFixed(1)}
            </text>
          </g>
        ))}
        {scored < n ? <line x1={x(scored)} x2={x(scored)} y1={PAD.top} y2={H - PAD.bottom} className="scored" /> : null}
        <polyline points={line(0)} className="left" />
        <polyline points={line(1)} className="right" />
        <line x1={x(step)} x2={x(step)} y1={PAD.top} y2={H - PAD.bottom} className="cursor" />
        {run.words.map((w, k) => (
          <text key={k} x={x(firstWord + k)} y={H - PAD.bottom + 16} textAnchor="middle" className="word">
            {w}
          </text>
        ))}
      </svg>
      <figcaption className="muted">
        <span className="key left">left arm</span> <span className="key right">right arm</span>; the dashed line is where the paper
        scores the posture (six steps after the last word).
      </figcaption>
    </figure>
  );
}
