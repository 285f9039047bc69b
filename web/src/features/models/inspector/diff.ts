// Comparing two models: the ModelDiff of GET /models/{id}/diff?against=other
// read defensively, turned into marks for each side's graph (added green,
// removed red, relabelled orange, changed branch probabilities on edges) and
// into the textual list of differences. "before" is the other model's value,
// "after" this model's.
import type { GraphDiff } from '../../../api/client';
import { edgeKey, formatProbability, type GraphMarks } from './graph';
import { isObject, nodeSymbol, num, statesText, type AogGraph, type AogNode, type Loose } from './model';

/** How one model differs from another (GET /models/{id}/diff). */
export type ModelDiff = GraphDiff;
export type Relabel = ModelDiff['relabelled'][number];
/** An Or-branch whose probability differs; a branch found in one graph only has null for the other's child and value. */
export type ProbabilityChange = ModelDiff['probability_changed'][number];

const text = (v: unknown): string | null => (typeof v === 'string' ? v : null);
const ids = (v: unknown): number[] => (Array.isArray(v) ? v.map(num).filter((x): x is number => x !== null) : []);
const objects = (v: unknown): Loose[] => (Array.isArray(v) ? v.filter(isObject) : []);

/** A diff as the server sent it, with malformed entries left out. */
export function toModelDiff(raw: unknown): ModelDiff {
  const d = isObject(raw) ? raw : {};
  const relabelled = objects(d.relabelled).flatMap((r): Relabel[] => {
    const node = num(r.node);
    const other = num(r.other_node);
    return node === null || other === null ? [] : [{ node, other_node: other, before: text(r.before), after: text(r.after) }];
  });
  const changed = objects(d.probability_changed).flatMap((p): ProbabilityChange[] => {
    const [node, other, child, otherChild, before, after] = [p.node, p.other_node, p.child, p.other_child, p.before, p.after].map(num);
    if (node == null || other == null || (child == null && otherChild == null)) return [];
    return [{ node, other_node: other, child: child ?? null, other_child: otherChild ?? null, before: before ?? null, after: after ?? null }];
  });
  const matched = (Array.isArray(d.matched) ? d.matched : []).flatMap((m): [number, number][] => {
    const p = Array.isArray(m) ? ids(m) : [];
    return p.length === 2 && p[0] !== undefined && p[1] !== undefined ? [[p[0], p[1]]] : [];
  });
  return { added: ids(d.added), removed: ids(d.removed), relabelled, probability_changed: changed, matched };
}

export function relabelNote(r: Pick<Relabel, 'before' | 'after'>): string {
  return `${r.before ?? '(no label)'} → ${r.after ?? '(no label)'}`;
}

export function probabilityNote(p: Pick<ProbabilityChange, 'before' | 'after'>): string {
  const f = (v: number | null) => (v === null ? '—' : formatProbability(v));
  return `${f(p.before)} → ${f(p.after)}`;
}

/** Marks on this model's graph (the "after" side): added nodes, relabelled nodes, changed branches. */
export function marksForModel(diff: ModelDiff): GraphMarks {
  const marks: GraphMarks = { nodes: new Map(), edges: new Map() };
  for (const id of diff.added) marks.nodes.set(id, { mark: 'added' });
  for (const r of diff.relabelled) marks.nodes.set(r.node, { mark: 'relabelled', note: relabelNote(r) });
  for (const p of diff.probability_changed) if (p.child !== null) marks.edges.set(edgeKey(p.node, p.child), probabilityNote(p));
  return marks;
}

/** Marks on the other model's graph (the "before" side): removed nodes, relabelled nodes, changed branches. */
export function marksForOther(diff: ModelDiff): GraphMarks {
  const marks: GraphMarks = { nodes: new Map(), edges: new Map() };
  for (const id of diff.removed) marks.nodes.set(id, { mark: 'removed' });
  for (const r of diff.relabelled) marks.nodes.set(r.other_node, { mark: 'relabelled', note: relabelNote(r) });
  for (const p of diff.probability_changed) {
    if (p.other_child !== null) marks.edges.set(edgeKey(p.other_node, p.other_child), probabilityNote(p));
  }
  return marks;
}

export type DiffKind = 'added' | 'removed' | 'relabelled' | 'probability';

export interface DiffLine {
  kind: DiffKind;
  text: string;
  /** The node in this model the line is about (null for a removed one). */
  node: number | null;
  /** The node in the other model (null for an added one). */
  otherNode: number | null;
}

function describe(graph: AogGraph | null, id: number, withLabel = true): string {
  const n: AogNode | undefined = graph?.nodes.find((x) => x.id === id);
  if (!n) return `#${id}`;
  const states = statesText(n);
  return [nodeSymbol(n), withLabel && n.label ? `“${n.label}”` : '', states].filter(Boolean).join(' ');
}

/** The differences as sentences, in the order added, removed, relabelled, probabilities. */
export function diffLines(diff: ModelDiff, model: AogGraph | null, other: AogGraph | null): DiffLine[] {
  const lines: DiffLine[] = [];
  for (const id of diff.added) lines.push({ kind: 'added', text: `Added ${describe(model, id)}`, node: id, otherNode: null });
  for (const id of diff.removed) lines.push({ kind: 'removed', text: `Removed ${describe(other, id)}`, node: null, otherNode: id });
  for (const r of diff.relabelled) {
    lines.push({
      kind: 'relabelled',
      text: `Relabelled ${describe(model, r.node, false)}: ${relabelNote(r)}`,
      node: r.node,
      otherNode: r.other_node,
    });
  }
  for (const p of diff.probability_changed) {
    const child =
      p.child !== null ? describe(model, p.child) : p.other_child !== null ? `${describe(other, p.other_child)} (only before)` : '?';
    const where = p.child !== null && p.other_child === null ? ' (only after)' : '';
    lines.push({
      kind: 'probability',
      text: `Branch ${describe(model, p.node)} → ${child}${where}: ${probabilityNote(p)}`,
      node: p.node,
      otherNode: p.other_node,
    });
  }
  return lines;
}
