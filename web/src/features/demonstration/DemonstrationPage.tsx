// One demonstration: the video, the timeline editor, the utterances, and the
// learning loop (parse with a model, correct the reading in a dialogue, learn
// again). `?start_ms=A&end_ms=B` opens it with the playhead at A and A..B selected.
import { useCallback, useEffect, useRef, useState } from 'react';
import { Link, useLocation } from 'react-router-dom';
import { api, type Demonstration, type UndoResult, type Utterance } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { EventHistory } from './EventHistory';
import { ExportMenu } from '../../shared/ExportMenu';
import { RerunViewer } from './RerunViewer';
import { SpeechJobs } from './SpeechJobs';
import { StreamImport } from './StreamImport';
import { StreamList } from './StreamList';
import { TranscriptImport } from './TranscriptImport';
import { Corrections } from '../aog/dialogue/Corrections';
import { DialoguePanel } from '../aog/dialogue/DialoguePanel';
import { loopApi } from '../aog/dialogue/loopApi';
import { GloveView } from '../taog/GloveView';
import { parseDeepLink } from '../aog/parse/deepLink';
import { ParsePanel } from '../aog/parse/ParsePanel';
import { RecognitionPanel } from '../scfg/RecognitionPanel';
import { stateMs } from '../aog/parse/parseTree';
import { UtteranceList } from './UtteranceList';
import { VideoPlayer, type PlayerHandle } from './VideoPlayer';
import { TimelineEditor } from '../timeline/TimelineEditor';
import { useTimelineData } from '../timeline/useTimelineData';
import { byStart } from './utteranceDraft';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { type DialogueView, type Granularity } from '../aog/api';
import { type Recognition, scfgApi } from '../scfg/api';

function undoText(direction: 'undo' | 'redo', r: UndoResult): string {
  if (!r.report) return direction === 'undo' ? 'Nothing to undo.' : 'Nothing to redo.';
  const what = r.report.action === 'create' ? 'restored' : r.report.action === 'delete' ? 'removed' : 'changed back';
  return `${direction === 'undo' ? 'Undid' : 'Redid'}: ${r.report.entity} ${what}.`;
}

export function DemonstrationPage({ demonstrationId }: { demonstrationId: string }) {
  const player = useRef<PlayerHandle>(null);
  const [demo, setDemo] = useState<Demonstration | null>(null);
  const [utterances, setUtterances] = useState<Utterance[] | null>(null);
  const [error, setError] = useState<unknown>(null);
  const [currentMs, setCurrentMs] = useState(0);
  const [recognition, setRecognition] = useState<Recognition | null>(null);
  const [learned, setLearned] = useState<string | null>(null);
  const projectId = demo?.project_id;
  // What the studio says in the dialogue about this demonstration's object.
  const onRecognition = useCallback((r: Recognition | null) => {
    setRecognition(r);
    if (!r) {
      setLearned(null);
      return;
    }
    const seen = r.action ? `This looks like ${r.action}.` : 'I cannot tell which action this is.';
    if (!projectId) return;
    scfgApi.getAssociations(projectId, r.model_id).then(
      (all) => {
        const mine = all.find((a) => a.colour === r.object_colour);
        setLearned(mine ? `${seen} What I have learned: ${mine.sentence} — ${mine.action} (${String(mine.count)} of ${String(mine.total)}).` : seen);
      },
      () => {
        setLearned(seen);
      },
    );
  }, [projectId]);
  // Bumped after every change so the history (when open) reloads.
  const [version, setVersion] = useState(0);
  const [videoElement, setVideoElement] = useState<HTMLVideoElement | null>(null);
  const timeline = useTimelineData(demo);
  const location = useLocation();
  const [deepLink] = useState(() => parseDeepLink(location.search));
  // The selected span: from the deep link, a parse node, a step or the dialogue's question.
  const [span, setSpan] = useState<[number, number] | null>(deepLink);
  const [modelId, setModelId] = useState<string | null>(null);
  const [granularity, setGranularity] = useState<Granularity>('intermediate');
  const [dialogue, setDialogue] = useState<DialogueView | null>(null);
  const [modelsVersion, setModelsVersion] = useState(0);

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

  const changed = (countChanged: boolean) => {
    setVersion((v) => v + 1);
    if (countChanged) reloadDemo().catch(() => undefined);
  };

  const seek = useCallback((ms: number) => {
    player.current?.seekMs(ms);
  }, []);
  // The glove view moves the page's time itself (and the video's, when there is one).
  const seekGlove = useCallback((ms: number) => {
    setCurrentMs(ms);
    player.current?.seekMs(ms);
  }, []);
  const focus = useCallback((startMs: number, endMs: number) => {
    setSpan([startMs, endMs]);
    player.current?.seekMs(startMs);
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

  const onDialogue = useCallback((d: DialogueView | null) => {
    setDialogue(d);
    if (d) setModelId(d.model_id);
  }, []);
  // A new question brings its span into view (not over a deep link when the page opens).
  const question = dialogue?.question ?? null;
  const questionKey = question && dialogue ? `${dialogue.id}:${String(question.time_span_ms[0])}-${String(question.time_span_ms[1])}` : null;
  const askedFirst = useRef(deepLink !== null);
  useEffect(() => {
    if (!question || !questionKey) return;
    if (askedFirst.current) {
      askedFirst.current = false;
      return;
    }
    focus(question.time_span_ms[0], question.time_span_ms[1]);
    // The question's identity is its key.
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [questionKey, focus]);

  const durationMs =
    demo?.video?.probe?.duration_ms ?? Math.max(1000, ...timeline.stateTimes, ...(utterances ?? []).map((u) => u.end_ms));
  const toMs = (s: [number, number]): [number, number] => {
    const ctx = { stateTimes: timeline.stateTimes, durationMs, stateCount: dialogue?.parse.states.length ?? timeline.stateTimes.length };
    return [stateMs(s[0], ctx), stateMs(s[1], ctx)];
  };
  const hasGlove = demo?.streams.some((s) => s.name === 'glove_pose') ?? false;
  // A speech job or a transcript import may have added utterances.
  const utterancesChanged = () => {
    reloadUtterances().catch(setError);
    changed(true);
  };
  const reloadAnnotations = async () => {
    await Promise.all([reloadUtterances(), timeline.reloadAlignments(), timeline.reloadLabels()]);
    changed(true);
  };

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
            ) : hasGlove ? null : (
              <p className="card muted">No video uploaded.</p>
            )}
            {hasGlove ? (
              <GloveView
                demonstrationId={demo.id}
                currentMs={currentMs}
                onSeek={seekGlove}
                labelsVersion={version}
                spaceKey={!demo.video}
                onLabelsChanged={() => {
                  changed(false);
                }}
              />
            ) : null}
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
                undo={async (direction) => {
                  const r = await api.undo(demo.id, direction);
                  await reloadAnnotations();
                  return undoText(direction, r);
                }}
                span={span}
                recognition={recognition}
              />
            ) : null}
            <ErrorMessage error={timeline.error} context="Loading the timeline" />
            {demo.streams.some((s) => s.name === 'detectors') ? (
              <RecognitionPanel demonstrationId={demo.id} projectId={demo.project_id} inTimeline={Boolean(utterances && demo.video)} onRecognition={onRecognition} />
            ) : null}
            <ParsePanel
              demonstrationId={demo.id}
              projectId={demo.project_id}
              durationMs={durationMs}
              stateTimes={timeline.stateTimes}
              currentMs={currentMs}
              modelId={modelId}
              onModelChange={setModelId}
              onModelsLoaded={(newest) => {
                setModelId((current) => current ?? newest);
              }}
              granularity={granularity}
              onGranularityChange={setGranularity}
              modelsVersion={modelsVersion}
              dialogueParse={dialogue?.parse ?? null}
              dialogueModelId={dialogue?.model_id ?? null}
              question={question}
              onSeek={focus}
            />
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
            {/* In the wide column: the viewer lays out its own panels. */}
            <RerunViewer demonstrationId={demo.id} />
          </div>
          <div className="demo-side">
            <DialoguePanel
              demonstrationId={demo.id}
              projectId={demo.project_id}
              modelId={modelId}
              granularity={granularity}
              dialogue={dialogue}
              onDialogue={onDialogue}
              onEdited={() => {
                timeline.reloadLabels().catch(setError);
                changed(false);
              }}
              onLearned={(id) => {
                setModelId(id);
                setModelsVersion((v) => v + 1);
              }}
              onSeek={focus}
              toMs={toMs}
              learned={learned}
            />
            <Corrections
              labels={timeline.labels}
              toMs={toMs}
              onSeek={focus}
              undo={async () => {
                const r = await api.undo(demo.id, 'undo');
                await reloadAnnotations();
                if (dialogue) setDialogue(await loopApi.getDialogue(dialogue.id));
                return undoText('undo', r);
              }}
            />
            <StreamList streams={demo.streams} />
            <SpeechJobs
              demonstrationId={demo.id}
              onFinished={utterancesChanged}
            />
            <TranscriptImport
              demonstrationId={demo.id}
              onImported={utterancesChanged}
            />
            <StreamImport
              demonstrationId={demo.id}
              onImported={() => {
                changed(true);
              }}
            />
            <ExportMenu scope="demonstration" id={demo.id} />
            <EventHistory demonstrationId={demo.id} version={version} />
          </div>
        </div>
      ) : null}
    </div>
  );
}
