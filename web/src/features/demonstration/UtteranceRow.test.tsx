// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen, waitFor } from '@testing-library/react';
import { afterEach, describe, expect, it, vi } from 'vitest';
import type { Utterance } from '../../api/client';
import { UtteranceRow } from './UtteranceRow';

const base: Utterance = {
  id: 'u1',
  demonstration_id: 'd1',
  start_ms: 1000,
  end_ms: 2000,
  text: 'fold the left sleeve',
  speaker: 'teacher',
  source: 'imported',
  verb_frame: null,
  proposed: false,
  revision: 1,
  created_at: '2026-01-01T00:00:00Z',
  updated_at: '2026-01-01T00:00:00Z',
};

function json(status: number, body: unknown, type = 'application/json') {
  return new Response(JSON.stringify(body), { status, headers: { 'Content-Type': type } });
}

afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

describe('UtteranceRow', () => {
  it('seeks on click and saves an edit with If-Match', async () => {
    const fetchMock = vi.fn<typeof fetch>(() => Promise.resolve(json(200, { ...base, text: 'fold it', revision: 2 })));
    vi.stubGlobal('fetch', fetchMock);
    const onSeek = vi.fn();
    const onSaved = vi.fn();
    render(<UtteranceRow utterance={base} onSeek={onSeek} onSaved={onSaved} onDeleted={vi.fn()} onReload={vi.fn()} />);
    fireEvent.click(screen.getByTestId('utterance-text'));
    expect(onSeek).toHaveBeenCalledWith(1000);
    fireEvent.click(screen.getByTestId('edit-utterance'));
    fireEvent.change(screen.getByLabelText('Text'), { target: { value: 'fold it' } });
    fireEvent.click(screen.getByTestId('save-utterance'));
    await waitFor(() => {
      expect(onSaved).toHaveBeenCalledWith(expect.objectContaining({ text: 'fold it', revision: 2 }));
    });
    const init = fetchMock.mock.calls[0]?.[1];
    expect(new Headers(init?.headers).get('If-Match')).toBe('"1"');
    expect(JSON.parse(init?.body as string)).toEqual({ start_ms: 1000, end_ms: 2000, text: 'fold it', speaker: 'teacher' });
  });

  it('on 412 keeps the draft, shows the server version and saves with the new revision next time', async () => {
    const server = { ...base, text: 'changed elsewhere', revision: 2 };
    const fetchMock = vi
      .fn<typeof fetch>()
      .mockResolvedValueOnce(
        json(412, { type: 'about:blank', title: 'Precondition Failed', status: 412, detail: 'stale', current_revision: 2 }, 'application/problem+json'),
      )
      .mockResolvedValueOnce(json(200, { ...server, text: 'mine', revision: 3 }));
    vi.stubGlobal('fetch', fetchMock);
    const onSaved = vi.fn();
    let current: Utterance = base;
    const props = { onSeek: vi.fn(), onSaved, onDeleted: vi.fn() };
    const view = render(<UtteranceRow utterance={current} {...props} onReload={() => Promise.resolve([current])} />);
    const onReload = () => {
      current = server;
      view.rerender(<UtteranceRow utterance={current} {...props} onReload={onReload} />);
      return Promise.resolve([current]);
    };
    view.rerender(<UtteranceRow utterance={current} {...props} onReload={onReload} />);

    fireEvent.click(screen.getByTestId('edit-utterance'));
    fireEvent.change(screen.getByLabelText('Text'), { target: { value: 'mine' } });
    fireEvent.click(screen.getByTestId('save-utterance'));
    expect(await screen.findByTestId('conflict-message')).toHaveProperty('textContent', expect.stringMatching(/changed elsewhere.*revision 2/));
    expect(screen.getByTestId('server-version-text').textContent).toBe('changed elsewhere');
    expect(screen.getByLabelText<HTMLInputElement>('Text').value).toBe('mine');
    expect(onSaved).not.toHaveBeenCalled();

    fireEvent.click(screen.getByTestId('save-utterance'));
    await waitFor(() => {
      expect(onSaved).toHaveBeenCalledWith(expect.objectContaining({ text: 'mine', revision: 3 }));
    });
    expect(new Headers(fetchMock.mock.calls[1]?.[1]?.headers).get('If-Match')).toBe('"2"');
  });

  it('rejects an invalid draft without a request', () => {
    const fetchMock = vi.fn<typeof fetch>();
    vi.stubGlobal('fetch', fetchMock);
    render(<UtteranceRow utterance={base} onSeek={vi.fn()} onSaved={vi.fn()} onDeleted={vi.fn()} onReload={vi.fn()} />);
    fireEvent.click(screen.getByTestId('edit-utterance'));
    fireEvent.change(screen.getByLabelText('End (ms)'), { target: { value: '500' } });
    fireEvent.click(screen.getByTestId('save-utterance'));
    expect(screen.getByRole('alert').textContent).toMatch(/End must not be before start/);
    expect(fetchMock).not.toHaveBeenCalled();
  });
});
