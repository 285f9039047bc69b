import { describe, expect, it } from 'vitest';
import { lambdaOf } from './model';

describe('lambdaOf', () => {
  it('reads the λ learn-aog stores under aog.induction', () => {
    expect(lambdaOf({ similarity: { kind: 'cosine' }, aog: { cluster_threshold: 0.9, induction: { lambda: 0.25, alpha: 1 } } })).toBe(0.25);
  });

  it('reads a λ at the top of a config written by hand, and nothing from anything else', () => {
    expect(lambdaOf({ lambda: 0.7 })).toBe(0.7);
    expect(lambdaOf({ aog: { induction: {} } })).toBeNull();
    expect(lambdaOf(null)).toBeNull();
    expect(lambdaOf([0.5])).toBeNull();
  });
});
