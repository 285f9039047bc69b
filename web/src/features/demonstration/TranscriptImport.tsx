// Importing a transcript file (WebVTT, SRT, ELAN .eaf, Praat TextGrid) into the
// open demonstration. The server parses it and imports it whole or not at all;
// a malformed file comes back with the line at fault.
import { useId, useRef, useState } from 'react';
import { api, type TranscriptFormatName, type TranscriptImport as Result } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';

interface Props {
  demonstrationId: string;
  /** Called after a successful import, so the page reloads its utterances and labels. */
  onImported: (result: Result) => void;
}

const FORMATS: { value: TranscriptFormatName; label: string }[] = [
  { value: 'auto', label: 'Tell from the file' },
  { value: 'vtt', label: 'WebVTT' },
  { value: 'srt', label: 'SRT' },
  { value: 'eaf', label: 'ELAN (.eaf)' },
  { value: 'textgrid', label: 'Praat TextGrid' },
];

export function TranscriptImport({ demonstrationId, onImported }: Props) {
  const fileInput = useRef<HTMLInputElement>(null);
  const formatId = useId();
  const tierId = useId();
  const [format, setFormat] = useState<TranscriptFormatName>('auto');
  const [tier, setTier] = useState('');
  const [busy, setBusy] = useState(false);
  const [result, setResult] = useState<Result | null>(null);
  const [failure, setFailure] = useState<{ name: string; error: unknown } | null>(null);

  const submit = async (e: React.SyntheticEvent<HTMLFormElement>) => {
    e.preventDefault();
    const file = fileInput.current?.files?.[0];
    if (!file) return;
    setBusy(true);
    setResult(null);
    setFailure(null);
    try {
      const r = await api.importTranscript(demonstrationId, file, {
        format,
        file_name: file.name,
        tier: tier.trim() || undefined,
      });
      setResult(r);
      onImported(r);
      if (fileInput.current) fileInput.current.value = '';
    } catch (error) {
      setFailure({ name: file.name, error });
    } finally {
      setBusy(false);
    }
  };

  return (
    <form className="card transcript-import" onSubmit={(e) => void submit(e)} aria-label="Import a transcript">
      <h2>Import a transcript</h2>
      <p className="muted">WebVTT, SRT, ELAN (.eaf) or Praat TextGrid. Other tiers become label tiers.</p>
      <input
        ref={fileInput}
        type="file"
        accept=".vtt,.srt,.eaf,.textgrid,.TextGrid,text/vtt,application/xml,text/plain"
        aria-label="Transcript file"
        data-testid="transcript-file"
        required
      />
      <label htmlFor={formatId}>Format</label>
      <select id={formatId} value={format} onChange={(e) => {
          setFormat(e.target.value as TranscriptFormatName);
        }}>
        {FORMATS.map((f) => (
          <option key={f.value} value={f.value}>
            {f.label}
          </option>
        ))}
      </select>
      <label htmlFor={tierId}>Utterance tier (optional)</label>
      <input id={tierId} value={tier} onChange={(e) => {
          setTier(e.target.value);
        }} placeholder="e.g. speech" />
      <button type="submit" disabled={busy} data-testid="transcript-import">
        {busy ? 'Importing…' : 'Import'}
      </button>
      {result ? (
        <p className="ok" role="status" data-testid="transcript-result">
          Imported {result.utterances} utterance{result.utterances === 1 ? '' : 's'}
          {result.frames ? ` (${result.frames} with verb frames)` : ''} and {result.labels} label
          {result.labels === 1 ? '' : 's'} from {result.format} tiers {result.tiers.join(', ')}.
        </p>
      ) : null}
      <ErrorMessage
        error={failure?.error}
        context={failure ? `Importing ${failure.name}` : undefined}
        testId="transcript-error"
      />
    </form>
  );
}
