// The demonstrations a model's occurrences point into, fetched once per id
// and shared across the inspector: their names (ids shown until known), and
// which have a video (for the terminals' thumbnails).
import { api, type Demonstration } from '../../../api/client';
import { useLoaded } from '../../../shared/hooks/useLoaded';

const cache = new Map<string, Promise<Demonstration | null>>();

function demonstrationOf(id: string): Promise<Demonstration | null> {
  let p = cache.get(id);
  if (!p) {
    p = api.getDemonstration(id).catch(() => null);
    cache.set(id, p);
  }
  return p;
}

async function nameOf(id: string): Promise<string> {
  return (await demonstrationOf(id))?.name ?? id;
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

/** Which of the given demonstrations have a video (null while loading). */
export function useDemonstrationsWithVideo(ids: readonly string[]): ReadonlySet<string> | null {
  const key = [...new Set(ids)].sort().join('\n');
  const { data } = useLoaded(async () => {
    const unique = key ? key.split('\n') : [];
    const demos = await Promise.all(unique.map(demonstrationOf));
    return new Set(demos.flatMap((d) => (d?.video ? [d.id] : [])));
  }, [key]);
  return data ?? null;
}
