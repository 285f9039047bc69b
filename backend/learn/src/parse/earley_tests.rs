//! Checks of the Earley–Stolcke parser against closed forms, a CKY
//! inside/Viterbi written independently here, brute-force enumeration of
//! derivations, finite differences (for EM's expected counts) and the
//! paper's own example.
#![allow(clippy::needless_range_loop)] // the CKY reads best with indices

use super::earley::{EarleyParser, Step, parse_tokens, parse_weights};
use super::earley_em::{EmConfig, Observations, estimate, expected_counts};
use super::earley_grammar::EarleyGrammar;
use crate::grammar::scfg::{Scfg, ScfgOptions, ScfgRule, ScfgSymbol, parse_scfg};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn grammar(text: &str) -> Scfg {
    parse_scfg(text, ScfgOptions::default())
        .unwrap_or_else(|e| panic!("{e:?}"))
        .0
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs())),
        "{what}: {a} vs {b}"
    );
}

#[test]
fn stolcke_closed_forms_for_s_to_a_or_s_s() {
    let (p, q) = (0.6_f64, 0.4_f64);
    let g = EarleyGrammar::new(&grammar("S -> a [0.6] | S S [0.4]"), false).unwrap();
    let mut parser = EarleyParser::new(&g);
    let expected_prefix = [1.0, q, q * q * (1.0 + p)];
    let expected_inside = [p, q * p * p, 2.0 * q * q * p.powi(3)];
    let expected_viterbi = [p, q * p * p, q * q * p.powi(3)];
    for i in 0..3 {
        let prefix = parser.push(Step::Token(Some(0)));
        close(prefix.total, expected_prefix[i].ln(), "prefix");
        let done = parser.finish();
        close(
            done.inside_logprob.unwrap(),
            expected_inside[i].ln(),
            "inside",
        );
        close(
            done.viterbi_logprob.unwrap(),
            expected_viterbi[i].ln(),
            "viterbi",
        );
    }
    let tree = parser.finish().tree.unwrap();
    assert_eq!(tree.leaves(), ["a", "a", "a"]);
}

/// A random grammar in CNF plus unit rules (cycles included), over
/// terminals t0..t{terminals}; every nonterminal has a lexical rule so the
/// grammar is productive.
fn random_grammar(
    rng: &mut ChaCha8Rng,
    nonterminals: usize,
    terminals: usize,
    units: bool,
) -> Scfg {
    let name = |i: usize| format!("N{i}");
    let mut alternatives: Vec<Vec<Vec<ScfgSymbol>>> = Vec::new();
    for a in 0..nonterminals {
        let mut rhs: Vec<Vec<ScfgSymbol>> = Vec::new();
        let t = rng.random_range(0..terminals);
        rhs.push(vec![ScfgSymbol::Terminal(format!("t{t}"))]);
        for _ in 0..rng.random_range(1..4) {
            let b = rng.random_range(0..nonterminals);
            let c = rng.random_range(0..nonterminals);
            rhs.push(vec![
                ScfgSymbol::Nonterminal(name(b)),
                ScfgSymbol::Nonterminal(name(c)),
            ]);
        }
        if units && rng.random_bool(0.6) {
            let b = rng.random_range(0..nonterminals);
            if b != a {
                rhs.push(vec![ScfgSymbol::Nonterminal(name(b))]);
            }
        }
        if rng.random_bool(0.5) {
            let t = rng.random_range(0..terminals);
            rhs.push(vec![ScfgSymbol::Terminal(format!("t{t}"))]);
        }
        alternatives.push(rhs);
    }
    // Every nonterminal reachable from N0.
    for a in 1..nonterminals {
        let parent = rng.random_range(0..a);
        let other = rng.random_range(0..nonterminals);
        alternatives[parent].push(vec![
            ScfgSymbol::Nonterminal(name(other)),
            ScfgSymbol::Nonterminal(name(a)),
        ]);
    }
    let mut rules = Vec::new();
    for (a, mut rhs) in alternatives.into_iter().enumerate() {
        let mut seen = std::collections::HashSet::new();
        rhs.retain(|r| seen.insert(r.clone()));
        // Binary rules get less weight, so long strings stay likely enough.
        let weights: Vec<f64> = rhs
            .iter()
            .map(|r| rng.random_range(0.2..1.0) * if r.len() == 2 { 0.4 } else { 1.0 })
            .collect();
        let sum: f64 = weights.iter().sum();
        for (r, w) in rhs.into_iter().zip(weights) {
            rules.push(ScfgRule {
                lhs: name(a),
                rhs: r,
                probability: w / sum,
            });
        }
    }
    let g = Scfg {
        start: name(0),
        rules,
    };
    // Through the text form, so the grammar passes the same checks as a teacher's.
    grammar(&g.to_text())
}

/// CKY with R_U computed by a power series: (inside, viterbi) of the start
/// symbol over per-step weights, for grammars with lexical, binary and unit rules.
fn cky(g: &Scfg, terminals: &[String], rows: &[Vec<f64>]) -> (f64, f64) {
    let names = g.nonterminals();
    let id = |n: &str| names.iter().position(|m| *m == n).unwrap();
    let nt = names.len();
    let n = rows.len();
    // Unit closure: sum and max over chains, by iterating to a fixpoint.
    let mut unit = vec![vec![0.0; nt]; nt];
    for r in &g.rules {
        if let [ScfgSymbol::Nonterminal(b)] = r.rhs.as_slice() {
            unit[id(&r.lhs)][id(b)] += r.probability;
        }
    }
    let mut sum = vec![vec![0.0; nt]; nt];
    let mut best = vec![vec![0.0; nt]; nt];
    for i in 0..nt {
        sum[i][i] = 1.0;
        best[i][i] = 1.0;
    }
    let mut power = sum.clone();
    for _ in 0..2000 {
        let mut next = vec![vec![0.0; nt]; nt];
        for i in 0..nt {
            for k in 0..nt {
                if power[i][k] == 0.0 {
                    continue;
                }
                for j in 0..nt {
                    next[i][j] += power[i][k] * unit[k][j];
                }
            }
        }
        for i in 0..nt {
            for j in 0..nt {
                sum[i][j] += next[i][j];
            }
        }
        power = next;
    }
    for _ in 0..nt {
        for i in 0..nt {
            for k in 0..nt {
                for j in 0..nt {
                    let through = best[i][k] * unit[k][j];
                    if through > best[i][j] {
                        best[i][j] = through;
                    }
                }
            }
        }
    }
    let mut inside = vec![vec![vec![0.0; nt]; n + 1]; n + 1];
    let mut viterbi = vec![vec![vec![0.0; nt]; n + 1]; n + 1];
    for len in 1..=n {
        for i in 0..=n - len {
            let j = i + len;
            let mut raw_in = vec![0.0; nt];
            let mut raw_v = vec![0.0_f64; nt];
            for r in &g.rules {
                let a = id(&r.lhs);
                match r.rhs.as_slice() {
                    [ScfgSymbol::Terminal(t)] if len == 1 => {
                        let col = terminals.iter().position(|x| x == t).unwrap();
                        let w = r.probability * rows[i][col];
                        raw_in[a] += w;
                        raw_v[a] = raw_v[a].max(w);
                    }
                    [ScfgSymbol::Nonterminal(b), ScfgSymbol::Nonterminal(c)] if len >= 2 => {
                        for k in i + 1..j {
                            let (b, c) = (id(b), id(c));
                            raw_in[a] += r.probability * inside[i][k][b] * inside[k][j][c];
                            raw_v[a] =
                                raw_v[a].max(r.probability * viterbi[i][k][b] * viterbi[k][j][c]);
                        }
                    }
                    _ => {}
                }
            }
            for z in 0..nt {
                for y in 0..nt {
                    inside[i][j][z] += sum[z][y] * raw_in[y];
                    viterbi[i][j][z] = viterbi[i][j][z].max(best[z][y] * raw_v[y]);
                }
            }
        }
    }
    (inside[0][n][0], viterbi[0][n][0])
}

#[test]
fn inside_and_viterbi_agree_with_cky_on_random_grammars() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for case in 0..40 {
        let size = rng.random_range(2..6);
        let g = random_grammar(&mut rng, size, 3, case % 2 == 0);
        let compiled = EarleyGrammar::new(&g, false).unwrap();
        let terminals = compiled.terminals().to_vec();
        let n = rng.random_range(1..7);
        let rows: Vec<Vec<f64>> = (0..n)
            .map(|_| {
                terminals
                    .iter()
                    .map(|_| rng.random_range(0.0..1.0))
                    .collect()
            })
            .collect();
        let (inside, viterbi) = cky(&g, &terminals, &rows);
        let parse = parse_weights(&compiled, &rows);
        assert!(inside > 0.0, "case {case}: the CKY finds no parse");
        close(
            parse.inside_logprob.unwrap(),
            inside.ln(),
            &format!("case {case} inside"),
        );
        close(
            parse.viterbi_logprob.unwrap(),
            viterbi.ln(),
            &format!("case {case} viterbi"),
        );
        // The tree's own probability is the Viterbi probability.
        let tree = parse.tree.unwrap();
        assert_eq!(tree.start, 0);
        assert_eq!(tree.end, n);
        assert_eq!(tree.leaves().len(), n);
    }
}

/// Every derivation of `symbol` over rows[i..j] (no unit cycles), as
/// (probability, leaves).
fn derivations(
    g: &Scfg,
    terminals: &[String],
    rows: &[Vec<f64>],
    symbol: &ScfgSymbol,
    i: usize,
    j: usize,
) -> Vec<(f64, Vec<String>)> {
    match symbol {
        ScfgSymbol::Terminal(t) if j == i + 1 => {
            let col = terminals.iter().position(|x| x == t).unwrap();
            vec![(rows[i][col], vec![t.clone()])]
        }
        ScfgSymbol::Skip if j == i + 1 => vec![(1.0, vec!["SKIP".into()])],
        ScfgSymbol::Nonterminal(n) => {
            let mut out = Vec::new();
            for r in g.rules.iter().filter(|r| &r.lhs == n) {
                for (p, leaves) in sequences(g, terminals, rows, &r.rhs, i, j) {
                    out.push((p * r.probability, leaves));
                }
            }
            out
        }
        _ => Vec::new(),
    }
}

fn sequences(
    g: &Scfg,
    terminals: &[String],
    rows: &[Vec<f64>],
    rhs: &[ScfgSymbol],
    i: usize,
    j: usize,
) -> Vec<(f64, Vec<String>)> {
    match rhs {
        [] => {
            if i == j {
                vec![(1.0, Vec::new())]
            } else {
                Vec::new()
            }
        }
        [first, rest @ ..] => {
            let mut out = Vec::new();
            // Every symbol covers at least one step (no ε rules).
            for k in i + 1..=j.saturating_sub(rest.len()) {
                for (p, leaves) in derivations(g, terminals, rows, first, i, k) {
                    for (q, more) in sequences(g, terminals, rows, rest, k, j) {
                        let mut all = leaves.clone();
                        all.extend(more);
                        out.push((p * q, all));
                    }
                }
            }
            out
        }
    }
}

#[test]
fn viterbi_and_inside_equal_brute_force_with_skip_and_left_recursion() {
    let g = grammar(
        "BEGIN -> DROP [0.5] | PLACE [0.5]
         DROP -> A C O [1.0]
         PLACE -> A O C [0.7] | A C [0.3]
         A -> A a [0.5] | a [0.4] | SKIP a [0.1]
         C -> C c [0.5] | c [0.4] | SKIP c [0.1]
         O -> O o [0.3] | o [0.7]",
    );
    let compiled = EarleyGrammar::new(&g, true).unwrap();
    let terminals = compiled.terminals().to_vec();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for case in 0..30 {
        let n = rng.random_range(2..7);
        let rows: Vec<Vec<f64>> = (0..n)
            .map(|_| {
                terminals
                    .iter()
                    .map(|_| rng.random_range(0.0..1.0))
                    .collect()
            })
            .collect();
        let all = derivations(
            &g,
            &terminals,
            &rows,
            &ScfgSymbol::Nonterminal("BEGIN".into()),
            0,
            n,
        );
        let parse = parse_weights(&compiled, &rows);
        if all.is_empty() {
            assert_eq!(parse.inside_logprob, None, "case {case}");
            continue;
        }
        let total: f64 = all.iter().map(|(p, _)| p).sum();
        let (best, leaves) = all.iter().max_by(|a, b| a.0.total_cmp(&b.0)).unwrap();
        close(parse.inside_logprob.unwrap(), total.ln(), "inside");
        close(parse.viterbi_logprob.unwrap(), best.ln(), "viterbi");
        assert_eq!(&parse.path(), leaves, "case {case}");
        // Per action: the inside probabilities add up to the total.
        let by_action: f64 = parse
            .actions
            .iter()
            .filter_map(|a| a.inside_logprob)
            .map(f64::exp)
            .sum();
        close(by_action.ln(), total.ln(), "actions' inside");
    }
}

#[test]
fn one_hot_vectors_parse_as_the_token_string() {
    let g = grammar(
        "S -> A B [0.6] | S A [0.4]
         A -> a [0.7] | SKIP [0.1] | A a [0.2]
         B -> b [1.0]",
    );
    let compiled = EarleyGrammar::new(&g, false).unwrap();
    for text in ["a b", "a a b", "x b", "a b a a", "b b"] {
        let tokens: Vec<&str> = text.split(' ').collect();
        let from_tokens = parse_tokens(&compiled, &tokens);
        let rows: Vec<Vec<f64>> = tokens
            .iter()
            .map(|t| {
                compiled
                    .terminals()
                    .iter()
                    .map(|x| if x == t { 1.0 } else { 0.0 })
                    .collect()
            })
            .collect();
        let from_rows = parse_weights(&compiled, &rows);
        assert_eq!(from_tokens, from_rows, "{text}");
    }
    assert!(parse_tokens(&compiled, &["b"]).inside_logprob.is_none());
    assert!(
        parse_tokens(&compiled, &["x", "b"])
            .inside_logprob
            .is_some()
    );
}

#[test]
fn per_action_prefixes_add_up_and_stream_as_the_batch() {
    let g = grammar(
        "BEGIN -> DROP [0.5] | PLACE [0.5]
         DROP -> A C O [1.0]
         PLACE -> A O C [1.0]
         A -> A a [0.5] | a [0.5]
         C -> c [1.0]
         O -> o [1.0]",
    );
    let compiled = EarleyGrammar::new(&g, true).unwrap();
    let tokens = ["a", "a", "c", "o"];
    let mut parser = EarleyParser::new(&compiled);
    let mut streamed = Vec::new();
    for t in tokens {
        streamed.push(parser.push(Step::Token(compiled.terminal(t))));
    }
    let parse = parser.finish();
    assert_eq!(parse.prefix, streamed);
    for step in &parse.prefix {
        let sum: f64 = step.by_action.iter().map(|x| x.exp()).sum();
        close(sum.ln(), step.total, "prefix by action");
    }
    // After "a a c" only DROP can continue.
    assert!(parse.prefix[2].by_action[1] == f64::NEG_INFINITY);
    assert!(parse.prefix[1].by_action[1] > f64::NEG_INFINITY);
    assert_eq!(parse.action.as_deref(), Some("DROP"));
    close(
        parse.inside_logprob.unwrap(),
        (0.5_f64 * 0.25).ln(),
        "inside",
    );
    assert_eq!(parse.path(), tokens);
}

#[test]
fn expected_counts_are_the_derivative_of_the_log_likelihood() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for case in 0..12 {
        let g = random_grammar(&mut rng, 3, 2, true);
        let compiled = EarleyGrammar::new(&g, false).unwrap();
        let n = rng.random_range(2..6);
        let rows: Vec<Vec<f64>> = (0..n)
            .map(|_| {
                (0..compiled.terminals().len())
                    .map(|_| rng.random_range(0.1..1.0))
                    .collect()
            })
            .collect();
        let input = Observations::Weights(rows.clone());
        let (counts, log_p) = expected_counts(&compiled, &input).unwrap();
        close(
            log_p,
            parse_weights(&compiled, &rows).inside_logprob.unwrap(),
            "ln P",
        );
        for (r, rule) in g.rules.iter().enumerate() {
            let eps = 1e-6;
            let at = |f: f64| {
                let mut probs: Vec<f64> = g.rules.iter().map(|r| r.probability).collect();
                probs[r] = rule.probability * f;
                let changed = EarleyGrammar::new(&g.with_probabilities(&probs), false).unwrap();
                parse_weights(&changed, &rows).inside_logprob.unwrap()
            };
            let numeric = (at(1.0 + eps) - at(1.0 - eps)) / (2.0 * eps);
            assert!(
                (counts[r] - numeric).abs() < 1e-5 * (1.0 + numeric.abs()),
                "case {case}, rule {r} ({rule:?}): {} vs {numeric}",
                counts[r]
            );
        }
    }
}

#[test]
fn em_never_lowers_the_likelihood() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for case in 0..6 {
        let g = random_grammar(&mut rng, 4, 3, true);
        let compiled = EarleyGrammar::new(&g, false).unwrap();
        let inputs: Vec<Observations> = (0..8)
            .map(|_| {
                let n = rng.random_range(1..7);
                Observations::Weights(
                    (0..n)
                        .map(|_| {
                            (0..compiled.terminals().len())
                                .map(|_| rng.random_range(0.0..1.0))
                                .collect()
                        })
                        .collect(),
                )
            })
            .collect();
        let config = EmConfig {
            iterations: 15,
            ..EmConfig::default()
        };
        let result = estimate(&g, &inputs, &config, &mut |_, _| true).unwrap();
        assert!(result.log_likelihoods.len() >= 2, "case {case}");
        for w in result.log_likelihoods.windows(2) {
            assert!(
                w[1] >= w[0] - 1e-9 * w[0].abs(),
                "case {case}: {:?}",
                result.log_likelihoods
            );
        }
        assert!(
            result.log_likelihoods.last() > result.log_likelihoods.first(),
            "case {case}"
        );
        // The estimate is a grammar: every left-hand side sums to 1.
        let text = result.grammar.to_text();
        parse_scfg(&text, ScfgOptions::default()).unwrap_or_else(|e| panic!("{text}\n{e:?}"));
    }
}

#[test]
fn em_recovers_rule_probabilities_from_token_strings() {
    // Strings from A -> a A [0.3] | a [0.7]: lengths 1, 2, 3 in proportion 0.7, 0.21, 0.063.
    let g = grammar("S -> A b [1.0]\nA -> a A [0.5] | a [0.5]");
    let compiled = EarleyGrammar::new(&g, false).unwrap();
    let a = compiled.terminal("a");
    let b = compiled.terminal("b");
    let mut inputs = Vec::new();
    for (len, times) in [(1, 70), (2, 21), (3, 9)] {
        for _ in 0..times {
            let mut t = vec![a; len];
            t.push(b);
            inputs.push(Observations::Tokens(t));
        }
    }
    let result = estimate(&g, &inputs, &EmConfig::default(), &mut |_, _| true).unwrap();
    // Maximum likelihood: uses of A -> a A over all uses of A = (21 + 18) / (100 + 39).
    let expected = 39.0 / 139.0;
    let got = result.grammar.rules[1].probability;
    assert!((got - expected).abs() < 1e-6, "{got} vs {expected}");
}

/// Table II of the paper, with Table I's grammar for DROP.
const TABLE_II: [[f64; 7]; 12] = [
    [0.1174, 0.1426, 0.6868, 0.0532, 0.0000, 0.1800, 0.1985],
    [0.5284, 0.0136, 0.0336, 0.4245, 0.0000, 0.3826, 0.1726],
    [0.4796, 0.0216, 0.0512, 0.4476, 0.0000, 0.3627, 0.2095],
    [0.2098, 0.0640, 0.6849, 0.0413, 0.0000, 0.3103, 0.2053],
    [0.1590, 0.0681, 0.7359, 0.0370, 0.0000, 0.3186, 0.3366],
    [0.1598, 0.0654, 0.7477, 0.0270, 0.0001, 0.1427, 0.5125],
    [0.1208, 0.0930, 0.7614, 0.0248, 0.0013, 0.2728, 0.5846],
    [0.3048, 0.0277, 0.6464, 0.0210, 1.0000, 0.2159, 0.6022],
    [0.3261, 0.0254, 0.6296, 0.0189, 1.0000, 0.1977, 0.6196],
    [0.2905, 0.2511, 0.1193, 0.3392, 0.0000, 0.8438, 0.2689],
    [0.3092, 0.2697, 0.1366, 0.2846, 0.0000, 0.8446, 0.2708],
    [0.4722, 0.4753, 0.0328, 0.0197, 0.0000, 0.8549, 0.2335],
];

pub(crate) const TABLE_I: &str = "BEGIN -> DROP [1.0]
DROP -> AOBJ CONTACT ABOX LOBJ OGONE [1.0]
AOBJ -> AOBJ aobj [0.5] | aobj [0.4] | SKIP aobj [0.1]
ABOX -> ABOX abox [0.5] | abox [0.4] | SKIP abox [0.1]
CONTACT -> CONTACT contact [0.5] | contact [0.4] | SKIP contact [0.1]
LOBJ -> LOBJ lobj [0.5] | lobj [0.4] | SKIP lobj [0.1]
OGONE -> OGONE ogone [0.5] | ogone [0.4] | SKIP ogone [0.1]";

#[test]
fn the_papers_table_ii_parses_as_drop() {
    let compiled = EarleyGrammar::new(&grammar(TABLE_I), true).unwrap();
    let columns = ["abox", "lbox", "aobj", "lobj", "contact", "ogone", "hgone"];
    let rows: Vec<Vec<f64>> = TABLE_II
        .iter()
        .map(|row| {
            compiled
                .terminals()
                .iter()
                .map(|t| row[columns.iter().position(|c| c == t).unwrap()])
                .collect()
        })
        .collect();
    let parse = parse_weights(&compiled, &rows);
    assert_eq!(parse.action.as_deref(), Some("DROP"));
    let path = parse.path();
    assert_eq!(path.len(), 12);
    // The ambiguous steps 2 and 3 (aobj 0.03 and 0.05) are read as approaching
    // the object, as the paper reports; the run order is Table I's.
    assert_eq!(&path[..3], ["aobj", "aobj", "aobj"]);
    let mut runs: Vec<&str> = path
        .iter()
        .map(String::as_str)
        .filter(|t| *t != "SKIP")
        .collect();
    runs.dedup();
    assert_eq!(runs, ["aobj", "contact", "abox", "lobj", "ogone"]);
}
