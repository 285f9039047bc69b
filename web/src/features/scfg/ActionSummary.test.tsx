// @vitest-environment jsdom
import { cleanup, render, screen } from '@testing-library/react';
import { afterEach, describe, expect, it } from 'vitest';
import { ActionSummary } from './ActionSummary';
import { recognition } from './fixtures';

afterEach(cleanup);

describe('ActionSummary', () => {
  it('says what was recognised, prints the path and each action share', () => {
    render(<ActionSummary recognition={recognition} />);
    const summary = screen.getByTestId('recognition-summary');
    expect(screen.getByTestId('recognition-verdict').textContent).toBe('Recognised as DROP');
    expect(screen.getByTestId('recognition-threshold').textContent).toContain('-1.50 ≥ threshold -2.50');
    expect(screen.getByTestId('recognition-path').textContent).toBe('aobj aobj aobj aobj aobj aobj SKIP contact abox lobj ogone ogone');
    const shares = screen.getAllByTestId('action-share');
    const drop = Math.exp(-17.5) / (Math.exp(-17.5) + Math.exp(-20));
    expect(shares.map((s) => s.querySelector('.share')?.textContent)).toEqual([`${((1 - drop) * 100).toFixed(1)}%`, `${(drop * 100).toFixed(1)}%`, '0.0%']);
    expect(summary.querySelector('.share-bar span')).not.toBeNull();
  });

  it('says when the best action fell under the threshold', () => {
    render(<ActionSummary recognition={{ ...recognition, action: null, recognised: false, best_action: 'PLACE', viterbi_logprob: -36 }} />);
    expect(screen.getByTestId('recognition-verdict').textContent).toBe('Not recognised (best: PLACE)');
    expect(screen.getByTestId('recognition-threshold').textContent).toContain('PLACE: mean ln probability per step -3.00 < threshold -2.50');
  });

  it('says when nothing parsed at all', () => {
    const none = { ...recognition, action: null, recognised: false, best_action: null, path: null, viterbi_logprob: null, inside_logprob: null, actions: recognition.actions.map((a) => ({ ...a, inside_logprob: null })) };
    render(<ActionSummary recognition={none} />);
    expect(screen.getByTestId('recognition-verdict').textContent).toContain('No parse');
    expect(screen.queryByTestId('recognition-path')).toBeNull();
    expect(screen.queryByTestId('recognition-threshold')).toBeNull();
    expect(screen.getAllByTestId('action-share').map((s) => s.querySelector('.share')?.textContent)).toEqual(['—', '—', '—']);
  });
});
