import type { SubmitEvent } from 'react';
import type { UtteranceDraft } from './utteranceDraft';

interface Props {
  idPrefix: string;
  draft: UtteranceDraft;
  onChange: (d: UtteranceDraft) => void;
  onSubmit: () => void;
  onCancel: () => void;
  onDelete?: () => void;
  busy: boolean;
  submitLabel?: string;
  invalidField?: keyof UtteranceDraft | null;
}

/** The inline form of one utterance: start, end, text, speaker, verb frame. */
export function UtteranceForm({ idPrefix, draft, onChange, onSubmit, onCancel, onDelete, busy, submitLabel = 'Save', invalidField }: Props) {
  const field = (name: keyof UtteranceDraft, label: string, type: 'number' | 'text') => {
    const id = `${idPrefix}-${name}`;
    return (
      <div className={`field field-${name}`}>
        <label htmlFor={id}>{label}</label>
        <input
          id={id}
          name={name}
          type={type}
          {...(type === 'number' ? { min: 0, step: 1, inputMode: 'numeric' as const } : {})}
          value={draft[name]}
          aria-invalid={invalidField === name || undefined}
          data-testid={`utterance-input-${name}`}
          onChange={(e) => {
            onChange({ ...draft, [name]: e.target.value });
          }}
        />
      </div>
    );
  };
  const submit = (e: SubmitEvent<HTMLFormElement>) => {
    e.preventDefault();
    onSubmit();
  };
  return (
    <form className="utterance-form" onSubmit={submit} data-testid="utterance-form">
      {field('start_ms', 'Start (ms)', 'number')}
      {field('end_ms', 'End (ms)', 'number')}
      {field('text', 'Text', 'text')}
      {field('speaker', 'Speaker', 'text')}
      {field('frame', 'Verb frame (blank: from the words)', 'text')}
      <div className="actions">
        <button type="submit" disabled={busy} data-testid="save-utterance">
          {submitLabel}
        </button>
        <button type="button" onClick={onCancel} disabled={busy} data-testid="cancel-utterance">
          Cancel
        </button>
        {onDelete ? (
          <button type="button" className="danger" onClick={onDelete} disabled={busy} data-testid="delete-utterance">
            Delete
          </button>
        ) : null}
      </div>
    </form>
  );
}
