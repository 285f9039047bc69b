//! ELAN annotation documents (`.eaf`, EAF 2.x and 3.0). Time slots are read
//! in milliseconds; a slot without a TIME_VALUE gets its time by linear
//! interpolation between the nearest valued slots before and after it in the
//! TIME_ORDER, as ELAN places unaligned slots. Alignable annotations take
//! their slots' times; reference annotations take the times of the
//! annotation they refer to, and a symbolic subdivision (several references
//! to one parent, chained by PREVIOUS_ANNOTATION) shares the parent's
//! interval out equally, in chain order. Tiers keep their PARENT_REF and
//! their linguistic type's constraint. Tiers the header marks as derived
//! (a `taskstudio:derived-tier` property, as our export writes for parse
//! levels) are left out. No DTD is accepted (roxmltree refuses one), so no
//! entity can expand or reach outside the file; the nesting depth is
//! measured ([`xml_depth`](super::xml_depth)) before roxmltree, which
//! recurses, parses the text. Reading is linear in the file's size.

use super::xml_depth::{self, MAX_XML_DEPTH};
use super::{Segment, Tier, TranscriptError, check_time};
use crate::export::documents::DERIVED_TIER_PROPERTY;
use roxmltree::{Document, Node, ParsingOptions};
use std::collections::{HashMap, VecDeque};

/// The most XML nodes (elements, runs of text, comments, processing
/// instructions) a document may have; roxmltree stops reading past it. A
/// 1.9 MB ELAN file has about 75,000, so a real file of
/// [`MAX_TRANSCRIPT_BYTES`](super::MAX_TRANSCRIPT_BYTES) stays well under.
pub const MAX_XML_NODES: u32 = 1 << 21;

/// The line of a node: binary search over the offsets of the text's line
/// breaks, counted once (roxmltree's `text_pos_at` rescans the text on
/// every call), giving the same row it does.
struct Lines(Vec<usize>);

impl Lines {
    fn new(text: &str) -> Lines {
        Lines(
            text.bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'\n')
                .map(|(i, _)| i)
                .collect(),
        )
    }

    fn of(&self, node: Node) -> usize {
        let at = node.range().start;
        1 + self.0.partition_point(|&n| n < at)
    }
}

fn attr<'a>(lines: &Lines, node: Node<'a, '_>, name: &str) -> Result<&'a str, TranscriptError> {
    node.attribute(name).ok_or_else(|| {
        TranscriptError::at(
            lines.of(node),
            format!("<{}> has no {name} attribute", node.tag_name().name()),
        )
    })
}

fn child<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(name))
}

/// Slot id → ms, interpolating the slots without a value.
fn time_slots(lines: &Lines, root: Node) -> Result<HashMap<String, i64>, TranscriptError> {
    let mut slots: Vec<(String, Option<i64>, usize)> = Vec::new();
    if let Some(order) = child(root, "TIME_ORDER") {
        for slot in order.children().filter(|c| c.has_tag_name("TIME_SLOT")) {
            let line = lines.of(slot);
            let id = attr(lines, slot, "TIME_SLOT_ID")?.to_string();
            let value = match slot.attribute("TIME_VALUE") {
                Some(v) => {
                    let ms = v.trim().parse::<i64>().map_err(|_| {
                        TranscriptError::at(
                            line,
                            format!("TIME_VALUE {v:?} is not a whole number of ms"),
                        )
                    })?;
                    Some(check_time(ms.into(), line, &format!("TIME_VALUE {v:?}"))?)
                }
                None => None,
            };
            slots.push((id, value, line));
        }
    }
    let known: Vec<(usize, i64)> = slots
        .iter()
        .enumerate()
        .filter_map(|(i, s)| s.1.map(|v| (i, v)))
        .collect();
    // ELAN keeps the TIME_ORDER sorted; a slot earlier than the one before
    // it means a broken (or hand-edited) file, not a time to trust.
    for pair in known.windows(2) {
        let ((_, before), (i, after)) = (pair[0], pair[1]);
        if after < before {
            let (id, _, line) = &slots[i];
            return Err(TranscriptError::at(
                *line,
                format!(
                    "time slot {id} ({after} ms) comes after a slot at {before} ms: the TIME_ORDER is out of order"
                ),
            ));
        }
    }
    let mut out = HashMap::with_capacity(slots.len());
    // known[next] is the first valued slot after the current one, so one
    // pass finds the valued neighbours of every slot without a value.
    let mut next = 0;
    for (i, (id, value, line)) in slots.iter().enumerate() {
        while known.get(next).is_some_and(|k| k.0 <= i) {
            next += 1;
        }
        let ms = match value {
            Some(v) => *v,
            None => {
                let before = next.checked_sub(1).map(|k| &known[k]);
                let after = known.get(next);
                match (before, after) {
                    // Both within ±MAX_TIME_MS, so neither the difference
                    // nor the result can overflow.
                    (Some(&(a, ta)), Some(&(b, tb))) => {
                        ta + ((tb - ta) as f64 * (i - a) as f64 / (b - a) as f64).round() as i64
                    }
                    (Some(&(_, t)), None) | (None, Some(&(_, t))) => t,
                    (None, None) => {
                        return Err(TranscriptError::at(*line, "no time slot has a TIME_VALUE"));
                    }
                }
            }
        };
        out.insert(id.clone(), ms);
    }
    Ok(out)
}

/// A reference annotation waiting for its parent's times.
struct Reference {
    tier: usize,
    id: String,
    parent: String,
    previous: Option<String>,
    text: String,
    line: usize,
}

/// Reads the tiers of an EAF document.
pub fn parse(text: &str) -> Result<Vec<Tier>, TranscriptError> {
    // roxmltree recurses once per level of nesting: measure it first.
    xml_depth::max_depth(text, MAX_XML_DEPTH)?;
    let options = ParsingOptions {
        allow_dtd: false,
        nodes_limit: MAX_XML_NODES,
    };
    let doc = Document::parse_with_options(text, options).map_err(|e| match e {
        roxmltree::Error::NodesLimitReached => TranscriptError::at(
            1,
            format!(
                "the document has more than {MAX_XML_NODES} XML nodes, more than an ELAN file holds"
            ),
        ),
        e => {
            let pos = e.pos();
            TranscriptError {
                line: pos.row as usize,
                column: Some(pos.col as usize),
                message: format!("not well-formed XML: {e}"),
            }
        }
    })?;
    let lines = Lines::new(doc.input_text());
    let root = doc.root_element();
    if !root.has_tag_name("ANNOTATION_DOCUMENT") {
        return Err(TranscriptError::at(
            lines.of(root),
            "the root element must be <ANNOTATION_DOCUMENT>",
        ));
    }
    if let Some(header) = child(root, "HEADER")
        && let Some(units) = header.attribute("TIME_UNITS")
        && units != "milliseconds"
    {
        return Err(TranscriptError::at(
            lines.of(header),
            format!("TIME_UNITS {units:?} is not supported (only milliseconds)"),
        ));
    }
    let slots = time_slots(&lines, root)?;
    let types: std::collections::HashSet<&str> = root
        .children()
        .filter(|c| c.has_tag_name("LINGUISTIC_TYPE"))
        .filter_map(|t| t.attribute("LINGUISTIC_TYPE_ID"))
        .collect();
    let constraints: HashMap<&str, &str> = root
        .children()
        .filter(|c| c.has_tag_name("LINGUISTIC_TYPE"))
        .filter_map(|t| {
            Some((
                t.attribute("LINGUISTIC_TYPE_ID")?,
                t.attribute("CONSTRAINTS")?,
            ))
        })
        .collect();
    let slot = |node: Node, name: &str| -> Result<i64, TranscriptError> {
        let id = attr(&lines, node, name)?;
        slots.get(id).copied().ok_or_else(|| {
            TranscriptError::at(lines.of(node), format!("{name} {id:?} names no time slot"))
        })
    };
    let mut tiers = Vec::new();
    let mut times: HashMap<String, (i64, i64)> = HashMap::new();
    let mut references = Vec::new();
    for (t, tier) in root
        .children()
        .filter(|c| c.has_tag_name("TIER"))
        .enumerate()
    {
        let speaker = tier.attribute("PARTICIPANT").unwrap_or("").to_string();
        let mut segments = Vec::new();
        for annotation in tier.children().filter(|c| c.has_tag_name("ANNOTATION")) {
            let Some(inner) = annotation.children().find(|c| c.is_element()) else {
                continue;
            };
            let line = lines.of(inner);
            let value = child(inner, "ANNOTATION_VALUE")
                .and_then(|v| v.text())
                .unwrap_or("")
                .trim()
                .to_string();
            let id = attr(&lines, inner, "ANNOTATION_ID")?.to_string();
            match inner.tag_name().name() {
                "ALIGNABLE_ANNOTATION" => {
                    let (start, end) = (
                        slot(inner, "TIME_SLOT_REF1")?,
                        slot(inner, "TIME_SLOT_REF2")?,
                    );
                    if end < start {
                        return Err(TranscriptError::at(
                            line,
                            format!("annotation {id} ends before it starts"),
                        ));
                    }
                    times.insert(id, (start, end));
                    segments.push(Segment {
                        start_ms: start,
                        end_ms: end,
                        text: value,
                        speaker: speaker.clone(),
                    });
                }
                "REF_ANNOTATION" => references.push(Reference {
                    tier: t,
                    parent: attr(&lines, inner, "ANNOTATION_REF")?.to_string(),
                    previous: inner.attribute("PREVIOUS_ANNOTATION").map(str::to_string),
                    id,
                    text: value,
                    line,
                }),
                other => {
                    return Err(TranscriptError::at(
                        line,
                        format!("unknown annotation element <{other}>"),
                    ));
                }
            }
        }
        tiers.push(Tier {
            name: attr(&lines, tier, "TIER_ID")?.to_string(),
            parent: tier.attribute("PARENT_REF").map(str::to_string),
            constraint: tier
                .attribute("LINGUISTIC_TYPE_REF")
                .and_then(|l| constraints.get(l))
                .map(|c| c.to_string()),
            segments,
        });
    }
    let tier_names: std::collections::HashSet<&str> =
        tiers.iter().map(|t| t.name.as_str()).collect();
    for tier in root.children().filter(|c| c.has_tag_name("TIER")) {
        if let Some(parent) = tier.attribute("PARENT_REF")
            && !tier_names.contains(parent)
        {
            return Err(TranscriptError::at(
                lines.of(tier),
                format!(
                    "tier {:?} names the parent tier {parent:?}, which the file does not have",
                    tier.attribute("TIER_ID").unwrap_or_default()
                ),
            ));
        }
        if let Some(kind) = tier.attribute("LINGUISTIC_TYPE_REF")
            && !types.contains(kind)
        {
            return Err(TranscriptError::at(
                lines.of(tier),
                format!("LINGUISTIC_TYPE_REF {kind:?} names no <LINGUISTIC_TYPE>"),
            ));
        }
    }
    resolve_references(&mut tiers, &mut times, references)?;
    // Tiers an export marked as derived from other data (our parse levels
    // and their container) are not annotations to import.
    let derived: std::collections::HashSet<&str> = child(root, "HEADER")
        .into_iter()
        .flat_map(|h| h.children().filter(|c| c.has_tag_name("PROPERTY")))
        .filter(|p| p.attribute("NAME") == Some(DERIVED_TIER_PROPERTY))
        .filter_map(|p| p.text())
        .collect();
    tiers.retain(|t| !derived.contains(t.name.as_str()));
    for tier in &mut tiers {
        tier.segments.sort_by_key(|s| (s.start_ms, s.end_ms));
    }
    Ok(tiers)
}

/// Gives reference annotations their times, parents first (a reference may
/// point at another reference), sharing a parent's interval among a chain.
/// Each parent's references are taken once, when its times are known, so
/// the work is linear however long the chains of references are.
fn resolve_references(
    tiers: &mut [Tier],
    times: &mut HashMap<String, (i64, i64)>,
    pending: Vec<Reference>,
) -> Result<(), TranscriptError> {
    // The references to each parent (file order), and the parents in the
    // order the file first refers to them.
    let mut by_parent: HashMap<String, Vec<(usize, Reference)>> = HashMap::new();
    let mut parents = Vec::new();
    for (i, r) in pending.into_iter().enumerate() {
        let children = by_parent.entry(r.parent.clone()).or_default();
        if children.is_empty() {
            parents.push(r.parent.clone());
        }
        children.push((i, r));
    }
    let mut ready: VecDeque<String> = parents
        .into_iter()
        .filter(|p| times.contains_key(p))
        .collect();
    while let Some(parent) = ready.pop_front() {
        let Some(chain) = by_parent.remove(&parent) else {
            continue;
        };
        let chain = order_chain(chain.into_iter().map(|(_, r)| r).collect());
        let (start, end) = times[&parent];
        let n = chain.len();
        for (i, r) in chain.into_iter().enumerate() {
            let (s, e) = (share(start, end, i, n), share(start, end, i + 1, n));
            times.insert(r.id.clone(), (s, e));
            tiers[r.tier].segments.push(Segment {
                start_ms: s,
                end_ms: e,
                text: r.text,
                speaker: String::new(),
            });
            ready.push_back(r.id);
        }
    }
    // What is left names no annotation with times, or is in a cycle.
    let first = by_parent.into_values().flatten().min_by_key(|&(i, _)| i);
    match first {
        None => Ok(()),
        Some((_, r)) => Err(TranscriptError::at(
            r.line,
            format!(
                "ANNOTATION_REF {:?} of {} names no annotation (or a cycle)",
                r.parent, r.id
            ),
        )),
    }
}

/// Where the `i`th of `n` equal parts of `[start, end]` begins, in exact
/// arithmetic (`(end - start) * i` overflows i64 for long intervals cut
/// into many parts).
fn share(start: i64, end: i64, i: usize, n: usize) -> i64 {
    let (start, end) = (i128::from(start), i128::from(end));
    let (i, n) = (i as i128, n as i128);
    let at = start + (end - start) * i / n;
    // Between start and end, so it fits.
    i64::try_from(at).unwrap_or(i64::MAX)
}

/// Orders references to one parent by their PREVIOUS_ANNOTATION chain (the
/// file's order where the chain says nothing): after each reference comes
/// the first one naming it as previous, else the first naming none, else
/// the first left. Linear: each reference waits in one queue.
fn order_chain(chain: Vec<Reference>) -> Vec<Reference> {
    let n = chain.len();
    let mut after: HashMap<&str, VecDeque<usize>> = HashMap::new();
    let mut heads = VecDeque::new();
    for (i, r) in chain.iter().enumerate() {
        match &r.previous {
            Some(p) => after.entry(p.as_str()).or_default().push_back(i),
            None => heads.push_back(i),
        }
    }
    let mut taken = vec![false; n];
    // The first reference of a queue not yet taken (taken ones are dropped).
    let first = |queue: &mut VecDeque<usize>, taken: &[bool]| {
        while queue.front().is_some_and(|&i| taken[i]) {
            queue.pop_front();
        }
        queue.front().copied()
    };
    let (mut order, mut previous, mut first_left) = (Vec::with_capacity(n), None, 0);
    for _ in 0..n {
        let next = previous
            .and_then(|p: usize| {
                let queue = after.get_mut(chain[p].id.as_str())?;
                first(queue, &taken)
            })
            .or_else(|| first(&mut heads, &taken))
            .unwrap_or_else(|| {
                while taken[first_left] {
                    first_left += 1;
                }
                first_left
            });
        taken[next] = true;
        order.push(next);
        previous = Some(next);
    }
    let mut slots: Vec<Option<Reference>> = chain.into_iter().map(Some).collect();
    order.into_iter().filter_map(|i| slots[i].take()).collect()
}
