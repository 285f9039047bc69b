// One row of the glove view: channels × time as a canvas heat map (a row of
// cells per channel, the channel groups named beside it), a cursor at the
// current time, and click or drag to seek. Pose is coloured as a per-channel
// z-score (blue below the channel's mean, red above), force from white (0) to
// dark red (1).
import { useEffect, useMemo, useRef, useState, type MouseEvent as ReactMouseEvent } from 'react';
import { cellColours, groupRuns, msOf, nearestFrame, seconds, xOf, Z_RANGE, type Axis } from './glove';
import { type GloveChannels } from './api';

interface Props {
  testId: string;
  kind: 'pose' | 'force';
  /** The row's name, e.g. "Pose". */
  title: string;
  channels: GloveChannels;
  tMs: number[];
  axis: Axis;
  currentMs: number;
  onSeek: (ms: number) => void;
}

/** Browsers refuse (or blank) very wide canvases: past this, the heat map is stretched. */
const MAX_CANVAS_PX = 8192;

function rowPx(kind: 'pose' | 'force'): number {
  return kind === 'pose' ? 4 : 5;
}

export function HeatMap({ testId, kind, title, channels, tMs, axis, currentMs, onSeek }: Props) {
  const canvas = useRef<HTMLCanvasElement>(null);
  const body = useRef<HTMLDivElement>(null);
  const [hover, setHover] = useState<string | null>(null);
  const row = rowPx(kind);
  const rows = Math.max(1, channels.names.length);
  const heightPx = rows * row;
  const dpr = typeof window === 'undefined' ? 1 : window.devicePixelRatio || 1;
  const cssWidth = Math.max(1, axis.widthPx);
  const pixelWidth = Math.max(1, Math.min(Math.round(cssWidth * dpr), MAX_CANVAS_PX));
  const pixelHeight = Math.round(heightPx * dpr);
  const colours = useMemo(() => cellColours(kind, channels), [kind, channels]);
  const runs = useMemo(() => groupRuns(channels.names), [channels.names]);
  const step = tMs.length > 1 ? (tMs.at(-1) ?? 0) - (tMs.at(-2) ?? 0) : axis.endMs;

  useEffect(() => {
    const ctx = canvas.current?.getContext('2d');
    if (!ctx) return; // jsdom, or no 2d canvas: nothing to draw
    ctx.setTransform(pixelWidth / cssWidth, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, cssWidth, heightPx);
    colours.forEach((cells, c) => {
      cells.forEach((colour, t) => {
        const x = xOf(axis, tMs[t] ?? 0);
        const next = t + 1 < tMs.length ? xOf(axis, tMs[t + 1] ?? 0) : xOf(axis, (tMs[t] ?? 0) + step);
        ctx.fillStyle = colour;
        // A hair wider than the cell, so no seams show between neighbours.
        ctx.fillRect(x, c * row, Math.max(0.5, next - x) + 0.5, row);
      });
    });
  }, [colours, tMs, axis, step, cssWidth, pixelWidth, dpr, heightPx, row]);

  const xIn = (clientX: number) => clientX - (body.current?.getBoundingClientRect().left ?? 0);

  const onMouseDown = (e: ReactMouseEvent) => {
    if (e.button !== 0) return;
    e.preventDefault();
    onSeek(msOf(axis, xIn(e.clientX)));
    const move = (m: MouseEvent) => {
      onSeek(msOf(axis, xIn(m.clientX)));
    };
    const up = () => {
      window.removeEventListener('mousemove', move);
      window.removeEventListener('mouseup', up);
    };
    window.addEventListener('mousemove', move);
    window.addEventListener('mouseup', up);
  };

  const onMouseMove = (e: ReactMouseEvent) => {
    const y = e.clientY - (body.current?.getBoundingClientRect().top ?? 0);
    const c = Math.floor(y / row);
    const name = channels.names[c];
    if (name === undefined) {
      setHover(null);
      return;
    }
    const ms = msOf(axis, xIn(e.clientX));
    const t = nearestFrame(tMs, ms);
    const v = channels.values[c]?.[t];
    const unit = kind === 'pose' ? ' rad' : '';
    setHover(`${name}: ${v === undefined ? '—' : v.toFixed(kind === 'pose' ? 2 : 3)}${unit} at ${seconds(ms)} s`);
  };

  const scale = kind === 'pose' ? `per-channel z-score, ±${String(Z_RANGE)} σ` : 'normalised, 0 (white) to 1 (dark red)';
  return (
    <div className="glove-row glove-heatmap" data-testid={testId} data-kind={kind}>
      <div className="glove-row-name" style={{ height: `${String(heightPx)}px` }}>
        <strong>{title}</strong>
        {runs.map((r) => (
          <span
            key={`${r.group}-${String(r.start)}`}
            className="glove-group"
            style={{ top: `${String(r.start * row)}px`, height: `${String(r.count * row)}px` }}
            title={channels.names.slice(r.start, r.start + r.count).join(', ')}
          >
            {r.count * row >= 9 ? r.group : null}
          </span>
        ))}
      </div>
      <div
        ref={body}
        className="glove-row-body"
        style={{ height: `${String(heightPx)}px` }}
        title={hover ?? `${title}: ${String(channels.names.length)} channels (${scale}); click or drag to seek`}
        onMouseDown={onMouseDown}
        onMouseMove={onMouseMove}
        onMouseLeave={() => {
          setHover(null);
        }}
      >
        <canvas
          ref={canvas}
          width={pixelWidth}
          height={pixelHeight}
          style={{ width: `${String(cssWidth)}px`, height: `${String(heightPx)}px` }}
          role="img"
          aria-label={`${title} over ${String(tMs.length)} frames: ${channels.names.length} channels`}
        />
        <div className="glove-cursor" data-testid="glove-cursor" style={{ left: `${String(xOf(axis, currentMs))}px` }} aria-hidden="true" />
      </div>
      <div className="glove-row-side muted" data-testid={`${testId}-readout`}>
        {hover ?? scale}
      </div>
    </div>
  );
}
