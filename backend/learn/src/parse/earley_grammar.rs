//! An [`Scfg`] compiled for the Earley–Stolcke parser: symbols as numbers,
//! dotted rules, and the two closures that make left recursion and unit
//! cycles exact (Stolcke 1995, §4.5): the left-corner relation
//! R_L = (I − P_L)⁻¹ used in prediction and the unit-production relation
//! R_U = (I − P_U)⁻¹ used in completion, plus the most probable unit chain
//! between two nonterminals for Viterbi parses.
//!
//! When top-level actions are tracked, every nonterminal an action reaches
//! is copied once per action (`AOBJ` under DROP and `AOBJ` under PLACE are
//! different symbols inside, shown with the same name), so each chart state
//! belongs to exactly one action and the forward probabilities split
//! exactly by action.

use crate::grammar::scfg::{Scfg, ScfgSymbol};
use std::collections::HashMap;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sym {
    N(u32),
    T(u32),
    Skip,
}

/// What follows the dot of a dotted rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Next {
    N(u32),
    T(u32),
    Skip,
    End,
}

#[derive(Debug, Clone)]
pub(crate) struct CompiledRule {
    pub lhs: u32,
    pub rhs: Vec<Sym>,
    pub log_p: f64,
    pub unit: bool,
    /// Its index in the source grammar's rules.
    pub source: usize,
}

/// One entry of R_U for a child nonterminal Y: a nonterminal Z that derives
/// Y through unit rules alone (Z itself included).
#[derive(Debug, Clone, Copy)]
pub(crate) struct UnitLink {
    pub parent: u32,
    /// ln R_U(Z, Y): the summed probability of all unit chains Z ⇒* Y.
    pub log_sum: f64,
    /// ln of the most probable unit chain Z ⇒* Y.
    pub log_best: f64,
}

/// A grammar ready for [`super::earley::EarleyParser`].
#[derive(Debug, Clone)]
pub struct EarleyGrammar {
    pub(crate) names: Vec<String>,
    /// Per nonterminal: the top-level action it belongs to (tracked only).
    pub(crate) action_of: Vec<Option<u32>>,
    pub(crate) actions: Vec<String>,
    pub(crate) terminals: Vec<String>,
    pub(crate) start: u32,
    pub(crate) rules: Vec<CompiledRule>,
    pub(crate) rules_of: Vec<Vec<u32>>,
    /// First dotted-rule id of each rule; rule r with its dot at d is `dotted[r] + d`.
    pub(crate) dotted: Vec<u32>,
    /// Per dotted rule: its rule and what follows the dot.
    pub(crate) dotted_rule: Vec<u32>,
    pub(crate) next: Vec<Next>,
    /// Z → [(Y, ln R_L(Z, Y))] for R_L(Z, Y) > 0.
    pub(crate) left_corner: Vec<Vec<(u32, f64)>>,
    /// Y → the Z with R_U(Z, Y) > 0.
    pub(crate) unit_into: Vec<Vec<UnitLink>>,
    /// R_U in linear space, dense (the EM step needs its entries).
    pub(crate) unit_closure: Vec<Vec<f64>>,
    /// best_hop[Z][Y]: the first nonterminal after Z on the best unit chain to Y.
    pub(crate) best_hop: Vec<Vec<u32>>,
    pub(crate) tracked: bool,
}

impl EarleyGrammar {
    /// Compiles `g`; with `track_actions`, per-action probabilities are
    /// computed (at the cost of copying shared nonterminals per action).
    pub fn new(g: &Scfg, track_actions: bool) -> Result<EarleyGrammar, String> {
        let actions: Vec<String> = g.actions().iter().map(|s| s.to_string()).collect();
        let terminals: Vec<String> = g.terminals().iter().map(|s| s.to_string()).collect();
        let terminal_index: HashMap<&str, u32> = terminals
            .iter()
            .enumerate()
            .map(|(i, t)| (t.as_str(), i as u32))
            .collect();
        let by_lhs = {
            let mut m: HashMap<&str, Vec<usize>> = HashMap::new();
            for (i, r) in g.rules.iter().enumerate() {
                m.entry(r.lhs.as_str()).or_default().push(i);
            }
            m
        };
        let whole = actions.len() == 1 && actions[0] == g.start;
        let tracked = track_actions || whole;
        // Nonterminals as (name, action copy); the start and untracked ones have no copy.
        let mut table = Interner {
            whole,
            ..Interner::default()
        };
        let start = table.intern(&g.start, None);
        let mut rules = Vec::new();
        let mut head = 0;
        while head < table.queue.len() {
            let (name, copy) = table.queue[head].clone();
            head += 1;
            for &source in by_lhs.get(name.as_str()).into_iter().flatten() {
                let r = &g.rules[source];
                let lhs = table.ids[&(name.clone(), copy)];
                let mut rhs = Vec::with_capacity(r.rhs.len());
                for s in &r.rhs {
                    rhs.push(match s {
                        ScfgSymbol::Terminal(t) => Sym::T(terminal_index[t.as_str()]),
                        ScfgSymbol::Skip => Sym::Skip,
                        ScfgSymbol::Nonterminal(n) => {
                            if !by_lhs.contains_key(n.as_str()) {
                                return Err(format!("{n} has no rules"));
                            }
                            let child_copy = if !track_actions || whole {
                                None
                            } else if lhs == start && copy.is_none() {
                                actions.iter().position(|a| a == n).map(|i| i as u32)
                            } else {
                                copy
                            };
                            Sym::N(table.intern(n, child_copy))
                        }
                    });
                }
                rules.push(CompiledRule {
                    lhs,
                    unit: matches!(rhs.as_slice(), [Sym::N(_)]),
                    rhs,
                    log_p: r.probability.ln(),
                    source,
                });
            }
        }
        let Interner {
            names, action_of, ..
        } = table;
        let n = names.len();
        let mut rules_of = vec![Vec::new(); n];
        let mut dotted = Vec::with_capacity(rules.len());
        let mut dotted_rule = Vec::new();
        let mut next = Vec::new();
        for (i, r) in rules.iter().enumerate() {
            rules_of[r.lhs as usize].push(i as u32);
            dotted.push(next.len() as u32);
            for d in 0..=r.rhs.len() {
                dotted_rule.push(i as u32);
                next.push(match r.rhs.get(d) {
                    None => Next::End,
                    Some(Sym::N(z)) => Next::N(*z),
                    Some(Sym::T(t)) => Next::T(*t),
                    Some(Sym::Skip) => Next::Skip,
                });
            }
        }
        // P_L and P_U.
        let mut p_left = vec![vec![0.0; n]; n];
        let mut p_unit = vec![vec![0.0; n]; n];
        for r in &rules {
            if let Some(Sym::N(y)) = r.rhs.first() {
                let p = r.log_p.exp();
                p_left[r.lhs as usize][*y as usize] += p;
                if r.unit {
                    p_unit[r.lhs as usize][*y as usize] += p;
                }
            }
        }
        let r_left = closure(&p_left)
            .ok_or("the grammar's left corners loop with probability 1 (a rule that only ever starts with itself)")?;
        let r_unit = closure(&p_unit)
            .ok_or("the grammar's unit rules loop with probability 1 (A -> B, B -> A, …)")?;
        let reach_left = reachability(&p_left);
        let reach_unit = reachability(&p_unit);
        let left_corner = (0..n)
            .map(|z| {
                (0..n)
                    .filter(|&y| reach_left[z][y] && r_left[z][y] > 0.0)
                    .map(|y| (y as u32, r_left[z][y].ln()))
                    .collect()
            })
            .collect();
        let (best, best_hop) = best_chains(&p_unit);
        let unit_into = (0..n)
            .map(|y| {
                (0..n)
                    .filter(|&z| reach_unit[z][y] && r_unit[z][y] > 0.0)
                    .map(|z| UnitLink {
                        parent: z as u32,
                        log_sum: r_unit[z][y].ln(),
                        log_best: best[z][y],
                    })
                    .collect()
            })
            .collect();
        Ok(EarleyGrammar {
            names,
            action_of,
            actions,
            terminals,
            start,
            rules,
            rules_of,
            dotted,
            dotted_rule,
            next,
            left_corner,
            unit_into,
            unit_closure: r_unit,
            best_hop,
            tracked,
        })
    }

    /// The terminals, in the order an observation vector lists them.
    pub fn terminals(&self) -> &[String] {
        &self.terminals
    }

    /// The top-level actions (see [`Scfg::actions`]).
    pub fn actions(&self) -> &[String] {
        &self.actions
    }

    /// Whether per-action probabilities are computed.
    pub fn tracks_actions(&self) -> bool {
        self.tracked
    }

    /// The number of rules the parser works with (copies included).
    pub fn rule_count(&self) -> usize {
        self.rules.len()
    }

    pub(crate) fn rule_of(&self, dotted: u32) -> &CompiledRule {
        &self.rules[self.dotted_rule[dotted as usize] as usize]
    }

    pub(crate) fn dot_of(&self, dotted: u32) -> usize {
        (dotted - self.dotted[self.dotted_rule[dotted as usize] as usize]) as usize
    }
}

/// Numbers for (nonterminal, action copy) pairs, in the order met.
#[derive(Debug, Default)]
struct Interner {
    ids: HashMap<(String, Option<u32>), u32>,
    names: Vec<String>,
    action_of: Vec<Option<u32>>,
    queue: Vec<(String, Option<u32>)>,
    /// The start symbol is the only action: everything belongs to it.
    whole: bool,
}

impl Interner {
    fn intern(&mut self, name: &str, copy: Option<u32>) -> u32 {
        let key = (name.to_string(), copy);
        if let Some(&id) = self.ids.get(&key) {
            return id;
        }
        let id = self.names.len() as u32;
        self.ids.insert(key.clone(), id);
        self.names.push(name.to_string());
        self.action_of.push(if self.whole { Some(0) } else { copy });
        self.queue.push(key);
        id
    }
}

/// (I − P)⁻¹ by Gauss–Jordan elimination with partial pivoting; `None`
/// when I − P is singular or the inverse has a negative entry (a loop of
/// probability ≥ 1).
pub(crate) fn closure(p: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let n = p.len();
    let mut a: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| if i == j { 1.0 } else { 0.0 } - p[i][j])
                .collect()
        })
        .collect();
    let mut inv: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect();
    for col in 0..n {
        let pivot = (col..n).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if a[pivot][col].abs() < 1e-12 {
            return None;
        }
        a.swap(col, pivot);
        inv.swap(col, pivot);
        let d = a[col][col];
        for j in 0..n {
            a[col][j] /= d;
            inv[col][j] /= d;
        }
        for i in 0..n {
            if i != col && a[i][col] != 0.0 {
                let f = a[i][col];
                for j in 0..n {
                    a[i][j] -= f * a[col][j];
                    inv[i][j] -= f * inv[col][j];
                }
            }
        }
    }
    // Rounding leaves tiny negatives where the true entry is 0.
    for row in &mut inv {
        for v in row.iter_mut() {
            if *v < -1e-9 {
                return None;
            }
            *v = v.max(0.0);
        }
    }
    Some(inv)
}

/// Which entries of the reflexive–transitive closure are structurally non-zero.
#[allow(clippy::needless_range_loop)] // matrix indices read best as indices
fn reachability(p: &[Vec<f64>]) -> Vec<Vec<bool>> {
    let n = p.len();
    let mut reach: Vec<Vec<bool>> = (0..n)
        .map(|i| (0..n).map(|j| i == j || p[i][j] > 0.0).collect())
        .collect();
    for k in 0..n {
        for i in 0..n {
            if reach[i][k] {
                for j in 0..n {
                    if reach[k][j] {
                        reach[i][j] = true;
                    }
                }
            }
        }
    }
    reach
}

/// The most probable unit chain between every two nonterminals (ln, with
/// 0 on the diagonal) and the first hop on it, by Floyd–Warshall in
/// max-product form; loops never help as every loop has probability < 1.
fn best_chains(p_unit: &[Vec<f64>]) -> (Vec<Vec<f64>>, Vec<Vec<u32>>) {
    let n = p_unit.len();
    let mut best = vec![vec![f64::NEG_INFINITY; n]; n];
    let mut hop = vec![vec![u32::MAX; n]; n];
    for i in 0..n {
        best[i][i] = 0.0;
        hop[i][i] = i as u32;
        for j in 0..n {
            if i != j && p_unit[i][j] > 0.0 {
                best[i][j] = p_unit[i][j].ln();
                hop[i][j] = j as u32;
            }
        }
    }
    for k in 0..n {
        for i in 0..n {
            if best[i][k] == f64::NEG_INFINITY {
                continue;
            }
            for j in 0..n {
                let through = best[i][k] + best[k][j];
                if through > best[i][j] {
                    best[i][j] = through;
                    hop[i][j] = hop[i][k];
                }
            }
        }
    }
    (best, hop)
}
