import { useState } from 'react';
import { api, type Utterance } from '../../api/client';
import { newUtteranceOf, validateDraft, type UtteranceDraft } from './utteranceDraft';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { UtteranceForm } from './UtteranceForm';

interface Props {
  demonstrationId: string;
  initial: UtteranceDraft;
  onCreated: (u: Utterance) => void;
  onCancel: () => void;
}

export function NewUtteranceForm({ demonstrationId, initial, onCreated, onCancel }: Props) {
  const [draft, setDraft] = useState(initial);
  const [busy, setBusy] = useState(false);
  const [error, setError] = useState<unknown>(null);
  const [invalidField, setInvalidField] = useState<keyof UtteranceDraft | null>(null);

  const save = () => {
    const result = validateDraft(draft);
    if (!result.ok) {
      setInvalidField(result.field);
      setError(new Error(result.message));
      return;
    }
    setInvalidField(null);
    setBusy(true);
    api.createUtterance(demonstrationId, newUtteranceOf(result.value)).then(
      (u) => {
        setBusy(false);
        onCreated(u);
      },
      (e: unknown) => {
        setBusy(false);
        setError(e);
      },
    );
  };

  return (
    <div className="utterance-row editing new" data-testid="new-utterance">
      <UtteranceForm
        idPrefix="new-utterance"
        draft={draft}
        onChange={setDraft}
        onSubmit={save}
        onCancel={onCancel}
        busy={busy}
        submitLabel="Add"
        invalidField={invalidField}
      />
      <ErrorMessage error={error} context="Adding the utterance" />
    </div>
  );
}
