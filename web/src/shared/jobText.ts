// A job's state in words, as the progress boxes show it: a queued job says
// how many jobs run before it.
import type { Job } from '../api/client';
import { plural } from './format';

/** What a job is doing, in words: its place in the queue, its message, or why it failed. */
export function jobText(job: Pick<Job, 'status' | 'message' | 'error' | 'queue_position'>): string {
  if (job.status === 'queued' && job.queue_position !== null) {
    return job.queue_position === 0 ? 'queued: next to run' : `queued: ${plural(job.queue_position, 'job')} ahead`;
  }
  if (job.status === 'failed') return job.error ?? 'failed';
  return job.message || job.status;
}
