// A glove demonstration: its pose and force as heat maps over time, the
// inferred and ground-truth label tiers the teacher can correct, and the 3D
// hand following the pose — all on one time axis, with a play button that
// moves the page's current time (Space toggles it).
import { useCallback, useMemo, useRef, useState } from 'react';
import { api, ApiError, type Label } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { axisEnd, eventIndex, GLOVE_TIERS, seconds, tickStep, tierLabels, xOf, type Axis } from './glove';
import { useElementWidth } from '../../shared/hooks/useElementWidth';
import { usePlayback } from '../../shared/hooks/usePlayback';
import { HandScene } from './HandScene';
import { HeatMap } from './HeatMap';
import { LabelTier } from './LabelTier';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { type GloveData, taogApi } from './api';

interface Props {
  demonstrationId: string;
  currentMs: number;
  onSeek: (ms: number) => void;
  /** Bumped by the page when labels may have changed elsewhere. */
  labelsVersion?: number;
  /** Space plays and pauses (off where a video's timeline owns the key). */
  spaceKey?: boolean;
  /** After this view changed a label, so the page's other label views can reload. */
  onLabelsChanged?: () => void;
}

/** The width the rows' time axis gets before the first measurement (and in jsdom). */
const DEFAULT_WIDTH = 640;

function Ruler({ axis, currentMs }: { axis: Axis; currentMs: number }) {
  const step = tickStep(axis);
  const ticks: number[] = [];
  for (let t = 0; t <= axis.endMs; t += step) ticks.push(t);
  return (
    <>
      {ticks.map((t) => (
        <span key={t} className="glove-tick" style={{ left: `${String(xOf(axis, t))}px` }}>
          {seconds(t)}
        </span>
      ))}
      <div className="glove-cursor" style={{ left: `${String(xOf(axis, currentMs))}px` }} aria-hidden="true" />
    </>
  );
}

export function GloveView({ demonstrationId, currentMs, onSeek, labelsVersion = 0, spaceKey = true, onLabelsChanged }: Props) {
  const [data, setData] = useState<GloveData | null | undefined>(undefined);
  const [error, setError] = useState<unknown>(null);
  const [labels, setLabels] = useState<Label[]>([]);
  const [labelsError, setLabelsError] = useState<unknown>(null);
  const [reloads, setReloads] = useState(0);
  const [selectedId, setSelectedId] = useState<string | null>(null);
  const [status, setStatus] = useState('');
  const ruler = useRef<HTMLDivElement>(null);

  useLoaded(() => taogApi.getGlove(demonstrationId), [demonstrationId], {
    onLoaded: setData,
    onError: (e) => {
      setData(null);
      if (!(e instanceof ApiError && e.status === 404)) setError(e);
    },
  });

  useLoaded(() => api.listAllLabels(demonstrationId), [demonstrationId, labelsVersion, reloads], {
    onLoaded: (list) => {
      setLabels(list);
      setLabelsError(null);
    },
    onError: setLabelsError,
  });

  const reloadLabels = useCallback(() => {
    setReloads((n) => n + 1);
  }, []);

  // The rows' time axis spans the ruler's body.
  const width = useElementWidth(ruler, DEFAULT_WIDTH, [data]);

  const endMs = data ? axisEnd(data.t_ms) : 1000;
  const axis = useMemo<Axis>(() => ({ endMs, widthPx: width }), [endMs, width]);

  const { playing, togglePlay, seek } = usePlayback({ currentMs, endMs, onSeek, spaceKey: spaceKey && !!data });

  const tiers = GLOVE_TIERS.map((tier) => ({ tier, labels: tierLabels(labels, tier) })).filter((t) => t.labels.length > 0);
  const others = useMemo(
    () => [...new Set(labels.filter((l) => (GLOVE_TIERS as readonly string[]).includes(l.tier)).map((l) => l.value))].filter((v) => eventIndex(v) === null).sort(),
    [labels],
  );
  const selectedTier = tiers.find((t) => t.labels.some((l) => l.id === selectedId))?.tier ?? null;

  return (
    <section className="card glove-view" data-testid="glove-view" aria-labelledby="glove-heading">
      <h2 id="glove-heading">Glove</h2>
      <ErrorMessage error={error} context="Loading the glove data" />
      {data === undefined ? <p className="muted">Loading the glove data…</p> : null}
      {data === null && !error ? <p className="muted" data-testid="glove-none">This demonstration has no glove pose stream.</p> : null}
      {data ? (
        <>
          <div className="glove-controls">
            <button type="button" data-testid="glove-play" aria-pressed={playing} onClick={togglePlay}>
              {playing ? 'Pause' : 'Play'}
            </button>
            <span className="glove-time" data-testid="glove-time" aria-live="off">
              {seconds(currentMs)} / {seconds(endMs)} s
            </span>
            <span className="muted">
              {data.t_ms.length} frames{spaceKey ? ' · Space plays or pauses' : ''} · click the heat maps to seek
            </span>
          </div>
          <div className="glove-layout">
            <div className="glove-axis">
              <div className="glove-row glove-ruler">
                <div className="glove-row-name muted">s</div>
                <div className="glove-row-body" ref={ruler}>
                  <Ruler axis={axis} currentMs={currentMs} />
                </div>
                <div className="glove-row-side" />
              </div>
              <HeatMap
                testId="glove-pose-heatmap"
                kind="pose"
                title="Pose"
                channels={data.pose}
                tMs={data.t_ms}
                axis={axis}
                currentMs={currentMs}
                onSeek={seek}
              />
              <HeatMap
                testId="glove-force-heatmap"
                kind="force"
                title="Force"
                channels={data.force}
                tMs={data.t_ms}
                axis={axis}
                currentMs={currentMs}
                onSeek={seek}
              />
              {tiers.map(({ tier, labels: mine }) => (
                <LabelTier
                  key={tier}
                  demonstrationId={demonstrationId}
                  tier={tier}
                  labels={mine}
                  others={others}
                  axis={axis}
                  currentMs={currentMs}
                  selectedId={selectedTier === tier ? selectedId : null}
                  onSelect={setSelectedId}
                  onSeek={seek}
                  onChanged={() => {
                    reloadLabels();
                    onLabelsChanged?.();
                  }}
                  onStatus={setStatus}
                />
              ))}
              {tiers.length === 0 ? (
                <p className="muted glove-no-tiers">No events yet: run the unsupervised segmentation to get the events tiers.</p>
              ) : null}
            </div>
            <HandScene hand={data.hand} force={data.force} tMs={data.t_ms} currentMs={currentMs} />
          </div>
          <p className="glove-status" role="status" data-testid="glove-status">
            {status}
          </p>
          <ErrorMessage error={labelsError} context="Loading the labels" />
        </>
      ) : null}
    </section>
  );
}
