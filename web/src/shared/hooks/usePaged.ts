import { useCallback, useState } from 'react';
import { useLoaded } from './useLoaded';

export interface Page<T> {
  items: T[];
  next_cursor?: string | null;
}

export interface Paged<T> {
  items: T[] | null;
  nextCursor: string | null;
  loading: boolean;
  error: unknown;
  loadMore: () => void;
  /** Puts an item first (or replaces the one with its id). */
  prepend: (item: T) => void;
}

/** Cursor paging over a list endpoint. `fetchPage` must be stable (useCallback); a new one starts over. */
export function usePaged<T extends { id: string }>(fetchPage: (cursor: string | null) => Promise<Page<T>>): Paged<T> {
  const [items, setItems] = useState<T[] | null>(null);
  const [nextCursor, setNextCursor] = useState<string | null>(null);
  const [loading, setLoading] = useState(true);
  const [error, setError] = useState<unknown>(null);

  // The first page, again whenever `fetchPage` is a new one.
  useLoaded(() => fetchPage(null), [fetchPage], {
    onLoaded: (page) => {
      setItems(page.items);
      setNextCursor(page.next_cursor ?? null);
      setError(null);
      setLoading(false);
    },
    onError: (e) => {
      setError(e);
      setLoading(false);
    },
  });

  const loadMore = useCallback(() => {
    if (!nextCursor) return;
    setLoading(true);
    fetchPage(nextCursor).then(
      (page) => {
        setItems((prev) => {
          const seen = new Set((prev ?? []).map((i) => i.id));
          return [...(prev ?? []), ...page.items.filter((i) => !seen.has(i.id))];
        });
        setNextCursor(page.next_cursor ?? null);
        setError(null);
        setLoading(false);
      },
      (e: unknown) => {
        setError(e);
        setLoading(false);
      },
    );
  }, [fetchPage, nextCursor]);

  const prepend = useCallback((item: T) => {
    setItems((prev) => [item, ...(prev ?? []).filter((i) => i.id !== item.id)]);
  }, []);

  return { items, nextCursor, loading, error, loadMore, prepend };
}
