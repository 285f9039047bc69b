import { describe, expect, it } from 'vitest';
import { checkLearnFields, DEFAULT_FIELDS, presetOf } from './learnConfig';

describe('learn-aog settings', () => {
  it('turns the defaults into the learner’s defaults', () => {
    expect(checkLearnFields(DEFAULT_FIELDS)).toEqual({ ok: true, config: { lambda: 0.5, threshold: 0.25, min_support: 2, beam: 1 } });
  });

  it('passes the parent model when one is chosen', () => {
    const r = checkLearnFields({ ...DEFAULT_FIELDS, lambda: '0', parentModelId: 'm1' });
    expect(r).toEqual({ ok: true, config: { lambda: 0, threshold: 0.25, min_support: 2, beam: 1, parent_model_id: 'm1' } });
  });

  it('names the field that is wrong', () => {
    expect(checkLearnFields({ ...DEFAULT_FIELDS, lambda: '1.5' })).toMatchObject({ ok: false, field: 'lambda' });
    expect(checkLearnFields({ ...DEFAULT_FIELDS, lambda: '' })).toMatchObject({ ok: false, field: 'lambda' });
    expect(checkLearnFields({ ...DEFAULT_FIELDS, threshold: '-1' })).toMatchObject({ ok: false, field: 'threshold' });
    expect(checkLearnFields({ ...DEFAULT_FIELDS, minSupport: '1.5' })).toMatchObject({ ok: false, field: 'minSupport' });
    expect(checkLearnFields({ ...DEFAULT_FIELDS, beam: '0' })).toMatchObject({ ok: false, field: 'beam' });
    // The server's ranges (docs/security.md): the probe's beam of a million is refused here too.
    expect(checkLearnFields({ ...DEFAULT_FIELDS, beam: '1000000' })).toMatchObject({ ok: false, field: 'beam' });
    expect(checkLearnFields({ ...DEFAULT_FIELDS, beam: '16' })).toMatchObject({ ok: true });
    expect(checkLearnFields({ ...DEFAULT_FIELDS, threshold: '1.5' })).toMatchObject({ ok: false, field: 'threshold' });
    expect(checkLearnFields({ ...DEFAULT_FIELDS, minSupport: '1001' })).toMatchObject({ ok: false, field: 'minSupport' });
  });

  it('recognises the presets', () => {
    expect(presetOf('0.5')).toBe('tight');
    expect(presetOf('0')).toBe('loose');
    expect(presetOf('0.3')).toBe('custom');
    expect(presetOf('')).toBe('custom');
  });
});
