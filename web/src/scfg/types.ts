// The shapes the server sends for SCFG action recognition: grammar
// checks, one demonstration's recognition, the confusion matrix over many, and
// what was learned by associating objects with recognised actions.
export interface Diagnostic { line: number; column: number; end_column: number; severity: 'error' | 'warning'; message: string }
export interface GrammarCheck { ok: boolean; diagnostics: Diagnostic[]; formatted: string | null; start: string | null; actions: string[]; terminals: string[]; rules: number }
export interface ScfgTreeNode { label: string; start: number; end: number; children?: ScfgTreeNode[] }
export interface ActionScore { action: string; inside_logprob: number | null; viterbi_logprob: number | null }
export interface PathSegment { terminal: string; start_ms: number; end_ms: number }
export interface Recognition {
  parse_id: string; model_id: string; created_at: string;
  action: string | null;            // null when not recognised
  recognised: boolean;
  best_action: string | null;       // the most probable action even when not recognised; null: no parse at all
  path: string[] | null;            // one terminal per time step ("SKIP" where the wildcard absorbed it)
  viterbi_logprob: number | null; inside_logprob: number | null;   // natural logs
  tree: ScfgTreeNode | null; steps: number; actions: ActionScore[]; min_logprob_per_step: number;
  t_ms: number[];                   // start time of each step
  step_ms: number;                  // a step's duration
  terminals: string[];              // the grammar's terminals, the order of each detectors row
  detectors: number[][];            // per step, per terminal, in [0, 1]
  prefix: Record<string, (number | null)[]>;   // per action: ln prefix probability after each step (null = 0)
  segments: PathSegment[];
  /** The colour word of the object's learned histogram (box study), when the demonstration has one. */
  object_colour?: string | null;          // runs of equal terminals in the path, in ms
}
export interface ConfusionRow { truth: string; counts: number[] /* one per action, then X (not recognised) */; total: number }
export interface Confusion { model_id: string; truth_tier: string; actions: string[]; rows: ConfusionRow[]; accuracy: number | null; unlabelled: number }
export interface Association { colour: string; action: string; count: number; total: number; sentence: string }
