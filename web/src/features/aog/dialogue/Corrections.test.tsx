// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen, waitFor } from '@testing-library/react';
import { afterEach, describe, expect, it, vi } from 'vitest';
import type { Label } from '../../../api/client';
import { Corrections } from './Corrections';

afterEach(cleanup);

const label = (id: string, tier: string, value: string, source: string): Label => ({
  id,
  demonstration_id: 'd1',
  tier,
  unit: 'state',
  start: 2,
  end: 3,
  value,
  source,
  revision: 1,
  created_at: '',
  updated_at: '',
});

describe('Corrections', () => {
  it('lists the dialogue tiers with their provenance and undoes the last edit', async () => {
    const undo = vi.fn(() => Promise.resolve('Undid: label removed.'));
    render(
      <Corrections
        labels={[label('a', 'segment', 'one-step', 'dialogue:g1#5'), label('b', 'gesture', 'wave', 'teacher'), label('c', 'action', 'FOLD', 'dialogue:g1#3')]}
        toMs={(s) => [s[0] * 6000, s[1] * 6000]}
        undo={undo}
        onSeek={() => undefined}
      />,
    );
    const rows = screen.getAllByTestId('correction');
    expect(rows.map((r) => r.dataset.tier)).toEqual(['action', 'segment']);
    expect(rows[0]?.textContent).toContain('0:12–0:18');
    expect(rows[0]?.textContent).toContain('from dialogue, turn 3');
    expect(rows[1]?.textContent).toContain('is one step');
    fireEvent.click(screen.getByTestId('corrections-undo'));
    await waitFor(() => {
      expect(screen.getByTestId('corrections-notice').textContent).toBe('Undid: label removed.');
    });
    expect(undo).toHaveBeenCalledOnce();
  });
});
