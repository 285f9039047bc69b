// The settings of a learn-aog job as the Learn form holds them (text fields)
// and their checked form, the job's `config`. Defaults are the learner's:
// λ 0.5 ("tight" language integration; 0 is "loose"), threshold 0.25,
// min support 2, beam 1 (greedy).
export interface LearnFields {
  lambda: string;
  threshold: string;
  minSupport: string;
  beam: string;
  parentModelId: string;
}

export interface LearnConfig {
  lambda: number;
  threshold: number;
  min_support: number;
  beam: number;
  parent_model_id?: string;
}

export const LAMBDA_PRESETS = [
  { name: 'tight', lambda: 0.5, hint: 'language shapes the grammar strongly' },
  { name: 'loose', lambda: 0, hint: 'structure from the states alone' },
] as const;

export const DEFAULT_FIELDS: LearnFields = { lambda: '0.5', threshold: '0.25', minSupport: '2', beam: '1', parentModelId: '' };

/** The preset a λ value is, or "custom". */
export function presetOf(lambda: string): string {
  const v = Number(lambda);
  return LAMBDA_PRESETS.find((p) => lambda.trim() !== '' && p.lambda === v)?.name ?? 'custom';
}

export type Checked = { ok: true; config: LearnConfig } | { ok: false; field: keyof LearnFields; message: string };

function number(text: string): number | null {
  if (text.trim() === '') return null;
  const v = Number(text);
  return Number.isFinite(v) ? v : null;
}

export function checkLearnFields(f: LearnFields): Checked {
  const lambda = number(f.lambda);
  if (lambda === null || lambda < 0 || lambda > 1) return { ok: false, field: 'lambda', message: 'λ is a number from 0 to 1' };
  const threshold = number(f.threshold);
  if (threshold === null || threshold < 0 || threshold > 1) {
    return { ok: false, field: 'threshold', message: 'the threshold is a number from 0 to 1' };
  }
  const minSupport = number(f.minSupport);
  if (minSupport === null || !Number.isInteger(minSupport) || minSupport < 1 || minSupport > 1000) {
    return { ok: false, field: 'minSupport', message: 'min support is a whole number from 1 to 1000' };
  }
  const beam = number(f.beam);
  if (beam === null || !Number.isInteger(beam) || beam < 1 || beam > 16) {
    return { ok: false, field: 'beam', message: 'the beam is a whole number from 1 to 16' };
  }
  const config: LearnConfig = { lambda, threshold, min_support: minSupport, beam };
  if (f.parentModelId) config.parent_model_id = f.parentModelId;
  return { ok: true, config };
}
