import { useCallback, useEffect, useRef, useState } from 'react';
import { Link } from 'react-router-dom';
import { api, type Demonstration, type Utterance } from '../api/client';
import { ErrorMessage } from '../components/ErrorMessage';
import { EventHistory } from '../components/EventHistory';
import { SpeechJobs } from '../components/SpeechJobs';
import { StreamList } from '../components/StreamList';
import { TranscriptImport } from '../components/TranscriptImport';
import { UtteranceList } from '../components/UtteranceList';
import { VideoPlayer, type PlayerHandle } from '../components/VideoPlayer';
import { TimelineEditor } from '../timeline/TimelineEditor';
import { useTimelineData } from '../timeline/useTimelineData';
import { byStart } from '../utteranceDraft';

export function DemonstrationPage({ demonstrationId }: { demonstrationId: string }) {
  const player = useRef<PlayerHandle>(null);
  const [demo, setDemo] = useState<Demonstration | null>(null);
  const [utterances, setUtterances] = useState<Utterance[] | null>(null);
  const [error, setError] = useState<unknown>(null);
  const [currentMs, setCurrentMs] = useState(0);
  // Bumped after every change so the history (when open) reloads.
  const [version, setVersion] = useState(0);
  const [videoElement, setVideoElement] = useState<HTMLVideoElement | null>(null);
  const timeline = useTimelineData(demo);

  const reloadDemo = useCallback(async () => {
    const d = await api.getDemonstration(demonstrationId);
    setDemo(d);
    return d;
  }, [demonstrationId]);

  const reloadUtterances = useCallback(async () => {
    const list = await api.listAllUtterances(demonstrationId);
    setUtterances(list.sort(byStart));
    return list;
  }, [demonstrationId]);

  useEffect(() => {
    let cancelled = false;
    Promise.all([api.getDemonstration(demonstrationId), api.listAllUtterances(demonstrationId)]).then(
      ([d, list]) => {
        if (cancelled) return;
        setDemo(d);
        setUtterances(list.sort(byStart));
      },
      (e: unknown) => {
        if (!cancelled) setError(e);
      },
    );
    return () => {
      cancelled = true;
    };
  }, [demonstrationId]);

  const changed = (countChanged: boolean) => {
    setVersion((v) => v + 1);
    if (countChanged) reloadDemo().catch(() => undefined);
  };

  const seek = useCallback((ms: number) => {
    player.current?.seekMs(ms);
  }, []);

  return (
    <div className="page">
      <nav className="breadcrumbs" aria-label="Breadcrumbs">
        <Link to="/">Projects</Link>
        {demo ? (
          <>
            {' › '}
            <Link to={`/projects/${encodeURIComponent(demo.project_id)}`}>Project</Link>
          </>
        ) : null}{' '}
        › <span>{demo?.name ?? demonstrationId}</span>
      </nav>
      <h1 data-testid="demonstration-title">{demo?.name ?? 'Demonstration'}</h1>
      {demo ? (
        <p className="muted">
          Teacher: {demo.teacher || '—'} · revision {demo.revision}
        </p>
      ) : null}
      <ErrorMessage error={error} context="Loading the demonstration" />
      {demo ? (
        <div className="demo-layout">
          <div className="demo-main">
            {demo.video ? (
              <VideoPlayer
                ref={player}
                src={api.mediaUrl(demo.id, 'video')}
                onTimeChange={setCurrentMs}
                onElement={setVideoElement}
              />
            ) : (
              <p className="card muted">No video uploaded.</p>
            )}
            {utterances && demo.video ? (
              <TimelineEditor
                demonstrationId={demo.id}
                player={player}
                media={videoElement}
                durationMs={
                  demo.video.probe?.duration_ms ?? Math.max(1000, ...timeline.stateTimes, ...utterances.map((u) => u.end_ms))
                }
                fps={demo.video.probe?.fps ?? null}
                currentMs={currentMs}
                utterances={utterances}
                stateTimes={timeline.stateTimes}
                alignments={timeline.alignments}
                labels={timeline.labels}
                peaks={timeline.peaks}
                reload={async () => {
                  await Promise.all([reloadUtterances(), timeline.reloadAlignments()]);
                  changed(true);
                }}
                undo={async (direction) => {
                  const r = await api.undo(demo.id, direction);
                  await Promise.all([reloadUtterances(), timeline.reloadAlignments()]);
                  changed(true);
                  if (!r.report) return direction === 'undo' ? 'Nothing to undo.' : 'Nothing to redo.';
                  return `${direction === 'undo' ? 'Undid' : 'Redid'}: ${r.report.entity} ${r.report.action === 'create' ? 'restored' : r.report.action === 'delete' ? 'removed' : 'changed back'}.`;
                }}
              />
            ) : null}
            <ErrorMessage error={timeline.error} context="Loading the timeline" />
            {utterances ? (
              <UtteranceList
                demonstrationId={demo.id}
                utterances={utterances}
                currentMs={currentMs}
                onSeek={seek}
                onSaved={(u) => {
                  setUtterances((list) => (list ?? []).map((x) => (x.id === u.id ? u : x)).sort(byStart));
                  changed(false);
                }}
                onCreated={(u) => {
                  setUtterances((list) => [...(list ?? []).filter((x) => x.id !== u.id), u].sort(byStart));
                  changed(true);
                }}
                onDeleted={(id) => {
                  setUtterances((list) => (list ?? []).filter((x) => x.id !== id));
                  changed(true);
                }}
                onReload={reloadUtterances}
              />
            ) : (
              <p className="muted">Loading utterances…</p>
            )}
          </div>
          <div className="demo-side">
            <StreamList streams={demo.streams} />
            <SpeechJobs
              demonstrationId={demo.id}
              onFinished={() => {
                reloadUtterances().catch((e: unknown) => {
                  setError(e);
                });
                changed(true);
              }}
            />
            <TranscriptImport
              demonstrationId={demo.id}
              onImported={() => {
                reloadUtterances().catch((e: unknown) => {
                  setError(e);
                });
                changed(true);
              }}
            />
            <EventHistory demonstrationId={demo.id} version={version} />
          </div>
        </div>
      ) : null}
    </div>
  );
}
