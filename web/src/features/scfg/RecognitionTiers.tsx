// One demonstration's SCFG recognition as three timeline tiers, on the same
// px scale as the tiers around them: what the low-level detectors said (a
// heat map, the parsed path outlined, as Table II of the paper prints it),
// the parsed path as segments, and how sure the parser was of each action as
// the steps came in. The heat map is drawn in the colour scheme's colours.
import { useEffect, useRef } from 'react';
import { themeColour, useColourScheme, withAlpha } from '../../shared/theme';
import { actionColour, heatmapCells, prefixPosterior, seconds, terminalColour } from './tiers';
import { type Recognition } from './api';

interface Props {
  recognition: Recognition;
  xOf: (ms: number) => number;
  widthPx: number;
}

const ROW_PX = 10;
const CHART_PX = 56;
/** Browsers refuse (or blank) very wide canvases: past this, the heat map is stretched. */
const MAX_CANVAS_PX = 8192;

function Heatmap({ recognition, xOf, widthPx }: Props) {
  const canvas = useRef<HTMLCanvasElement>(null);
  const rows = Math.max(1, recognition.terminals.length);
  const dpr = typeof window === 'undefined' ? 1 : window.devicePixelRatio || 1;
  const cssWidth = Math.max(1, widthPx);
  const pixelWidth = Math.max(1, Math.min(Math.round(cssWidth * dpr), MAX_CANVAS_PX));
  const pixelHeight = Math.round(rows * ROW_PX * dpr);
  const scheme = useColourScheme();

  useEffect(() => {
    const ctx = canvas.current?.getContext('2d');
    if (!ctx) return; // jsdom, or a browser without 2d canvas: nothing to draw
    ctx.setTransform(pixelWidth / cssWidth, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, cssWidth, rows * ROW_PX);
    const cells = heatmapCells(recognition, xOf);
    const cell = themeColour('--heatmap-cell', '#2857c5');
    for (const c of cells) {
      ctx.fillStyle = withAlpha(cell, c.value);
      ctx.fillRect(c.x, c.row * ROW_PX, Math.max(1, c.width), ROW_PX);
    }
    // Outlines after every fill, so a neighbour's fill cannot cover them.
    ctx.strokeStyle = themeColour('--fg', '#1d2330');
    ctx.lineWidth = 1.5;
    for (const c of cells) if (c.onPath) ctx.strokeRect(c.x + 0.75, c.row * ROW_PX + 0.75, Math.max(1, c.width - 1.5), ROW_PX - 1.5);
  }, [recognition, xOf, cssWidth, pixelWidth, dpr, rows, scheme]);

  return (
    <div
      className="tier scfg-detectors"
      data-testid="tier-detectors"
      style={{ height: `${String(rows * ROW_PX + 1)}px` }}
      title="Detectors: each terminal's probability per step (stronger colour: more likely); outlined: the parsed path"
    >
      <canvas
        ref={canvas}
        width={pixelWidth}
        height={pixelHeight}
        style={{ width: `${String(cssWidth)}px`, height: `${String(rows * ROW_PX)}px` }}
        role="img"
        aria-label={`Detector probabilities of ${recognition.terminals.join(', ')} over ${String(recognition.t_ms.length)} steps`}
      />
      <div className="scfg-row-names tier-gutter" aria-hidden="true">
        {recognition.terminals.map((t) => (
          <span key={t}>{t}</span>
        ))}
      </div>
    </div>
  );
}

function PathTier({ recognition, xOf }: Props) {
  return (
    <div className="tier scfg-path" data-testid="tier-path" title="The parsed path: the terminal that explains each stretch">
      <span className="tier-name">path</span>
      {recognition.segments.map((s) => {
        const left = xOf(s.start_ms);
        const width = Math.max(2, xOf(s.end_ms) - left);
        const skip = s.terminal === 'SKIP';
        return (
          <span
            key={s.start_ms}
            className={`path-segment${skip ? ' skip' : ''}`}
            data-terminal={s.terminal}
            style={{ left: `${String(left)}px`, width: `${String(width)}px`, background: skip ? undefined : terminalColour(recognition.terminals, s.terminal) }}
            title={`${s.terminal} ${seconds(s.start_ms)}–${seconds(s.end_ms)} s`}
          >
            {width >= 24 ? s.terminal : null}
          </span>
        );
      })}
    </div>
  );
}

/** Consecutive defined points: a null (no action can explain the prefix) breaks the line. */
function runs(points: ([number, number] | null)[]): [number, number][][] {
  const out: [number, number][][] = [];
  let current: [number, number][] = [];
  for (const p of [...points, null]) {
    if (p) current.push(p);
    else if (current.length) {
      // A lone point would draw nothing: repeat it, the round cap makes a dot.
      out.push(current.length === 1 && current[0] ? [current[0], current[0]] : current);
      current = [];
    }
  }
  return out;
}

function PrefixTier({ recognition, xOf, widthPx }: Props) {
  const actions = recognition.actions.map((a) => a.action);
  const posterior = prefixPosterior(recognition.prefix, actions);
  const y = (p: number) => 3 + (1 - p) * (CHART_PX - 6);
  // Each point is the posterior once its step has been seen: the step's end.
  const xAt = (step: number) => xOf((recognition.t_ms[step] ?? 0) + recognition.step_ms);
  const emphasised = recognition.action ?? recognition.best_action;
  return (
    <div
      className="tier scfg-prefix"
      data-testid="tier-prefix"
      style={{ height: `${String(CHART_PX + 1)}px` }}
      title="P(action | the steps so far): how the parser's belief in each action grew"
    >
      <svg width={Math.max(1, widthPx)} height={CHART_PX} aria-hidden="true">
        <line className="scfg-half" x1={0} x2={widthPx} y1={y(0.5)} y2={y(0.5)} />
        {actions.map((action, k) =>
          runs((posterior[k] ?? []).map((p, step) => (p === null ? null : [xAt(step), y(p)]))).map((run) => (
            <polyline
              key={`${action}-${String(run[0]?.[0] ?? 0)}`}
              data-action={action}
              points={run.map(([px, py]) => `${px.toFixed(1)},${py.toFixed(1)}`).join(' ')}
              fill="none"
              stroke={actionColour(actions, action)}
              strokeWidth={action === emphasised ? 2.5 : 1.25}
              strokeLinecap="round"
              strokeLinejoin="round"
            />
          )),
        )}
      </svg>
      <ul className="scfg-legend tier-gutter" aria-label="Actions">
        {actions.map((action) => (
          <li key={action} data-action={action}>
            <span className="swatch" style={{ background: actionColour(actions, action) }} aria-hidden="true" />
            {action === recognition.action ? <strong>{action}</strong> : action}
          </li>
        ))}
      </ul>
    </div>
  );
}

export function RecognitionTiers(props: Props) {
  return (
    <>
      <Heatmap {...props} />
      <PathTier {...props} />
      <PrefixTier {...props} />
    </>
  );
}
