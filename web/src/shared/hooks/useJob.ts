// Follows one job through its server-sent events until it finishes, falling
// back to polling where EventSource is missing (tests) or the stream breaks.
import { useEffect, useState } from 'react';
import { api, type Job } from '../../api/client';

export function isFinished(job: Job | null): boolean {
  return job !== null && ['succeeded', 'failed', 'cancelled'].includes(job.status);
}

/** The latest state of job `id` (null until known); `onFinished` runs once at the end. */
export function useJob(id: string | null, onFinished?: (job: Job) => void): Job | null {
  const [job, setJob] = useState<Job | null>(null);
  useEffect(() => {
    if (!id) return;
    let done = false;
    let source: EventSource | null = null;
    let timer: ReturnType<typeof setTimeout> | null = null;
    const update = (j: Job) => {
      if (done) return;
      setJob(j);
      if (isFinished(j)) {
        done = true;
        source?.close();
        onFinished?.(j);
      }
    };
    const poll = () => {
      api.getJob(id).then(
        (j) => {
          update(j);
          if (!done) timer = setTimeout(poll, 500);
        },
        () => {
          if (!done) timer = setTimeout(poll, 2000);
        },
      );
    };
    if (typeof EventSource === 'undefined') {
      poll();
    } else {
      source = new EventSource(api.jobEventsUrl(id));
      source.addEventListener('job', (e) => {
        update(JSON.parse((e as MessageEvent<string>).data) as Job);
      });
      source.onerror = () => {
        source?.close();
        if (!done) poll();
      };
    }
    return () => {
      done = true;
      source?.close();
      if (timer) clearTimeout(timer);
    };
    // onFinished is read when the job ends; re-subscribing on its identity would restart the stream.
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [id]);
  return job;
}
