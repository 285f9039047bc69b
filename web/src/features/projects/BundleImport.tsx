// Importing a project from a file: our bundle or a LeRobot v3.0 dataset (a
// .tar), or a Label Studio JSON export. The server imports it whole or not at
// all; on success the new project opens, a bad file comes back with where it
// is bad.
import { useId, useRef, useState } from 'react';
import { useNavigate } from 'react-router-dom';
import { api, type ImportFormat } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';

const FORMATS: { value: ImportFormat; label: string; accept: string; hint: string }[] = [
  { value: 'bundle', label: 'taskstudio bundle (.tar)', accept: '.tar,application/x-tar', hint: 'A project exported as a bundle, with its media.' },
  {
    value: 'lerobot',
    label: 'LeRobot v3.0 dataset (.tar)',
    accept: '.tar,application/x-tar',
    hint: 'Episodes become demonstrations with their video and streams; tasks become utterances.',
  },
  {
    value: 'labelstudio',
    label: 'Label Studio export (.json)',
    accept: '.json,application/json',
    hint: 'Tasks become demonstrations; timeline and audio labels, transcriptions and dialogues come along (media stay in Label Studio).',
  },
];

export function BundleImport() {
  const navigate = useNavigate();
  const fileInput = useRef<HTMLInputElement>(null);
  const id = useId();
  const [format, setFormat] = useState<ImportFormat>('bundle');
  const [name, setName] = useState('');
  const [busy, setBusy] = useState(false);
  const [failure, setFailure] = useState<{ name: string; error: unknown } | null>(null);
  const chosen = FORMATS.find((f) => f.value === format);

  const submit = async (e: React.SyntheticEvent<HTMLFormElement>) => {
    e.preventDefault();
    const file = fileInput.current?.files?.[0];
    if (!file) return;
    setBusy(true);
    setFailure(null);
    try {
      const r = await api.importProject(file, format, name.trim() || undefined);
      await navigate(`/projects/${encodeURIComponent(r.project.id)}`);
    } catch (error) {
      setFailure({ name: file.name, error });
      setBusy(false);
    }
  };

  return (
    <form className="card form bundle-import" onSubmit={(e) => void submit(e)} aria-labelledby={`${id}-heading`}>
      <h2 id={`${id}-heading`}>Import a project</h2>
      <label htmlFor={`${id}-format`}>Format</label>
      <select
        id={`${id}-format`}
        value={format}
        data-testid="import-format"
        onChange={(e) => {
          setFormat(e.target.value as ImportFormat);
        }}
      >
        {FORMATS.map((f) => (
          <option key={f.value} value={f.value}>
            {f.label}
          </option>
        ))}
      </select>
      <p className="muted">{chosen?.hint}</p>
      <label htmlFor={`${id}-file`}>File</label>
      <input id={`${id}-file`} ref={fileInput} type="file" accept={chosen?.accept} data-testid="bundle-file" required />
      <label htmlFor={`${id}-name`}>Name (optional)</label>
      <input
        id={`${id}-name`}
        value={name}
        placeholder="the file's own"
        onChange={(e) => {
          setName(e.target.value);
        }}
      />
      <div className="actions">
        <button type="submit" disabled={busy} data-testid="bundle-import">
          {busy ? 'Importing…' : 'Import'}
        </button>
      </div>
      <ErrorMessage error={failure?.error} context={failure ? `Importing ${failure.name}` : undefined} testId="bundle-error" />
    </form>
  );
}
