// Helpers for the glove view's tests: a stand-in for fetch that answers by method and
// path and records every call, and a non-null check.
import { vi } from 'vitest';

export interface Call {
  method: string;
  path: string;
  headers: Headers;
  body: unknown;
}

export type Answer = (method: string, path: string, body: unknown) => { status?: number; body: unknown } | undefined;

/** Stubs the global fetch; unanswered requests get a 404 problem document. */
export function mockFetch(answer: Answer): Call[] {
  const calls: Call[] = [];
  vi.stubGlobal(
    'fetch',
    vi.fn((url: string, init: RequestInit = {}) => {
      const method = init.method ?? 'GET';
      const path = url.split('?')[0] ?? url;
      const body: unknown = typeof init.body === 'string' ? JSON.parse(init.body) : undefined;
      calls.push({ method, path, headers: new Headers(init.headers), body });
      const a = answer(method, path, body);
      const status = a ? (a.status ?? 200) : 404;
      return Promise.resolve(new Response(JSON.stringify(a ? a.body : { detail: `no ${method} ${path}` }), { status }));
    }),
  );
  return calls;
}

/** The value, or a thrown error when it is missing. */
export function must<T>(value: T | null | undefined, what = 'element'): T {
  if (value === null || value === undefined) throw new Error(`no ${what}`);
  return value;
}
