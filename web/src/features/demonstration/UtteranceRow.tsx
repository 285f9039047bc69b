import { useState } from 'react';
import { ApiError, api, etagOf, type Utterance } from '../../api/client';
import { formatClock } from '../../shared/format';
import { draftOf, validateDraft, type UtteranceDraft } from './utteranceDraft';
import { formatFrame } from '../frames/verbFrame';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { UtteranceForm } from './UtteranceForm';

interface Props {
  utterance: Utterance;
  onSeek: (ms: number) => void;
  onSaved: (u: Utterance) => void;
  onDeleted: (id: string) => void;
  /** Re-reads the list from the server (after a conflict) and returns it. */
  onReload: () => Promise<Utterance[]>;
  active?: boolean;
}

interface Conflict {
  /** The server's version after the reload, or null when it is gone. */
  current: Utterance | null;
  revision: number | null;
}

export function UtteranceRow({ utterance: u, onSeek, onSaved, onDeleted, onReload, active = false }: Props) {
  const [draft, setDraft] = useState<UtteranceDraft | null>(null);
  const [busy, setBusy] = useState(false);
  const [error, setError] = useState<unknown>(null);
  const [invalidField, setInvalidField] = useState<keyof UtteranceDraft | null>(null);
  const [conflict, setConflict] = useState<Conflict | null>(null);

  const close = () => {
    setDraft(null);
    setError(null);
    setInvalidField(null);
    setConflict(null);
  };

  const handleFailure = async (e: unknown) => {
    if (e instanceof ApiError && e.isConflict) {
      // Keep the draft; show what the server holds now. The reload gives this row the
      // new revision, so saving again is a deliberate overwrite.
      setError(null);
      try {
        const list = await onReload();
        setConflict({ current: list.find((x) => x.id === u.id) ?? null, revision: e.currentRevision });
      } catch (reloadError) {
        setConflict({ current: null, revision: e.currentRevision });
        setError(reloadError);
      }
    } else {
      setError(e);
    }
  };

  const save = async () => {
    if (!draft) return;
    const result = validateDraft(draft);
    if (!result.ok) {
      setInvalidField(result.field);
      setError(new Error(result.message));
      return;
    }
    setInvalidField(null);
    setBusy(true);
    try {
      const v = result.value;
      const patch: Parameters<typeof api.updateUtterance>[2] = { start_ms: v.start_ms, end_ms: v.end_ms, text: v.text, speaker: v.speaker };
      // A frame typed or changed by hand is sent; otherwise new text is parsed by the server.
      if (draft.frame.trim() !== draftOf(u).frame) patch.verb_frame = v.frame;
      const updated = await api.updateUtterance(u.id, etagOf(u), patch);
      close();
      onSaved(updated);
    } catch (e) {
      await handleFailure(e);
    } finally {
      setBusy(false);
    }
  };

  const remove = async () => {
    setBusy(true);
    try {
      await api.deleteUtterance(u.id, etagOf(u));
      onDeleted(u.id);
    } catch (e) {
      await handleFailure(e);
    } finally {
      setBusy(false);
    }
  };

  const accept = async () => {
    setBusy(true);
    try {
      onSaved(await api.updateUtterance(u.id, etagOf(u), { proposed: false }));
    } catch (e) {
      await handleFailure(e);
    } finally {
      setBusy(false);
    }
  };

  const classes = ['utterance-row', active ? 'active' : '', draft ? 'editing' : '', u.proposed ? 'proposed' : '']
    .filter(Boolean)
    .join(' ');

  if (draft) {
    return (
      <li className={classes} data-testid="utterance-row" data-utterance-id={u.id}>
        <UtteranceForm
          idPrefix={`utterance-${u.id}`}
          draft={draft}
          onChange={setDraft}
          onSubmit={() => void save()}
          onCancel={close}
          onDelete={() => void remove()}
          busy={busy}
          invalidField={invalidField}
        />
        {conflict ? (
          <div className="conflict" role="alert" data-testid="conflict-message">
            <p>
              This utterance was changed elsewhere
              {conflict.revision != null ? ` (the server now has revision ${conflict.revision})` : ''}. Your edit is kept in the form.
              {conflict.current
                ? ' Save again to replace the server version, or Cancel to keep it.'
                : ' It has been deleted on the server.'}
            </p>
            {conflict.current ? (
              <p className="server-version" data-testid="server-version">
                Server version: {conflict.current.start_ms}–{conflict.current.end_ms} ms, “
                <span data-testid="server-version-text">{conflict.current.text}</span>”
                {conflict.current.speaker ? ` (${conflict.current.speaker})` : ''}
              </p>
            ) : null}
          </div>
        ) : null}
        <ErrorMessage error={error} context="Saving the utterance" />
      </li>
    );
  }

  return (
    <li
      className={classes}
      data-testid="utterance-row"
      data-utterance-id={u.id}
      onClick={() => {
        onSeek(u.start_ms);
      }}
    >
      <button
        type="button"
        className="link time"
        title={`${formatClock(u.start_ms)} – ${formatClock(u.end_ms)}; play from here`}
        aria-label={`Seek to ${u.start_ms} ms`}
        data-testid="utterance-seek"
        onClick={(e) => {
          e.stopPropagation();
          onSeek(u.start_ms);
        }}
      >
        <span data-testid="utterance-start">{u.start_ms}</span>–<span data-testid="utterance-end">{u.end_ms}</span> ms
      </button>
      <span className="text" data-testid="utterance-text">
        {u.text}
      </span>
      <span className="speaker" data-testid="utterance-speaker">
        {u.speaker}
      </span>
      {u.verb_frame ? (
        <span className="frame" data-testid="utterance-frame">
          {formatFrame(u.verb_frame)}
        </span>
      ) : u.text.trim() ? (
        <span className="badge unparsed" data-testid="utterance-unparsed" title="The project's frame grammar cannot parse this text; edit it or type a frame">
          unparsed
        </span>
      ) : null}
      <span className="source badge">{u.source}</span>
      {u.proposed ? (
        <>
          <span className="badge proposed" data-testid="utterance-proposed">
            proposed
          </span>
          <button
            type="button"
            data-testid="accept-utterance"
            disabled={busy}
            onClick={(e) => {
              e.stopPropagation();
              void accept();
            }}
          >
            Accept
          </button>
          <button
            type="button"
            data-testid="reject-utterance"
            disabled={busy}
            onClick={(e) => {
              e.stopPropagation();
              void remove();
            }}
          >
            Reject
          </button>
        </>
      ) : null}
      <button
        type="button"
        data-testid="edit-utterance"
        aria-label={`Edit utterance “${u.text}”`}
        onClick={(e) => {
          e.stopPropagation();
          setDraft(draftOf(u));
        }}
      >
        Edit
      </button>
      <ErrorMessage error={error} context="Changing the utterance" />
    </li>
  );
}
