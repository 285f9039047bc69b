// The timeline editor of a demonstration: the waveform and the tiers under
// the video, zoom and scroll, and every edit by mouse or keyboard. Each edit
// is saved at once with If-Match; one that lost a race with another tab or
// teacher reloads the item and says so, so nothing is silently overwritten.
import { useCallback, useEffect, useRef, useState, type ReactNode, type RefObject } from 'react';
import { ApiError, api, etagOf, type Alignment, type Label, type Utterance } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import type { PlayerHandle } from '../demonstration/VideoPlayer';
import { isTypingTarget } from '../../shared/keyboard';
import { HelpOverlay } from './HelpOverlay';
import { editorAction } from './shortcuts';
import { clampZoom, compensate, frameAt, msToX, seekMsOfFrame, statesCovering, timeAndFrame } from './time';
import { GUTTER_PX, Tracks } from './Tracks';
import { Waveform } from './Waveform';
import type { TimelineAxis } from './axis';
import './timeline.css';

interface Props {
  demonstrationId: string;
  player: RefObject<PlayerHandle | null>;
  media: HTMLVideoElement | null;
  durationMs: number;
  fps: number | null;
  currentMs: number;
  utterances: Utterance[];
  stateTimes: number[];
  alignments: Alignment[];
  labels: Label[];
  peaks: number[];
  /** Re-reads utterances and alignments after an edit (or a conflict). */
  reload: () => Promise<void>;
  /** Undo or redo the teacher's last edit on the server; resolves to what it did. */
  undo: (direction: 'undo' | 'redo') => Promise<string>;
  /** A span to show selected (a deep link, a parse node, the dialogue's question): zoomed and scrolled into view, and marked. */
  span?: [number, number] | null;
  /** More tiers (the methods'), drawn under the labels on the same axis. */
  tiers?: (axis: TimelineAxis) => ReactNode;
}

const DEFAULT_LAG_MS = 250;

export function TimelineEditor(p: Props) {
  const scroller = useRef<HTMLDivElement>(null);
  const section = useRef<HTMLElement>(null);
  const [pxPerSec, setPxPerSec] = useState<number | null>(null);
  const [selectedId, setSelectedId] = useState<string | null>(null);
  const [segmentStart, setSegmentStart] = useState<number | null>(null);
  const [lagMs, setLagMs] = useState(DEFAULT_LAG_MS);
  const [help, setHelp] = useState(false);
  const [notice, setNotice] = useState<string | null>(null);
  const [error, setError] = useState<unknown>(null);
  // The scrolled view, in px: [left, width]; updated once per animation frame.
  const [view, setView] = useState<[number, number]>([0, 1400]);
  const scale = { pxPerSec: pxPerSec ?? 100 };
  const measure = useCallback(() => {
    const el = scroller.current;
    if (el) setView([el.scrollLeft, el.clientWidth - GUTTER_PX]);
  }, []);
  useEffect(() => {
    measure();
    window.addEventListener('resize', measure);
    return () => {
      window.removeEventListener('resize', measure);
    };
  }, [measure, pxPerSec]);

  // Fit the whole demonstration into the view at first.
  useEffect(() => {
    if (pxPerSec !== null || p.durationMs <= 0) return;
    const width = scroller.current?.clientWidth ?? 800;
    setPxPerSec(clampZoom((width - GUTTER_PX - 20) / (p.durationMs / 1000)));
  }, [p.durationMs, pxPerSec]);

  // Keep the playhead in view while playing.
  useEffect(() => {
    const el = scroller.current;
    if (!el) return;
    // In px along the tiers, right of the names' gutter.
    const x = msToX(p.currentMs, scale);
    const lane = el.clientWidth - GUTTER_PX;
    if (x < el.scrollLeft || x > el.scrollLeft + lane - 20) el.scrollLeft = Math.max(0, x - lane * 0.2);
  });

  // A new span: zoom so that it fills about 60% of the view when it is far too wide or narrow, then scroll to it.
  const shownSpan = useRef<string | null>(null);
  const pendingScroll = useRef<{ ms: number; pxPerSec: number } | null>(null);
  useEffect(() => {
    const key = p.span ? `${String(p.span[0])}-${String(p.span[1])}` : null;
    if (!p.span || pxPerSec === null || shownSpan.current === key) return;
    shownSpan.current = key;
    const [a, b] = p.span;
    const width = (scroller.current?.clientWidth ?? 800) - GUTTER_PX;
    const spanPx = msToX(b - a, { pxPerSec });
    const zoom = b > a && (spanPx > width * 0.8 || spanPx < 40) ? clampZoom((width * 0.6) / ((b - a) / 1000)) : pxPerSec;
    pendingScroll.current = { ms: a, pxPerSec: zoom };
    if (zoom !== pxPerSec) setPxPerSec(zoom);
  }, [p.span, pxPerSec]);
  useEffect(() => {
    const el = scroller.current;
    const pending = pendingScroll.current;
    if (!el || pending?.pxPerSec !== scale.pxPerSec) return;
    pendingScroll.current = null;
    el.scrollLeft = Math.max(0, msToX(pending.ms, scale) - (el.clientWidth - GUTTER_PX) * 0.2);
  });

  const run = useCallback(
    async (what: string, edit: () => Promise<unknown>) => {
      setError(null);
      setNotice(null);
      try {
        await edit();
        await p.reload();
      } catch (e) {
        if (e instanceof ApiError && e.isConflict) {
          setNotice(`${what}: someone changed this elsewhere first; the editor now shows their version. Nothing of theirs was overwritten.`);
          await p.reload().catch(setError);
        } else {
          setError(e);
          await p.reload().catch(() => undefined);
        }
      }
    },
    [p],
  );

  const selected = p.utterances.find((u) => u.id === selectedId) ?? null;
  const sorted = [...p.utterances].sort((a, b) => a.start_ms - b.start_ms);

  const create = (startMs: number, endMs: number) =>
    run('Creating the utterance', async () => {
      const u = await api.createUtterance(p.demonstrationId, { start_ms: startMs, end_ms: endMs, text: '' });
      setSelectedId(u.id);
    });
  const retime = (u: Utterance, startMs: number, endMs: number) =>
    run('Moving the utterance', () => api.updateUtterance(u.id, etagOf(u), { start_ms: startMs, end_ms: endMs }));
  const align = (u: Utterance) =>
    run('Aligning the utterance', async () => {
      const span = statesCovering(p.stateTimes, u.start_ms, u.end_ms);
      if (!span) throw new Error('this demonstration has no key states to align to');
      const [start_index, end_index] = span;
      const existing = p.alignments.find((a) => a.utterance_id === u.id);
      if (existing) await api.updateAlignment(existing.id, etagOf(existing), { start_index, end_index });
      else await api.createAlignment(p.demonstrationId, { utterance_id: u.id, start_index, end_index });
    });

  const act = (action: NonNullable<ReturnType<typeof editorAction>>) => {
    const player = p.player.current;
    const now = player?.currentMs() ?? p.currentMs;
    switch (action) {
      case 'play':
        player?.togglePlay();
        return;
      case 'frame-back':
      case 'frame-forward': {
        if (!p.fps) {
          player?.step(action === 'frame-back' ? -40 : 40);
          return;
        }
        const f = frameAt(now, p.fps) + (action === 'frame-back' ? -1 : 1);
        player?.seekMs(seekMsOfFrame(f, p.fps));
        return;
      }
      case 'second-back':
        player?.step(-1000);
        return;
      case 'second-forward':
        player?.step(1000);
        return;
      case 'previous-segment':
      case 'next-segment': {
        const from = selected?.start_ms ?? now;
        const next =
          action === 'next-segment' ? sorted.find((u) => u.start_ms > from) : [...sorted].reverse().find((u) => u.start_ms < from);
        if (next) {
          setSelectedId(next.id);
          player?.seekMs(next.start_ms);
        }
        return;
      }
      case 'segment': {
        if (segmentStart === null) {
          if (player && !player.isPlaying()) player.togglePlay();
          setSegmentStart(compensate(now, lagMs));
        } else {
          const end = compensate(now, lagMs);
          const start = segmentStart;
          setSegmentStart(null);
          if (end - start >= 100) void create(start, end);
          else setNotice('That segment was shorter than 100 ms; nothing was created.');
        }
        return;
      }
      case 'delete':
        if (selected) void run('Deleting the utterance', () => api.deleteUtterance(selected.id, etagOf(selected)));
        return;
      case 'split':
        if (selected && now > selected.start_ms && now < selected.end_ms) {
          void run('Splitting the utterance', async () => {
            await api.updateUtterance(selected.id, etagOf(selected), { end_ms: Math.round(now) });
            await api.createUtterance(p.demonstrationId, { start_ms: Math.round(now), end_ms: selected.end_ms, text: '', speaker: selected.speaker });
          });
        } else setNotice('Put the playhead inside the selected utterance to split it.');
        return;
      case 'merge': {
        const next = selected ? sorted.find((u) => u.start_ms > selected.start_ms) : undefined;
        if (selected && next) {
          void run('Merging the utterances', async () => {
            await api.updateUtterance(selected.id, etagOf(selected), {
              end_ms: Math.max(selected.end_ms, next.end_ms),
              text: [selected.text, next.text].filter(Boolean).join(' '),
            });
            await api.deleteUtterance(next.id, etagOf(next));
          });
        }
        return;
      }
      case 'align':
        if (selected) void align(selected);
        return;
      case 'undo':
      case 'redo':
        setError(null);
        p.undo(action).then(
          (what) => {
            setNotice(what);
          },
          (e: unknown) => {
            setError(e);
          },
        );
        return;
      case 'zoom-in':
        setPxPerSec((z) => clampZoom((z ?? 100) * 1.5));
        return;
      case 'zoom-out':
        setPxPerSec((z) => clampZoom((z ?? 100) / 1.5));
        return;
      case 'help':
        setHelp((h) => !h);
        return;
    }
  };

  // One listener, re-bound each render so it sees the current state.
  useEffect(() => {
    const onKey = (e: KeyboardEvent) => {
      if (isTypingTarget(e.target)) return;
      // Tab steps through utterances only once one is selected and the
      // focus is nowhere else (the page, or the timeline); otherwise it
      // moves the keyboard focus, as everywhere.
      if (e.key === 'Tab' && (selectedId === null || !(e.target === document.body || section.current?.contains(e.target as Node)))) return;
      const action = editorAction(e);
      if (!action) return;
      e.preventDefault();
      act(action);
    };
    window.addEventListener('keydown', onKey);
    return () => {
      window.removeEventListener('keydown', onKey);
    };
  });

  return (
    <section ref={section} className="card timeline" aria-label="Timeline" data-testid="timeline">
      <div className="timeline-bar">
        <span data-testid="timeline-time">{timeAndFrame(p.currentMs, p.fps)}</span>
        <span className="muted">{p.fps ? `${p.fps.toFixed(2)} fps` : 'frame rate unknown'}</span>
        <button type="button" aria-label="Zoom out" onClick={() => { act('zoom-out'); }}>−</button>
        <button type="button" aria-label="Zoom in" onClick={() => { act('zoom-in'); }}>+</button>
        <label>
          Reaction lag{' '}
          <input
            type="number"
            min={0}
            max={2000}
            step={50}
            value={lagMs}
            aria-label="Reaction lag in ms"
            onChange={(e) => {
              setLagMs(Math.max(0, Number(e.target.value) || 0));
            }}
          />{' '}
          ms
        </label>
        <button type="button" disabled={!selected} data-testid="align-selected" onClick={() => { if (selected) void align(selected); }}>
          Align to the states it covers
        </button>
        <button type="button" data-testid="undo" onClick={() => { act('undo'); }}>Undo</button>
        <button type="button" data-testid="redo" onClick={() => { act('redo'); }}>Redo</button>
        <button type="button" aria-label="Keyboard shortcuts" onClick={() => { setHelp(true); }}>?</button>
      </div>
      {/* Time 0 under the tiers' time 0, right of their names. */}
      <div style={{ marginLeft: GUTTER_PX }}>
        <Waveform
          media={p.media}
          peaks={p.peaks}
          durationMs={p.durationMs}
          pxPerSec={scale.pxPerSec}
          scrollLeft={view[0]}
          onScroll={(left) => {
            const el = scroller.current;
            if (el && Math.abs(el.scrollLeft - left) > 1) el.scrollLeft = left;
          }}
        />
      </div>
      <div
        className="timeline-scroll"
        ref={scroller}
        onScroll={() => {
          requestAnimationFrame(measure);
        }}
        onWheel={(e) => {
          if (!e.ctrlKey) return;
          e.preventDefault();
          setPxPerSec((z) => clampZoom((z ?? 100) * (e.deltaY < 0 ? 1.2 : 1 / 1.2)));
        }}
      >
        <Tracks
          durationMs={p.durationMs}
          fps={p.fps}
          scale={scale}
          currentMs={p.currentMs}
          utterances={p.utterances}
          stateTimes={p.stateTimes}
          alignments={p.alignments}
          labels={p.labels}
          selectedId={selectedId}
          visibleMs={[
            Math.max(0, ((view[0] - view[1] / 2) / scale.pxPerSec) * 1000),
            ((view[0] + 1.5 * view[1]) / scale.pxPerSec) * 1000,
          ]}
          viewWidthPx={view[1]}
          thumbnail={(ms) => api.thumbnailUrl(p.demonstrationId, ms, 128)}
          segmentStartMs={segmentStart}
          span={p.span ?? null}
          tiers={p.tiers}
          onSeek={(ms) => p.player.current?.seekMs(ms)}
          onSelect={setSelectedId}
          onCreate={(a, b) => void create(a, b)}
          onRetime={(u, a, b) => void retime(u, a, b)}
          onRealign={(al, start_index, end_index) =>
            void run('Changing the alignment', () => api.updateAlignment(al.id, etagOf(al), { start_index, end_index }))
          }
        />
      </div>
      {notice ? (
        <p className="notice" role="status" data-testid="timeline-notice">
          {notice}
        </p>
      ) : null}
      <ErrorMessage error={error} context="The edit" testId="timeline-error" />
      {help ? <HelpOverlay onClose={() => { setHelp(false); }} /> : null}
    </section>
  );
}
