import fs from 'node:fs';
import path from 'node:path';
import { describe, expect, it, vi } from 'vitest';
import { ApiClient, ApiError, buildUrl, etagOf, routes } from './client';

interface OpenApiDoc {
  openapi: string;
  paths: Record<string, Record<string, unknown>>;
  components: { schemas: Record<string, unknown> };
}

const doc = JSON.parse(fs.readFileSync(path.join(import.meta.dirname, 'openapi.json'), 'utf8')) as OpenApiDoc;

describe('the client against openapi.json', () => {
  it('is an OpenAPI 3.1 document', () => {
    expect(doc.openapi).toMatch(/^3\.1/);
  });

  it.each(Object.entries(routes))('%s: the (method, path) exists in the document', (_, r) => {
    expect(Object.keys(doc.paths)).toContain(r.path);
    expect(Object.keys(doc.paths[r.path] ?? {})).toContain(r.method);
  });

  it('has the schemas the client names', () => {
    const source = fs.readFileSync(path.join(import.meta.dirname, 'client.ts'), 'utf8');
    const named = [...source.matchAll(/Schemas\['(\w+)'\]/g)].map((m) => m[1]);
    expect(named.length).toBeGreaterThan(10);
    for (const name of named) expect(Object.keys(doc.components.schemas)).toContain(name);
  });
});

describe('client helpers', () => {
  it('builds URLs with encoded parameters and non-empty query values', () => {
    expect(buildUrl('/api/v1/demonstrations/{id}/streams/{name}', { id: 'a/b', name: 's' }, { kind: 'states', q: '', x: null })).toBe(
      '/api/v1/demonstrations/a%2Fb/streams/s?kind=states',
    );
    expect(() => buildUrl('/api/v1/projects/{id}', {})).toThrow(/missing path parameter id/);
  });

  it('quotes the revision as the ETag', () => {
    expect(etagOf({ revision: 7 })).toBe('"7"');
  });

  it('sends If-Match and turns a 412 problem into a conflict error', async () => {
    const fetchMock = vi.fn<typeof fetch>(() =>
      Promise.resolve(
        new Response(
          JSON.stringify({ type: 'about:blank', title: 'Precondition Failed', status: 412, detail: 'stale revision', current_revision: 4 }),
          { status: 412, headers: { 'Content-Type': 'application/problem+json' } },
        ),
      ),
    );
    const client = new ApiClient({ fetch: fetchMock, actor: 'tester' });
    const err = await client.updateUtterance('u1', '"3"', { text: 'x' }).catch((e: unknown) => e);
    expect(err).toBeInstanceOf(ApiError);
    const apiErr = err as ApiError;
    expect(apiErr.isConflict).toBe(true);
    expect(apiErr.currentRevision).toBe(4);
    expect(apiErr.message).toBe('stale revision');
    const [url, init] = fetchMock.mock.calls[0] ?? [];
    expect(url).toBe('/api/v1/utterances/u1');
    const headers = new Headers(init?.headers);
    expect(init?.method).toBe('PATCH');
    expect(headers.get('If-Match')).toBe('"3"');
    expect(headers.get('X-Actor')).toBe('tester');
    expect(headers.get('Content-Type')).toBe('application/json');
    expect(init?.body).toBe('{"text":"x"}');
  });

  it('sends a CSV stream as text/csv with the kind', async () => {
    const fetchMock = vi.fn<typeof fetch>(() =>
      Promise.resolve(new Response(JSON.stringify({ name: 'states', kind: 'states', dim: 2, n_samples: 1 }), { status: 200 })),
    );
    const client = new ApiClient({ fetch: fetchMock });
    const summary = await client.putStreamCsv('d1', 'states', 'states', 't_ms,a,b\n0,1,2\n');
    expect(summary.n_samples).toBe(1);
    const [url, init] = fetchMock.mock.calls[0] ?? [];
    expect(url).toBe('/api/v1/demonstrations/d1/streams/states?kind=states');
    expect(init?.method).toBe('PUT');
    expect(new Headers(init?.headers).get('Content-Type')).toBe('text/csv');
  });

  it('keeps a non-problem error body readable', async () => {
    const client = new ApiClient({ fetch: () => Promise.resolve(new Response('boom', { status: 500, statusText: 'Internal Server Error' })) });
    await expect(client.getProject('p')).rejects.toThrow('500 Internal Server Error: boom');
  });
});
