// The shapes of parses and dialogues as the API contract describes
// them. The generated schema types parse bodies and edits as bare objects, so
// these spell them out (loopApi.ts puts them on the client's answers).

export type ParseNodeKind = 'terminal' | 'and' | 'or' | 'unknown';
export type Granularity = 'primitive' | 'intermediate' | 'task';

/** One node of a parse tree over the demonstration's states. */
export interface ParseNode {
  /** The model's node id. */
  node: number | null;
  kind: ParseNodeKind;
  name: string | null;
  labels: { frame: string; count: number }[] | null;
  /** Key-state indices [i, j] of the demonstration this node spans. */
  state_span: [number, number];
  time_span_ms: [number | null, number | null];
  states: [number, number];
  /** 0..1 */
  confidence: number;
  children: ParseNode[];
}

/** A parse without its identity (what a dialogue carries, re-parsed under its corrections). */
export interface ParseBody {
  demonstration_id: string;
  model_id: string;
  partial: boolean;
  log_score: number;
  states: number[];
  trees: ParseNode[];
  primitive: string[];
  complex: { frame: string; state_span: [number, number] }[];
}

export interface ParseView extends ParseBody {
  id: string;
  job_id: string | null;
  created_at: string;
}

/** A parse as listed (without its trees). */
export type ParseSummary = Omit<ParseView, 'trees'> & { trees?: ParseNode[] };

export type EditAct = 'confirm' | 'relabel' | 'reject' | 'split' | 'merge' | 'name' | 'undo';

export interface Edit {
  act: EditAct;
  label_id: string | null;
  /** The label tier; for an undo, the kind of thing undone. */
  tier: string;
  value: string;
  /** null for an undo. */
  state_span: [number, number] | null;
  event_seq: number | null;
}

export interface Turn {
  seq: number;
  speaker: 'studio' | 'teacher';
  text: string;
  edits: Edit[];
  created_at: string;
}

export interface Step {
  /** 1-based */
  index: number;
  node: number | null;
  name: string | null;
  state_span: [number, number];
  time_span_ms: [number, number];
  confidence: number;
  corrected: boolean;
}

export interface Question {
  state_span: [number, number];
  time_span_ms: [number, number];
  label: string | null;
  step: number | null;
}

export interface DialogueView {
  id: string;
  demonstration_id: string;
  model_id: string;
  status: 'open' | 'closed';
  granularity: Granularity;
  created_at: string;
  updated_at: string;
  turns: Turn[];
  parse: ParseBody;
  steps: Step[];
  question: Question | null;
}

export interface TurnResult {
  dialogue: DialogueView;
  reply: Turn;
  edits: Edit[];
}
