// @vitest-environment jsdom
import { act, cleanup, renderHook, waitFor } from '@testing-library/react';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { useLoaded } from './useLoaded';

afterEach(cleanup);

/** A promise settled by hand. */
function deferred<T>() {
  let resolve: (v: T) => void = () => undefined;
  const promise = new Promise<T>((r) => {
    resolve = r;
  });
  return { promise, resolve };
}

describe('useLoaded', () => {
  it('keeps the answer for the current deps and drops a late one for the previous', async () => {
    const first = deferred<string>();
    const second = deferred<string>();
    const onLoaded = vi.fn();
    const { result, rerender } = renderHook(({ id }) => useLoaded(() => (id === 'a' ? first.promise : second.promise), [id], { onLoaded }), {
      initialProps: { id: 'a' },
    });
    expect(result.current.loading).toBe(true);
    rerender({ id: 'b' });
    second.resolve('B');
    await waitFor(() => {
      expect(result.current.data).toBe('B');
    });
    first.resolve('A');
    await act(async () => {
      await first.promise;
    });
    expect(result.current.data).toBe('B');
    expect(onLoaded.mock.calls).toEqual([['B']]);
    expect(result.current.loading).toBe(false);
  });

  it('loads nothing while there is nothing to load, and reloads on request', async () => {
    let calls = 0;
    const load = () => Promise.resolve(++calls);
    const { result, rerender } = renderHook(({ on }) => useLoaded(on ? load : null, []), { initialProps: { on: false } });
    expect(result.current.loading).toBe(false);
    expect(calls).toBe(0);
    rerender({ on: true });
    await waitFor(() => {
      expect(result.current.data).toBe(1);
    });
    act(() => {
      result.current.reload();
    });
    await waitFor(() => {
      expect(result.current.data).toBe(2);
    });
  });

  it('reports a failure', async () => {
    const onError = vi.fn();
    const { result } = renderHook(() => useLoaded(() => Promise.reject(new Error('down')), [], { onError }));
    await waitFor(() => {
      expect(result.current.error).toBeInstanceOf(Error);
    });
    expect(onError).toHaveBeenCalledTimes(1);
    expect(result.current.data).toBeNull();
  });
});
