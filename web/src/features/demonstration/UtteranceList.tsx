import { useState } from 'react';
import type { Utterance } from '../../api/client';
import { newDraftAt, type UtteranceDraft } from './utteranceDraft';
import { NewUtteranceForm } from './NewUtteranceForm';
import { UtteranceRow } from './UtteranceRow';

interface Props {
  demonstrationId: string;
  utterances: Utterance[];
  currentMs: number;
  onSeek: (ms: number) => void;
  onSaved: (u: Utterance) => void;
  onCreated: (u: Utterance) => void;
  onDeleted: (id: string) => void;
  onReload: () => Promise<Utterance[]>;
}

export function UtteranceList({ demonstrationId, utterances, currentMs, onSeek, onSaved, onCreated, onDeleted, onReload }: Props) {
  const [adding, setAdding] = useState<UtteranceDraft | null>(null);
  return (
    <section className="card" aria-labelledby="utterances-heading">
      <div className="section-head">
        <h2 id="utterances-heading">Utterances</h2>
        <button
          type="button"
          data-testid="add-utterance"
          disabled={adding !== null}
          onClick={() => {
            setAdding(newDraftAt(currentMs));
          }}
        >
          Add utterance
        </button>
      </div>
      {adding ? (
        <NewUtteranceForm
          demonstrationId={demonstrationId}
          initial={adding}
          onCreated={(u) => {
            setAdding(null);
            onCreated(u);
          }}
          onCancel={() => {
            setAdding(null);
          }}
        />
      ) : null}
      {utterances.length === 0 ? (
        <p className="muted">No utterances.</p>
      ) : (
        <ol className="utterance-list" data-testid="utterance-list">
          {utterances.map((u) => (
            <UtteranceRow
              key={u.id}
              utterance={u}
              active={currentMs >= u.start_ms && currentMs < u.end_ms}
              onSeek={onSeek}
              onSaved={onSaved}
              onDeleted={onDeleted}
              onReload={onReload}
            />
          ))}
        </ol>
      )}
    </section>
  );
}
