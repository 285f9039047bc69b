// The width of an element as it resizes (ResizeObserver), at least 200 px;
// `fallback` until the first measurement and where there is no observer
// (jsdom). `deps` re-attach the observer when the element may have been
// replaced (e.g. once the data it draws has loaded).
import { useEffect, useState, type DependencyList, type RefObject } from 'react';

export function useElementWidth(ref: RefObject<HTMLElement | null>, fallback: number, deps: DependencyList): number {
  const [width, setWidth] = useState(fallback);
  useEffect(() => {
    const el = ref.current;
    if (!el || typeof ResizeObserver === 'undefined') return;
    const observer = new ResizeObserver(() => {
      setWidth(Math.max(200, el.clientWidth));
    });
    observer.observe(el);
    return () => {
      observer.disconnect();
    };
    // The caller says when the element may have changed.
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, deps);
  return width;
}
