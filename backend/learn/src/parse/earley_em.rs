//! Rule probabilities from demonstrations by expectation–maximisation on
//! the Earley chart (Stolcke 1995, §5.2; the paper's "future work": with
//! the structure fixed, estimate the probabilities by inside–outside).
//!
//! The chart computes the input's probability P as sums of products, so
//! the outer probability β of a state is ∂P/∂γ(state), found by replaying
//! the completions backwards (the parser records them). The expected
//! number of uses of a rule X → λ is then
//!
//! - for a non-unit rule: Σ over its predicted states `i: X → . λ` of
//!   β · γ / P (γ of a predicted state is the rule's probability);
//! - for a unit rule A → B, which the chart only sees inside R_U:
//!   p(A → B) · Σ_{Z,Y} G(Z, Y) R_U(Z, A) R_U(B, Y) / P, where G(Z, Y) =
//!   ∂P/∂R_U(Z, Y) is summed over the completions that used R_U(Z, Y)
//!   (since ∂R/∂P(A, B) = R e_A e_Bᵀ R for R = (I − P)⁻¹).
//!
//! The M-step divides each rule's expected count by its left-hand side's.
//! With uncertain input the "probability" of a demonstration is the
//! weighted sum the parser computes (rule probabilities × detector
//! probabilities); EM never lowers it.

use super::earley::{Back, EarleyParser, Step, log_add};
use super::earley_grammar::{EarleyGrammar, Next};
use crate::grammar::scfg::Scfg;

/// Settings of [`estimate`].
#[derive(Debug, Clone, PartialEq)]
pub struct EmConfig {
    /// At most this many iterations (default 20).
    pub iterations: usize,
    /// Stop when an iteration raises the log-likelihood by less than this (default 1e-6).
    pub tolerance: f64,
    /// Added to every rule's expected count before normalising (default 0:
    /// plain maximum likelihood; with more, EM maximises a posterior and
    /// the likelihood may dip).
    pub pseudocount: f64,
}

impl Default for EmConfig {
    fn default() -> Self {
        EmConfig {
            iterations: 20,
            tolerance: 1e-6,
            pseudocount: 0.0,
        }
    }
}

/// One demonstration, as the parser reads it.
#[derive(Debug, Clone, PartialEq)]
pub enum Observations {
    /// Terminal indices in [`EarleyGrammar::terminals`] order (`None`: unknown).
    Tokens(Vec<Option<u32>>),
    /// Per step, a probability per terminal in that order.
    Weights(Vec<Vec<f64>>),
}

impl Observations {
    fn steps(&self) -> Vec<Step<'_>> {
        match self {
            Observations::Tokens(t) => t.iter().map(|&t| Step::Token(t)).collect(),
            Observations::Weights(w) => w.iter().map(|r| Step::Weights(r)).collect(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct EmResult {
    /// The grammar with its estimated probabilities.
    pub grammar: Scfg,
    /// Σ ln P over the demonstrations that parse: before the first
    /// iteration, then after each.
    pub log_likelihoods: Vec<f64>,
    /// How many demonstrations parse (only those inform the estimate).
    pub parsed: usize,
    pub total: usize,
}

/// Expected rule uses (per source rule) and ln P of one demonstration;
/// `None` when it has no parse.
pub fn expected_counts(g: &EarleyGrammar, input: &Observations) -> Option<(Vec<f64>, f64)> {
    let mut parser = EarleyParser::recording(g);
    for step in input.steps() {
        parser.push(step);
    }
    let finals = parser.finals();
    let n = parser.columns.len() - 1;
    let mut log_p = f64::NEG_INFINITY;
    for &(s, log_unit, _) in &finals {
        log_p = log_add(log_p, parser.columns[n].states[s as usize].gamma + log_unit);
    }
    if log_p == f64::NEG_INFINITY {
        return None;
    }
    let nt = g.names.len();
    // β in ln, per column and state; G(Z, Y) / P in linear space.
    let mut beta: Vec<Vec<f64>> = parser
        .columns
        .iter()
        .map(|c| vec![f64::NEG_INFINITY; c.states.len()])
        .collect();
    let mut unit_gradient: Vec<(u32, u32, f64)> = Vec::new();
    for &(s, log_unit, _) in &finals {
        beta[n][s as usize] = log_add(beta[n][s as usize], log_unit);
        let y = g.rule_of(parser.columns[n].states[s as usize].dotted).lhs;
        let gamma = parser.columns[n].states[s as usize].gamma;
        unit_gradient.push((g.start, y, (gamma - log_p).exp()));
    }
    let tape = parser
        .tape
        .as_ref()
        .expect("a recording parser keeps its tape");
    for j in (1..=n).rev() {
        for edge in tape[j].iter().rev() {
            let result = beta[j][edge.result as usize];
            if result == f64::NEG_INFINITY {
                continue;
            }
            let child = parser.columns[j].states[edge.child as usize];
            let k = child.origin as usize;
            let pred = parser.columns[k].states[edge.pred as usize];
            let to_pred = result + edge.log_unit + child.gamma;
            beta[k][edge.pred as usize] = log_add(beta[k][edge.pred as usize], to_pred);
            let to_child = result + edge.log_unit + pred.gamma;
            beta[j][edge.child as usize] = log_add(beta[j][edge.child as usize], to_child);
            let Next::N(z) = g.next[pred.dotted as usize] else {
                unreachable!("a completion's predecessor waits for a nonterminal")
            };
            let y = g.rule_of(child.dotted).lhs;
            unit_gradient.push((z, y, (result + pred.gamma + child.gamma - log_p).exp()));
        }
        for (s, state) in parser.columns[j].states.iter().enumerate() {
            if let Back::Scan { pred } = state.back {
                let b = beta[j][s];
                if b == f64::NEG_INFINITY {
                    continue;
                }
                let before = parser.columns[j - 1].states[pred as usize].gamma;
                let slot = &mut beta[j - 1][pred as usize];
                *slot = log_add(*slot, b + state.gamma - before);
            }
        }
    }
    let sources = g.rules.iter().map(|r| r.source).max().map_or(0, |m| m + 1);
    let mut counts = vec![0.0; sources];
    for (i, column) in parser.columns.iter().enumerate() {
        for (s, state) in column.states.iter().enumerate() {
            if state.back != Back::Predicted {
                continue;
            }
            let rule = g.rule_of(state.dotted);
            if rule.unit {
                continue;
            }
            let b = beta[i][s];
            if b > f64::NEG_INFINITY {
                counts[rule.source] += (b + state.gamma - log_p).exp();
            }
        }
    }
    // Unit rules through R_U: sum G per (Z, Y) first.
    let mut gradient = vec![vec![0.0; nt]; nt];
    for (z, y, v) in unit_gradient {
        gradient[z as usize][y as usize] += v;
    }
    let r = &g.unit_closure;
    for rule in g.rules.iter().filter(|r| r.unit) {
        let (a, b) = match rule.rhs.as_slice() {
            [super::earley_grammar::Sym::N(b)] => (rule.lhs as usize, *b as usize),
            _ => continue,
        };
        let mut sum = 0.0;
        for z in 0..nt {
            if r[z][a] == 0.0 {
                continue;
            }
            for y in 0..nt {
                if gradient[z][y] != 0.0 {
                    sum += gradient[z][y] * r[z][a] * r[b][y];
                }
            }
        }
        counts[rule.source] += rule.log_p.exp() * sum;
    }
    Some((counts, log_p))
}

/// Re-estimates `grammar`'s rule probabilities from `inputs` by EM;
/// `progress` hears (iteration, log-likelihood) after each iteration and
/// returns whether to go on (false stops with the estimate so far).
pub fn estimate(
    grammar: &Scfg,
    inputs: &[Observations],
    config: &EmConfig,
    progress: &mut dyn FnMut(usize, f64) -> bool,
) -> Result<EmResult, String> {
    let mut current = grammar.clone();
    let mut log_likelihoods = Vec::new();
    let mut parsed = 0;
    for iteration in 0..=config.iterations {
        let g = EarleyGrammar::new(&current, false)?;
        let mut counts = vec![0.0; current.rules.len()];
        let mut ll = 0.0;
        parsed = 0;
        for input in inputs {
            if let Some((c, log_p)) = expected_counts(&g, input) {
                parsed += 1;
                ll += log_p;
                for (total, x) in counts.iter_mut().zip(c) {
                    *total += x;
                }
            }
        }
        let go_on = iteration == 0 || progress(iteration, ll);
        let gain = log_likelihoods.last().map(|&last| ll - last);
        log_likelihoods.push(ll);
        if !go_on
            || iteration == config.iterations
            || parsed == 0
            || gain.is_some_and(|d| d < config.tolerance)
        {
            break;
        }
        current = maximise(&current, &counts, config.pseudocount);
    }
    Ok(EmResult {
        grammar: current,
        log_likelihoods,
        parsed,
        total: inputs.len(),
    })
}

/// The M-step: each rule's share of its left-hand side's expected uses; a
/// left-hand side never used keeps its probabilities.
fn maximise(grammar: &Scfg, counts: &[f64], pseudocount: f64) -> Scfg {
    let mut totals: std::collections::HashMap<&str, f64> = std::collections::HashMap::new();
    for (r, c) in grammar.rules.iter().zip(counts) {
        *totals.entry(r.lhs.as_str()).or_default() += c + pseudocount;
    }
    let probabilities: Vec<f64> = grammar
        .rules
        .iter()
        .zip(counts)
        .map(|(r, c)| {
            let total = totals[r.lhs.as_str()];
            if total > 0.0 {
                (c + pseudocount) / total
            } else {
                r.probability
            }
        })
        .collect();
    grammar.with_probabilities(&probabilities)
}
