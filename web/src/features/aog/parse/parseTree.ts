import { type Granularity, type ParseNode } from '../api';
// Pure logic of the parse tree drawing: which nodes a granularity shows, the
// time span of each node, the rows brackets go in (by depth, never
// overlapping in a row), and the mapping from time to a horizontal position.

export const GRANULARITIES: { value: Granularity; label: string }[] = [
  { value: 'primitive', label: 'Primitive actions' },
  { value: 'intermediate', label: 'Intermediate steps' },
  { value: 'task', label: 'Whole task' },
];

/** What is needed to place a node in time when the parse has no times for it. */
export interface TimeContext {
  /** The demonstration's key-state times (ms), by index. */
  stateTimes: readonly number[];
  durationMs: number;
  /** How many states the parse covers (to place nodes proportionally without state times). */
  stateCount: number;
}

/** A node with where it sits in its tree. */
export interface PlacedNode {
  node: ParseNode;
  /** "0", "0.1", "0.1.2": the tree index, then the child indices. */
  key: string;
  /** Depth in its tree (0: the tree's root). */
  depth: number;
  startMs: number;
  endMs: number;
}

/** A node that is shown, with its row. */
export interface Bracket extends PlacedNode {
  row: number;
}

/** ms → percent of the demonstration's duration, clamped to 0..100. */
export function percentOf(ms: number, durationMs: number): number {
  if (durationMs <= 0) return 0;
  return Math.min(100, Math.max(0, (ms / durationMs) * 100));
}

/** The time of key state `i`: its stored time, else a proportional guess. */
export function stateMs(i: number, ctx: TimeContext): number {
  const t = ctx.stateTimes[i];
  if (t !== undefined) return t;
  const last = Math.max(1, ctx.stateCount - 1);
  return Math.round((Math.min(Math.max(0, i), last) / last) * ctx.durationMs);
}

/** A node's span in ms: its own times, else those of its states. */
export function spanMs(node: Pick<ParseNode, 'time_span_ms' | 'state_span'>, ctx: TimeContext): [number, number] {
  const [a, b] = node.time_span_ms;
  const start = a ?? stateMs(node.state_span[0], ctx);
  const end = b ?? stateMs(node.state_span[1], ctx);
  return start <= end ? [start, end] : [end, start];
}

/** Every node of the trees, parents before children. */
export function flatten(trees: readonly ParseNode[], ctx: TimeContext): PlacedNode[] {
  const out: PlacedNode[] = [];
  const walk = (node: ParseNode, key: string, depth: number) => {
    const [startMs, endMs] = spanMs(node, ctx);
    out.push({ node, key, depth, startMs, endMs });
    node.children.forEach((c, i) => {
      walk(c, `${key}.${String(i)}`, depth + 1);
    });
  };
  trees.forEach((t, i) => {
    walk(t, String(i), 0);
  });
  return out;
}

/**
 * Whether a granularity shows a node. Unexplained stretches show at every
 * granularity. The whole task is the root of a full parse; a partial parse has
 * no root of the task, so its fragments' tops stand in for it (and count as
 * intermediate steps too).
 */
export function shows(g: Granularity, p: Pick<PlacedNode, 'node' | 'depth'>, partial: boolean): boolean {
  const { kind } = p.node;
  if (kind === 'unknown') return true;
  switch (g) {
    case 'primitive':
      return kind === 'terminal';
    case 'intermediate':
      return kind !== 'terminal' && !(p.depth === 0 && !partial);
    case 'task':
      return p.depth === 0;
  }
}

/**
 * Rows for the shown nodes: a node goes at its depth among the shown nodes
 * (how many of its shown ancestors there are), or lower when something in that
 * row overlaps it.
 */
export function layoutBrackets(all: readonly PlacedNode[], g: Granularity, partial: boolean): Bracket[] {
  const shown = all.filter((p) => shows(g, p, partial));
  const shownKeys = new Set(shown.map((p) => p.key));
  const rows: [number, number][][] = [];
  return shown.map((p) => {
    const parts = p.key.split('.');
    let ancestors = 0;
    for (let n = 1; n < parts.length; n++) if (shownKeys.has(parts.slice(0, n).join('.'))) ancestors++;
    let row = ancestors;
    const overlaps = (r: number) => (rows[r] ?? []).some(([a, b]) => p.startMs < b && a < p.endMs);
    while (overlaps(row)) row++;
    (rows[row] ??= []).push([p.startMs, p.endMs]);
    return { ...p, row };
  });
}

/** How many rows the brackets take. */
export function rowCount(brackets: readonly Bracket[]): number {
  return brackets.reduce((n, b) => Math.max(n, b.row + 1), 0);
}

/** What a bracket says: the node's name, "?" when unlabelled, "unexplained" for a change the model cannot explain. */
export function nodeLabel(node: Pick<ParseNode, 'kind' | 'name'>): string {
  if (node.kind === 'unknown') return node.name ? `unexplained (${node.name})` : 'unexplained';
  return node.name ?? '?';
}

/** 0.873 → "87%" */
export function percentText(confidence: number): string {
  return `${String(Math.round(Math.min(1, Math.max(0, confidence)) * 100))}%`;
}

/** Opacity of a bracket: faint when unsure, never invisible. */
export function confidenceOpacity(confidence: number): number {
  return 0.35 + 0.65 * Math.min(1, Math.max(0, confidence));
}

export function sameSpan(a: readonly [number, number], b: readonly [number, number]): boolean {
  return a[0] === b[0] && a[1] === b[1];
}
