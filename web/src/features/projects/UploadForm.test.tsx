// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen, waitFor } from '@testing-library/react';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { api, ApiError, type Demonstration } from '../../api/client';
import { UploadForm } from './UploadForm';

const demo: Demonstration = {
  id: 'd1',
  project_id: 'p1',
  name: 'fold 1',
  teacher: 'ann',
  notes: '',
  revision: 1,
  created_at: '2026-01-01T00:00:00Z',
  updated_at: '2026-01-01T00:00:00Z',
  video: null,
  audio: null,
  streams: [],
  utterance_count: 0,
};

function fill(transcript: string) {
  fireEvent.change(screen.getByLabelText('Name'), { target: { value: 'fold 1' } });
  fireEvent.change(screen.getByLabelText('Teacher'), { target: { value: 'ann' } });
  const video = new File(['webm'], 'clip.webm', { type: 'video/webm' });
  const states = new File(['t_ms,area\n0,1\n'], 'states.csv', { type: 'text/csv' });
  const words = new File([transcript], 'words.csv', { type: 'text/csv' });
  fireEvent.change(screen.getByLabelText(/^Video/), { target: { files: [video] } });
  fireEvent.change(screen.getByLabelText(/^State stream/), { target: { files: [states] } });
  fireEvent.change(screen.getByLabelText(/^Transcript/), { target: { files: [words] } });
  fireEvent.click(screen.getByTestId('upload-submit'));
}

afterEach(() => {
  cleanup();
  vi.restoreAllMocks();
});

describe('UploadForm', () => {
  it('creates, uploads the video, the states and one utterance per line, in order', async () => {
    const calls: string[] = [];
    vi.spyOn(api, 'createDemonstration').mockImplementation((pid, body) => {
      calls.push(`create ${pid} ${body.name} ${body.teacher ?? ''}`);
      return Promise.resolve(demo);
    });
    vi.spyOn(api, 'uploadMedia').mockImplementation((id, kind, file) => {
      calls.push(`media ${id} ${kind} ${file.type}`);
      return Promise.resolve(demo);
    });
    vi.spyOn(api, 'putStreamCsv').mockImplementation((id, name, kind) => {
      calls.push(`stream ${id} ${name} ${kind}`);
      return Promise.resolve({ name, kind, dim: 1, n_samples: 1, schema: ['area'], start_ms: 0, end_ms: 0 });
    });
    vi.spyOn(api, 'createUtterance').mockImplementation((id, body) => {
      calls.push(`utterance ${id} ${body.start_ms} ${body.text} ${body.source ?? ''}`);
      return Promise.resolve({
        ...body,
        proposed: false,
        id: 'u',
        demonstration_id: id,
        speaker: '',
        source: 'imported',
        verb_frame: null,
        revision: 1,
        created_at: '',
        updated_at: '',
      });
    });
    vi.spyOn(api, 'getDemonstration').mockResolvedValue({ ...demo, utterance_count: 2 });
    const onUploaded = vi.fn();
    render(<UploadForm projectId="p1" onUploaded={onUploaded} />);
    fill('start_ms,end_ms,text\n0,1000,grab it\n1000,2000,fold it\n');
    await waitFor(() => {
      expect(onUploaded).toHaveBeenCalledWith(expect.objectContaining({ utterance_count: 2 }));
    });
    expect(calls).toEqual([
      'create p1 fold 1 ann',
      'media d1 video video/webm',
      'stream d1 states states',
      'utterance d1 0 grab it imported',
      'utterance d1 1000 fold it imported',
    ]);
    expect(screen.getByTestId('upload-done').textContent).toMatch(/fold 1/);
  });

  it('stops at a bad transcript line before touching the server', async () => {
    const create = vi.spyOn(api, 'createDemonstration');
    render(<UploadForm projectId="p1" onUploaded={vi.fn()} />);
    fill('0,1000,ok\n2000,1000,backwards\n');
    expect((await screen.findByTestId('upload-error')).textContent).toMatch(/words\.csv.*line 2: end_ms \(1000\) is before/);
    expect(create).not.toHaveBeenCalled();
  });

  it('shows the server problem with its line', async () => {
    vi.spyOn(api, 'createDemonstration').mockResolvedValue(demo);
    vi.spyOn(api, 'uploadMedia').mockResolvedValue(demo);
    vi.spyOn(api, 'putStreamCsv').mockRejectedValue(
      new ApiError(400, {
          type: 'about:blank',
          title: 'Bad Request',
          status: 400,
          detail: 'area is not a number',
          field: null,
          line: 3,
          column: null,
          current_revision: null,
        }, '400'),
    );
    vi.spyOn(api, 'getDemonstration').mockResolvedValue(demo);
    const onUploaded = vi.fn();
    render(<UploadForm projectId="p1" onUploaded={onUploaded} />);
    fill('0,1000,ok\n');
    const error = await screen.findByTestId('upload-error');
    expect(error.textContent).toMatch(/Uploading the state stream.*failed: area is not a number \(line 3\)/);
    await waitFor(() => {
      expect(onUploaded).toHaveBeenCalled();
    });
  });
});
