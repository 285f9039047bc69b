interface Props {
  nextCursor: string | null;
  loading: boolean;
  onLoadMore: () => void;
}

export function LoadMore({ nextCursor, loading, onLoadMore }: Props) {
  if (!nextCursor) return null;
  return (
    <div className="actions">
      <button type="button" onClick={onLoadMore} disabled={loading} data-testid="load-more">
        {loading ? 'Loading…' : 'Load more'}
      </button>
    </div>
  );
}
