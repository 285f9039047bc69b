// Time on the timeline: milliseconds are what is stored; frames are shown
// beside them, computed from the media's frame rate, so the two never drift.
// Also the mapping between time and pixels, and snapping.
import { formatClock } from '../../shared/format';

/** The frame that is on screen at `ms` (frame 0 starts at 0 ms). */
export function frameAt(ms: number, fps: number): number {
  // The epsilon keeps exact frame starts (e.g. 40 ms at 25 fps) in their own frame.
  return Math.max(0, Math.floor((ms * fps) / 1000 + 1e-6));
}

/** Where to seek to show frame `frame`: its middle, so rounding in the player cannot land on a neighbour. */
export function seekMsOfFrame(frame: number, fps: number): number {
  return ((Math.max(0, frame) + 0.5) * 1000) / fps;
}

/** The first whole millisecond that shows frame `frame`. */
export function frameStartMs(frame: number, fps: number): number {
  return Math.ceil((Math.max(0, frame) * 1000) / fps - 1e-6);
}

/** "1:23.456 · f 2086" */
export function timeAndFrame(ms: number, fps: number | null): string {
  const abs = Math.max(0, Math.round(ms));
  const clock = formatClock(abs);
  return fps ? `${clock} · f ${String(frameAt(abs, fps))}` : clock;
}

export interface Scale {
  /** Pixels per second. */
  pxPerSec: number;
}

export function msToX(ms: number, s: Scale): number {
  return (ms / 1000) * s.pxPerSec;
}

export function xToMs(x: number, s: Scale): number {
  return Math.max(0, Math.round((x / s.pxPerSec) * 1000));
}

/** The target nearest to `ms` within `tolerancePx` on screen, else `ms` itself. */
export function snap(ms: number, targets: readonly number[], tolerancePx: number, s: Scale): number {
  let best = ms;
  let bestPx = tolerancePx;
  for (const t of targets) {
    const d = Math.abs(msToX(t, s) - msToX(ms, s));
    if (d <= bestPx) {
      best = t;
      bestPx = d;
    }
  }
  return best;
}

/** Zoom levels of the toolbar, in px per second. */
export const ZOOM_MIN = 5;
export const ZOOM_MAX = 2000;

export function clampZoom(pxPerSec: number): number {
  return Math.min(ZOOM_MAX, Math.max(ZOOM_MIN, pxPerSec));
}

/** A segment typed by key presses while playing: both ends moved back by the teacher's reaction lag. */
export function compensate(ms: number, lagMs: number): number {
  return Math.max(0, Math.round(ms - lagMs));
}

/** The first and last index of `times` inside [startMs, endMs]; the nearest state when none is inside. */
export function statesCovering(times: readonly number[], startMs: number, endMs: number): [number, number] | null {
  if (times.length === 0) return null;
  const inside = times.flatMap((t, i) => (t >= startMs && t <= endMs ? [i] : []));
  const first = inside[0];
  const last = inside[inside.length - 1];
  if (first !== undefined && last !== undefined) return first === last ? [Math.max(0, first - 1), first] : [first, last];
  const mid = (startMs + endMs) / 2;
  let nearest = 0;
  times.forEach((t, i) => {
    if (Math.abs(t - mid) < Math.abs((times[nearest] ?? 0) - mid)) nearest = i;
  });
  // The change that ends at the nearest state (or starts at the first one).
  return nearest === 0 ? [0, Math.min(1, times.length - 1)] : [nearest - 1, nearest];
}
