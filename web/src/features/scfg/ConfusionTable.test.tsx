// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen } from '@testing-library/react';
import { afterEach, describe, expect, it } from 'vitest';
import { ConfusionTable } from './ConfusionTable';
import { type Confusion } from './api';

afterEach(cleanup);

// The paper's Table III.
const table3: Confusion = {
  model_id: 'm1',
  truth_tier: 'action',
  actions: ['NEXTBOX', 'DROP', 'PLACE'],
  rows: [
    { truth: 'NEXTBOX', counts: [85, 7, 0, 2], total: 94 },
    { truth: 'DROP', counts: [8, 76, 7, 3], total: 94 },
    { truth: 'PLACE', counts: [7, 22, 60, 5], total: 94 },
  ],
  accuracy: 221 / 282,
  unlabelled: 3,
};

const cells = (row: Element | null | undefined) => [...(row?.children ?? [])].map((c) => c.textContent);

describe('ConfusionTable', () => {
  it('shows the counts with an X column and sums, as Table III', () => {
    render(<ConfusionTable confusion={table3} />);
    const table = screen.getByTestId('confusion-table');
    expect(cells(table.querySelector('thead tr'))).toEqual(['Gt \\ Ob', 'NEXTBOX', 'DROP', 'PLACE', 'X', 'Sum']);
    expect(table.querySelector('thead th[title="not recognised"]')?.textContent).toBe('X');
    expect(cells(table.querySelector('tbody tr'))).toEqual(['NEXTBOX', '85', '7', '0', '2', '94']);
    expect(cells(table.querySelector('tfoot tr'))).toEqual(['Sum', '100', '105', '67', '10', '282']);
    expect([...table.querySelectorAll('td.diagonal')].map((c) => c.textContent)).toEqual(['85', '76', '60']);
    const caption = table.querySelector('caption')?.textContent ?? '';
    expect(caption).toContain('Accuracy: 78.4%');
    expect(caption).toContain('3 demonstrations have no ground-truth label');
  });

  it('switches to fractions of each row, to 2 decimals as Table IV', () => {
    render(<ConfusionTable confusion={table3} />);
    const fractions = screen.getByLabelText<HTMLInputElement>('Fractions');
    expect(screen.getByLabelText<HTMLInputElement>('Counts').checked).toBe(true);
    fireEvent.click(fractions);
    expect(fractions.checked).toBe(true);
    const table = screen.getByTestId('confusion-table');
    expect(cells(table.querySelectorAll('tbody tr')[2])).toEqual(['PLACE', '0.07', '0.23', '0.64', '0.05', '94']);
    expect(table.querySelector('tfoot')).toBeNull();
    expect([...table.querySelectorAll('td.diagonal')].map((c) => c.textContent)).toEqual(['0.90', '0.81', '0.64']);
    fireEvent.click(screen.getByLabelText('Counts'));
    expect(cells(table.querySelectorAll('tbody tr')[2])[1]).toBe('7');
  });

  it('has no diagonal for a truth that is no action, and no accuracy when there is none', () => {
    render(<ConfusionTable confusion={{ ...table3, rows: [{ truth: 'WAVE', counts: [1, 0, 0, 1], total: 2 }], accuracy: null, unlabelled: 1 }} />);
    const table = screen.getByTestId('confusion-table');
    expect(table.querySelectorAll('.diagonal')).toHaveLength(0);
    expect(table.querySelector('caption')?.textContent).toContain('Accuracy: —');
    expect(table.querySelector('caption')?.textContent).toContain('1 demonstration has no ground-truth label');
  });

  it('says when there is nothing to count', () => {
    render(<ConfusionTable confusion={{ ...table3, rows: [], accuracy: null, unlabelled: 0 }} />);
    expect(screen.getByTestId('confusion-empty').textContent).toBe('No recognitions yet');
    expect(screen.queryByTestId('confusion-table')).toBeNull();
  });
});
