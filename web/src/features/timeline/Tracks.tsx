// The tiers under one time axis: a ruler (time and frame), the key states,
// the utterances (drag on empty space to create one, drag an edge to resize,
// the body to move; edges snap to key states and to other boundaries unless
// Alt is held), the alignment brackets, and every label tier.
import { useRef, useState, type PointerEvent as ReactPointerEvent, type ReactNode } from 'react';
import type { Alignment, Label, Utterance } from '../../api/client';
import { msToX, snap, timeAndFrame, xToMs, type Scale } from './time';
import type { TimelineAxis } from './axis';

const SNAP_PX = 8;
/** The gutter at the tiers' left that holds their names; time 0 is at its right edge. */
export const GUTTER_PX = 88;
const MIN_LENGTH_MS = 100;

interface Drag {
  kind: 'create' | 'start' | 'end' | 'move';
  id: string | null;
  grabMs: number;
  startMs: number;
  endMs: number;
  moved: boolean;
}

interface Props {
  durationMs: number;
  fps: number | null;
  scale: Scale;
  currentMs: number;
  utterances: Utterance[];
  stateTimes: number[];
  alignments: Alignment[];
  labels: Label[];
  selectedId: string | null;
  /** The time range in view (with a margin): only what overlaps it is drawn. */
  visibleMs: [number, number];
  /** The view's width in px, to thin out key-state marks that would overlap. */
  viewWidthPx: number;
  /** The URL of a thumbnail of the video at a time (none: no thumbnail strip). */
  thumbnail?: (ms: number) => string;
  /** A segment being typed with the keyboard: where it started. */
  segmentStartMs: number | null;
  /** A span marked as selected (deep link, parse node, question). */
  span?: [number, number] | null;
  /** More tiers (a method's), drawn under the labels on the same axis. */
  tiers?: (axis: TimelineAxis) => ReactNode;
  onSeek: (ms: number) => void;
  onSelect: (id: string | null) => void;
  onCreate: (startMs: number, endMs: number) => void;
  onRetime: (u: Utterance, startMs: number, endMs: number) => void;
  /** A bracket end was dragged to another state. */
  onRealign: (a: Alignment, startIndex: number, endIndex: number) => void;
}

interface BracketDrag {
  id: string;
  end: 'start' | 'end';
  startIndex: number;
  endIndex: number;
}

const THUMB_PX = 64;

/** The smallest distance on screen between consecutive times. */
function minGapPx(times: number[], s: Scale): number {
  let gap = Infinity;
  for (let i = 1; i < times.length; i++) gap = Math.min(gap, msToX((times[i] ?? 0) - (times[i - 1] ?? 0), s));
  return gap;
}

function rulerStep(pxPerSec: number): number {
  const steps = [0.1, 0.2, 0.5, 1, 2, 5, 10, 15, 30, 60, 120, 300];
  return steps.find((s) => s * pxPerSec >= 90) ?? 600;
}

export function Tracks(p: Props) {
  const tier = useRef<HTMLDivElement>(null);
  const bracketTier = useRef<HTMLDivElement>(null);
  const [drag, setDrag] = useState<Drag | null>(null);
  const [bracketDrag, setBracketDrag] = useState<BracketDrag | null>(null);
  const width = Math.max(1, msToX(p.durationMs, p.scale));
  const x = (ms: number) => `${String(msToX(ms, p.scale))}px`;
  const w = (a: number, b: number) => `${String(Math.max(2, msToX(b, p.scale) - msToX(a, p.scale)))}px`;

  const msAt = (e: ReactPointerEvent) => {
    const rect = tier.current?.getBoundingClientRect();
    return Math.min(p.durationMs, Math.max(0, xToMs(e.clientX - (rect?.left ?? 0) - GUTTER_PX, p.scale)));
  };
  const targets = (except: string | null) => [
    ...p.stateTimes,
    ...p.utterances.filter((u) => u.id !== except).flatMap((u) => [u.start_ms, u.end_ms]),
  ];
  const snapped = (ms: number, e: ReactPointerEvent, except: string | null) =>
    e.altKey ? ms : snap(ms, targets(except), SNAP_PX, p.scale);

  const begin = (e: ReactPointerEvent, kind: Drag['kind'], u: Utterance | null) => {
    if (e.button !== 0) return;
    e.stopPropagation();
    e.preventDefault();
    tier.current?.setPointerCapture(e.pointerId);
    const at = msAt(e);
    const startMs = u?.start_ms ?? snapped(at, e, null);
    setDrag({ kind, id: u?.id ?? null, grabMs: at, startMs, endMs: u?.end_ms ?? startMs, moved: false });
    if (u) p.onSelect(u.id);
  };

  const move = (e: ReactPointerEvent) => {
    if (!drag) return;
    const at = msAt(e);
    const d = { ...drag, moved: drag.moved || Math.abs(at - drag.grabMs) > 0 };
    const original = p.utterances.find((u) => u.id === drag.id);
    if (drag.kind === 'create') d.endMs = snapped(at, e, null);
    else if (drag.kind === 'start' && original) d.startMs = Math.min(snapped(at, e, drag.id), original.end_ms - MIN_LENGTH_MS);
    else if (drag.kind === 'end' && original) d.endMs = Math.max(snapped(at, e, drag.id), original.start_ms + MIN_LENGTH_MS);
    else if (drag.kind === 'move' && original) {
      const length = original.end_ms - original.start_ms;
      const start = Math.max(0, original.start_ms + at - drag.grabMs);
      const snappedStart = snapped(start, e, drag.id);
      d.startMs = snappedStart;
      d.endMs = snappedStart + length;
    }
    setDrag(d);
  };

  const end = (e: ReactPointerEvent) => {
    if (!drag) return;
    tier.current?.releasePointerCapture(e.pointerId);
    setDrag(null);
    const [a, b] = drag.startMs <= drag.endMs ? [drag.startMs, drag.endMs] : [drag.endMs, drag.startMs];
    if (drag.kind === 'create') {
      if (b - a >= MIN_LENGTH_MS) p.onCreate(a, b);
      else {
        p.onSelect(null);
        p.onSeek(drag.grabMs);
      }
      return;
    }
    const u = p.utterances.find((x) => x.id === drag.id);
    if (!u) return;
    if (!drag.moved) p.onSeek(u.start_ms);
    else if (a !== u.start_ms || b !== u.end_ms) p.onRetime(u, a, b);
  };

  // Bracket ends move between states: the nearest state to the pointer.
  const nearestState = (e: ReactPointerEvent) => {
    const rect = bracketTier.current?.getBoundingClientRect();
    const ms = xToMs(e.clientX - (rect?.left ?? 0) - GUTTER_PX, p.scale);
    let best = 0;
    p.stateTimes.forEach((t, i) => {
      if (Math.abs(t - ms) < Math.abs((p.stateTimes[best] ?? 0) - ms)) best = i;
    });
    return best;
  };
  const beginBracket = (e: ReactPointerEvent, a: Alignment, end: BracketDrag['end']) => {
    if (e.button !== 0) return;
    e.stopPropagation();
    e.preventDefault();
    bracketTier.current?.setPointerCapture(e.pointerId);
    setBracketDrag({ id: a.id, end, startIndex: a.start_index, endIndex: a.end_index });
    p.onSelect(a.utterance_id);
  };
  const moveBracket = (e: ReactPointerEvent) => {
    if (!bracketDrag) return;
    const i = nearestState(e);
    setBracketDrag(
      bracketDrag.end === 'start'
        ? { ...bracketDrag, startIndex: Math.min(i, bracketDrag.endIndex) }
        : { ...bracketDrag, endIndex: Math.max(i, bracketDrag.startIndex) },
    );
  };
  const endBracket = (e: ReactPointerEvent) => {
    if (!bracketDrag) return;
    bracketTier.current?.releasePointerCapture(e.pointerId);
    setBracketDrag(null);
    const a = p.alignments.find((x) => x.id === bracketDrag.id);
    if (a && (a.start_index !== bracketDrag.startIndex || a.end_index !== bracketDrag.endIndex)) {
      p.onRealign(a, bracketDrag.startIndex, bracketDrag.endIndex);
    }
  };

  const shown = (u: Utterance): [number, number] =>
    drag?.id === u.id ? [Math.min(drag.startMs, drag.endMs), Math.max(drag.startMs, drag.endMs)] : [u.start_ms, u.end_ms];
  const stateMs = (i: number) => p.stateTimes[Math.min(Math.max(0, i), p.stateTimes.length - 1)] ?? 0;
  // Windowing: long demonstrations have thousands of items; draw the ones in view.
  const [from, to] = p.visibleMs;
  const inView = (a: number, b: number) => b >= from && a <= to;
  const step = rulerStep(p.scale.pxPerSec);
  const firstTick = Math.max(0, Math.floor(from / 1000 / step));
  const lastTick = Math.min(Math.floor(p.durationMs / 1000 / step), Math.ceil(to / 1000 / step));
  const ticks = Array.from({ length: Math.max(0, lastTick - firstTick + 1) }, (_, i) => (firstTick + i) * step * 1000);
  const labelTiers = [...new Set(p.labels.map((l) => l.tier))].sort();
  const byUtterance = new Map(p.utterances.map((u) => [u.id, u]));
  const visibleStates = p.stateTimes.flatMap((t, i) => (inView(t, t) ? [i] : []));
  // At most one key-state mark per 8 px of view: thin out the rest.
  const every = Math.max(1, Math.ceil(visibleStates.length / Math.max(1, p.viewWidthPx / 8)));
  const shownStates = visibleStates.filter((_, k) => k % every === 0);
  const shownUtterances = p.utterances.filter((u) => inView(u.start_ms, u.end_ms) || drag?.id === u.id || u.id === p.selectedId);
  // Proposals (from speech jobs) have their own tier, so they never cover
  // what the teacher said.
  const said = shownUtterances.filter((u) => !u.proposed);
  const proposed = shownUtterances.filter((u) => u.proposed);
  const hasProposals = p.utterances.some((u) => u.proposed);
  // Zoomed out over many utterances (more than one per 6 px), blocks would be
  // slivers: draw where speech is instead, as merged spans, until zoomed in.
  const overview = shownUtterances.length > p.viewWidthPx / 6;
  const coverageOf = (list: Utterance[]) => {
    const spans: [number, number][] = [];
    const gapMs = xToMs(3, p.scale);
    for (const u of [...list].sort((a, b) => a.start_ms - b.start_ms)) {
      const last = spans[spans.length - 1];
      if (last && u.start_ms - last[1] <= gapMs) last[1] = Math.max(last[1], u.end_ms);
      else spans.push([u.start_ms, u.end_ms]);
    }
    return spans;
  };
  const utteranceBlocks = (list: Utterance[]) =>
    overview
      ? coverageOf(list).map(([a, b]) => (
          <div key={a} className="coverage" data-testid="utterance-coverage" style={{ left: x(a), width: w(a, b) }} title="Zoom in to edit these utterances" />
        ))
      : list.map((u) => {
          const [a, b] = shown(u);
          const classes = ['block', u.id === p.selectedId ? 'selected' : '', u.proposed ? 'proposed' : ''].filter(Boolean).join(' ');
          return (
            <div
              key={u.id}
              className={classes}
              data-testid="utterance-block"
              data-utterance-id={u.id}
              data-start-ms={a}
              data-end-ms={b}
              style={{ left: x(a), width: w(a, b) }}
              title={`${u.proposed ? 'Proposed: ' : ''}${u.text || '(no text yet)'} — ${timeAndFrame(a, p.fps)} to ${timeAndFrame(b, p.fps)}`}
              onPointerDown={(e) => {
                begin(e, 'move', u);
              }}
            >
              <span className="edge start" data-testid="edge-start" onPointerDown={(e) => { begin(e, 'start', u); }} />
              {msToX(b - a, p.scale) >= 24 ? <span className="text">{u.text || '…'}</span> : null}
              <span className="edge end" data-testid="edge-end" onPointerDown={(e) => { begin(e, 'end', u); }} />
            </div>
          );
        });

  return (
    <div className="tracks" style={{ width: `${String(width + GUTTER_PX)}px`, ['--gutter' as string]: `${String(GUTTER_PX)}px` }} data-testid="tracks">
      <div className="tier ruler" aria-hidden="true">
        <span className="tier-name">time</span>
        {ticks.map((t) => (
          <span key={t} className="tick" style={{ left: x(t) }}>
            {timeAndFrame(t, p.fps)}
          </span>
        ))}
      </div>
      <div className="tier states" data-testid="tier-states" title="Key states">
        <span className="tier-name">states</span>
        {shownStates.map((i) => {
          const t = p.stateTimes[i] ?? 0;
          return (
            <span key={i} className="key-state" data-testid="key-state" data-ms={t} style={{ left: x(t) }} title={`state ${String(i)} at ${timeAndFrame(t, p.fps)}`}>
              {i}
            </span>
          );
        })}
      </div>
      {p.thumbnail && shownStates.length > 0 && minGapPx(shownStates.map((i) => p.stateTimes[i] ?? 0), p.scale) >= THUMB_PX + 4 ? (
        <div className="tier thumbnails" data-testid="tier-thumbnails" aria-hidden="true">
          <span className="tier-name">frames</span>
          {shownStates.map((i) => {
            const t = p.stateTimes[i] ?? 0;
            return (
              <img
                key={i}
                className="thumbnail"
                data-testid="key-state-thumbnail"
                loading="lazy"
                alt=""
                width={THUMB_PX}
                src={p.thumbnail?.(t)}
                style={{ left: `${String(msToX(t, p.scale) - THUMB_PX / 2)}px` }}
              />
            );
          })}
        </div>
      ) : null}
      <div
        ref={tier}
        className="tier utterances"
        data-testid="tier-utterances"
        title="Drag to create an utterance; drag edges to resize (Alt: no snapping)"
        onPointerDown={(e) => {
          begin(e, 'create', null);
        }}
        onPointerMove={move}
        onPointerUp={end}
      >
        <span className="tier-name" onPointerDown={(e) => { e.stopPropagation(); }}>
          speech
        </span>
        {utteranceBlocks(said)}
        {drag?.kind === 'create' ? (
          <div className="block preview" style={{ left: x(Math.min(drag.startMs, drag.endMs)), width: w(Math.min(drag.startMs, drag.endMs), Math.max(drag.startMs, drag.endMs)) }} />
        ) : null}
        {p.segmentStartMs !== null ? (
          <div className="block preview recording" data-testid="segment-recording" style={{ left: x(p.segmentStartMs), width: w(p.segmentStartMs, Math.max(p.segmentStartMs, p.currentMs)) }} />
        ) : null}
      </div>
      {hasProposals ? (
        // Drags here capture the pointer on the speech tier (`begin`), which
        // has the same left edge, so its move and up handlers serve both.
        <div className="tier utterances proposals" data-testid="tier-proposals" title="Proposals from speech jobs: accept or reject them in the list below">
          <span className="tier-name">proposed</span>
          {utteranceBlocks(proposed)}
        </div>
      ) : null}
      <div
        ref={bracketTier}
        className="tier alignments"
        data-testid="tier-alignments"
        title="Which states each utterance describes (drag a bracket's ends)"
        onPointerMove={moveBracket}
        onPointerUp={endBracket}
      >
        <span className="tier-name">alignment</span>
        {p.alignments.map((al) => {
          const dragged = bracketDrag?.id === al.id ? bracketDrag : null;
          const [si, ei] = dragged ? [dragged.startIndex, dragged.endIndex] : [al.start_index, al.end_index];
          const a = stateMs(si);
          const b = stateMs(ei);
          if (!inView(a, b) && !dragged) return null;
          const u = byUtterance.get(al.utterance_id);
          return (
            <span
              key={al.id}
              className={`bracket${al.utterance_id === p.selectedId ? ' selected' : ''}`}
              data-testid="alignment-bracket"
              data-utterance-id={al.utterance_id}
              data-start-index={si}
              data-end-index={ei}
              style={{ left: x(a), width: w(a, b) }}
              title={`${u?.text ?? ''}: states ${String(si)}–${String(ei)}`}
            >
              <span className="bracket-end start" data-testid="bracket-start" onPointerDown={(e) => { beginBracket(e, al, 'start'); }} />
              <span className="bracket-end end" data-testid="bracket-end" onPointerDown={(e) => { beginBracket(e, al, 'end'); }} />
            </span>
          );
        })}
      </div>
      {labelTiers.map((name) => (
        <div key={name} className="tier labels" data-testid="tier-labels" data-tier={name} title={`Labels: ${name}`}>
          <span className="tier-name">{name}</span>
          {p.labels
            .filter((l) => l.tier === name)
            .map((l) => {
              const [a, b] = l.unit === 'state' ? [stateMs(l.start), stateMs(l.end)] : [l.start, l.end];
              if (!inView(a, b)) return null;
              return (
                <span key={l.id} className="label" style={{ left: x(a), width: w(a, b) }} title={`${l.value} (${l.source})`}>
                  {l.value}
                </span>
              );
            })}
        </div>
      ))}
      {p.tiers?.({ xOf: (ms) => msToX(ms, p.scale), widthPx: width })}
      {p.span ? (
        <div
          className="span-highlight"
          data-testid="timeline-span"
          data-start-ms={p.span[0]}
          data-end-ms={p.span[1]}
          style={{ left: x(p.span[0]), width: w(p.span[0], p.span[1]) }}
          aria-hidden="true"
        />
      ) : null}
      <div className="playhead" style={{ left: x(p.currentMs) }} data-testid="playhead" />
    </div>
  );
}
