// The pure part of the glove view: the shared time axis, the nearest frame,
// channel groups, the heat maps' colour scales, bone colours from force, and
// the label tiers' values and colours (kept out of the .tsx files, which may
// only export components).
import type { Label, UndoResult } from '../../api/client';
import { type GloveChannels, type GloveHand } from './api';

/** The tiers the view draws, in this order, when the demonstration has them. */
export const GLOVE_TIERS = ['events_taog', 'events', 'primitive'] as const;

/** ms ↔ px on a row of the view: 0 ms at x 0, `endMs` at `widthPx`. */
export interface Axis {
  endMs: number;
  widthPx: number;
}

export function xOf(axis: Axis, ms: number): number {
  return axis.endMs > 0 ? (ms / axis.endMs) * axis.widthPx : 0;
}

/** The time under x px, clamped to the axis. */
export function msOf(axis: Axis, x: number): number {
  if (axis.widthPx <= 0) return 0;
  return Math.min(axis.endMs, Math.max(0, (x / axis.widthPx) * axis.endMs));
}

/** The typical frame step (median difference), 50 ms when there is one frame or none. */
export function frameStep(tMs: readonly number[]): number {
  const d: number[] = [];
  for (let i = 1; i < tMs.length; i++) d.push((tMs[i] ?? 0) - (tMs[i - 1] ?? 0));
  d.sort((a, b) => a - b);
  const mid = d[Math.floor(d.length / 2)];
  return mid !== undefined && mid > 0 ? mid : 50;
}

/** Where the axis ends: one step past the last frame. */
export function axisEnd(tMs: readonly number[]): number {
  const last = tMs.at(-1);
  return last === undefined ? 1000 : last + frameStep(tMs);
}

/** The index of the frame nearest `ms` (0 when there are none); `tMs` ascending. */
export function nearestFrame(tMs: readonly number[], ms: number): number {
  let lo = 0;
  let hi = tMs.length - 1;
  if (hi <= 0) return 0;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if ((tMs[mid] ?? 0) <= ms) lo = mid;
    else hi = mid;
  }
  return Math.abs((tMs[hi] ?? 0) - ms) < Math.abs(ms - (tMs[lo] ?? 0)) ? hi : lo;
}

/** A channel's group: its name up to the first separator ("thumb_prox_roll" → "thumb"). */
export function channelGroup(name: string): string {
  return name.split(/[_.\s/-]/)[0] ?? name;
}

export interface GroupRun {
  group: string;
  start: number;
  count: number;
}

/** Consecutive channels of one group, for the row labels. */
export function groupRuns(names: readonly string[]): GroupRun[] {
  const runs: GroupRun[] = [];
  names.forEach((name, i) => {
    const group = channelGroup(name);
    const last = runs.at(-1);
    if (last?.group === group) last.count++;
    else runs.push({ group, start: i, count: 1 });
  });
  return runs;
}

export type Rgb = [number, number, number];

function mix(a: Rgb, b: Rgb, u: number): Rgb {
  return [Math.round(a[0] + (b[0] - a[0]) * u), Math.round(a[1] + (b[1] - a[1]) * u), Math.round(a[2] + (b[2] - a[2]) * u)];
}

/** Piecewise-linear through evenly spaced stops, u in 0..1. */
function ramp(stops: readonly Rgb[], u: number): Rgb {
  const v = Math.min(1, Math.max(0, Number.isFinite(u) ? u : 0)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(v));
  const a = stops[i] ?? [0, 0, 0];
  const b = stops[i + 1] ?? a;
  return mix(a, b, v - i);
}

const DIVERGING: Rgb[] = [
  [33, 102, 172],
  [146, 197, 222],
  [247, 247, 247],
  [244, 165, 130],
  [178, 24, 43],
];
const SEQUENTIAL: Rgb[] = [
  [255, 255, 255],
  [254, 224, 144],
  [244, 109, 67],
  [165, 0, 38],
  [60, 0, 20],
];
const BONE: Rgb[] = [
  [150, 158, 168],
  [244, 109, 67],
  [165, 0, 38],
];

/** Blue (−1) – white (0) – red (+1). */
export function divergingRgb(u: number): Rgb {
  return ramp(DIVERGING, (u + 1) / 2);
}

/** White (0) to dark red (1). */
export function sequentialRgb(v: number): Rgb {
  return ramp(SEQUENTIAL, v);
}

/** A bone's colour on white: grey without force, orange to red with it. */
export function boneRgb(v: number): Rgb {
  return ramp(BONE, v);
}

export function css(c: Rgb): string {
  return `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
}

/** How far a z-score reaches before the pose colour saturates. */
export const Z_RANGE = 2.5;

/** Per channel: mean and standard deviation (1 where the channel is flat). */
export function channelStats(values: readonly (readonly number[])[]): { mean: number; sd: number }[] {
  return values.map((row) => {
    const n = Math.max(1, row.length);
    const mean = row.reduce((s, v) => s + v, 0) / n;
    const variance = row.reduce((s, v) => s + (v - mean) ** 2, 0) / n;
    const sd = Math.sqrt(variance);
    return { mean, sd: sd > 1e-9 ? sd : 1 };
  });
}

/** The colour of every cell, `[channel][t]`: pose as a per-channel z-score, force as 0..1. */
export function cellColours(kind: 'pose' | 'force', channels: GloveChannels): string[][] {
  if (kind === 'force') return channels.values.map((row) => row.map((v) => css(sequentialRgb(v))));
  const stats = channelStats(channels.values);
  return channels.values.map((row, c) => {
    const { mean, sd } = stats[c] ?? { mean: 0, sd: 1 };
    return row.map((v) => css(divergingRgb((v - mean) / sd / Z_RANGE)));
  });
}

/** Each bone's colour at a frame from its sensor's force (grey where it has none). */
export function boneColours(hand: GloveHand, force: GloveChannels, frame: number): string[] {
  return hand.bones.map((_, b) => {
    const sensor = hand.bone_sensor[b];
    const v = sensor === null || sensor === undefined ? 0 : (force.values[sensor]?.[frame] ?? 0);
    return css(boneRgb(v));
  });
}

/** The mean palm force at a frame (0 without palm sensors). */
export function palmForce(hand: GloveHand, force: GloveChannels, frame: number): number {
  if (hand.palm_sensors.length === 0) return 0;
  return hand.palm_sensors.reduce((s, i) => s + (force.values[i]?.[frame] ?? 0), 0) / hand.palm_sensors.length;
}

/** The k of "e{k}", or null for another value. */
export function eventIndex(value: string): number | null {
  const m = /^e(\d+)$/.exec(value);
  return m ? Number(m[1]) : null;
}

/** What a tier's segment may be set to: e0..e{k-1} (k = the largest seen + 1, at least 5), then its other values. */
export function tierOptions(labels: readonly Pick<Label, 'value'>[]): string[] {
  const seen = labels.map((l) => eventIndex(l.value)).filter((k): k is number => k !== null);
  const k = Math.max(5, ...seen.map((n) => n + 1));
  const events = Array.from({ length: k }, (_, i) => `e${String(i)}`);
  const others = [...new Set(labels.map((l) => l.value).filter((v) => eventIndex(v) === null))].sort();
  return [...events, ...others];
}

/** Event labels: e{k} takes colour k, so that every tier agrees. */
export const EVENT_PALETTE = ['#4e79a7', '#f28e2b', '#59a14f', '#e15759', '#76b7b2', '#edc948', '#b07aa1', '#ff9da7', '#9c755f', '#86bcb6'];
/** Other values (ground truth): a palette of their own, by their place among the sorted values. */
export const VALUE_PALETTE = ['#2857c5', '#c0392b', '#1e7a3c', '#8e44ad', '#d26a00', '#16808a', '#6b4f1d', '#b8336a'];

/** A colour per value: `others` is every non-event value the view shows, in a fixed order. */
export function valueColour(value: string, others: readonly string[]): string {
  const k = eventIndex(value);
  if (k !== null) return EVENT_PALETTE[k % EVENT_PALETTE.length] ?? '#a0aec0';
  const i = others.indexOf(value);
  return i < 0 ? '#a0aec0' : (VALUE_PALETTE[i % VALUE_PALETTE.length] ?? '#a0aec0');
}

/** A tier's labels on the glove's time axis (ms labels only), by start. */
export function tierLabels(labels: readonly Label[], tier: string): Label[] {
  return labels.filter((l) => l.tier === tier && l.unit === 'ms').sort((a, b) => a.start - b.start || a.end - b.end);
}

/** What an undo or redo did, in a sentence. */
export function undoText(direction: 'undo' | 'redo', r: UndoResult): string {
  if (!r.report) return direction === 'undo' ? 'Nothing to undo.' : 'Nothing to redo.';
  const what = r.report.action === 'create' ? 'restored' : r.report.action === 'delete' ? 'removed' : 'changed back';
  return `${direction === 'undo' ? 'Undid' : 'Redid'}: ${r.report.entity} ${what}.`;
}

/** Seconds with one decimal: 1530 → "1.5". */
export function seconds(ms: number): string {
  return (ms / 1000).toFixed(1);
}

/** A ruler step (ms) that puts ticks at least `minPx` apart. */
export function tickStep(axis: Axis, minPx = 64): number {
  const steps = [100, 200, 500, 1000, 2000, 5000, 10000, 20000, 30000, 60000, 120000, 300000];
  for (const s of steps) if (xOf(axis, s) >= minPx) return s;
  return steps.at(-1) ?? 300000;
}
