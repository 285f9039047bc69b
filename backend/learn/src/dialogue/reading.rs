//! What the studio believes a demonstration shows: its parse, with the
//! teacher's corrections laid over it ([`Reading`]); the corrections as
//! parser constraints ([`bias`]); the steps at a granularity; and which
//! question to ask next.

use crate::VerbFrame;
use crate::aog::evaluate::{Labelled, frames_match};
use crate::aog::{AndOrGraph, NodeId, NodeKind};
use crate::parse::{ParseResult, ParseTree};
use serde::{Deserialize, Serialize};

/// How strongly a correction steers a re-parse (natural-log units, added per
/// matching node): large against typical step scores (≈ −1), so a parse that
/// honours the corrections wins whenever the graph has one.
pub const CORRECTION_BONUS: f64 = 8.0;

/// What one correction says about the observations `span.0..=span.1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CorrectionKind {
    /// The span is the action `frame` (confirmed, relabelled or named).
    Action,
    /// The span is not the action `frame`.
    NotAction,
    /// The span is one step.
    OneStep,
    /// The span is more than one step.
    SeveralSteps,
}

/// A teacher's correction; stored as a label (see [`Correction::tier`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Correction {
    pub kind: CorrectionKind,
    pub span: (usize, usize),
    pub frame: Option<VerbFrame>,
}

impl Correction {
    pub fn action(frame: VerbFrame, span: (usize, usize)) -> Self {
        Correction {
            kind: CorrectionKind::Action,
            span,
            frame: Some(frame),
        }
    }

    pub fn not_action(frame: VerbFrame, span: (usize, usize)) -> Self {
        Correction {
            kind: CorrectionKind::NotAction,
            span,
            frame: Some(frame),
        }
    }

    pub fn segment(kind: CorrectionKind, span: (usize, usize)) -> Self {
        Correction {
            kind,
            span,
            frame: None,
        }
    }

    /// The label tier: `action`, `not-action` or `segment`.
    pub fn tier(&self) -> &'static str {
        match self.kind {
            CorrectionKind::Action => "action",
            CorrectionKind::NotAction => "not-action",
            CorrectionKind::OneStep | CorrectionKind::SeveralSteps => "segment",
        }
    }

    /// The label value: the frame, or `one-step` / `several-steps`.
    pub fn value(&self) -> String {
        match self.kind {
            CorrectionKind::OneStep => "one-step".into(),
            CorrectionKind::SeveralSteps => "several-steps".into(),
            _ => self
                .frame
                .as_ref()
                .map(ToString::to_string)
                .unwrap_or_default(),
        }
    }

    /// Reads a label back; `None` for other tiers or unreadable values.
    pub fn from_label(tier: &str, value: &str, span: (usize, usize)) -> Option<Correction> {
        match (tier, value) {
            ("action", v) => Some(Correction::action(VerbFrame::parse(v).ok()?, span)),
            ("not-action", v) => Some(Correction::not_action(VerbFrame::parse(v).ok()?, span)),
            ("segment", "one-step") => Some(Correction::segment(CorrectionKind::OneStep, span)),
            ("segment", "several-steps") => {
                Some(Correction::segment(CorrectionKind::SeveralSteps, span))
            }
            _ => None,
        }
    }
}

/// Whether two frames name the same action, either saying less than the other.
pub fn same_action(a: &VerbFrame, b: &VerbFrame) -> bool {
    a == b || frames_match(a, b) || frames_match(b, a)
}

/// The corrections as a parser bias ([`crate::parse::parse_biased`]): a bonus
/// for a node over a span named as the teacher said, a penalty for one the
/// teacher rejected, a bonus for any constituent over a span said to be one
/// step, and a penalty for a terminal over a span said to be several.
pub fn bias<'a>(
    g: &'a AndOrGraph,
    corrections: &'a [Correction],
) -> impl Fn(NodeId, usize, usize) -> f64 + 'a {
    move |id, i, j| {
        let n = g.node(id);
        let mut b = 0.0;
        for c in corrections.iter().filter(|c| c.span == (i, j)) {
            let named = match (&c.frame, n.name()) {
                (Some(f), Some(name)) => same_action(f, name),
                _ => false,
            };
            b += match c.kind {
                CorrectionKind::Action if named => CORRECTION_BONUS,
                CorrectionKind::NotAction if named => -CORRECTION_BONUS,
                CorrectionKind::OneStep => CORRECTION_BONUS / 2.0,
                CorrectionKind::SeveralSteps if n.is_terminal() => -CORRECTION_BONUS,
                _ => 0.0,
            };
        }
        b
    }
}

/// One thing the reading says happened. Its `confidence` is how sure the
/// studio is of what the step was: the parse's per-step fit of the span
/// (`fit`, what the parse panel shows) times the label's share of the node's
/// instances (so an unlabelled node is asked about first); 1 once the
/// teacher confirmed it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Item {
    pub span: (usize, usize),
    /// The graph node (None: a change nothing explains, or a span only the
    /// teacher named).
    pub node: Option<NodeId>,
    pub frame: Option<VerbFrame>,
    pub confidence: f64,
    /// How well the parse fits the span, in (0, 1] (1 for a span only the
    /// teacher named): the same figure the parse itself reports.
    #[serde(default = "full")]
    pub fit: f64,
    /// A primitive step: a terminal, an unexplained change, or a span the
    /// teacher said is one step.
    pub primitive: bool,
    /// A change the graph cannot explain.
    pub unknown: bool,
    pub root: bool,
    /// The teacher has answered for this span.
    pub corrected: bool,
    /// Inside a span the teacher said is one step: not a step of its own.
    pub hidden: bool,
    /// Said to be several steps: never shown as one.
    pub expanded: bool,
}

/// A parse with the corrections laid over it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Reading {
    pub items: Vec<Item>,
    pub partial: bool,
}

/// The granularity of narration and steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Granularity {
    Primitive,
    #[default]
    Intermediate,
    Task,
}

impl Granularity {
    pub fn parse(s: &str) -> Option<Granularity> {
        match s {
            "primitive" => Some(Granularity::Primitive),
            "intermediate" => Some(Granularity::Intermediate),
            "task" => Some(Granularity::Task),
            _ => None,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Granularity::Primitive => "primitive",
            Granularity::Intermediate => "intermediate",
            Granularity::Task => "task",
        }
    }
}

fn full() -> f64 {
    1.0
}

fn collect(g: &AndOrGraph, t: &ParseTree, root: bool, out: &mut Vec<Item>) {
    // An Or-node and the branch it chose over the same span read as one item.
    let mut inner = t;
    let mut frame = t.node.and_then(|n| g.node(n).name().cloned());
    let mut node = t.node;
    while inner
        .node
        .is_some_and(|n| matches!(g.node(n).kind, NodeKind::Or { .. }))
        && inner.children.len() == 1
        && inner.children[0].span == inner.span
        && !(root && inner.node == t.node)
    {
        inner = &inner.children[0];
        if frame.is_none() {
            frame = inner.node.and_then(|n| g.node(n).name().cloned());
            node = inner.node;
        }
    }
    let terminal = inner.node.is_none_or(|n| g.node(n).is_terminal());
    // How sure the label is: the share of the node's instances the teacher
    // called so (0 without a label), times how well the parse fits the span.
    let label_share = node.map_or(0.0, |n| {
        let n = g.node(n);
        let said: usize = n.labels.iter().map(|l| l.count).sum();
        n.labels
            .first()
            .map_or(0.0, |l| l.count as f64 / n.support.max(said).max(1) as f64)
    });
    let fit = inner.confidence.min(t.confidence);
    out.push(Item {
        span: t.span,
        node,
        frame,
        confidence: fit * label_share,
        fit,
        primitive: terminal,
        unknown: inner.node.is_none(),
        root,
        corrected: false,
        hidden: false,
        expanded: false,
    });
    for c in &inner.children {
        collect(g, c, false, out);
    }
}

impl Reading {
    /// The parse's items with `corrections` applied in order.
    pub fn new(g: &AndOrGraph, parse: &ParseResult, corrections: &[Correction]) -> Reading {
        let mut items = Vec::new();
        for t in &parse.trees {
            collect(g, t, !parse.partial, &mut items);
        }
        let mut r = Reading {
            items,
            partial: parse.partial,
        };
        for c in corrections {
            r.apply(c);
        }
        // Reading order: by start, longer spans (and the root) first.
        r.items
            .sort_by_key(|i| (i.span.0, std::cmp::Reverse(i.span.1), !i.root));
        r
    }

    fn apply(&mut self, c: &Correction) {
        let at: Vec<usize> = (0..self.items.len())
            .filter(|&k| self.items[k].span == c.span)
            .collect();
        match c.kind {
            CorrectionKind::Action => {
                // Prefer a non-root item; a span only the teacher named is added.
                let k = at
                    .iter()
                    .copied()
                    .find(|&k| !self.items[k].root)
                    .or(at.first().copied());
                match k {
                    Some(k) => {
                        let it = &mut self.items[k];
                        it.frame = c.frame.clone();
                        it.corrected = true;
                        it.confidence = 1.0;
                    }
                    None => self.items.push(Item {
                        span: c.span,
                        node: None,
                        frame: c.frame.clone(),
                        confidence: 1.0,
                        fit: 1.0,
                        primitive: c.span.1 == c.span.0 + 1,
                        unknown: false,
                        root: false,
                        corrected: true,
                        hidden: false,
                        expanded: false,
                    }),
                }
            }
            CorrectionKind::NotAction => {
                for k in at {
                    let it = &mut self.items[k];
                    if let (Some(f), Some(g)) = (&it.frame, &c.frame)
                        && same_action(f, g)
                    {
                        it.frame = None;
                    }
                    it.corrected = true;
                }
            }
            CorrectionKind::SeveralSteps => {
                for k in at {
                    let it = &mut self.items[k];
                    it.frame = None;
                    it.corrected = true;
                    it.expanded = true;
                }
            }
            CorrectionKind::OneStep => {
                // The parts' labels, before they are hidden: the merged step
                // is named from them.
                let named = merged_name(self.visible(), c.span);
                for it in self.items.iter_mut() {
                    let inside = it.span.0 >= c.span.0 && it.span.1 <= c.span.1;
                    if inside && it.span != c.span {
                        it.hidden = true;
                    }
                }
                let k = match at.iter().copied().find(|&k| !self.items[k].root) {
                    Some(k) => {
                        let it = &mut self.items[k];
                        it.primitive = true;
                        it.expanded = false;
                        k
                    }
                    None => {
                        self.items.push(Item {
                            span: c.span,
                            node: None,
                            frame: None,
                            confidence: 1.0,
                            fit: 1.0,
                            primitive: true,
                            unknown: false,
                            root: false,
                            corrected: true,
                            hidden: false,
                            expanded: false,
                        });
                        self.items.len() - 1
                    }
                };
                let it = &mut self.items[k];
                match (&it.frame, named) {
                    // Parts that were all one action: the step is that action.
                    (_, MergedName::One(f)) => {
                        it.frame = Some(f);
                        it.corrected = true;
                    }
                    // Else the span's own label, if the parse gave it one.
                    (Some(_), _) => it.corrected = true,
                    // Parts that were different actions: the longest one's
                    // name, to be asked about (the teacher said where the
                    // step is, not what it was).
                    (None, MergedName::Several(f)) => {
                        it.frame = Some(f);
                        it.corrected = false;
                        it.confidence = 0.0;
                    }
                    (None, MergedName::None) => it.corrected = true,
                }
            }
        }
    }

    fn visible(&self) -> impl Iterator<Item = &Item> {
        self.items.iter().filter(|i| !i.hidden)
    }

    /// The primitive steps' frames in order (unlabelled ones say nothing),
    /// as [`crate::aog::evaluate::primitive_labels`] reads a parse.
    pub fn primitive_labels(&self) -> Vec<VerbFrame> {
        self.steps(Granularity::Primitive)
            .into_iter()
            .filter_map(|i| i.frame.clone())
            .collect()
    }

    /// Labelled spans of more than one change, each once, as
    /// [`crate::aog::evaluate::complex_labels`] reads a parse.
    pub fn complex_labels(&self) -> Vec<Labelled> {
        let mut out: Vec<Labelled> = Vec::new();
        for i in self.visible() {
            if let Some(f) = &i.frame
                && i.span.1 >= i.span.0 + 2
                && !out.iter().any(|(g, s)| *s == i.span && g == f)
            {
                out.push((f.clone(), i.span));
            }
        }
        out
    }

    /// The steps at a granularity, in order: primitive steps; the largest
    /// labelled actions with primitive steps between them; or the whole task.
    pub fn steps(&self, granularity: Granularity) -> Vec<&Item> {
        // `items` is in reading order (see `new`).
        let items: Vec<&Item> = self.visible().collect();
        match granularity {
            Granularity::Primitive => items.into_iter().filter(|i| i.primitive).collect(),
            Granularity::Task => {
                let roots: Vec<&Item> = items.iter().copied().filter(|i| i.root).collect();
                if roots.is_empty() {
                    tile(&items, |i| !i.expanded)
                } else {
                    roots
                }
            }
            Granularity::Intermediate => tile(&items, |i| {
                !i.root && !i.expanded && (i.primitive || i.frame.is_some())
            }),
        }
    }

    /// The studio's next question: the least confident of `steps` (the list
    /// the teacher sees) not yet answered, skipping spans in `asked`, items at
    /// or above `threshold`, and any step the parse reads over the whole
    /// demonstration (the root's span: a question about a step never
    /// relabels the task; one the teacher made a single step is asked).
    pub fn next_step_question<'a>(
        &self,
        steps: &[&'a Item],
        asked: &[(usize, usize)],
        threshold: f64,
    ) -> Option<&'a Item> {
        let roots: Vec<(usize, usize)> = self
            .items
            .iter()
            .filter(|i| i.root)
            .map(|i| i.span)
            .collect();
        steps
            .iter()
            .copied()
            .filter(|i| {
                // The parse's reading of the whole demonstration, not a step
                // the teacher made of it.
                let whole = roots.contains(&i.span) && !i.primitive;
                !i.root
                    && !whole
                    && !i.corrected
                    && !i.expanded
                    && i.confidence < threshold
                    && !asked.contains(&i.span)
            })
            .min_by(|a, b| {
                a.confidence
                    .total_cmp(&b.confidence)
                    .then(a.span.cmp(&b.span))
            })
    }

    /// The next question: the least confident item not yet answered (or, with
    /// `order`, the first of those in that order), skipping spans in `asked`
    /// and items at or above `threshold`.
    pub fn next_question(
        &self,
        asked: &[(usize, usize)],
        threshold: f64,
        order: Option<&dyn Fn(&Item) -> u64>,
    ) -> Option<&Item> {
        let open = self.visible().filter(|i| {
            !i.root
                && !i.corrected
                && !i.expanded
                && i.confidence < threshold
                && !asked.contains(&i.span)
        });
        match order {
            Some(key) => open.min_by_key(|i| (key(i), i.span)),
            None => open.min_by(|a, b| {
                a.confidence
                    .total_cmp(&b.confidence)
                    .then(a.span.cmp(&b.span))
            }),
        }
    }
}

/// What the parts of a merged span were called.
enum MergedName {
    /// No part had a label.
    None,
    /// Every labelled part was this one action.
    One(VerbFrame),
    /// Several actions; the one over the most states.
    Several(VerbFrame),
}

/// The name a span the teacher merged takes from the labelled items inside
/// it (the span itself excluded).
fn merged_name<'a>(items: impl Iterator<Item = &'a Item>, span: (usize, usize)) -> MergedName {
    let mut parts: Vec<&Item> = items
        .filter(|i| i.span.0 >= span.0 && i.span.1 <= span.1 && i.span != span && !i.root)
        .filter(|i| i.frame.is_some())
        .collect();
    // The longest first; among equals, the earliest.
    parts.sort_by_key(|i| (std::cmp::Reverse(i.span.1 - i.span.0), i.span.0));
    let Some(first) = parts.first().and_then(|i| i.frame.clone()) else {
        return MergedName::None;
    };
    if parts
        .iter()
        .all(|i| i.frame.as_ref().is_some_and(|f| same_action(f, &first)))
    {
        MergedName::One(first)
    } else {
        MergedName::Several(first)
    }
}

/// A left-to-right tiling: at each position the longest item `keep` allows,
/// else the longest primitive one.
fn tile<'a>(items: &[&'a Item], keep: impl Fn(&Item) -> bool) -> Vec<&'a Item> {
    let end = items.iter().map(|i| i.span.1).max().unwrap_or(0);
    let mut out = Vec::new();
    let mut p = items.iter().map(|i| i.span.0).min().unwrap_or(0);
    while p < end {
        let pick = items
            .iter()
            .filter(|i| i.span.0 == p && i.span.1 > p)
            .find(|i| keep(i))
            .or_else(|| items.iter().find(|i| i.span.0 == p && i.primitive));
        match pick {
            Some(i) => {
                out.push(*i);
                p = i.span.1;
            }
            None => p += 1,
        }
    }
    out
}
