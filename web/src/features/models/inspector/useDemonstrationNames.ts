// The names of the demonstrations a model's occurrences point into, fetched
// once per id and shared across the inspector (ids shown until known).
import { api } from '../../../api/client';
import { useLoaded } from '../../../shared/hooks/useLoaded';

const cache = new Map<string, Promise<string>>();

function nameOf(id: string): Promise<string> {
  let p = cache.get(id);
  if (!p) {
    p = api.getDemonstration(id).then(
      (d) => d.name,
      () => id,
    );
    cache.set(id, p);
  }
  return p;
}

const EMPTY: ReadonlyMap<string, string> = new Map();

/** id → name for the given demonstration ids (missing while loading). */
export function useDemonstrationNames(ids: readonly string[]): ReadonlyMap<string, string> {
  const key = [...new Set(ids)].sort().join('\n');
  const { data } = useLoaded(async () => {
    const unique = key ? key.split('\n') : [];
    return new Map(await Promise.all(unique.map(async (id) => [id, await nameOf(id)] as const)));
  }, [key]);
  return data ?? EMPTY;
}
