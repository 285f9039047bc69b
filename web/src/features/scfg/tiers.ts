import { type Recognition } from './api';
// The pure part of the recognition tiers and summary: heat-map geometry, the
// posterior of each action as the steps come in, log-sum-exp, and the fixed
// colours of terminals and actions (kept here so that the tiers, the legend
// and the summary agree, and because .tsx files may only export components).

/** Ten distinguishable colours; a terminal's colour is its place in the grammar's list. */
export const TERMINAL_PALETTE = ['#4e79a7', '#f28e2b', '#59a14f', '#e15759', '#76b7b2', '#edc948', '#b07aa1', '#ff9da7', '#9c755f', '#86bcb6'];
/** Actions get darker colours so their lines read over the light heat map. */
export const ACTION_PALETTE = ['#2857c5', '#c0392b', '#1e7a3c', '#8e44ad', '#d26a00', '#16808a', '#6b4f1d', '#b8336a'];

export function terminalColour(terminals: readonly string[], terminal: string): string {
  const i = terminals.indexOf(terminal);
  return i < 0 ? '#a0aec0' : (TERMINAL_PALETTE[i % TERMINAL_PALETTE.length] ?? '#a0aec0');
}

export function actionColour(actions: readonly string[], action: string): string {
  const i = Math.max(0, actions.indexOf(action));
  return ACTION_PALETTE[i % ACTION_PALETTE.length] ?? '#2857c5';
}

/** ln Σ exp(v), without overflow (the values are logs of tiny probabilities). */
export function logSumExp(values: readonly number[]): number {
  const finite = values.filter((v) => !Number.isNaN(v));
  const max = Math.max(...finite);
  if (!Number.isFinite(max)) return max;
  return max + Math.log(finite.reduce((s, v) => s + Math.exp(v - max), 0));
}

/** Normalises logs into shares that sum to 1; null (probability 0) gives 0; all null: all null. */
export function softmax(logs: readonly (number | null)[]): (number | null)[] {
  const present = logs.filter((v): v is number => v !== null && !Number.isNaN(v));
  if (present.length === 0) return logs.map(() => null);
  const total = logSumExp(present);
  return logs.map((v) => (v === null || Number.isNaN(v) ? 0 : Math.exp(v - total)));
}

export interface HeatmapCell {
  x: number;
  width: number;
  /** The terminal's index in recognition.terminals. */
  row: number;
  value: number;
  /** The parsed path went through this terminal at this step. */
  onPath: boolean;
}

/** One cell per step and terminal, on the timeline's px scale. */
export function heatmapCells(recognition: Recognition, xOf: (ms: number) => number): HeatmapCell[] {
  const { t_ms: times, step_ms: stepMs, terminals, detectors, path } = recognition;
  return times.flatMap((t, step) => {
    const x = xOf(t);
    const width = xOf(t + stepMs) - x;
    return terminals.map((terminal, row) => ({
      x,
      width,
      row,
      value: detectors[step]?.[row] ?? 0,
      onPath: path?.[step] === terminal,
    }));
  });
}

/**
 * P(action | the steps so far), per action and step: the prefix probabilities
 * normalised over the actions. A step where no action has a prefix (all null)
 * is a gap (null for every action).
 */
export function prefixPosterior(prefix: Record<string, (number | null)[]>, actions: readonly string[]): (number | null)[][] {
  const steps = Math.max(0, ...actions.map((a) => prefix[a]?.length ?? 0));
  const out = actions.map(() => new Array<number | null>(steps).fill(null));
  for (let s = 0; s < steps; s++) {
    const shares = softmax(actions.map((a) => prefix[a]?.[s] ?? null));
    shares.forEach((p, k) => {
      const row = out[k];
      if (row) row[s] = p;
    });
  }
  return out;
}

/** 1234 → "1.2" (seconds, as the path tier's titles print them). */
export function seconds(ms: number): string {
  return (ms / 1000).toFixed(1);
}
