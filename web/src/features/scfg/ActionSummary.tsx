// What the SCFG parser made of one demonstration, in words: the action it
// recognised (or why not: the best action's probability per step fell under
// the model's threshold, or nothing parsed at all), the terminal path as the
// paper prints it under Table II, and each action's share of the probability.
import { actionColour, softmax } from './tiers';
import { type Recognition } from './api';

function ln(v: number): string {
  return v.toFixed(2);
}

/** Why it was or was not recognised: the best parse's mean ln probability per step against the threshold. */
function Threshold({ recognition: r }: { recognition: Recognition }) {
  if (r.viterbi_logprob === null || r.steps <= 0) return null;
  const mean = r.viterbi_logprob / r.steps;
  const above = mean >= r.min_logprob_per_step;
  return (
    <p className="muted" data-testid="recognition-threshold">
      {r.best_action}: mean ln probability per step {ln(mean)} {above ? '≥' : '<'} threshold {ln(r.min_logprob_per_step)}
      {above ? '' : ' — too many observations that no rule explains'}
    </p>
  );
}

export function ActionSummary({ recognition: r }: { recognition: Recognition }) {
  const actions = r.actions.map((a) => a.action);
  // Shares of exp(inside): normalised in log space, the raw values underflow.
  const shares = softmax(r.actions.map((a) => a.inside_logprob));
  const verdict =
    r.best_action === null ? 'No parse' : r.recognised && r.action !== null ? `Recognised as ${r.action}` : 'Not recognised';
  return (
    <section className="scfg-summary" data-testid="recognition-summary" aria-label="Recognition">
      <p className={`scfg-verdict ${r.recognised ? 'ok' : 'error'}`} data-testid="recognition-verdict">
        <strong>{verdict}</strong>
        {r.best_action !== null && !r.recognised ? <> (best: {r.best_action})</> : null}
        {r.best_action === null ? <span className="muted"> — no action of the grammar explains these observations</span> : null}
      </p>
      {r.best_action !== null ? <Threshold recognition={r} /> : null}
      {r.path ? (
        <p className="scfg-path-text">
          Parsed path: <code data-testid="recognition-path">{r.path.join(' ')}</code>
        </p>
      ) : null}
      {r.actions.length > 0 ? (
        <ul className="scfg-shares" aria-label="Share of the probability per action">
          {r.actions.map((a, i) => {
            const share = shares[i] ?? null;
            return (
              <li key={a.action} data-testid="action-share" data-action={a.action}>
                <span className="name">{a.action === r.action ? <strong>{a.action}</strong> : a.action}</span>
                <span className="share-bar" aria-hidden="true">
                  <span style={{ width: `${String((share ?? 0) * 100)}%`, background: actionColour(actions, a.action) }} />
                </span>
                <span className="share">{share === null ? '—' : `${(share * 100).toFixed(1)}%`}</span>
              </li>
            );
          })}
        </ul>
      ) : null}
    </section>
  );
}
