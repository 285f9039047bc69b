// Importing a numeric stream (a CSV with a `t_ms,<dims…>` header, or a StreamData
// JSON object) into the open demonstration. A stream of the same name is replaced;
// a malformed CSV comes back with the line at fault.
import { useId, useRef, useState } from 'react';
import { api, type StreamContentType, type StreamSummary } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';

interface Props {
  demonstrationId: string;
  /** Called after a successful import, so the page reloads its streams. */
  onImported: (summary: StreamSummary) => void;
}

/** The longest stream name the form sends. */
export const MAX_STREAM_NAME = 100;

/** The file's name without its extension, as a default stream name. */
// eslint-disable-next-line react-refresh/only-export-components -- pure logic, tested
export function streamNameOf(fileName: string): string {
  const dot = fileName.lastIndexOf('.');
  const stem = dot > 0 ? fileName.slice(0, dot) : fileName;
  return stem.trim().slice(0, MAX_STREAM_NAME);
}

/** JSON for a `.json` file (or one the browser calls JSON), CSV otherwise. */
// eslint-disable-next-line react-refresh/only-export-components -- pure logic, tested
export function streamContentType(file: File): StreamContentType {
  const name = file.name.toLowerCase();
  if (name.endsWith('.json')) return 'application/json';
  if (name.endsWith('.csv')) return 'text/csv';
  return file.type.includes('json') ? 'application/json' : 'text/csv';
}

export function StreamImport({ demonstrationId, onImported }: Props) {
  const fileInput = useRef<HTMLInputElement>(null);
  const nameId = useId();
  const kindId = useId();
  const [name, setName] = useState('');
  // The name the last chosen file suggested: a new file replaces it unless it was edited.
  const [suggested, setSuggested] = useState('');
  const [kind, setKind] = useState('');
  const [busy, setBusy] = useState(false);
  const [result, setResult] = useState<StreamSummary | null>(null);
  const [failure, setFailure] = useState<{ name: string; error: unknown } | null>(null);

  const chosen = (file: File | undefined) => {
    if (!file) return;
    const next = streamNameOf(file.name);
    if (name.trim() === '' || name === suggested) setName(next);
    setSuggested(next);
  };

  const submit = async (e: React.SyntheticEvent<HTMLFormElement>) => {
    e.preventDefault();
    const file = fileInput.current?.files?.[0];
    if (!file) return;
    const streamName = name.trim();
    setResult(null);
    if (streamName === '' || streamName.length > MAX_STREAM_NAME) {
      setFailure({
        name: file.name,
        error: new Error(streamName === '' ? 'give the stream a name' : `a stream name has at most ${String(MAX_STREAM_NAME)} characters`),
      });
      return;
    }
    setBusy(true);
    setFailure(null);
    try {
      const summary = await api.putStream(demonstrationId, streamName, file, kind.trim() || undefined, streamContentType(file));
      setResult(summary);
      onImported(summary);
      if (fileInput.current) fileInput.current.value = '';
    } catch (error) {
      setFailure({ name: file.name, error });
    } finally {
      setBusy(false);
    }
  };

  return (
    <form className="card stream-import" onSubmit={(e) => void submit(e)} aria-label="Import a stream">
      <h2>Import a stream (CSV or JSON)</h2>
      <p className="muted">
        A CSV with a <code>t_ms,&lt;dimension names…&gt;</code> header and one row per sample, or a stream JSON
        object. A stream of the same name is replaced.
      </p>
      <input
        ref={fileInput}
        type="file"
        accept=".csv,.json,text/csv,application/json"
        aria-label="Stream file"
        data-testid="stream-file"
        required
        onChange={(e) => {
          chosen(e.target.files?.[0]);
        }}
      />
      <label htmlFor={nameId}>Stream name</label>
      <input
        id={nameId}
        value={name}
        onChange={(e) => {
          setName(e.target.value);
        }}
        required
        maxLength={MAX_STREAM_NAME}
        data-testid="stream-name"
        placeholder="e.g. joints"
      />
      <label htmlFor={kindId}>Kind (optional)</label>
      <input
        id={kindId}
        value={kind}
        onChange={(e) => {
          setKind(e.target.value);
        }}
        placeholder="e.g. states, joints, glove_force"
      />
      <button type="submit" disabled={busy} data-testid="stream-import">
        {busy ? 'Importing…' : 'Import'}
      </button>
      {result ? (
        <p className="ok" role="status" data-testid="stream-result">
          Imported {result.name}: {result.n_samples} sample{result.n_samples === 1 ? '' : 's'} × {result.dim}
        </p>
      ) : null}
      <ErrorMessage
        error={failure?.error}
        context={failure ? `Importing ${failure.name}` : undefined}
        testId="stream-error"
      />
    </form>
  );
}
