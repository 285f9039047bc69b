// The progress of a followed job: a box carrying its status (data-status), a
// bar (data-testid="job-progress") and what the job is doing or how it ended.
import type { ReactNode } from 'react';
import type { Job } from '../api/client';

interface Props {
  job: Job;
  /** The box's test id: "job-status", or another where several jobs share a page. */
  testId?: string;
  /** The bar's accessible name. */
  label: string;
  messageTestId?: string;
  /** The message; by default the job's error when it failed, else its message (or status). */
  children?: ReactNode;
}

export function JobProgress({ job, testId = 'job-status', label, messageTestId, children }: Props) {
  return (
    <div className="job" data-testid={testId} data-status={job.status}>
      <progress data-testid="job-progress" max={1} value={job.progress} aria-label={label} />
      <span data-testid={messageTestId}>
        {children ?? (job.status === 'failed' ? (job.error ?? 'failed') : job.message || job.status)}
      </span>
    </div>
  );
}
