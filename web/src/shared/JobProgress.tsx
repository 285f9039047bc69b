// The progress of a followed job: a box carrying its status (data-status), a
// bar (data-testid="job-progress") and what the job is doing or how it ended
// (`jobText`: a queued job says how many run before it).
import type { ReactNode } from 'react';
import type { Job } from '../api/client';
import { jobText } from './jobText';

interface Props {
  job: Job;
  /** The box's test id: "job-status", or another where several jobs share a page. */
  testId?: string;
  /** The bar's accessible name. */
  label: string;
  messageTestId?: string;
  /** The message; by default `jobText`. */
  children?: ReactNode;
}

export function JobProgress({ job, testId = 'job-status', label, messageTestId, children }: Props) {
  return (
    <div className="job" data-testid={testId} data-status={job.status}>
      <progress data-testid="job-progress" max={1} value={job.progress} aria-label={label} />
      <span data-testid={messageTestId}>{children ?? jobText(job)}</span>
    </div>
  );
}
