// The model as a probabilistic context-free grammar: the text of
// GET /models/{id}/export?format=pcfg, shown as is.
import { ErrorMessage } from '../../../shared/ErrorMessage';
import { useLoaded } from '../../../shared/hooks/useLoaded';
import { modelApi } from './modelApi';

export function PcfgView({ modelId }: { modelId: string }) {
  const exportText = modelApi.exportText;
  const { data: text, error } = useLoaded(exportText ? () => exportText(modelId, 'pcfg') : null, [modelId, exportText]);

  if (!exportText) return <p className="muted">This server cannot export models as a PCFG yet.</p>;
  return (
    <section className="card pcfg-view" aria-label="PCFG">
      <ErrorMessage error={error} context="Exporting the PCFG" />
      {text === null && !error ? <p className="muted">Loading…</p> : null}
      {text !== null ? (
        <pre className="pcfg-text" data-testid="pcfg-text">
          {text}
        </pre>
      ) : null}
    </section>
  );
}
