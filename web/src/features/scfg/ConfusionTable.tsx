// How well a model's grammar recognises the demonstrations whose action is
// known, laid out as the paper's Tables III (counts, with sums) and IV
// (fractions of each ground truth): rows are the ground truth, columns what
// was observed, X the demonstrations no action explained.
import { useId, useState } from 'react';
import { type Confusion } from './api';

type Mode = 'counts' | 'fractions';

function fraction(count: number, total: number): string {
  return total > 0 ? (count / total).toFixed(2) : '—';
}

function Caption({ confusion }: { confusion: Confusion }) {
  const n = confusion.unlabelled;
  return (
    <>
      {confusion.accuracy === null ? 'Accuracy: —' : `Accuracy: ${(confusion.accuracy * 100).toFixed(1)}%`}
      {` (ground truth from the “${confusion.truth_tier}” labels)`}
      {n > 0 ? (
        <span className="muted" data-testid="confusion-unlabelled">
          {' '}
          · {n} {n === 1 ? 'demonstration has' : 'demonstrations have'} no ground-truth label
        </span>
      ) : null}
    </>
  );
}

export function ConfusionTable({ confusion }: { confusion: Confusion }) {
  const name = useId();
  const [mode, setMode] = useState<Mode>('counts');
  const { actions, rows } = confusion;
  if (rows.length === 0) {
    return (
      <div className="scfg-confusion">
        <p className="muted" data-testid="confusion-empty">
          No recognitions yet
        </p>
        {confusion.unlabelled > 0 ? (
          <p className="muted">
            <Caption confusion={confusion} />
          </p>
        ) : null}
      </div>
    );
  }
  const columns = actions.length + 1; // the actions, then X
  const sums = Array.from({ length: columns }, (_, j) => rows.reduce((s, r) => s + (r.counts[j] ?? 0), 0));
  const cell = (count: number, total: number) => (mode === 'counts' ? String(count) : fraction(count, total));
  return (
    <div className="scfg-confusion">
      <fieldset className="scfg-toggle">
        <legend>Show</legend>
        {(['counts', 'fractions'] as const).map((m) => (
          <label key={m}>
            <input
              type="radio"
              name={name}
              value={m}
              checked={mode === m}
              onChange={() => {
                setMode(m);
              }}
            />{' '}
            {m === 'counts' ? 'Counts' : 'Fractions'}
          </label>
        ))}
      </fieldset>
      <table className="scfg-confusion-table" data-testid="confusion-table" data-mode={mode}>
        <caption>
          <Caption confusion={confusion} />
        </caption>
        <thead>
          <tr>
            <th scope="col" title="Ground truth \ observed result">
              Gt \ Ob
            </th>
            {actions.map((a) => (
              <th key={a} scope="col">
                {a}
              </th>
            ))}
            <th scope="col" title="not recognised">
              X
            </th>
            <th scope="col" title={mode === 'counts' ? undefined : 'demonstrations with this ground truth'}>
              Sum
            </th>
          </tr>
        </thead>
        <tbody>
          {rows.map((r) => (
            <tr key={r.truth} data-truth={r.truth}>
              <th scope="row">{r.truth}</th>
              {Array.from({ length: columns }, (_, j) => {
                const count = r.counts[j] ?? 0;
                // The diagonal: observed as what it is (X never is).
                const diagonal = j < actions.length && actions[j] === r.truth;
                return (
                  <td key={j} className={diagonal ? 'diagonal' : undefined}>
                    {cell(count, r.total)}
                  </td>
                );
              })}
              <td className="sum">{r.total}</td>
            </tr>
          ))}
        </tbody>
        {mode === 'counts' ? (
          // Table III sums the columns too; fractions of different totals do not add up (Table IV).
          <tfoot>
            <tr>
              <th scope="row">Sum</th>
              {sums.map((s, j) => (
                <td key={j}>{s}</td>
              ))}
              <td className="sum">{rows.reduce((s, r) => s + r.total, 0)}</td>
            </tr>
          </tfoot>
        ) : null}
      </table>
    </div>
  );
}
