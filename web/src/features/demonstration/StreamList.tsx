import type { StreamSummary } from '../../api/client';

function span(s: StreamSummary): string {
  if (s.start_ms == null || s.end_ms == null) return '—';
  return `${s.start_ms}–${s.end_ms} ms`;
}

/** A stream's column names; a long schema (a histogram's bins) as its first and last. */
function schemaText(schema: string[] | null | undefined): string {
  if (!schema) return '—';
  if (schema.length <= 8) return schema.join(', ');
  return `${schema.slice(0, 3).join(', ')}, … ${String(schema.at(-1))} (${String(schema.length)})`;
}

export function StreamList({ streams }: { streams: StreamSummary[] }) {
  return (
    <section aria-labelledby="streams-heading" className="card">
      <h2 id="streams-heading">Streams</h2>
      {streams.length === 0 ? (
        <p className="muted">No streams.</p>
      ) : (
        <table className="table" data-testid="stream-list">
          <thead>
            <tr>
              <th scope="col">Name</th>
              <th scope="col">Kind</th>
              <th scope="col">Dim</th>
              <th scope="col">Samples</th>
              <th scope="col">Span</th>
              <th scope="col">Schema</th>
            </tr>
          </thead>
          <tbody>
            {streams.map((s) => (
              <tr key={s.name} data-testid="stream-item">
                <td>{s.name}</td>
                <td>{s.kind}</td>
                <td>{s.dim}</td>
                <td>{s.n_samples}</td>
                <td>{span(s)}</td>
                <td title={s.schema?.join(', ')}>{schemaText(s.schema)}</td>
              </tr>
            ))}
          </tbody>
        </table>
      )}
    </section>
  );
}
