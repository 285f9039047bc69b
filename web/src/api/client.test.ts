import fs from 'node:fs';
import path from 'node:path';
import { describe, expect, it, vi } from 'vitest';
import { ApiClient, ApiError, buildUrl, etagOf, routes, type Route } from './client';

interface OpenApiDoc {
  openapi: string;
  paths: Record<string, Record<string, unknown>>;
  components: { schemas: Record<string, unknown> };
}

const doc = JSON.parse(fs.readFileSync(path.join(import.meta.dirname, 'openapi.json'), 'utf8')) as OpenApiDoc;

// A feature's own calls: every `features/*/api.ts` exports its routes as `<feature>Routes`.
const featureModules = import.meta.glob<Record<string, unknown>>('../features/*/api.ts', { eager: true });
const featureRoutes = Object.entries(featureModules).flatMap(([file, mod]) =>
  Object.entries(mod)
    .filter(([name]) => name.endsWith('Routes'))
    .flatMap(([, table]) => Object.entries(table as Record<string, Route>).map(([name, r]) => [`${file}: ${name}`, r] as const)),
);
const clientSources = [path.join(import.meta.dirname, 'client.ts'), ...Object.keys(featureModules).map((f) => path.join(import.meta.dirname, f))];

describe('the client against openapi.json', () => {
  it('is an OpenAPI 3.1 document', () => {
    expect(doc.openapi).toMatch(/^3\.1/);
  });

  it('finds the features\' own routes', () => {
    expect(Object.keys(featureModules).length).toBeGreaterThanOrEqual(4);
    expect(featureRoutes.length).toBeGreaterThan(10);
  });

  it.each([...Object.entries(routes), ...featureRoutes])('%s: the (method, path) exists in the document', (_, r) => {
    expect(Object.keys(doc.paths)).toContain(r.path);
    expect(Object.keys(doc.paths[r.path] ?? {})).toContain(r.method);
  });

  it('has the schemas the client names', () => {
    const source = clientSources.map((f) => fs.readFileSync(f, 'utf8')).join('\n');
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

  it('lists one kind of model, newest version first, across pages', async () => {
    const model = (id: string, kind: string, version: number) => ({ id, kind, version, project_id: 'p' });
    const pages = [
      { items: [model('a1', 'scfg', 1), model('t1', 'taog', 1)], next_cursor: 'c2' },
      { items: [model('a3', 'scfg', 3), model('g', 'aog', 1), model('a2', 'scfg', 2)], next_cursor: null },
    ];
    const fetchMock = vi.fn<typeof fetch>(() => Promise.resolve(new Response(JSON.stringify(pages.shift()), { status: 200 })));
    const client = new ApiClient({ fetch: fetchMock, actor: 'tester' });
    const scfg = await client.listModelsOfKind('p', 'scfg');
    expect(scfg.map((m) => m.id)).toEqual(['a3', 'a2', 'a1']);
    expect(fetchMock).toHaveBeenCalledTimes(2);
    expect(fetchMock.mock.calls[1]?.[0]).toContain('cursor=c2');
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
