// The demonstration's utterances as a list under the timeline: add one,
// edit, accept or reject a proposal, or every proposal at once.
import { useState } from 'react';
import { api, type ProposalDecision, type Utterance } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { plural } from '../../shared/format';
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
  const [deciding, setDeciding] = useState(false);
  const [error, setError] = useState<unknown>(null);
  const proposals = utterances.filter((u) => u.proposed).length;
  const decideAll = async (decision: ProposalDecision) => {
    setDeciding(true);
    setError(null);
    try {
      await api.decideProposals(demonstrationId, decision);
      await onReload();
    } catch (e) {
      setError(e);
    } finally {
      setDeciding(false);
    }
  };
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
      {proposals > 0 ? (
        <div className="buttons proposals-bar" data-testid="proposals-bar">
          <span>{plural(proposals, 'proposal')} from speech jobs:</span>
          <button type="button" data-testid="accept-all-proposals" disabled={deciding} onClick={() => void decideAll('accept')}>
            Accept all
          </button>
          <button type="button" data-testid="reject-all-proposals" disabled={deciding} onClick={() => void decideAll('reject')}>
            Reject all
          </button>
        </div>
      ) : null}
      <ErrorMessage error={error} context="Deciding the proposals" />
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
