// The settings of a learn-aog job as the Learn form holds them (text fields)
// and their checked form, the job's `config`. Defaults and ranges are the
// server's, from the API document (../api/jobSettings, generated): λ 0.5
// ("tight" language integration; 0 is "loose"), threshold 0.25, min support
// 2, beam 1 (greedy) as the learner has them today.
import { JOB_SETTINGS, type JobSetting } from '../../api/jobSettings';
import type { components } from '../../api/schema';

export type LearnConfig = components['schemas']['LearnAogConfig'];

export interface LearnFields {
  lambda: string;
  threshold: string;
  minSupport: string;
  beam: string;
  parentModelId: string;
}

export const LAMBDA_PRESETS = [
  { name: 'tight', lambda: 0.5, hint: 'language shapes the grammar strongly' },
  { name: 'loose', lambda: 0, hint: 'structure from the states alone' },
] as const;

type NumericSetting = 'lambda' | 'threshold' | 'min_support' | 'beam';

/** A setting of learn-aog as the document gives it; a missing one is a broken build. */
function setting(name: NumericSetting): JobSetting & { minimum: number; maximum: number } {
  const s = JOB_SETTINGS['learn-aog']?.[name];
  if (s?.minimum === undefined || s.maximum === undefined) {
    throw new Error(`the API document gives learn-aog's ${name} no range`);
  }
  return { ...s, minimum: s.minimum, maximum: s.maximum };
}

function defaultText(name: NumericSetting): string {
  const d = setting(name).default;
  return typeof d === 'number' ? String(d) : '';
}

export const DEFAULT_FIELDS: LearnFields = {
  lambda: defaultText('lambda'),
  threshold: defaultText('threshold'),
  minSupport: defaultText('min_support'),
  beam: defaultText('beam'),
  parentModelId: '',
};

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

/** The value of a field if it is in the setting's range (and whole, for a count). */
function inRange(text: string, name: NumericSetting): number | null {
  const { minimum, maximum, type } = setting(name);
  const v = number(text);
  if (v === null || v < minimum || v > maximum) return null;
  if (type === 'integer' && !Number.isInteger(v)) return null;
  return v;
}

function rangeText(name: NumericSetting): string {
  const { minimum, maximum } = setting(name);
  return `from ${String(minimum)} to ${String(maximum)}`;
}

export function checkLearnFields(f: LearnFields): Checked {
  const lambda = inRange(f.lambda, 'lambda');
  if (lambda === null) return { ok: false, field: 'lambda', message: `λ is a number ${rangeText('lambda')}` };
  const threshold = inRange(f.threshold, 'threshold');
  if (threshold === null) {
    return { ok: false, field: 'threshold', message: `the threshold is a number ${rangeText('threshold')}` };
  }
  const minSupport = inRange(f.minSupport, 'min_support');
  if (minSupport === null) {
    return { ok: false, field: 'minSupport', message: `min support is a whole number ${rangeText('min_support')}` };
  }
  const beam = inRange(f.beam, 'beam');
  if (beam === null) return { ok: false, field: 'beam', message: `the beam is a whole number ${rangeText('beam')}` };
  const config: LearnConfig = { lambda, threshold, min_support: minSupport, beam };
  if (f.parentModelId) config.parent_model_id = f.parentModelId;
  return { ok: true, config };
}
