import { describe, expect, it } from 'vitest';
import { jobText } from './jobText';

const job = { status: 'queued' as const, message: '', error: null, queue_position: 0 };

describe('jobText', () => {
  it('says where a queued job stands', () => {
    expect(jobText(job)).toBe('queued: next to run');
    expect(jobText({ ...job, queue_position: 1 })).toBe('queued: 1 job ahead');
    expect(jobText({ ...job, queue_position: 3 })).toBe('queued: 3 jobs ahead');
    // An older server says nothing of the queue.
    expect(jobText({ ...job, queue_position: null })).toBe('queued');
  });

  it('says what a running job does, and why a failed one failed', () => {
    expect(jobText({ ...job, status: 'running', queue_position: null, message: 'recognised region 2 of 5' })).toBe('recognised region 2 of 5');
    expect(jobText({ ...job, status: 'failed', queue_position: null, error: 'no audio' })).toBe('no audio');
  });
});
