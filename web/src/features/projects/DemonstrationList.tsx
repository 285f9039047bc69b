import { Link } from 'react-router-dom';
import type { Demonstration, StreamSummary } from '../../api/client';

function describeStream(s: StreamSummary): string {
  return `${s.name} (${s.kind}, ${s.dim}-d, ${s.n_samples} samples)`;
}

export function DemonstrationList({ demonstrations }: { demonstrations: Demonstration[] }) {
  if (demonstrations.length === 0) return <p className="muted">No demonstrations yet.</p>;
  return (
    <table className="table" data-testid="demonstration-list">
      <thead>
        <tr>
          <th scope="col">Name</th>
          <th scope="col">Teacher</th>
          <th scope="col">Video</th>
          <th scope="col">Utterances</th>
          <th scope="col">Streams</th>
        </tr>
      </thead>
      <tbody>
        {demonstrations.map((d) => (
          <tr key={d.id} data-testid="demonstration-item" data-demonstration-id={d.id}>
            <td>
              <Link to={`/demonstrations/${encodeURIComponent(d.id)}`}>{d.name}</Link>
            </td>
            <td>{d.teacher}</td>
            <td data-testid="demonstration-has-video">{d.video ? 'yes' : 'no'}</td>
            <td data-testid="demonstration-utterance-count">{d.utterance_count}</td>
            <td data-testid="demonstration-streams">{d.streams.length ? d.streams.map(describeStream).join(', ') : '—'}</td>
          </tr>
        ))}
      </tbody>
    </table>
  );
}
