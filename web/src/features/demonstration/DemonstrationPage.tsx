// One demonstration: the video, the timeline editor, the utterances, and the
// learning loop (parse with a model, correct the reading in a dialogue, learn
// again). `?start_ms=A&end_ms=B` opens it with the playhead at A and A..B selected.
import { useCallback, useEffect, useMemo, useRef, useState, type ReactNode } from 'react';
import { Link, useLocation } from 'react-router-dom';
import { api, type Demonstration, type UndoResult, type Utterance } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { ExportMenu } from '../../shared/ExportMenu';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { parseDeepLink } from './deepLink';
import type { DemonstrationContext } from '../method';
import { methods } from '../methods';
import type { TimelineAxis } from '../timeline/axis';
import { TimelineEditor } from '../timeline/TimelineEditor';
import { useTimelineData } from '../timeline/useTimelineData';
import { EventHistory } from './EventHistory';
import { RerunViewer } from './RerunViewer';
import { SpeechJobs } from './SpeechJobs';
import { StreamImport } from './StreamImport';
import { StageResizer } from './StageResizer';
import { StreamList } from './StreamList';
import { initialDrawerOpen, initialVideoHeight, saveDrawerOpen } from './layoutPrefs';
import { TranscriptImport } from './TranscriptImport';
import { UtteranceList } from './UtteranceList';
import { byStart } from './utteranceDraft';
import { VideoPlayer, type PlayerHandle } from './VideoPlayer';
import './demonstration.css';

function undoText(direction: 'undo' | 'redo', r: UndoResult): string {
  if (!r.report) return direction === 'undo' ? 'Nothing to undo.' : 'Nothing to redo.';
  const what = r.report.action === 'create' ? 'restored' : r.report.action === 'delete' ? 'removed' : 'changed back';
  return `${direction === 'undo' ? 'Undid' : 'Redid'}: ${r.report.entity} ${what}.`;
}

/** Wraps the page in every method's provider, in the registry's order. */
function MethodProviders({ page, children }: { page: DemonstrationContext; children: ReactNode }) {
  return methods.reduceRight<ReactNode>((inner, m) => (m.Provider ? <m.Provider key={m.kind} page={page}>{inner}</m.Provider> : inner), children);
}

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
  const location = useLocation();
  const [deepLink] = useState(() => parseDeepLink(location.search));
  // The selected span: from the deep link, or one a method's panel chose.
  const [span, setSpan] = useState<[number, number] | null>(deepLink);
  const projectId = demo?.project_id ?? null;
  // The breadcrumb names the project (a failure leaves it as "Project").
  const { data: project } = useLoaded(projectId ? () => api.getProject(projectId) : null, [projectId]);
  const [videoHeight, setVideoHeight] = useState(initialVideoHeight);
  const [drawerOpen, setDrawerOpen] = useState(initialDrawerOpen);
  useEffect(() => {
    saveDrawerOpen(drawerOpen);
  }, [drawerOpen]);
  // What each method would say in a dialogue, by its kind.
  const [remarkOf, setRemarkOf] = useState<Record<string, string>>({});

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

  useLoaded(() => Promise.all([api.getDemonstration(demonstrationId), api.listAllUtterances(demonstrationId)]), [demonstrationId], {
    onLoaded: ([d, list]) => {
      setDemo(d);
      setUtterances(list.sort(byStart));
    },
    onError: setError,
  });

  const changed = useCallback(
    (countChanged: boolean) => {
      setVersion((v) => v + 1);
      if (countChanged) reloadDemo().catch(() => undefined);
    },
    [reloadDemo],
  );

  const seek = useCallback((ms: number) => {
    player.current?.seekMs(ms);
  }, []);
  // What the methods' panels ask for reaches the video after the render that
  // asked, so the context they get holds no ref.
  const [seekRequest, setSeekRequest] = useState<{ ms: number } | null>(null);
  useEffect(() => {
    if (seekRequest) player.current?.seekMs(seekRequest.ms);
  }, [seekRequest]);
  // A view of a stream moves the page's time itself (and the video's, when there is one).
  const moveTo = useCallback((ms: number) => {
    setCurrentMs(ms);
    setSeekRequest({ ms });
  }, []);
  const focus = useCallback((startMs: number, endMs: number) => {
    setSpan([startMs, endMs]);
    setSeekRequest({ ms: startMs });
  }, []);
  const remark = useCallback((kind: string, text: string | null) => {
    setRemarkOf((all) => {
      const others = Object.fromEntries(Object.entries(all).filter(([k]) => k !== kind));
      return text === null ? others : { ...others, [kind]: text };
    });
  }, []);

  // The deep link's playhead, once the video can seek.
  const deepLinked = useRef(false);
  useEffect(() => {
    if (!deepLink || !videoElement || deepLinked.current) return;
    deepLinked.current = true;
    const go = () => {
      player.current?.seekMs(deepLink[0]);
    };
    if (videoElement.readyState >= 1) go();
    else videoElement.addEventListener('loadedmetadata', go, { once: true });
  }, [deepLink, videoElement]);

  const durationMs =
    demo?.video?.probe?.duration_ms ?? Math.max(1000, ...timeline.stateTimes, ...(utterances ?? []).map((u) => u.end_ms));
  // A speech job or a transcript import may have added utterances.
  const utterancesChanged = () => {
    reloadUtterances().catch(setError);
    changed(true);
  };
  const { reloadAlignments, reloadLabels } = timeline;
  const undo = useCallback(
    async (direction: 'undo' | 'redo') => {
      const r = await api.undo(demonstrationId, direction);
      await Promise.all([reloadUtterances(), reloadAlignments(), reloadLabels()]);
      changed(true);
      return undoText(direction, r);
    },
    [demonstrationId, reloadUtterances, reloadAlignments, reloadLabels, changed],
  );
  const inTimeline = Boolean(utterances && demo?.video);
  const remarks = useMemo(() => Object.values(remarkOf), [remarkOf]);
  const page: DemonstrationContext | null = demo
    ? { demo, currentMs, durationMs, timeline, inTimeline, version, changed, showError: setError, moveTo, focus, openedOnSpan: deepLink !== null, undo, remarks, remark }
    : null;
  const applying = demo ? methods.filter((m) => m.appliesTo(demo)) : [];
  const stages = applying.filter((m) => m.Stage);
  const tiers = (axis: TimelineAxis) =>
    page ? applying.map((m) => (m.Tiers ? <m.Tiers key={m.kind} page={page} axis={axis} /> : null)) : null;

  return (
    <div className="page demo-page">
      <nav className="breadcrumbs" aria-label="Breadcrumbs">
        <Link to="/">Projects</Link>
        {demo ? (
          <>
            {' › '}
            <Link to={`/projects/${encodeURIComponent(demo.project_id)}`} data-testid="breadcrumb-project">
              {project?.name ?? 'Project'}
            </Link>
          </>
        ) : null}{' '}
        › <span>{demo?.name ?? demonstrationId}</span>
      </nav>
      <div className="demo-head">
        <h1 data-testid="demonstration-title">{demo?.name ?? 'Demonstration'}</h1>
        {demo ? (
          <p className="muted">
            Teacher: {demo.teacher || '—'} · revision {demo.revision}
          </p>
        ) : null}
        {demo ? (
          <button
            type="button"
            className="drawer-toggle"
            aria-expanded={drawerOpen}
            aria-controls="demo-drawer"
            data-testid="drawer-toggle"
            onClick={() => {
              setDrawerOpen(!drawerOpen);
            }}
          >
            {drawerOpen ? 'Hide panels' : 'Show panels'}
          </button>
        ) : null}
      </div>
      <ErrorMessage error={error} context="Loading the demonstration" />
      {demo && page ? (
        <MethodProviders page={page}>
          <div
            className={`demo-layout${drawerOpen ? '' : ' drawer-closed'}`}
            style={{ ['--video-height' as string]: `${String(videoHeight)}px` }}
          >
            <div className="demo-stage">
              {demo.video?.probe?.browser_playable === false ? (
                <p className="notice" role="status" data-testid="video-unplayable">
                  Browsers cannot play this video ({[demo.video.probe.video_codec, demo.video.probe.audio_codec].filter(Boolean).join(', ')}). The
                  studio keeps it, and exports and recordings use it; to watch it here, convert it (for example{' '}
                  <code>ffmpeg -i in -c:v libx264 -c:a aac out.mp4</code>) and upload that.
                </p>
              ) : null}
              {demo.video ? (
                <>
                  <VideoPlayer
                    ref={player}
                    src={api.mediaUrl(demo.id, 'video')}
                    onTimeChange={setCurrentMs}
                    onElement={setVideoElement}
                  />
                  <StageResizer heightPx={videoHeight} onChange={setVideoHeight} />
                </>
              ) : stages.length > 0 ? null : (
                <p className="card muted">No video uploaded.</p>
              )}
              {stages.map((m) => (m.Stage ? <m.Stage key={m.kind} page={page} /> : null))}
            </div>
            <aside id="demo-drawer" className="demo-drawer" aria-label="Panels" hidden={!drawerOpen} data-testid="demo-drawer">
              <div className="drawer-scroll">
                {applying.map((m) => (m.Side ? <m.Side key={m.kind} page={page} /> : null))}
                <StreamList streams={demo.streams} />
                <SpeechJobs demonstrationId={demo.id} onFinished={utterancesChanged} />
                <TranscriptImport demonstrationId={demo.id} onImported={utterancesChanged} />
                <StreamImport
                  demonstrationId={demo.id}
                  onImported={() => {
                    changed(true);
                  }}
                />
                <ExportMenu scope="demonstration" id={demo.id} />
                <EventHistory demonstrationId={demo.id} version={version} />
              </div>
            </aside>
            <div className="demo-timeline">
              {utterances && demo.video ? (
                <TimelineEditor
                  demonstrationId={demo.id}
                  player={player}
                  media={videoElement}
                  durationMs={durationMs}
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
                  undo={undo}
                  span={span}
                  tiers={tiers}
                />
              ) : null}
              <ErrorMessage error={timeline.error} context="Loading the timeline" />
            </div>
            <div className="demo-main">
              {applying.map((m) => (m.Main ? <m.Main key={m.kind} page={page} /> : null))}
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
              {/* Full width: the viewer lays out its own panels. */}
              <RerunViewer demonstrationId={demo.id} />
            </div>
          </div>
        </MethodProviders>
      ) : null}
    </div>
  );
}
