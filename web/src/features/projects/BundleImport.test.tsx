// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen, waitFor } from '@testing-library/react';
import { MemoryRouter, Route, Routes, useParams } from 'react-router-dom';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { BundleImport } from './BundleImport';

const project = {
  id: 'p 9',
  name: 'Imported',
  description: '',
  revision: 1,
  created_at: '2026-01-01T00:00:00Z',
  updated_at: '2026-01-01T00:00:00Z',
  demonstration_count: 2,
};

function Opened() {
  const { id } = useParams();
  return <p data-testid="opened">{id}</p>;
}

function renderAtRoot() {
  render(
    <MemoryRouter initialEntries={['/']}>
      <Routes>
        <Route path="/" element={<BundleImport />} />
        <Route path="/projects/:id" element={<Opened />} />
      </Routes>
    </MemoryRouter>,
  );
}

function choose(name = 'fold.tar') {
  const file = new File(['tar bytes'], name, { type: 'application/x-tar' });
  fireEvent.change(screen.getByLabelText('File'), { target: { files: [file] } });
  // (A click would stop at jsdom's check of the required input, which sees no real file.)
  fireEvent.submit(screen.getByRole('form', { name: 'Import a project' }));
  return file;
}

afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

describe('BundleImport', () => {
  it('posts the .tar as application/x-tar and opens the new project', async () => {
    const fetchMock = vi.fn<typeof fetch>(() =>
      Promise.resolve(
        new Response(JSON.stringify({ project, demonstrations: 2, utterances: 5, media_files: 1 }), {
          status: 201,
          headers: { 'Content-Type': 'application/json' },
        }),
      ),
    );
    vi.stubGlobal('fetch', fetchMock);
    renderAtRoot();
    const file = choose();
    await waitFor(() => {
      expect(screen.getByTestId('opened').textContent).toBe('p 9');
    });
    const [url, init] = fetchMock.mock.calls[0] ?? [];
    expect(url).toBe('/api/v1/projects/import?format=bundle');
    expect(init?.method).toBe('POST');
    expect(new Headers(init?.headers).get('Content-Type')).toBe('application/x-tar');
    expect(init?.body).toBe(file);
  });

  it('sends a Label Studio export as JSON with its format and the chosen name', async () => {
    const fetchMock = vi.fn<typeof fetch>(() =>
      Promise.resolve(
        new Response(JSON.stringify({ project, demonstrations: 1, utterances: 1, media_files: 0, notes: [] }), {
          status: 201,
          headers: { 'Content-Type': 'application/json' },
        }),
      ),
    );
    vi.stubGlobal('fetch', fetchMock);
    renderAtRoot();
    fireEvent.change(screen.getByTestId('import-format'), { target: { value: 'labelstudio' } });
    expect(screen.getByLabelText<HTMLInputElement>('File').accept).toContain('.json');
    fireEvent.change(screen.getByLabelText('Name (optional)'), { target: { value: 'From LS' } });
    choose('export.json');
    await waitFor(() => {
      expect(screen.getByTestId('opened').textContent).toBe('p 9');
    });
    const [url, init] = fetchMock.mock.calls[0] ?? [];
    expect(url).toBe('/api/v1/projects/import?format=labelstudio&name=From+LS');
    expect(new Headers(init?.headers).get('Content-Type')).toBe('application/json');
  });

  it("shows the problem's detail when the bundle is bad, and stays", async () => {
    vi.stubGlobal(
      'fetch',
      vi.fn<typeof fetch>(() =>
        Promise.resolve(
          new Response(JSON.stringify({ type: 'about:blank', title: 'Bad Request', status: 400, detail: 'manifest.json is missing' }), {
            status: 400,
            headers: { 'Content-Type': 'application/problem+json' },
          }),
        ),
      ),
    );
    renderAtRoot();
    choose('broken.tar');
    const error = await screen.findByTestId('bundle-error');
    expect(error.textContent).toBe('Importing broken.tar failed: manifest.json is missing');
    expect(screen.queryByTestId('opened')).toBeNull();
    expect(screen.getByTestId<HTMLButtonElement>('bundle-import').disabled).toBe(false);
  });

  it('sends nothing without a file', () => {
    const fetchMock = vi.fn<typeof fetch>();
    vi.stubGlobal('fetch', fetchMock);
    renderAtRoot();
    fireEvent.submit(screen.getByRole('form', { name: 'Import a project' }));
    expect(fetchMock).not.toHaveBeenCalled();
  });
});
