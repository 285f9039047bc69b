// The corrections the teacher made on this demonstration: the labels of the
// tiers the dialogue writes ("action", "not-action", "segment"), with their
// span and where each came from; the newest edit can be undone here.
import { useState } from 'react';
import type { Label } from '../../../api/client';
import { ErrorMessage } from '../../../shared/ErrorMessage';
import type { SpanToMs } from './DialogueParts';
import { correctionText, corrections, provenanceText, spanText } from './dialogueText';

interface Props {
  labels: Label[];
  toMs: SpanToMs;
  /** Undoes the newest edit; resolves to what it did. */
  undo: () => Promise<string>;
  onSeek: (startMs: number, endMs: number) => void;
}

export function Corrections({ labels, toMs, undo, onSeek }: Props) {
  const [notice, setNotice] = useState<string | null>(null);
  const [error, setError] = useState<unknown>(null);
  const [busy, setBusy] = useState(false);
  const rows = corrections(labels);
  const spanOf = (l: Label): [number, number] => (l.unit === 'state' ? toMs([l.start, l.end]) : [l.start, l.end]);

  const undoLast = async () => {
    setBusy(true);
    setError(null);
    setNotice(null);
    try {
      setNotice(await undo());
    } catch (e) {
      setError(e);
    } finally {
      setBusy(false);
    }
  };

  return (
    <section className="card corrections" aria-labelledby="corrections-heading" data-testid="corrections">
      <h2 id="corrections-heading">Corrections</h2>
      {rows.length === 0 ? (
        <p className="muted">No corrections yet.</p>
      ) : (
        <table className="table">
          <thead>
            <tr>
              <th>Tier</th>
              <th>Span</th>
              <th>Says</th>
              <th>Source</th>
            </tr>
          </thead>
          <tbody>
            {rows.map((l) => {
              const span = spanOf(l);
              return (
                <tr key={l.id} data-testid="correction" data-tier={l.tier} data-label-id={l.id}>
                  <td>{l.tier}</td>
                  <td>
                    <button type="button" className="link" onClick={() => { onSeek(span[0], span[1]); }}>
                      {spanText(span)}
                    </button>
                  </td>
                  <td>{correctionText(l.tier, l.value)}</td>
                  <td className="muted" title={l.source}>
                    {provenanceText(l.source)}
                  </td>
                </tr>
              );
            })}
          </tbody>
        </table>
      )}
      <div className="buttons">
        <button type="button" data-testid="corrections-undo" disabled={busy} onClick={() => void undoLast()}>
          Undo last edit
        </button>
      </div>
      {notice ? (
        <p className="notice" role="status" data-testid="corrections-notice">
          {notice}
        </p>
      ) : null}
      <ErrorMessage error={error} context="Undoing" testId="corrections-error" />
    </section>
  );
}
