// Which stream a demonstration's 3D replay animates, and finding a sample by time.
import type { Demonstration, StreamData } from '../../api/client';

/** The stream the replay animates: a recorded scene first, else the joints. */
export function replayStream(demo: Demonstration) {
  return demo.streams.find((s) => s.kind === 'meshcat_poses') ?? demo.streams.find((s) => s.name === 'joints') ?? null;
}

/** The sample at or before `ms` (the first before the stream starts). */
export function sampleAt(data: StreamData, ms: number): number {
  let lo = 0;
  let hi = data.t_ms.length - 1;
  while (lo < hi) {
    const mid = Math.ceil((lo + hi) / 2);
    if ((data.t_ms[mid] ?? 0) <= ms) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

/** The values at `ms`, interpolated between samples as the 3D view does (held before the first and after the last). */
export function valuesAt(data: StreamData, ms: number): number[] {
  const k = sampleAt(data, ms);
  const a = data.values[k] ?? [];
  const b = data.values[k + 1];
  const ta = data.t_ms[k] ?? 0;
  const tb = data.t_ms[k + 1];
  if (b === undefined || tb === undefined || ms <= ta) return a;
  const w = Math.min(1, (ms - ta) / (tb - ta));
  return a.map((v, i) => v + w * ((b[i] ?? v) - v));
}
