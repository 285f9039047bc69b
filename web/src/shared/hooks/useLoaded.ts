// The one way the UI loads data from the server: `load` runs when `deps`
// change (not at all while it is null), and an answer that arrives after the
// deps changed again, or after the component went away, is dropped (so a
// slow answer for the previous project never overwrites the current one).
// `reload()` runs it again with the same deps.
import { useCallback, useEffect, useRef, useState, type DependencyList } from 'react';

export interface Loaded<T> {
  /** The newest answer (null until the first one). */
  data: T | null;
  /** Why the newest load failed (null when it did not). */
  error: unknown;
  loading: boolean;
  reload: () => void;
  /** Replaces the data (after a change the page made itself). */
  setData: (data: T | null) => void;
}

export interface LoadOptions<T> {
  /** Sees each answer as it arrives (to seed a form, or pick a default). */
  onLoaded?: (data: T) => void;
  /** Sees each failure. */
  onError?: (error: unknown) => void;
}

export function useLoaded<T>(load: (() => Promise<T>) | null, deps: DependencyList, options: LoadOptions<T> = {}): Loaded<T> {
  const [data, setData] = useState<T | null>(null);
  const [error, setError] = useState<unknown>(null);
  const [loading, setLoading] = useState(load !== null);
  const [generation, setGeneration] = useState(0);
  // The callbacks are read when an answer arrives: a new identity on every
  // render must not start another load.
  const latest = useRef({ load, options });
  useEffect(() => {
    latest.current = { load, options };
  });
  useEffect(() => {
    const run = latest.current.load;
    if (!run) {
      setLoading(false);
      return;
    }
    let current = true;
    setLoading(true);
    run().then(
      (value) => {
        if (!current) return;
        setData(value);
        setError(null);
        setLoading(false);
        latest.current.options.onLoaded?.(value);
      },
      (e: unknown) => {
        if (!current) return;
        setError(e);
        setLoading(false);
        latest.current.options.onError?.(e);
      },
    );
    return () => {
      current = false;
    };
    // The caller's deps say when to load again (as for useEffect).
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [...deps, load === null, generation]);
  const reload = useCallback(() => {
    setGeneration((g) => g + 1);
  }, []);
  return { data, error, loading, reload, setData };
}
