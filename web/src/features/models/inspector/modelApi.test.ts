import { describe, expect, it, vi } from 'vitest';
import { ApiClient, ApiError } from '../../../api/client';

describe('the model calls of the client', () => {
  it('reads an export as text and asks for text', async () => {
    const fetchMock = vi.fn<typeof fetch>(() => Promise.resolve(new Response('S -> A [1.0]\n', { status: 200 })));
    const client = new ApiClient({ fetch: fetchMock });
    expect(await client.exportModel('m 1', 'pcfg')).toBe('S -> A [1.0]\n');
    const [url, init] = fetchMock.mock.calls[0] ?? [];
    expect(url).toBe('/api/v1/models/m%201/export?format=pcfg');
    expect(new Headers(init?.headers).get('Accept')).toMatch(/^text\/plain/);
  });

  it('turns a failed export into an ApiError with the server’s detail', async () => {
    const problem = { type: 'about:blank', title: 'Bad Request', status: 400, detail: 'unknown export format' };
    const client = new ApiClient({ fetch: () => Promise.resolve(new Response(JSON.stringify(problem), { status: 400 })) });
    const err = await client.exportModel('m1', 'dot').catch((e: unknown) => e);
    expect(err).toBeInstanceOf(ApiError);
    expect((err as ApiError).message).toBe('unknown export format');
  });

  it('asks for a diff against the other model and deletes with DELETE', async () => {
    const fetchMock = vi.fn<typeof fetch>(() => Promise.resolve(new Response(null, { status: 204 })));
    const client = new ApiClient({ fetch: fetchMock });
    await client.diffModels('m2', 'm1');
    await client.deleteModel('m2');
    expect(fetchMock.mock.calls.map(([u, i]) => `${i?.method ?? ''} ${u as string}`)).toEqual([
      'GET /api/v1/models/m2/diff?against=m1',
      'DELETE /api/v1/models/m2',
    ]);
  });
});
