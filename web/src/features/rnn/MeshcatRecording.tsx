// Recording what a meshcat client (meshcat-python, Drake, Pinocchio) draws in
// the project's scene into a demonstration: Start keeps every transform from
// now on, timed from now; Stop stores them as the demonstration's `meshcat`
// stream with the scene's objects, which its page replays in step with its
// video (start the video's recording when this one starts).
import { useEffect, useState } from 'react';
import { Link } from 'react-router-dom';
import { api, ApiError, type Demonstration } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { rnnApi, type RecordingView, type StreamSummary } from './api';

const NEW = '';

export function MeshcatRecording({ projectId }: { projectId: string }) {
  const [recording, setRecording] = useState<RecordingView | null>(null);
  const [demos, setDemos] = useState<Demonstration[]>([]);
  const [chosen, setChosen] = useState(NEW);
  const [stored, setStored] = useState<{ demo: string; stream: StreamSummary } | null>(null);
  const [error, setError] = useState<unknown>(null);
  const [busy, setBusy] = useState(false);

  useEffect(() => {
    let live = true;
    api.listAllDemonstrations(projectId).then(
      (list) => {
        if (live) setDemos(list);
      },
      (e: unknown) => {
        if (live) setError(e);
      },
    );
    return () => {
      live = false;
    };
  }, [projectId, stored]);

  // Where the recording stands: every second while it runs, every five
  // otherwise (one started from another tab or over the API shows up).
  const running = recording !== null;
  useEffect(() => {
    let live = true;
    const look = () => {
      rnnApi.getRecording(projectId).then(
        (r) => {
          if (live) setRecording(r);
        },
        (e: unknown) => {
          if (!live) return;
          if (e instanceof ApiError && e.status === 404) setRecording(null);
          else setError(e);
        },
      );
    };
    look();
    const id = window.setInterval(look, running ? 1000 : 5000);
    return () => {
      live = false;
      window.clearInterval(id);
    };
  }, [projectId, running]);

  const start = async () => {
    setError(null);
    setBusy(true);
    try {
      let demoId = chosen;
      if (chosen === NEW) {
        const made = await api.createDemonstration(projectId, { name: `meshcat recording ${new Date().toLocaleString()}` });
        setDemos((list) => [...list, made]);
        // Chosen from now on, so a failed start leaves one new demonstration, not one per try.
        setChosen(made.id);
        demoId = made.id;
      }
      setStored(null);
      setRecording(await rnnApi.startRecording(projectId, demoId));
    } catch (e) {
      setError(e);
    } finally {
      setBusy(false);
    }
  };

  const stop = async () => {
    if (!recording) return;
    setError(null);
    setBusy(true);
    try {
      const stream = await rnnApi.stopRecording(projectId);
      setStored({ demo: recording.demonstration_id, stream });
      setRecording(null);
    } catch (e) {
      setRecording(null);
      setError(e);
    } finally {
      setBusy(false);
    }
  };

  const nameOf = (id: string) => demos.find((d) => d.id === id)?.name ?? id;
  return (
    <section className="card" aria-labelledby="meshcat-recording-heading" data-testid="meshcat-recording">
      <h2 id="meshcat-recording-heading">Record a meshcat client</h2>
      <ErrorMessage error={error} context="Recording" />
      {recording ? (
        <p role="status" data-testid="recording-status">
          Recording into <strong>{nameOf(recording.demonstration_id)}</strong>: {(recording.elapsed_ms / 1000).toFixed(0)} s,{' '}
          {recording.transforms} transforms{recording.dropped > 0 ? ` (${String(recording.dropped)} past the limits, not kept)` : ''}.{' '}
          <button type="button" onClick={() => void stop()} disabled={busy} data-testid="recording-stop">
            Stop and store
          </button>
        </p>
      ) : (
        <p>
          <label>
            Into{' '}
            <select value={chosen} onChange={(e) => {
              setChosen(e.target.value);
            }} data-testid="recording-demo">
              <option value={NEW}>a new demonstration</option>
              {demos.map((d) => (
                <option key={d.id} value={d.id}>
                  {d.name}
                </option>
              ))}
            </select>
          </label>{' '}
          <button type="button" onClick={() => void start()} disabled={busy} data-testid="recording-start">
            Start recording
          </button>
        </p>
      )}
      {stored ? (
        <p data-testid="recording-stored">
          Stored {stored.stream.n_samples} samples of {stored.stream.dim / 16} moving{' '}
          {stored.stream.dim === 16 ? 'part' : 'parts'} as stream <code>{stored.stream.name}</code> of{' '}
          <Link to={`/demonstrations/${encodeURIComponent(stored.demo)}`}>{nameOf(stored.demo)}</Link>.
        </p>
      ) : (
        <p className="muted">What the robot here and meshcat clients move is kept, timed from Start; a demonstration's page replays it.</p>
      )}
    </section>
  );
}
