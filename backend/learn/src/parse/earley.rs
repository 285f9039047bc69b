//! Stolcke's probabilistic Earley parser (Stolcke 1995, "An efficient
//! probabilistic context-free parsing algorithm that computes prefix
//! probabilities") over uncertain input, as the box-handling paper uses it
//! (its §III-D; Ivanov & Bobick's scanning): each time step carries a
//! probability for every terminal, and scanning multiplies a state's
//! probabilities by the probability of the terminal it expects. A token
//! string is the special case with probability 1 for the token seen.
//!
//! Each chart state `k: X → λ . μ` at position i carries, in natural logs,
//! - the forward probability α: the total probability of derivations of the
//!   input up to i that pass through the state (summing α over the states
//!   that scanned step i gives the prefix probability of the input so far);
//! - the inner probability γ: the probability that λ derives the input
//!   between k and i;
//! - the Viterbi probability: the best single derivation of that stretch,
//!   with a back-pointer to it.
//!
//! Prediction uses the left-corner closure R_L and completion the unit
//! closure R_U ([`EarleyGrammar`]), so left recursion (`AOBJ -> AOBJ aobj`)
//! and unit cycles are summed exactly; complete states of unit rules are
//! not propagated, as R_U already counts their chains. Complete states are
//! completed in order of decreasing start position, so a state's inner
//! probability is final before it is used.
//!
//! `SKIP` absorbs any one observation with weight 1: its cost is its rule's
//! probability alone. The parser is incremental: [`EarleyParser::push`]
//! takes one time step and returns the prefix probability of the whole
//! grammar and of every top-level action, so recognition can be shown while
//! a demonstration plays.

use super::earley_grammar::{EarleyGrammar, Next, Sym};
use serde::{Deserialize, Serialize};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

type StateIndex = HashMap<u64, u32, foldhash::fast::FixedState>;

/// One time step of input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step<'a> {
    /// A token: the index of a terminal of the grammar, or `None` for a
    /// symbol the grammar does not know (only `SKIP` can absorb it).
    Token(Option<u32>),
    /// A probability (in [0, 1]) for every terminal, in
    /// [`EarleyGrammar::terminals`] order.
    Weights(&'a [f64]),
}

/// Back-pointer of a state's best derivation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Back {
    Predicted,
    /// Scanned from `pred` in the previous column.
    Scan {
        pred: u32,
    },
    /// Completed: `pred` in the column where `child` (in this column) starts.
    Complete {
        pred: u32,
        child: u32,
    },
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct State {
    pub dotted: u32,
    pub origin: u32,
    pub alpha: f64,
    pub gamma: f64,
    pub viterbi: f64,
    pub back: Back,
}

#[derive(Debug, Clone, Default)]
pub(crate) struct Column {
    pub states: Vec<State>,
    index: StateIndex,
    /// (Z, state) for every state with the nonterminal Z after its dot, sorted.
    waiting: Vec<(u32, u32)>,
}

impl Column {
    fn waiting_on(&self, z: u32) -> impl Iterator<Item = u32> + '_ {
        let from = self.waiting.partition_point(|&(n, _)| n < z);
        self.waiting[from..]
            .iter()
            .take_while(move |&&(n, _)| n == z)
            .map(|&(_, s)| s)
    }
}

/// A completion the EM step replays backwards: `result` (this column) from
/// `pred` (the column `child` starts in) and `child` (this column).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Edge {
    pub result: u32,
    pub pred: u32,
    pub child: u32,
    pub log_unit: f64,
}

/// What one time step changed: the prefix probabilities so far (ln).
#[derive(Debug, Clone, PartialEq)]
pub struct StepPrefix {
    /// ln P(grammar ⇒* the input so far …).
    pub total: f64,
    /// The same per top-level action (empty when actions are not tracked).
    pub by_action: Vec<f64>,
}

/// A node of the Viterbi tree: a grammar symbol over the time steps
/// `start..end`; leaves are terminals (or `SKIP`) over one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ScfgTree {
    pub label: String,
    pub start: usize,
    pub end: usize,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    #[cfg_attr(feature = "openapi", schema(no_recursion))]
    pub children: Vec<ScfgTree>,
}

impl ScfgTree {
    /// The leaves' labels in order.
    pub fn leaves(&self) -> Vec<&str> {
        let mut out = Vec::new();
        let mut stack = vec![self];
        while let Some(node) = stack.pop() {
            if node.children.is_empty() {
                out.push(node.label.as_str());
            } else {
                stack.extend(node.children.iter().rev());
            }
        }
        out
    }

    /// NLTK's bracketed form: `(BEGIN (DROP (AOBJ aobj) …))`.
    pub fn bracketed(&self) -> String {
        if self.children.is_empty() {
            return self.label.clone();
        }
        let inner: Vec<String> = self.children.iter().map(ScfgTree::bracketed).collect();
        format!("({} {})", self.label, inner.join(" "))
    }
}

/// One top-level action's share of the parse (ln; `None`: no parse).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ActionScore {
    pub action: String,
    #[cfg_attr(feature = "openapi", schema(required))]
    pub inside_logprob: Option<f64>,
    #[cfg_attr(feature = "openapi", schema(required))]
    pub viterbi_logprob: Option<f64>,
}

/// The parse of a whole input.
#[derive(Debug, Clone, PartialEq)]
pub struct EarleyParse {
    pub steps: usize,
    /// ln of the total probability of the input (`None`: it has no parse).
    pub inside_logprob: Option<f64>,
    /// ln of the most probable derivation's probability.
    pub viterbi_logprob: Option<f64>,
    /// The most probable derivation.
    pub tree: Option<ScfgTree>,
    /// The top-level action of the most probable derivation.
    pub action: Option<String>,
    /// Per action (tracked grammars only), in [`EarleyGrammar::actions`] order.
    pub actions: Vec<ActionScore>,
    /// After each step.
    pub prefix: Vec<StepPrefix>,
}

/// When a parse counts as recognising its action. The paper fails a
/// demonstration ("X") when its probability is extremely low; it gives no
/// number, so the default here is stated per step, not tuned: a
/// demonstration is not recognised when its best derivation explains the
/// average time step with less than e⁻³ ≈ 1/20.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RecognitionConfig {
    /// The least mean ln probability per time step of the Viterbi derivation (default −3).
    pub min_logprob_per_step: f64,
}

impl Default for RecognitionConfig {
    fn default() -> Self {
        RecognitionConfig {
            min_logprob_per_step: -3.0,
        }
    }
}

impl EarleyParse {
    /// Whether the best derivation is probable enough to name the action.
    pub fn recognised(&self, config: &RecognitionConfig) -> bool {
        match self.viterbi_logprob {
            Some(v) if self.steps > 0 => v / self.steps as f64 >= config.min_logprob_per_step,
            _ => false,
        }
    }

    /// The terminal the best derivation reads at each step (`SKIP` where the
    /// wildcard absorbed it): the paper's "parsed action sequence".
    pub fn path(&self) -> Vec<String> {
        self.tree
            .as_ref()
            .map(|t| t.leaves().into_iter().map(str::to_string).collect())
            .unwrap_or_default()
    }
}

/// ln(eᵃ + eᵇ) without overflow.
pub(crate) fn log_add(a: f64, b: f64) -> f64 {
    if a == f64::NEG_INFINITY {
        return b;
    }
    if b == f64::NEG_INFINITY {
        return a;
    }
    let (hi, lo) = if a > b { (a, b) } else { (b, a) };
    hi + (lo - hi).exp().ln_1p()
}

fn key(dotted: u32, origin: u32) -> u64 {
    (u64::from(dotted) << 32) | u64::from(origin)
}

/// The incremental parser: one column per position, the first holding the
/// predictions from the start symbol.
#[derive(Debug, Clone)]
pub struct EarleyParser<'g> {
    g: &'g EarleyGrammar,
    pub(crate) columns: Vec<Column>,
    prefix: Vec<StepPrefix>,
    /// Completions per column, kept when estimating rule probabilities.
    pub(crate) tape: Option<Vec<Vec<Edge>>>,
    /// Scratch: summed forward probability per nonterminal after a dot.
    scratch: Vec<f64>,
    scratch_touched: Vec<u32>,
}

impl<'g> EarleyParser<'g> {
    pub fn new(g: &'g EarleyGrammar) -> EarleyParser<'g> {
        let mut parser = EarleyParser {
            g,
            columns: vec![Column::default()],
            prefix: Vec::new(),
            tape: None,
            scratch: vec![f64::NEG_INFINITY; g.names.len()],
            scratch_touched: Vec::new(),
        };
        parser.predict(0, true);
        parser
    }

    /// A parser that records its completions for [`super::earley_em`].
    pub(crate) fn recording(g: &'g EarleyGrammar) -> EarleyParser<'g> {
        let mut parser = EarleyParser::new(g);
        parser.tape = Some(vec![Vec::new()]);
        parser
    }

    /// Steps read so far.
    pub fn len(&self) -> usize {
        self.columns.len() - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Reads one time step: scanning, completion, prediction.
    pub fn push(&mut self, step: Step<'_>) -> StepPrefix {
        let i = self.columns.len() - 1;
        let g = self.g;
        let mut column = Column::default();
        let mut heap: BinaryHeap<(u32, Reverse<u32>)> = BinaryHeap::new();
        let mut total = f64::NEG_INFINITY;
        let mut by_action = vec![f64::NEG_INFINITY; if g.tracked { g.actions.len() } else { 0 }];
        for (s, state) in self.columns[i].states.iter().enumerate() {
            let weight = match (g.next[state.dotted as usize], step) {
                (Next::Skip, _) => 1.0,
                (Next::T(a), Step::Token(t)) => {
                    if t == Some(a) {
                        1.0
                    } else {
                        0.0
                    }
                }
                (Next::T(a), Step::Weights(w)) => w.get(a as usize).copied().unwrap_or(0.0),
                _ => continue,
            };
            if weight <= 0.0 || weight.is_nan() {
                continue;
            }
            let lw = weight.ln();
            let scanned = State {
                dotted: state.dotted + 1,
                origin: state.origin,
                alpha: state.alpha + lw,
                gamma: state.gamma + lw,
                viterbi: state.viterbi + lw,
                back: Back::Scan { pred: s as u32 },
            };
            total = log_add(total, scanned.alpha);
            if g.tracked {
                let lhs = g.rule_of(scanned.dotted).lhs as usize;
                if let Some(a) = g.action_of[lhs] {
                    by_action[a as usize] = log_add(by_action[a as usize], scanned.alpha);
                }
            }
            let at = column.states.len() as u32;
            column.index.insert(key(scanned.dotted, scanned.origin), at);
            if g.next[scanned.dotted as usize] == Next::End {
                heap.push((scanned.origin, Reverse(at)));
            }
            column.states.push(scanned);
        }
        self.columns.push(column);
        if let Some(tape) = &mut self.tape {
            tape.push(Vec::new());
        }
        self.complete(i + 1, heap);
        self.predict(i + 1, false);
        let prefix = StepPrefix { total, by_action };
        self.prefix.push(prefix.clone());
        prefix
    }

    /// Completion in column j: every complete non-unit state, latest start
    /// first, advances the states waiting for its left-hand side (or for a
    /// nonterminal that reaches it by unit rules).
    fn complete(&mut self, j: usize, mut heap: BinaryHeap<(u32, Reverse<u32>)>) {
        let g = self.g;
        let (before, rest) = self.columns.split_at_mut(j);
        let column = &mut rest[0];
        let mut tape = self.tape.as_mut().map(|t| &mut t[j]);
        while let Some((k, Reverse(c))) = heap.pop() {
            let child = column.states[c as usize];
            let y = g.rule_of(child.dotted).lhs;
            let from = &before[k as usize];
            for link in &g.unit_into[y as usize] {
                for p in from.waiting_on(link.parent) {
                    let pred = from.states[p as usize];
                    let dotted = pred.dotted + 1;
                    let rule = g.rule_of(dotted);
                    let complete = g.next[dotted as usize] == Next::End;
                    if complete && rule.unit {
                        continue;
                    }
                    let alpha = pred.alpha + link.log_sum + child.gamma;
                    let gamma = pred.gamma + link.log_sum + child.gamma;
                    let viterbi = pred.viterbi + link.log_best + child.viterbi;
                    let back = Back::Complete { pred: p, child: c };
                    let at = match column.index.get(&key(dotted, pred.origin)) {
                        Some(&at) => {
                            let s = &mut column.states[at as usize];
                            s.alpha = log_add(s.alpha, alpha);
                            s.gamma = log_add(s.gamma, gamma);
                            if viterbi > s.viterbi {
                                s.viterbi = viterbi;
                                s.back = back;
                            }
                            at
                        }
                        None => {
                            let at = column.states.len() as u32;
                            column.index.insert(key(dotted, pred.origin), at);
                            column.states.push(State {
                                dotted,
                                origin: pred.origin,
                                alpha,
                                gamma,
                                viterbi,
                                back,
                            });
                            if complete {
                                heap.push((pred.origin, Reverse(at)));
                            }
                            at
                        }
                    };
                    if let Some(tape) = tape.as_deref_mut() {
                        tape.push(Edge {
                            result: at,
                            pred: p,
                            child: c,
                            log_unit: link.log_sum,
                        });
                    }
                }
            }
        }
    }

    /// Prediction in column i with R_L: the forward probability of every
    /// non-predicted state waiting for Z flows to each Y that Z reaches by
    /// left corners, and from Y into its rules. At position 0 the start
    /// symbol is predicted with probability 1.
    fn predict(&mut self, i: usize, initial: bool) {
        let g = self.g;
        let column = &mut self.columns[i];
        let waiting_for = &mut self.scratch;
        let touched = &mut self.scratch_touched;
        touched.clear();
        if initial {
            waiting_for[g.start as usize] = 0.0;
            touched.push(g.start);
        }
        for state in &column.states {
            if let Next::N(z) = g.next[state.dotted as usize] {
                let slot = &mut waiting_for[z as usize];
                if *slot == f64::NEG_INFINITY {
                    touched.push(z);
                }
                *slot = log_add(*slot, state.alpha);
            }
        }
        // Y → Σ_Z α(Z) R_L(Z, Y)
        let mut flow: HashMap<u32, f64, foldhash::fast::FixedState> = HashMap::default();
        for &z in touched.iter() {
            let a = waiting_for[z as usize];
            waiting_for[z as usize] = f64::NEG_INFINITY;
            for &(y, l) in &g.left_corner[z as usize] {
                let e = flow.entry(y).or_insert(f64::NEG_INFINITY);
                *e = log_add(*e, a + l);
            }
        }
        let mut flow: Vec<(u32, f64)> = flow.into_iter().collect();
        flow.sort_unstable_by_key(|&(y, _)| y);
        for (y, a) in flow {
            for &r in &g.rules_of[y as usize] {
                let rule = &g.rules[r as usize];
                if rule.log_p == f64::NEG_INFINITY {
                    continue;
                }
                let dotted = g.dotted[r as usize];
                let at = column.states.len() as u32;
                column.index.insert(key(dotted, i as u32), at);
                column.states.push(State {
                    dotted,
                    origin: i as u32,
                    alpha: a + rule.log_p,
                    gamma: rule.log_p,
                    viterbi: rule.log_p,
                    back: Back::Predicted,
                });
            }
        }
        column.waiting = column
            .states
            .iter()
            .enumerate()
            .filter_map(|(s, st)| match g.next[st.dotted as usize] {
                Next::N(z) => Some((z, s as u32)),
                _ => None,
            })
            .collect();
        column.waiting.sort_unstable();
    }

    /// The complete states that finish a parse of the whole input so far:
    /// (state, the R_U link from the start symbol to its left-hand side).
    pub(crate) fn finals(&self) -> Vec<(u32, f64, f64)> {
        let g = self.g;
        let n = self.columns.len() - 1;
        let column = &self.columns[n];
        let mut out = Vec::new();
        if n == 0 {
            return out;
        }
        for (s, state) in column.states.iter().enumerate() {
            if state.origin != 0 || g.next[state.dotted as usize] != Next::End {
                continue;
            }
            let y = g.rule_of(state.dotted).lhs;
            if let Some(link) = g.unit_into[y as usize].iter().find(|l| l.parent == g.start) {
                out.push((s as u32, link.log_sum, link.log_best));
            }
        }
        out
    }

    /// The parse of everything read so far.
    pub fn finish(&self) -> EarleyParse {
        let g = self.g;
        let n = self.columns.len() - 1;
        let column = &self.columns[n];
        let mut inside = f64::NEG_INFINITY;
        let mut best: Option<(f64, u32)> = None;
        let mut by_action: Vec<(f64, f64)> = vec![
            (f64::NEG_INFINITY, f64::NEG_INFINITY);
            if g.tracked { g.actions.len() } else { 0 }
        ];
        for (s, log_sum, log_best) in self.finals() {
            let state = column.states[s as usize];
            let total = state.gamma + log_sum;
            let v = state.viterbi + log_best;
            inside = log_add(inside, total);
            if best.is_none_or(|(b, _)| v > b) {
                best = Some((v, s));
            }
            let y = g.rule_of(state.dotted).lhs as usize;
            if let Some(a) = g.action_of[y].filter(|_| g.tracked) {
                let e = &mut by_action[a as usize];
                e.0 = log_add(e.0, total);
                e.1 = e.1.max(v);
            }
        }
        let finite = |x: f64| (x > f64::NEG_INFINITY).then_some(x);
        let tree = best.map(|(_, s)| {
            let y = g.rule_of(column.states[s as usize].dotted).lhs;
            self.chain(g.start, y, 0, n, self.subtree(n, s))
        });
        let action = tree.as_ref().map(|t| {
            if g.actions.len() == 1 && g.actions[0] == g.names[g.start as usize] {
                t.label.clone()
            } else {
                t.children
                    .first()
                    .map(|c| c.label.clone())
                    .unwrap_or_else(|| t.label.clone())
            }
        });
        EarleyParse {
            steps: n,
            inside_logprob: finite(inside),
            viterbi_logprob: best.map(|(v, _)| v),
            tree,
            action,
            actions: g
                .actions
                .iter()
                .zip(&by_action)
                .map(|(a, &(i, v))| ActionScore {
                    action: a.clone(),
                    inside_logprob: finite(i),
                    viterbi_logprob: finite(v),
                })
                .collect(),
            prefix: self.prefix.clone(),
        }
    }

    /// The node of `state` (column j) with the children its back-pointers name.
    fn subtree(&self, j: usize, s: u32) -> ScfgTree {
        let g = self.g;
        let state = self.columns[j].states[s as usize];
        let rule = g.rule_of(state.dotted);
        let mut children = Vec::with_capacity(rule.rhs.len());
        let (mut col, mut at) = (j, s);
        loop {
            let st = self.columns[col].states[at as usize];
            let dot = g.dot_of(st.dotted);
            if dot == 0 {
                break;
            }
            match st.back {
                Back::Scan { pred } => {
                    let label = match rule.rhs[dot - 1] {
                        Sym::T(t) => g.terminals[t as usize].clone(),
                        _ => crate::grammar::scfg::SKIP.to_string(),
                    };
                    children.push(ScfgTree {
                        label,
                        start: col - 1,
                        end: col,
                        children: Vec::new(),
                    });
                    (col, at) = (col - 1, pred);
                }
                Back::Complete { pred, child } => {
                    let c = self.columns[col].states[child as usize];
                    let Sym::N(z) = rule.rhs[dot - 1] else {
                        unreachable!("a completed state has a nonterminal before its dot")
                    };
                    let y = g.rule_of(c.dotted).lhs;
                    let inner = self.subtree(col, child);
                    children.push(self.chain(z, y, c.origin as usize, col, inner));
                    (col, at) = (c.origin as usize, pred);
                }
                Back::Predicted => break,
            }
        }
        children.reverse();
        ScfgTree {
            label: g.names[rule.lhs as usize].clone(),
            start: state.origin as usize,
            end: j,
            children,
        }
    }

    /// Wraps `inner` (a node of Y) in the best unit chain Z ⇒* Y.
    fn chain(&self, z: u32, y: u32, start: usize, end: usize, inner: ScfgTree) -> ScfgTree {
        let g = self.g;
        let mut hops = vec![z];
        let mut at = z;
        while at != y {
            at = g.best_hop[at as usize][y as usize];
            if at == u32::MAX {
                break;
            }
            hops.push(at);
        }
        hops.pop();
        hops.iter().rev().fold(inner, |node, &x| ScfgTree {
            label: g.names[x as usize].clone(),
            start,
            end,
            children: vec![node],
        })
    }
}

/// Parses a whole input.
pub fn parse_steps<'a>(
    g: &EarleyGrammar,
    steps: impl IntoIterator<Item = Step<'a>>,
) -> EarleyParse {
    let mut parser = EarleyParser::new(g);
    for step in steps {
        parser.push(step);
    }
    parser.finish()
}

/// Parses a token string; tokens the grammar does not know can only be skipped.
pub fn parse_tokens(g: &EarleyGrammar, tokens: &[&str]) -> EarleyParse {
    let ids: Vec<Option<u32>> = tokens.iter().map(|t| g.terminal(t)).collect();
    parse_steps(g, ids.into_iter().map(Step::Token))
}

/// Parses per-step terminal probabilities (rows in [`EarleyGrammar::terminals`] order).
pub fn parse_weights(g: &EarleyGrammar, rows: &[Vec<f64>]) -> EarleyParse {
    parse_steps(g, rows.iter().map(|r| Step::Weights(r)))
}

impl EarleyGrammar {
    /// The index of a terminal by name.
    pub fn terminal(&self, name: &str) -> Option<u32> {
        self.terminals
            .iter()
            .position(|t| t == name)
            .map(|i| i as u32)
    }
}
