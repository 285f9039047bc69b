// A project's models as a table: version (a link to the inspector), when it
// was made, its metrics, the model it refines, export links, a pick box for
// comparing two, and (soft) delete.
import { Link } from 'react-router-dom';
import type { ModelExportFormat, ModelSummary } from '../../api/client';
import { lambdaOf, readMetrics, trainingCount } from './inspector/model';

interface Props {
  models: ModelSummary[];
  /** The model just learned (marked "new"). */
  newId: string | null;
  picked: readonly string[];
  onPick: (id: string, on: boolean) => void;
  onDelete: ((m: ModelSummary) => void) | null;
  exportUrl: ((id: string, format: ModelExportFormat) => string) | null;
}

const FORMATS: ModelExportFormat[] = ['json', 'pcfg', 'dot'];

const dash = (v: number | null) => (v === null ? '—' : String(v));

export function ModelTable({ models, newId, picked, onPick, onDelete, exportUrl }: Props) {
  if (models.length === 0) return <p className="muted">No models yet: learn one from the project’s demonstrations.</p>;
  const versions = new Map(models.map((m) => [m.id, m.version]));
  return (
    <table className="table model-table" data-testid="model-list">
      <thead>
        <tr>
          <th scope="col">
            <span className="visually-hidden">Compare</span>
          </th>
          <th scope="col">Version</th>
          <th scope="col">Created</th>
          <th scope="col">States</th>
          <th scope="col">Nodes</th>
          <th scope="col">Labelled non-terminals</th>
          <th scope="col">Demonstrations</th>
          <th scope="col">λ</th>
          <th scope="col">Parent</th>
          {exportUrl ? <th scope="col">Export</th> : null}
          {onDelete ? (
            <th scope="col">
              <span className="visually-hidden">Delete</span>
            </th>
          ) : null}
        </tr>
      </thead>
      <tbody>
        {models.map((m) => {
          const metrics = readMetrics(m.metrics);
          const parentVersion = m.parent_id ? versions.get(m.parent_id) : undefined;
          const isPicked = picked.includes(m.id);
          return (
            <tr key={m.id} className={m.id === newId ? 'new' : undefined} data-testid="model-item" data-model-id={m.id} data-version={m.version}>
              <td>
                <input
                  type="checkbox"
                  data-testid="compare-pick"
                  aria-label={`Pick v${m.version} to compare`}
                  checked={isPicked}
                  disabled={!isPicked && picked.length >= 2}
                  onChange={(e) => {
                    onPick(m.id, e.target.checked);
                  }}
                />
              </td>
              <td>
                <Link to={`/models/${encodeURIComponent(m.id)}`} data-testid="model-link">
                  v{m.version}
                </Link>
                {m.id === newId ? <span className="badge new" data-testid="model-new">new</span> : null}
              </td>
              <td>{new Date(m.created_at).toLocaleString()}</td>
              <td data-testid="model-states">{dash(metrics.states)}</td>
              <td data-testid="model-nodes">{dash(metrics.nodes)}</td>
              <td data-testid="model-labelled">
                {dash(metrics.labelledNonterminals)}
                {metrics.nonterminals !== null ? ` / ${metrics.nonterminals}` : ''}
              </td>
              <td data-testid="model-demonstrations">{dash(trainingCount(m.training_data, metrics))}</td>
              <td data-testid="model-lambda">{dash(lambdaOf(m.config))}</td>
              <td>
                {m.parent_id ? (
                  <Link to={`/models/${encodeURIComponent(m.parent_id)}`}>{parentVersion !== undefined ? `v${parentVersion}` : 'parent'}</Link>
                ) : (
                  '—'
                )}
              </td>
              {exportUrl ? (
                <td className="export-links">
                  {FORMATS.map((f) => (
                    <a key={f} href={exportUrl(m.id, f)} download={`model-v${m.version}.${f}`} data-testid={`export-${f}`}>
                      {f}
                    </a>
                  ))}
                </td>
              ) : null}
              {onDelete ? (
                <td>
                  <button
                    type="button"
                    className="danger"
                    data-testid="model-delete"
                    onClick={() => {
                      onDelete(m);
                    }}
                  >
                    Delete
                  </button>
                </td>
              ) : null}
            </tr>
          );
        })}
      </tbody>
    </table>
  );
}
