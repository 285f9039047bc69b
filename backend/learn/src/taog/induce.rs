//! T-AOG induction after Tu, Pavlovskaia & Zhu (2013) and their jAOG
//! learner (§III-C): start from a root Or-node with one And-node per
//! sample, then add And-Or fragments bottom-up while they raise the
//! posterior. A fragment is a new And-node X → O_R O_C over two new
//! Or-nodes, O_R over a set R of symbols and O_C over a set C, found as a
//! bicluster of the table a_rc of adjacent pairs (r ∈ R followed by c ∈ C)
//! in the corpus as reduced so far; every such pair is then reduced to X.
//!
//! The posterior gain of a fragment (log-likelihood gain + prior gain),
//! with r_r and c_c the bicluster's row and column sums, s its total, EC
//! the expression–context matrix of its pair occurrences (a context is up
//! to `context_range` symbols on each side) and e_x its column sums:
//!
//! ΔlogL = Σ_r r_r ln r_r + Σ_c c_c ln c_c − 2 s ln s + Σ_x e_x ln e_x − Σ EC ln EC
//! Δprior = α (dl2 · s + dl3 · |R| |C| − dl1 · (|R| + |C|))
//!
//! The first three terms are how well the pairs factor into a choice of r
//! times a choice of c; the next two how well their contexts ignore which
//! pair they surround; the prior rewards the s symbols saved and charges
//! for the Or-nodes' children. A bicluster grows (and shrinks) greedily
//! from a seed pair, one row or column at a time, while the gain rises.
//! With restarts > 1 the seed pairs are drawn among the most frequent, and
//! the run with the largest total gain wins.

use crate::Interrupt;
use crate::grammar::{Scfg, ScfgRule, ScfgSymbol};
use rand::Rng;
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// Settings of [`induce`], with jAOG's defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct InductionConfig {
    /// The prior's weight α (default 0.5).
    pub alpha: f64,
    /// Description length of an Or-node's child (default 2).
    pub dl1: f64,
    /// Description length saved per reduced pair (default 3).
    pub dl2: f64,
    /// Per cell of the bicluster (default 0).
    pub dl3: f64,
    /// Symbols of context on each side of a pair (default 5).
    pub context_range: usize,
    /// Runs; past the first, seed pairs are drawn at random (default 1).
    pub restarts: usize,
    /// How many of the most frequent pairs a random seed comes from (default 5).
    pub seed_pool: usize,
    /// At most this many fragments (default 200).
    pub max_fragments: usize,
    /// Checked before every fragment and restart; stopping keeps the best run so far.
    pub interrupt: Interrupt,
}

impl Default for InductionConfig {
    fn default() -> Self {
        InductionConfig {
            alpha: 0.5,
            dl1: 2.0,
            dl2: 3.0,
            dl3: 0.0,
            context_range: 5,
            restarts: 1,
            seed_pool: 5,
            max_fragments: 200,
            interrupt: Interrupt::never(),
        }
    }
}

/// A learned And-Or fragment: And-node `id` → Or(R) Or(C), with the counts
/// each member had when the fragment was made.
#[derive(Debug, Clone, PartialEq)]
pub struct Fragment {
    pub id: usize,
    pub left: Vec<(usize, f64)>,
    pub right: Vec<(usize, f64)>,
    pub gain: f64,
}

/// What induction found: the fragments in the order they were added, the
/// samples as reduced by them, and the summed posterior gain.
#[derive(Debug, Clone, PartialEq)]
pub struct Induced {
    pub terminals: Vec<String>,
    pub fragments: Vec<Fragment>,
    pub reduced: Vec<Vec<usize>>,
    pub gain: f64,
}

type Corpus = Vec<Vec<usize>>;
/// The symbols before and after a pair occurrence.
type Context = (Vec<usize>, Vec<usize>);
/// A bicluster: its rows, its columns and its gain.
type Bicluster = (BTreeSet<usize>, BTreeSet<usize>, f64);

/// The bicluster's pair occurrences: a left-to-right scan that never lets
/// two occurrences share a symbol (the same scan reduces them).
fn occurrences(
    corpus: &Corpus,
    rows: &BTreeSet<usize>,
    cols: &BTreeSet<usize>,
) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (s, seq) in corpus.iter().enumerate() {
        let mut i = 0;
        while i + 1 < seq.len() {
            if rows.contains(&seq[i]) && cols.contains(&seq[i + 1]) {
                out.push((s, i));
                i += 2;
            } else {
                i += 1;
            }
        }
    }
    out
}

fn xlnx(x: f64) -> f64 {
    if x > 0.0 { x * x.ln() } else { 0.0 }
}

/// The posterior gain of the fragment over (rows, cols), and its row and column counts.
fn gain(
    corpus: &Corpus,
    rows: &BTreeSet<usize>,
    cols: &BTreeSet<usize>,
    config: &InductionConfig,
) -> (f64, BTreeMap<usize, f64>, BTreeMap<usize, f64>) {
    let found = occurrences(corpus, rows, cols);
    let mut row_sums: BTreeMap<usize, f64> = BTreeMap::new();
    let mut col_sums: BTreeMap<usize, f64> = BTreeMap::new();
    let mut ec: HashMap<((usize, usize), Context), f64> = HashMap::new();
    let mut context_sums: HashMap<Context, f64> = HashMap::new();
    let k = config.context_range;
    for &(s, i) in &found {
        let seq = &corpus[s];
        let (r, c) = (seq[i], seq[i + 1]);
        *row_sums.entry(r).or_default() += 1.0;
        *col_sums.entry(c).or_default() += 1.0;
        let left = seq[i.saturating_sub(k)..i].to_vec();
        let right = seq[i + 2..(i + 2 + k).min(seq.len())].to_vec();
        *ec.entry(((r, c), (left.clone(), right.clone())))
            .or_default() += 1.0;
        *context_sums.entry((left, right)).or_default() += 1.0;
    }
    let s = found.len() as f64;
    let likelihood = row_sums.values().map(|&v| xlnx(v)).sum::<f64>()
        + col_sums.values().map(|&v| xlnx(v)).sum::<f64>()
        - 2.0 * xlnx(s)
        + context_sums.values().map(|&v| xlnx(v)).sum::<f64>()
        - ec.values().map(|&v| xlnx(v)).sum::<f64>();
    let prior = config.alpha
        * (config.dl2 * s + config.dl3 * (rows.len() * cols.len()) as f64
            - config.dl1 * (rows.len() + cols.len()) as f64);
    (likelihood + prior, row_sums, col_sums)
}

/// Adjacent pairs and their counts, most frequent first (ties by symbol).
fn pairs(corpus: &Corpus) -> Vec<((usize, usize), usize)> {
    let mut counts: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    for seq in corpus {
        for w in seq.windows(2) {
            *counts.entry((w[0], w[1])).or_default() += 1;
        }
    }
    let mut out: Vec<_> = counts.into_iter().collect();
    out.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    out
}

/// Grows and shrinks a bicluster from a seed pair while the gain rises.
fn grow(corpus: &Corpus, seed: (usize, usize), config: &InductionConfig) -> Bicluster {
    let mut rows = BTreeSet::from([seed.0]);
    let mut cols = BTreeSet::from([seed.1]);
    let mut best = gain(corpus, &rows, &cols, config).0;
    let symbols: BTreeSet<usize> = corpus.iter().flatten().copied().collect();
    loop {
        let mut step: Option<Bicluster> = None;
        let consider = |r: BTreeSet<usize>, c: BTreeSet<usize>, step: &mut Option<Bicluster>| {
            if r.is_empty() || c.is_empty() {
                return;
            }
            let g = gain(corpus, &r, &c, config).0;
            if g > best + 1e-9 && step.as_ref().is_none_or(|s| g > s.2) {
                *step = Some((r, c, g));
            }
        };
        for &x in &symbols {
            let mut r = rows.clone();
            if r.insert(x) {
                consider(r, cols.clone(), &mut step);
            } else if rows.len() > 1 {
                r.remove(&x);
                consider(r, cols.clone(), &mut step);
            }
            let mut c = cols.clone();
            if c.insert(x) {
                consider(rows.clone(), c, &mut step);
            } else if cols.len() > 1 {
                c.remove(&x);
                consider(rows.clone(), c, &mut step);
            }
        }
        match step {
            Some((r, c, g)) => {
                rows = r;
                cols = c;
                best = g;
            }
            None => return (rows, cols, best),
        }
    }
}

/// One run: fragments while the best one found raises the posterior.
fn run(
    mut corpus: Corpus,
    first_id: usize,
    config: &InductionConfig,
    mut choose: impl FnMut(usize) -> usize,
) -> (Vec<Fragment>, Corpus, f64) {
    let mut fragments = Vec::new();
    let mut total = 0.0;
    let mut next_id = first_id;
    while fragments.len() < config.max_fragments && !config.interrupt.stop() {
        let candidates = pairs(&corpus);
        if candidates.is_empty() {
            break;
        }
        let pick = choose(candidates.len().min(config.seed_pool.max(1)));
        let (rows, cols, g) = grow(&corpus, candidates[pick].0, config);
        if g <= 0.0 {
            break;
        }
        let (_, row_sums, col_sums) = gain(&corpus, &rows, &cols, config);
        let found = occurrences(&corpus, &rows, &cols);
        // Reduce, last occurrence first so earlier positions stay valid.
        for &(s, i) in found.iter().rev() {
            corpus[s].splice(i..i + 2, [next_id]);
        }
        fragments.push(Fragment {
            id: next_id,
            left: row_sums.into_iter().collect(),
            right: col_sums.into_iter().collect(),
            gain: g,
        });
        total += g;
        next_id += 1;
    }
    (fragments, corpus, total)
}

/// Induces a T-AOG from sequences of terminal names.
pub fn induce(samples: &[Vec<String>], config: &InductionConfig, rng: &mut impl Rng) -> Induced {
    let mut terminals: Vec<String> = Vec::new();
    let mut index: HashMap<&str, usize> = HashMap::new();
    let corpus: Corpus = samples
        .iter()
        .map(|s| {
            s.iter()
                .map(|t| {
                    *index.entry(t.as_str()).or_insert_with(|| {
                        terminals.push(t.clone());
                        terminals.len() - 1
                    })
                })
                .collect()
        })
        .collect();
    let first_id = terminals.len();
    let mut best = run(corpus.clone(), first_id, config, |_| 0);
    for _ in 1..config.restarts {
        if config.interrupt.stop() {
            break;
        }
        let candidate = run(corpus.clone(), first_id, config, |n| rng.random_range(0..n));
        if candidate.2 > best.2 {
            best = candidate;
        }
    }
    Induced {
        terminals,
        fragments: best.0,
        reduced: best.1,
        gain: best.2,
    }
}

impl Induced {
    /// The T-AOG as an SCFG: `S` over the distinct reduced samples (by
    /// count), `A{id}` → `L{id} R{id}` per fragment, and the Or-nodes
    /// `L{id}`, `R{id}` over their members by count.
    pub fn to_scfg(&self) -> Scfg {
        let symbol = |x: usize| {
            if x < self.terminals.len() {
                ScfgSymbol::Terminal(self.terminals[x].clone())
            } else {
                ScfgSymbol::Nonterminal(format!("A{x}"))
            }
        };
        let mut distinct: BTreeMap<&Vec<usize>, f64> = BTreeMap::new();
        for s in &self.reduced {
            *distinct.entry(s).or_default() += 1.0;
        }
        let total = self.reduced.len() as f64;
        let mut rules: Vec<ScfgRule> = distinct
            .into_iter()
            .filter(|(s, _)| !s.is_empty())
            .map(|(s, n)| ScfgRule {
                lhs: "S".into(),
                rhs: s.iter().map(|&x| symbol(x)).collect(),
                probability: n / total,
            })
            .collect();
        for f in &self.fragments {
            rules.push(ScfgRule {
                lhs: format!("A{}", f.id),
                rhs: vec![
                    ScfgSymbol::Nonterminal(format!("L{}", f.id)),
                    ScfgSymbol::Nonterminal(format!("R{}", f.id)),
                ],
                probability: 1.0,
            });
            for (side, members) in [("L", &f.left), ("R", &f.right)] {
                let sum: f64 = members.iter().map(|m| m.1).sum();
                for &(x, n) in members {
                    rules.push(ScfgRule {
                        lhs: format!("{side}{}", f.id),
                        rhs: vec![symbol(x)],
                        probability: n / sum,
                    });
                }
            }
        }
        Scfg {
            start: "S".into(),
            rules,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse::score_corpus;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn corpus(lines: &[&str]) -> Vec<Vec<String>> {
        lines
            .iter()
            .map(|l| l.split_whitespace().map(str::to_string).collect())
            .collect()
    }

    #[test]
    fn the_gain_of_a_hand_made_bicluster() {
        // Pairs (x a) ×2 and (x b) ×1 in distinct contexts: r = {x: 3}, c = {a: 2, b: 1}.
        let c: Corpus = vec![vec![0, 1, 5], vec![6, 0, 1], vec![0, 2, 7]];
        let config = InductionConfig {
            context_range: 1,
            ..InductionConfig::default()
        };
        let (g, rows, cols) = gain(&c, &BTreeSet::from([0]), &BTreeSet::from([1, 2]), &config);
        assert_eq!(rows.get(&0), Some(&3.0));
        assert_eq!((cols.get(&1), cols.get(&2)), (Some(&2.0), Some(&1.0)));
        // Every context is different: e = EC = 1, their terms vanish.
        let likelihood = xlnx(3.0) + xlnx(2.0) + xlnx(1.0) - 2.0 * xlnx(3.0);
        let prior = 0.5 * (3.0 * 3.0 - 2.0 * 3.0);
        assert!((g - (likelihood + prior)).abs() < 1e-12, "{g}");
    }

    #[test]
    fn shared_structure_becomes_fragments_and_the_grammar_covers_its_corpus() {
        let samples = corpus(&[
            "approach grasp twist twist pull",
            "approach grasp twist pull",
            "approach grasp push twist pull",
            "approach grasp twist twist pull",
            "approach grasp push twist push twist pull",
            "approach grasp twist pull",
        ]);
        let induced = induce(
            &samples,
            &InductionConfig::default(),
            &mut ChaCha8Rng::seed_from_u64(1),
        );
        assert!(!induced.fragments.is_empty());
        assert!(induced.gain > 0.0);
        // Reduction shortened the samples.
        let before: usize = samples.iter().map(Vec::len).sum();
        let after: usize = induced.reduced.iter().map(Vec::len).sum();
        assert!(after < before, "{after} vs {before}");
        let g = induced.to_scfg();
        let score = score_corpus(&g, &samples).unwrap();
        assert_eq!(score.parsed, samples.len(), "{}", g.to_text());
        // It generalises beyond the samples it saw a little: compact, not a list.
        assert!(score.rhs_symbols < before, "{}", g.to_text());
    }

    #[test]
    fn deterministic_per_seed() {
        let samples = corpus(&["a b c a b", "a b a b c", "c a b", "a b c c a b"]);
        let config = InductionConfig {
            restarts: 4,
            ..InductionConfig::default()
        };
        let one = induce(&samples, &config, &mut ChaCha8Rng::seed_from_u64(7));
        let two = induce(&samples, &config, &mut ChaCha8Rng::seed_from_u64(7));
        assert_eq!(one, two);
        assert_eq!(one.to_scfg(), two.to_scfg());
    }
}
