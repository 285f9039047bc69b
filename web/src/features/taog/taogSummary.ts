// What a finished glove job found, as the T-AOG page says it.
import type { Job } from '../../api/client';

export function percent(x: unknown): string {
  return typeof x === 'number' ? `${(100 * x).toFixed(1)} %` : '—';
}

/** What a finished job found, in a sentence (its message for other kinds). */
export function jobSummary(job: Job): string {
  if (job.status !== 'succeeded') return job.status === 'failed' ? (job.error ?? 'failed') : job.message || job.status;
  if (job.kind === 'segment-glove' && 'segments' in job.result) {
    const r = job.result;
    const accuracy = r.accuracy === null ? '' : `; ${percent(r.accuracy)} of frames match the primitive tier`;
    return `${String(r.segments)} segments in ${String(r.demonstrations)} demonstrations${accuracy}.`;
  }
  if (job.kind === 'learn-taog' && 'rules' in job.result) {
    const r = job.result;
    const before = r.accuracy_before;
    const after = r.accuracy_after;
    const accuracy = typeof before === 'number' && typeof after === 'number' ? `; frame accuracy ${percent(before)} → ${percent(after)}` : '';
    const relabelled = typeof r.relabelled === 'number' ? `; annealing relabelled ${String(r.relabelled)} of ${String(r.segments)} segments` : '';
    return `A T-AOG of ${String(r.rules)} rules from ${String(r.strings)} label strings${relabelled}${accuracy}.`;
  }
  return job.message;
}
