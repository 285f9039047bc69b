// The And-Or graph as the inspector works with it: its view of the model's
// nodes (labels as text, the state change as start/end), edges and
// occurrences, read defensively from a ModelView (a model stored by an older
// server may lack fields; metrics are free-form), plus the names the UI shows
// for a node (its symbol T12/A3/O0, its state change s3→s5, its caption).
import type { components } from '../../../api/schema';
import { formatFrame, type VerbFrame } from '../../frames/verbFrame';

type Schemas = components['schemas'];
type GraphEdge = Schemas['GraphEdge'];

export type NodeKind = 'terminal' | 'and' | 'or';

export interface LabelCount {
  /** The verb frame's text, e.g. "FOLD [PART: left sleeve]". */
  frame: string;
  count: number;
}

export interface AogNode {
  id: number;
  kind: NodeKind;
  start: number | null;
  end: number | null;
  label: string | null;
  labels: LabelCount[];
  support: number;
  root: boolean;
}

/** An edge: an And-node's child (with its place) or an Or-node's branch (with its probability). */
export type AogEdge = GraphEdge;

/** Where a node occurs in the training data, where both ends have times. */
export type Occurrence = Omit<Schemas['Occurrence'], 'time_span_ms'> & { time_span_ms: [number, number] };

export interface AogGraph {
  nodes: AogNode[];
  edges: AogEdge[];
  occurrences: Occurrence[];
}

export interface ModelMetrics {
  states: number | null;
  nodes: number | null;
  labelledNonterminals: number | null;
  nonterminals: number | null;
  demonstrations: number | null;
}

export type Loose = Record<string, unknown>;

/** A JSON object (not an array). */
export function isObject(v: unknown): v is Loose {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

/** A finite number, else null. */
export function num(v: unknown): number | null {
  return typeof v === 'number' && Number.isFinite(v) ? v : null;
}

function pair(v: unknown): [number, number] | null {
  if (!Array.isArray(v) || v.length < 2) return null;
  const a = num(v[0]);
  const b = num(v[1]);
  return a === null || b === null ? null : [a, b];
}

/** A frame as the server sends it (an object, or already its text) as text. */
export function frameText(frame: unknown): string {
  if (typeof frame === 'string') return frame;
  if (isObject(frame) && typeof frame.verb === 'string' && Array.isArray(frame.args)) {
    return formatFrame(frame as unknown as VerbFrame);
  }
  return '';
}

function readKind(v: unknown): NodeKind {
  return v === 'and' || v === 'or' ? v : 'terminal';
}

function readLabels(v: unknown): LabelCount[] {
  if (!Array.isArray(v)) return [];
  return v.flatMap((l: unknown) => {
    if (!isObject(l)) return [];
    const frame = frameText(l.frame);
    return frame ? [{ frame, count: num(l.count) ?? 0 }] : [];
  });
}

function readNode(v: unknown): AogNode | null {
  if (!isObject(v)) return null;
  const id = num(v.id);
  if (id === null) return null;
  const labels = readLabels(v.labels);
  const label = typeof v.label === 'string' && v.label !== '' ? v.label : (labels[0]?.frame ?? null);
  return {
    id,
    kind: readKind(v.kind),
    start: num(v.start_state),
    end: num(v.end_state),
    label,
    labels,
    support: num(v.support) ?? 0,
    root: v.root === true,
  };
}

function readEdge(v: unknown): AogEdge | null {
  if (!isObject(v)) return null;
  const from = num(v.from);
  const to = num(v.to);
  if (from === null || to === null) return null;
  return { from, to, order: num(v.order), probability: num(v.probability) };
}

function readOccurrence(v: unknown): Occurrence | null {
  if (!isObject(v)) return null;
  const node = num(v.node);
  const states = pair(v.state_span);
  const times = pair(v.time_span_ms);
  if (node === null || typeof v.demonstration_id !== 'string' || !states || !times) return null;
  return { node, demonstration_id: v.demonstration_id, state_span: states, time_span_ms: times };
}

function readList<T>(v: unknown, read: (x: unknown) => T | null): T[] {
  if (!Array.isArray(v)) return [];
  return v.map(read).filter((x): x is T => x !== null);
}

/** The graph view of a model (empty lists where the model has none). */
export function toAogGraph(view: { nodes?: unknown; edges?: unknown; occurrences?: unknown }): AogGraph {
  return {
    nodes: readList(view.nodes, readNode),
    edges: readList(view.edges, readEdge),
    occurrences: readList(view.occurrences, readOccurrence),
  };
}

/** An AoG model's metrics; the ones it lacks are null. */
/**
 * The λ an And-Or graph was induced with: `learn-aog` stores it under
 * `aog.induction`; a config written by hand may have it at the top.
 */
export function lambdaOf(config: unknown): number | null {
  if (!isObject(config)) return null;
  const aog = isObject(config.aog) ? config.aog : null;
  const induction = aog && isObject(aog.induction) ? aog.induction : null;
  return num(induction?.lambda) ?? num(config.lambda);
}

export function readMetrics(metrics: unknown): ModelMetrics {
  const m = isObject(metrics) ? metrics : {};
  return {
    states: num(m.states),
    nodes: num(m.nodes),
    labelledNonterminals: num(m.labelled_nonterminals),
    nonterminals: num(m.nonterminals),
    demonstrations: num(m.demonstrations),
  };
}

/** How many demonstrations a model was trained on (its training_data list, or its metric). */
export function trainingCount(trainingData: unknown, metrics: ModelMetrics): number | null {
  return Array.isArray(trainingData) ? trainingData.length : metrics.demonstrations;
}

const PREFIX: Record<NodeKind, string> = { terminal: 'T', and: 'A', or: 'O' };

/** T12, A3, O0. */
export function nodeSymbol(n: Pick<AogNode, 'id' | 'kind'>): string {
  return `${PREFIX[n.kind]}${n.id}`;
}

/** s3→s5, or "" where the node covers no single state change. */
export function statesText(n: Pick<AogNode, 'start' | 'end'>): string {
  const s = (v: number | null) => (v === null ? '?' : `s${v}`);
  return n.start === null && n.end === null ? '' : `${s(n.start)}→${s(n.end)}`;
}

/** The two lines a node is drawn with: its label (or symbol), then its states. */
export function nodeCaption(n: AogNode): string {
  const states = statesText(n);
  const head = n.label ?? nodeSymbol(n);
  return states ? `${head}\n${states}` : head;
}

export const KIND_NAMES: Record<NodeKind, string> = { terminal: 'Terminal', and: 'And-node', or: 'Or-node' };

/** The editor's deep link to an occurrence's span. */
export function occurrenceHref(o: Occurrence): string {
  const [a, b] = o.time_span_ms;
  return `/demonstrations/${encodeURIComponent(o.demonstration_id)}?start_ms=${Math.round(a)}&end_ms=${Math.round(b)}`;
}
