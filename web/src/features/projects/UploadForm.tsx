import { useRef, useState, type SubmitEvent } from 'react';
import { api, type Demonstration } from '../../api/client';
import { readText } from '../../shared/files';
import { formatBytes } from '../../shared/format';
import { parseTranscript, type TranscriptCue } from './transcript';
import { ErrorMessage } from '../../shared/ErrorMessage';

interface Props {
  projectId: string;
  /** Called with the stored demonstration once every step has run (or after a later step failed). */
  onUploaded: (d: Demonstration) => void;
}

interface Progress {
  step: string;
  loaded?: number;
  total?: number;
}

interface Failure {
  context: string;
  error: unknown;
}

/** Creates a demonstration, then uploads its video, its `states` stream and its transcript, in that order. */
export function UploadForm({ projectId, onUploaded }: Props) {
  const form = useRef<HTMLFormElement>(null);
  const [name, setName] = useState('');
  const [teacher, setTeacher] = useState('');
  const [video, setVideo] = useState<File | null>(null);
  const [states, setStates] = useState<File | null>(null);
  const [transcript, setTranscript] = useState<File | null>(null);
  const [progress, setProgress] = useState<Progress | null>(null);
  const [failure, setFailure] = useState<Failure | null>(null);
  const [done, setDone] = useState<string | null>(null);

  const run = async () => {
    setFailure(null);
    setDone(null);
    // Read the transcript first: a bad file stops everything before the server is touched.
    let cues: TranscriptCue[] = [];
    if (transcript) {
      try {
        cues = parseTranscript(await readText(transcript), transcript.name);
      } catch (e) {
        setFailure({ context: `Reading the transcript ${transcript.name}`, error: e });
        return;
      }
    }
    let demo: Demonstration | null = null;
    let context = 'Creating the demonstration';
    try {
      setProgress({ step: context });
      demo = await api.createDemonstration(projectId, { name: name.trim(), teacher: teacher.trim() });
      const id = demo.id;
      if (video) {
        context = 'Uploading the video';
        setProgress({ step: context, loaded: 0, total: video.size });
        await api.uploadMedia(id, 'video', video, (loaded, total) => {
          setProgress({ step: 'Uploading the video', loaded, total });
        });
      }
      if (states) {
        context = 'Uploading the state stream';
        setProgress({ step: context });
        await api.putStreamCsv(id, 'states', 'states', states);
      }
      for (const [i, cue] of cues.entries()) {
        context = `Creating utterance ${i + 1} of ${cues.length}`;
        setProgress({ step: context, loaded: i, total: cues.length });
        await api.createUtterance(id, { ...cue, source: 'imported' });
      }
      setDone(`Uploaded “${demo.name}”.`);
      setName('');
      setTeacher('');
      setVideo(null);
      setStates(null);
      setTranscript(null);
      form.current?.reset();
    } catch (e) {
      setFailure({
        context: demo ? `${context} (the demonstration “${demo.name}” was created)` : context,
        error: e,
      });
    } finally {
      setProgress(null);
    }
    if (demo) {
      try {
        onUploaded(await api.getDemonstration(demo.id));
      } catch {
        onUploaded(demo);
      }
    }
  };

  const submit = (e: SubmitEvent<HTMLFormElement>) => {
    e.preventDefault();
    void run();
  };

  const busy = progress !== null;
  const fileHint = (f: File | null) => (f ? <span className="muted">{` ${formatBytes(f.size)}`}</span> : null);

  return (
    <form ref={form} className="card form" onSubmit={submit} aria-labelledby="upload-heading" data-testid="upload-form">
      <h2 id="upload-heading">Upload a demonstration</h2>
      <label htmlFor="demo-name">Name</label>
      <input id="demo-name" required value={name} onChange={(e) => { setName(e.target.value); }} />
      <label htmlFor="demo-teacher">Teacher</label>
      <input id="demo-teacher" value={teacher} onChange={(e) => { setTeacher(e.target.value); }} />
      <label htmlFor="demo-video">Video {fileHint(video)}</label>
      <input id="demo-video" type="file" accept="video/*" onChange={(e) => { setVideo(e.target.files?.[0] ?? null); }} />
      <label htmlFor="demo-states">State stream (CSV: t_ms,&lt;dimensions…&gt;) {fileHint(states)}</label>
      <input id="demo-states" type="file" accept=".csv,text/csv" onChange={(e) => { setStates(e.target.files?.[0] ?? null); }} />
      <label htmlFor="demo-transcript">Transcript (WebVTT or CSV start_ms,end_ms,text[,speaker]) {fileHint(transcript)}</label>
      <input
        id="demo-transcript"
        type="file"
        accept=".vtt,.csv,text/vtt,text/csv"
        onChange={(e) => { setTranscript(e.target.files?.[0] ?? null); }}
      />
      <div className="actions">
        <button type="submit" disabled={busy || name.trim() === ''} data-testid="upload-submit">
          Upload
        </button>
      </div>
      {progress ? (
        <div className="progress" data-testid="upload-progress">
          <span>{progress.step}…</span>
          {progress.total ? <progress max={progress.total} value={progress.loaded ?? 0} aria-label={progress.step} /> : null}
        </div>
      ) : null}
      {failure ? (
        <ErrorMessage testId="upload-error" context={failure.context} error={failure.error} />
      ) : null}
      {done ? (
        <p className="success" role="status" data-testid="upload-done">
          {done}
        </p>
      ) : null}
    </form>
  );
}
