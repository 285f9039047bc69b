// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen } from '@testing-library/react';
import { useState } from 'react';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { GrammarTextArea } from './GrammarTextArea';
import { type Diagnostic } from './api';

afterEach(cleanup);

const text = 'BEGIN -> DROP [1.0]\nDROP -> AOBJ\nAOBJ -> aobj [1.0]';
const problems: Diagnostic[] = [
  { line: 2, column: 9, end_column: 13, severity: 'error', message: 'the alternative has no probability' },
  { line: 3, column: 1, end_column: 5, severity: 'warning', message: 'AOBJ never finishes' },
];

function Editor(props: { diagnostics: Diagnostic[]; onSave?: () => void }) {
  const [value, setValue] = useState(text);
  return <GrammarTextArea label="Action grammar" value={value} onChange={setValue} {...props} />;
}

describe('GrammarTextArea', () => {
  it('highlights a copy of the text, marks lines and underlines the ranges', () => {
    const { container } = render(<Editor diagnostics={problems} />);
    const area = screen.getByLabelText<HTMLTextAreaElement>('Action grammar');
    expect(area.dataset.testid).toBe('grammar-text');
    expect(area.getAttribute('spellcheck')).toBe('false');
    expect(area.getAttribute('aria-invalid')).toBe('true');
    const copy = container.querySelector('pre[aria-hidden="true"]');
    expect(copy?.textContent).toBe(`${text}\n`);
    expect(copy?.querySelector('.tok-nonterminal')?.textContent).toBe('BEGIN');
    expect(copy?.querySelector('.tok-probability')?.textContent).toBe('[1.0]');
    expect(copy?.querySelector('.diag-error')?.textContent).toBe('AOBJ');
    expect(copy?.querySelector('.diag-warning')?.textContent).toBe('AOBJ');
    expect(container.querySelector('[data-line="2"]')?.className).toBe('gutter-error');
    expect(container.querySelector('[data-line="3"]')?.className).toBe('gutter-warning');
    expect(container.querySelector('[data-line="1"]')?.className).toBe('');
  });

  it('lists the diagnostics; clicking one puts the caret there', () => {
    render(<Editor diagnostics={problems} />);
    const items = screen.getAllByTestId('grammar-diagnostic');
    const [first, second] = items;
    if (!first || !second) throw new Error('two diagnostics expected');
    expect(items.map((b) => b.dataset.severity)).toEqual(['error', 'warning']);
    expect(items[0]?.textContent).toBe('line 2, column 9: the alternative has no probability');
    expect(screen.queryByTestId('grammar-ok')).toBeNull();
    const area = screen.getByTestId<HTMLTextAreaElement>('grammar-text');
    fireEvent.click(first);
    expect(document.activeElement).toBe(area);
    expect(area.selectionStart).toBe(20 + 8);
    expect(area.selectionEnd).toBe(28);
    fireEvent.click(second);
    expect(area.selectionStart).toBe(20 + 13);
  });

  it('saves on Ctrl+S and Cmd+S, and says when there are no problems', () => {
    const onSave = vi.fn();
    render(<Editor diagnostics={[]} onSave={onSave} />);
    expect(screen.getByTestId('grammar-ok').textContent).toBe('No problems');
    const area = screen.getByTestId('grammar-text');
    expect(area.getAttribute('aria-invalid')).toBeNull();
    const ctrl = fireEvent.keyDown(area, { key: 's', ctrlKey: true });
    fireEvent.keyDown(area, { key: 'S', metaKey: true });
    fireEvent.keyDown(area, { key: 's' });
    expect(onSave).toHaveBeenCalledTimes(2);
    expect(ctrl).toBe(false); // preventDefault: the browser's own save dialog stays shut
  });

  it('leaves Ctrl+S to the browser without onSave, and edits go through onChange', () => {
    render(<Editor diagnostics={[]} />);
    const area = screen.getByTestId<HTMLTextAreaElement>('grammar-text');
    expect(fireEvent.keyDown(area, { key: 's', ctrlKey: true })).toBe(true);
    fireEvent.change(area, { target: { value: 'A -> b [1.0]' } });
    expect(area.value).toBe('A -> b [1.0]');
  });

  it('underlines a problem past the end of a line on an added space', () => {
    const { container } = render(
      <GrammarTextArea label="g" value="A -> b" onChange={() => undefined} diagnostics={[{ line: 1, column: 7, end_column: 8, severity: 'error', message: 'no probability' }]} />,
    );
    const mark = container.querySelector('pre .diag-error');
    expect(mark?.textContent).toBe(' ');
  });
});
