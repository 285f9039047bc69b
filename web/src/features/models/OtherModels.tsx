// The project's models of the other methods (action grammars, temporal
// grammars), each linked to the page that shows it: the table above is the
// And-Or graphs', which this page learns and compares.
import { Link } from 'react-router-dom';
import type { ModelSummary } from '../../api/client';
import { methods } from '../methods';

export function OtherModels({ models }: { models: ModelSummary[] }) {
  if (models.length === 0) return null;
  return (
    <section aria-labelledby="other-models-heading">
      <h2 id="other-models-heading">Other models</h2>
      <table className="table" data-testid="other-models">
        <thead>
          <tr>
            <th scope="col">Kind</th>
            <th scope="col">Version</th>
            <th scope="col">Created</th>
          </tr>
        </thead>
        <tbody>
          {models.map((m) => {
            const href = methods.find((x) => x.kind === m.kind)?.modelHref?.(m) ?? `/models/${encodeURIComponent(m.id)}`;
            return (
              <tr key={m.id} data-testid="other-model" data-kind={m.kind}>
                <td>{m.kind}</td>
                <td>
                  <Link to={href}>v{m.version}</Link>
                </td>
                <td>{new Date(m.created_at).toLocaleString()}</td>
              </tr>
            );
          })}
        </tbody>
      </table>
    </section>
  );
}
