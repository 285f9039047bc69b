// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen } from '@testing-library/react';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { StreamImport, streamContentType, streamNameOf } from './StreamImport';

const summary = { name: 'joints', kind: 'joints', dim: 7, n_samples: 120, start_ms: 0, end_ms: 3966, schema: null };

function ok(body: unknown) {
  return vi.fn<typeof fetch>(() =>
    Promise.resolve(new Response(JSON.stringify(body), { status: 200, headers: { 'Content-Type': 'application/json' } })),
  );
}

function problem(status: number, body: Record<string, unknown>) {
  return vi.fn<typeof fetch>(() =>
    Promise.resolve(
      new Response(JSON.stringify({ type: 'about:blank', title: 'Error', status, ...body }), {
        status,
        headers: { 'Content-Type': 'application/problem+json' },
      }),
    ),
  );
}

function choose(name: string, type = '') {
  const file = new File(['t_ms,a\n0,1\n'], name, { type });
  fireEvent.change(screen.getByTestId('stream-file'), { target: { files: [file] } });
  return file;
}

function submit() {
  // (A click would stop at jsdom's check of the required input, which sees no real file.)
  fireEvent.submit(screen.getByRole('form', { name: 'Import a stream' }));
}

afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

describe('streamNameOf and streamContentType', () => {
  it('drops the extension and keeps at most 100 characters', () => {
    expect(streamNameOf('joints.csv')).toBe('joints');
    expect(streamNameOf('glove.force.json')).toBe('glove.force');
    expect(streamNameOf('.hidden')).toBe('.hidden');
    expect(streamNameOf(`${'x'.repeat(150)}.csv`)).toHaveLength(100);
  });

  it('picks the content type from the extension', () => {
    expect(streamContentType(new File([''], 'a.csv', { type: 'application/vnd.ms-excel' }))).toBe('text/csv');
    expect(streamContentType(new File([''], 'a.JSON'))).toBe('application/json');
    expect(streamContentType(new File([''], 'a', { type: 'application/json' }))).toBe('application/json');
    expect(streamContentType(new File([''], 'a.txt'))).toBe('text/csv');
  });
});

describe('StreamImport', () => {
  it('PUTs a CSV as text/csv under the file name, shows the summary and tells the page', async () => {
    const fetchMock = ok(summary);
    vi.stubGlobal('fetch', fetchMock);
    const onImported = vi.fn();
    render(<StreamImport demonstrationId="d 1" onImported={onImported} />);
    const file = choose('joints.csv', 'application/vnd.ms-excel');
    expect(screen.getByTestId<HTMLInputElement>('stream-name').value).toBe('joints');
    submit();
    const result = await screen.findByTestId('stream-result');
    expect(result.textContent).toBe('Imported joints: 120 samples × 7');
    expect(onImported).toHaveBeenCalledWith(summary);
    const [url, init] = fetchMock.mock.calls[0] ?? [];
    expect(url).toBe('/api/v1/demonstrations/d%201/streams/joints');
    expect(init?.method).toBe('PUT');
    expect(new Headers(init?.headers).get('Content-Type')).toBe('text/csv');
    expect(init?.body).toBe(file);
    expect(screen.queryByTestId('stream-error')).toBeNull();
  });

  it('sends a JSON file as application/json with an edited name and the kind', async () => {
    const fetchMock = ok({ ...summary, name: 'left glove', kind: 'glove_force', dim: 5, n_samples: 1 });
    vi.stubGlobal('fetch', fetchMock);
    render(<StreamImport demonstrationId="d1" onImported={vi.fn()} />);
    choose('glove.json');
    fireEvent.change(screen.getByTestId('stream-name'), { target: { value: ' left glove ' } });
    fireEvent.change(screen.getByLabelText('Kind (optional)'), { target: { value: 'glove_force' } });
    submit();
    const result = await screen.findByTestId('stream-result');
    expect(result.textContent).toBe('Imported left glove: 1 sample × 5');
    const [url, init] = fetchMock.mock.calls[0] ?? [];
    expect(url).toBe('/api/v1/demonstrations/d1/streams/left%20glove?kind=glove_force');
    expect(new Headers(init?.headers).get('Content-Type')).toBe('application/json');
  });

  it('keeps an edited name when another file is chosen, and follows the file otherwise', () => {
    vi.stubGlobal('fetch', vi.fn<typeof fetch>());
    render(<StreamImport demonstrationId="d1" onImported={vi.fn()} />);
    const name = screen.getByTestId<HTMLInputElement>('stream-name');
    expect(name.maxLength).toBe(100);
    expect(name.required).toBe(true);
    expect(screen.getByTestId<HTMLInputElement>('stream-file').accept).toBe('.csv,.json,text/csv,application/json');
    choose('a.csv');
    choose('b.csv');
    expect(name.value).toBe('b');
    fireEvent.change(name, { target: { value: 'mine' } });
    choose('c.json');
    expect(name.value).toBe('mine');
  });

  it('shows a CSV problem with its line, and does not tell the page', async () => {
    vi.stubGlobal('fetch', problem(400, { detail: 'expected 3 values, found 2', line: 4 }));
    const onImported = vi.fn();
    render(<StreamImport demonstrationId="d1" onImported={onImported} />);
    choose('states.csv');
    submit();
    const error = await screen.findByTestId('stream-error');
    expect(error.textContent).toBe('Importing states.csv failed: expected 3 values, found 2 (line 4)');
    expect(onImported).not.toHaveBeenCalled();
    expect(screen.queryByTestId('stream-result')).toBeNull();
    expect(screen.getByTestId<HTMLButtonElement>('stream-import').disabled).toBe(false);
  });

  it('shows an unsupported type (415) with the server detail', async () => {
    vi.stubGlobal('fetch', problem(415, { detail: 'send text/csv or application/json' }));
    render(<StreamImport demonstrationId="d1" onImported={vi.fn()} />);
    choose('states.json');
    submit();
    const error = await screen.findByTestId('stream-error');
    expect(error.textContent).toBe('Importing states.json failed: send text/csv or application/json');
  });

  it('sends nothing without a file or without a name', () => {
    const fetchMock = vi.fn<typeof fetch>();
    vi.stubGlobal('fetch', fetchMock);
    render(<StreamImport demonstrationId="d1" onImported={vi.fn()} />);
    submit();
    expect(fetchMock).not.toHaveBeenCalled();
    choose('x.csv');
    fireEvent.change(screen.getByTestId('stream-name'), { target: { value: '   ' } });
    submit();
    expect(fetchMock).not.toHaveBeenCalled();
    expect(screen.getByTestId('stream-error').textContent).toBe('Importing x.csv failed: give the stream a name');
  });
});
