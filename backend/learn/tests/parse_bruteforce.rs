//! The lattice chart parser against brute force: on hundreds of random small
//! AoGs and lattices, enumerate every state assignment × every derivation of the
//! root, score each by log P(T | G) + Σ log q_m(s_m), and check the parser finds
//! the same maximum (or, when none exists, reports a partial parse).

use std::collections::HashMap;
use taskstudio_learn::VerbFrame;
use taskstudio_learn::aog::*;
use taskstudio_learn::parse::{Lattice, ParseConfig, ParseTree, parse};

/// A small deterministic generator (SplitMix64), so the test needs no crates.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_graph(rng: &mut Rng) -> AndOrGraph {
    let n_states = 2 + rng.below(3);
    let n_seqs = 2 + rng.below(5);
    let sequences: Vec<TrainingSequence> = (0..n_seqs)
        .map(|_| {
            let len = 2 + rng.below(4);
            let states: Vec<usize> = (0..len).map(|_| rng.below(n_states)).collect();
            let mut utterances = Vec::new();
            if len > 2 && rng.below(2) == 0 {
                let i = rng.below(len - 1);
                let j = i + 1 + rng.below(len - 1 - i);
                utterances.push(AlignedFrame {
                    frame: VerbFrame::parse("FOLD").unwrap(),
                    span: (i, j),
                });
            }
            TrainingSequence { states, utterances }
        })
        .collect();
    let config = InductionConfig {
        lambda: [0.0, 0.5][rng.below(2)],
        min_support: 1 + rng.below(2),
        threshold: 0.0,
        beam_width: 1 + rng.below(2),
        max_and_nodes: 8,
        ..InductionConfig::default()
    };
    let (nodes, root) = induce(&sequences, &config);
    AndOrGraph {
        version: MODEL_VERSION,
        nodes,
        root,
        states: StateClusters {
            similarity: Similarity::Distance {
                mean: vec![],
                std: vec![],
                bandwidth: 1.0,
            },
            members: vec![Vec::new(); n_states],
        },
    }
}

/// A derivation's state sequence and log P(T | G).
type Derivation = (Vec<StateId>, f64);

/// Every derivation of a node with at most `max` changes: its state sequence
/// and log P(T | G). (Graphs may be recursive through self-changes, so the
/// bound is what makes this finite: every child covers at least one change.)
fn derivations(
    g: &AndOrGraph,
    id: NodeId,
    max: usize,
    memo: &mut HashMap<(NodeId, usize), Vec<Derivation>>,
) -> Vec<Derivation> {
    if let Some(d) = memo.get(&(id, max)) {
        return d.clone();
    }
    let n = g.node(id);
    let out = match &n.kind {
        _ if max == 0 => Vec::new(),
        NodeKind::Terminal => vec![(vec![n.start.unwrap(), n.end.unwrap()], 0.0)],
        NodeKind::Or { branches } => branches
            .iter()
            .flat_map(|b| {
                derivations(g, b.child, max, memo)
                    .into_iter()
                    .map(|(s, lp)| (s, lp + b.probability.ln()))
                    .collect::<Vec<_>>()
            })
            .collect(),
        NodeKind::And { children } => {
            let mut acc: Vec<Derivation> = vec![(Vec::new(), 0.0)];
            for (t, c) in children.iter().enumerate() {
                let rest = children.len() - t - 1;
                let mut next = Vec::new();
                for (s, lp) in &acc {
                    let used = s.len().saturating_sub(1);
                    if used + rest >= max {
                        continue;
                    }
                    for (p, plp) in derivations(g, *c, max - used - rest, memo) {
                        let mut joined = s.clone();
                        if !joined.is_empty() {
                            assert_eq!(joined.last(), p.first(), "children meet in a shared state");
                            joined.pop();
                        }
                        joined.extend_from_slice(&p);
                        next.push((joined, lp + plp));
                    }
                }
                acc = next;
            }
            acc
        }
    };
    memo.insert((id, max), out.clone());
    out
}

fn random_lattice(rng: &mut Rng, g: &AndOrGraph, derivs: &[Derivation]) -> Lattice {
    let n_states = g.states.len();
    // Half the time, plant a derivation's states so that a full parse exists.
    let planted = (rng.below(2) == 0 && !derivs.is_empty())
        .then(|| derivs[rng.below(derivs.len())].0.clone());
    let planted = planted.filter(|p| p.len() <= 6);
    let m = planted.as_ref().map_or(2 + rng.below(4), Vec::len);
    let hypotheses = (0..m)
        .map(|i| {
            let k = 1 + rng.below(n_states);
            let mut states: Vec<StateId> = Vec::new();
            if let Some(p) = &planted {
                states.push(p[i]);
            }
            while states.len() < k {
                let s = rng.below(n_states);
                if !states.contains(&s) {
                    states.push(s);
                }
            }
            let weights: Vec<f64> = states.iter().map(|_| 0.05 + rng.unit()).collect();
            let total: f64 = weights.iter().sum();
            states
                .into_iter()
                .zip(weights)
                .map(|(s, w)| (s, w / total))
                .collect()
        })
        .collect();
    Lattice { hypotheses }
}

fn assignments(lattice: &Lattice) -> Vec<Vec<StateId>> {
    let mut out: Vec<Vec<StateId>> = vec![Vec::new()];
    for hyps in &lattice.hypotheses {
        out = out
            .iter()
            .flat_map(|prefix| {
                hyps.iter().map(move |(s, _)| {
                    let mut p = prefix.clone();
                    p.push(*s);
                    p
                })
            })
            .collect();
    }
    out
}

fn leaves(t: &ParseTree, out: &mut Vec<NodeId>) {
    if t.children.is_empty() {
        out.extend(t.node);
    }
    for c in &t.children {
        leaves(c, out);
    }
}

#[test]
fn the_chart_parser_equals_brute_force_on_random_graphs() {
    let mut rng = Rng(20161101);
    let (mut full, mut partial) = (0, 0);
    for case in 0..300 {
        let g = random_graph(&mut rng);
        let mut memo = HashMap::new();
        let root_derivs = derivations(&g, g.root, 5, &mut memo);
        let lattice = random_lattice(&mut rng, &g, &root_derivs);
        let m = lattice.len();
        // Brute force: every assignment of states × every derivation of the root.
        let mut brute = f64::NEG_INFINITY;
        for a in assignments(&lattice) {
            let state_terms: f64 = a
                .iter()
                .enumerate()
                .map(|(i, s)| lattice.log_q(i, *s))
                .sum();
            for (states, lp) in root_derivs.iter().filter(|(s, _)| s.len() == m) {
                if *states == a {
                    brute = brute.max(lp + state_terms);
                }
            }
        }
        let result = parse(&g, &lattice, &ParseConfig::default());
        if brute.is_finite() {
            full += 1;
            assert!(
                !result.partial,
                "case {case}: brute force found a parse of score {brute}"
            );
            assert!(
                (result.log_score - brute).abs() < 1e-9,
                "case {case}: parser {} vs brute {brute}",
                result.log_score
            );
            // The tree's own states score to the same value.
            let terms: f64 = result
                .states
                .iter()
                .enumerate()
                .map(|(i, s)| lattice.log_q(i, *s))
                .sum();
            assert!(
                terms.is_finite(),
                "case {case}: chosen states are hypotheses"
            );
            let mut ts = Vec::new();
            leaves(&result.trees[0], &mut ts);
            assert_eq!(ts.len(), m - 1, "case {case}: one terminal per change");
        } else {
            partial += 1;
            assert!(
                result.partial,
                "case {case}: no derivation fits, yet a full parse came back"
            );
            // The cover spans the whole input, fragment after fragment.
            assert_eq!(result.trees.first().unwrap().span.0, 0);
            assert_eq!(result.trees.last().unwrap().span.1, m - 1);
            for w in result.trees.windows(2) {
                assert_eq!(
                    w[0].span.1, w[1].span.0,
                    "case {case}: fragments are contiguous"
                );
            }
        }
    }
    assert!(
        full >= 100 && partial >= 50,
        "both kinds exercised: {full} full, {partial} partial"
    );
}

#[test]
fn or_branch_probabilities_sum_to_one_on_random_graphs() {
    let mut rng = Rng(7);
    for _ in 0..200 {
        let g = random_graph(&mut rng);
        for n in &g.nodes {
            if let NodeKind::Or { branches } = &n.kind {
                let total: f64 = branches.iter().map(|b| b.probability).sum();
                assert!((total - 1.0).abs() < 1e-12);
                assert!(
                    branches.iter().all(|b| b.probability > 0.0),
                    "no branch is impossible"
                );
            }
        }
    }
}

#[test]
fn the_exported_pcfg_parses_certain_states_like_the_lattice_parser() {
    use taskstudio_learn::grammar::Pcfg;
    use taskstudio_learn::parse::viterbi::viterbi;
    let mut rng = Rng(99);
    let mut compared = 0;
    for _ in 0..200 {
        let g = random_graph(&mut rng);
        let pcfg = Pcfg::parse(&g.to_pcfg()).expect("the export reads back");
        let mut memo = HashMap::new();
        let derivs = derivations(&g, g.root, 5, &mut memo);
        let Some((states, _)) = derivs.first() else {
            continue;
        };
        // One certain hypothesis per position: the lattice score is log P(T | G) alone.
        let lattice = Lattice {
            hypotheses: states.iter().map(|s| vec![(*s, 1.0)]).collect(),
        };
        let lat = parse(&g, &lattice, &ParseConfig::default());
        let tokens: Vec<String> = states
            .windows(2)
            .map(|w| format!("{}>{}", w[0], w[1]))
            .collect();
        let refs: Vec<&str> = tokens.iter().map(String::as_str).collect();
        let Some(v) = viterbi(&pcfg, &refs) else {
            panic!("{}\n{refs:?}", g.to_pcfg())
        };
        assert!(!lat.partial);
        assert!(
            (lat.log_score - v.log_prob).abs() < 1e-9,
            "{} vs {}",
            lat.log_score,
            v.log_prob
        );
        compared += 1;
    }
    assert!(compared >= 150, "{compared}");
}
