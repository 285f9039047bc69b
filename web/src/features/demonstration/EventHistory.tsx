// The demonstration's history: who did what, newest first, each event in
// words with its before and after on request.
import { useCallback, useState } from 'react';
import { api, type Event } from '../../api/client';
import { usePaged } from '../../shared/hooks/usePaged';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { LoadMore } from '../../shared/LoadMore';
import { describeEvent } from './eventText';

type Row = Event & { id: string };

function EventList({ demonstrationId }: { demonstrationId: string }) {
  const fetchPage = useCallback(
    async (cursor: string | null) => {
      const page = await api.listEvents(demonstrationId, { order: 'desc', cursor, limit: 50 });
      return { items: page.items.map((e): Row => ({ ...e, id: String(e.seq) })), next_cursor: page.next_cursor ?? null };
    },
    [demonstrationId],
  );
  const { items, nextCursor, loading, error, loadMore } = usePaged(fetchPage);
  return (
    <>
      <ErrorMessage error={error} context="Loading the history" />
      {items === null ? (
        <p className="muted">Loading…</p>
      ) : items.length === 0 ? (
        <p className="muted">No events.</p>
      ) : (
        <ol className="event-list" data-testid="event-list">
          {items.map((e) => (
            <li key={e.seq} data-testid="event-item">
              <span className="event-seq">#{e.seq}</span> <time dateTime={e.at}>{new Date(e.at).toLocaleString()}</time>{' '}
              <strong>{e.actor}</strong> <span data-testid="event-text">{describeEvent(e)}</span>
              {e.before != null || e.after != null ? (
                <details className="event-diff">
                  <summary>Before / after</summary>
                  <div className="diff">
                    <pre aria-label="before">{JSON.stringify(e.before, null, 2)}</pre>
                    <pre aria-label="after">{JSON.stringify(e.after, null, 2)}</pre>
                  </div>
                </details>
              ) : null}
            </li>
          ))}
        </ol>
      )}
      <LoadMore nextCursor={nextCursor} loading={loading} onLoadMore={loadMore} />
    </>
  );
}

/** The demonstration's history, collapsed until opened; `version` changes reload it. */
export function EventHistory({ demonstrationId, version }: { demonstrationId: string; version: number }) {
  const [open, setOpen] = useState(false);
  return (
    <details
      className="card history"
      data-testid="event-history"
      onToggle={(e) => {
        setOpen(e.currentTarget.open);
      }}
    >
      <summary>History</summary>
      {open ? <EventList key={version} demonstrationId={demonstrationId} /> : null}
    </details>
  );
}
