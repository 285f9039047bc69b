// A project's frame grammar: edit the text with live errors (line and
// column, as you type), try a sentence against the draft, save, and parse
// every utterance again with the saved grammar.
import { useEffect, useId, useState } from 'react';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { type ApplyResult, type GrammarCheck, framesApi } from './api';

export function FrameGrammarEditor({ projectId }: { projectId: string }) {
  const textId = useId();
  const [saved, setSaved] = useState<{ text: string; isDefault: boolean } | null>(null);
  const [text, setText] = useState('');
  const [check, setCheck] = useState<GrammarCheck | null>(null);
  const [sentence, setSentence] = useState('fold the right sleeve to the middle');
  const [tried, setTried] = useState<string | null | undefined>(undefined);
  const [applied, setApplied] = useState<ApplyResult | null>(null);
  const [busy, setBusy] = useState(false);
  const [error, setError] = useState<unknown>(null);

  useLoaded(() => framesApi.getFrameGrammar(projectId), [projectId], {
    onLoaded: (g) => {
      setSaved({ text: g.text, isDefault: g.is_default });
      setText(g.text);
    },
    onError: setError,
  });

  // Check the draft and try the sentence a moment after typing stops.
  useEffect(() => {
    if (saved === null) return;
    const timer = setTimeout(() => {
      framesApi.checkFrameGrammar(text).then(setCheck, setError);
      if (sentence.trim()) {
        framesApi.tryFrameGrammar(projectId, sentence, text).then(
          (r) => {
            setTried(r.text ?? null);
          },
          () => {
            setTried(undefined);
          },
        );
      }
    }, 300);
    return () => {
      clearTimeout(timer);
    };
  }, [text, sentence, projectId, saved]);

  const save = async (value: string | null) => {
    setBusy(true);
    setError(null);
    setApplied(null);
    try {
      const g = await framesApi.putFrameGrammar(projectId, value);
      setSaved({ text: g.text, isDefault: g.is_default });
      setText(g.text);
    } catch (e) {
      setError(e);
    } finally {
      setBusy(false);
    }
  };

  const apply = async () => {
    setBusy(true);
    setError(null);
    try {
      setApplied(await framesApi.applyFrameGrammar(projectId));
    } catch (e) {
      setError(e);
    } finally {
      setBusy(false);
    }
  };

  const dirty = saved !== null && text !== saved.text;
  return (
    <section className="card frame-grammar" aria-labelledby="grammar-heading">
      <h2 id="grammar-heading">Frame grammar</h2>
      <p className="muted">
        How utterances become verb frames (Phoenix style: frames with slots, nets of phrases, fillers skipped).
        {saved?.isDefault ? ' This project uses the default cloth-folding grammar.' : ''}
      </p>
      <label htmlFor={textId}>Grammar</label>
      <textarea
        id={textId}
        className="grammar-text"
        rows={14}
        spellCheck={false}
        value={text}
        data-testid="grammar-text"
        aria-invalid={check?.ok === false || undefined}
        onChange={(e) => {
          setText(e.target.value);
        }}
      />
      <p className={check?.ok === false ? 'error' : 'ok'} data-testid="grammar-check" role="status">
        {check === null
          ? 'Checking…'
          : check.ok
            ? `Parses: ${String(check.frames)} frame(s), ${String(check.nets)} net(s).`
            : `Line ${String(check.line)}, column ${String(check.column)}: ${check.message ?? ''}`}
      </p>
      <label>
        Try a sentence{' '}
        <input
          value={sentence}
          data-testid="grammar-sentence"
          onChange={(e) => {
            setSentence(e.target.value);
          }}
        />
      </label>
      <p data-testid="grammar-tried">{tried === undefined ? '' : tried === null ? 'not parsed' : `→ ${tried}`}</p>
      <div className="buttons">
        <button type="button" disabled={busy || !dirty || check?.ok === false} data-testid="grammar-save" onClick={() => void save(text)}>
          Save
        </button>
        <button type="button" disabled={busy || saved?.isDefault} onClick={() => void save(null)}>
          Use the default grammar
        </button>
        <button
          type="button"
          disabled={busy || dirty}
          title="Every utterance's frame is read again from its text, replacing frames typed by hand"
          data-testid="grammar-apply"
          onClick={() => void apply()}
        >
          Parse all utterances again
        </button>
      </div>
      {applied ? (
        <p className="ok" data-testid="grammar-applied">
          {applied.utterances} utterances: {applied.parsed} parsed, {applied.unparsed} unparsed, {applied.changed} changed.
        </p>
      ) : null}
      <ErrorMessage error={error} context="The frame grammar" />
    </section>
  );
}
