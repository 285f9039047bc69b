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
//! recurses, parses the text.

use super::xml_depth::{self, MAX_XML_DEPTH};
use super::{Segment, Tier, TranscriptError};
use crate::export::documents::DERIVED_TIER_PROPERTY;
use roxmltree::{Document, Node, ParsingOptions};
use std::collections::HashMap;

/// The most XML nodes (elements, runs of text, comments, processing
/// instructions) a document may have; roxmltree stops reading past it. A
/// 1.9 MB ELAN file has about 75,000.
pub const MAX_XML_NODES: u32 = 1 << 21;

fn line_of(doc: &Document, node: Node) -> usize {
    doc.text_pos_at(node.range().start).row as usize
}

fn attr<'a>(doc: &Document, node: Node<'a, '_>, name: &str) -> Result<&'a str, TranscriptError> {
    node.attribute(name).ok_or_else(|| {
        TranscriptError::at(
            line_of(doc, node),
            format!("<{}> has no {name} attribute", node.tag_name().name()),
        )
    })
}

fn child<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(name))
}

/// Slot id → ms, interpolating the slots without a value.
fn time_slots(doc: &Document, root: Node) -> Result<HashMap<String, i64>, TranscriptError> {
    let mut slots: Vec<(String, Option<i64>, usize)> = Vec::new();
    if let Some(order) = child(root, "TIME_ORDER") {
        for slot in order.children().filter(|c| c.has_tag_name("TIME_SLOT")) {
            let line = line_of(doc, slot);
            let id = attr(doc, slot, "TIME_SLOT_ID")?.to_string();
            let value = match slot.attribute("TIME_VALUE") {
                Some(v) => Some(v.trim().parse::<i64>().map_err(|_| {
                    TranscriptError::at(
                        line,
                        format!("TIME_VALUE {v:?} is not a whole number of ms"),
                    )
                })?),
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
    for (i, (id, value, line)) in slots.iter().enumerate() {
        let ms = match value {
            Some(v) => *v,
            None => {
                let before = known.iter().rev().find(|k| k.0 < i);
                let after = known.iter().find(|k| k.0 > i);
                match (before, after) {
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
    let root = doc.root_element();
    if !root.has_tag_name("ANNOTATION_DOCUMENT") {
        return Err(TranscriptError::at(
            line_of(&doc, root),
            "the root element must be <ANNOTATION_DOCUMENT>",
        ));
    }
    if let Some(header) = child(root, "HEADER")
        && let Some(units) = header.attribute("TIME_UNITS")
        && units != "milliseconds"
    {
        return Err(TranscriptError::at(
            line_of(&doc, header),
            format!("TIME_UNITS {units:?} is not supported (only milliseconds)"),
        ));
    }
    let slots = time_slots(&doc, root)?;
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
        let id = attr(&doc, node, name)?;
        slots.get(id).copied().ok_or_else(|| {
            TranscriptError::at(
                line_of(&doc, node),
                format!("{name} {id:?} names no time slot"),
            )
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
            let line = line_of(&doc, inner);
            let value = child(inner, "ANNOTATION_VALUE")
                .and_then(|v| v.text())
                .unwrap_or("")
                .trim()
                .to_string();
            let id = attr(&doc, inner, "ANNOTATION_ID")?.to_string();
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
                    parent: attr(&doc, inner, "ANNOTATION_REF")?.to_string(),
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
            name: attr(&doc, tier, "TIER_ID")?.to_string(),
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
                line_of(&doc, tier),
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
                line_of(&doc, tier),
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
fn resolve_references(
    tiers: &mut [Tier],
    times: &mut HashMap<String, (i64, i64)>,
    mut pending: Vec<Reference>,
) -> Result<(), TranscriptError> {
    while !pending.is_empty() {
        let (ready, waiting): (Vec<Reference>, Vec<Reference>) = pending
            .into_iter()
            .partition(|r| times.contains_key(&r.parent));
        if ready.is_empty() {
            let r = &waiting[0];
            return Err(TranscriptError::at(
                r.line,
                format!(
                    "ANNOTATION_REF {:?} of {} names no annotation (or a cycle)",
                    r.parent, r.id
                ),
            ));
        }
        let mut by_parent: HashMap<String, Vec<Reference>> = HashMap::new();
        for r in ready {
            by_parent.entry(r.parent.clone()).or_default().push(r);
        }
        for (parent, mut chain) in by_parent {
            order_chain(&mut chain);
            let (start, end) = times[&parent];
            let n = chain.len() as i64;
            for (i, r) in chain.into_iter().enumerate() {
                let i = i as i64;
                let (s, e) = (
                    start + (end - start) * i / n,
                    start + (end - start) * (i + 1) / n,
                );
                times.insert(r.id.clone(), (s, e));
                tiers[r.tier].segments.push(Segment {
                    start_ms: s,
                    end_ms: e,
                    text: r.text,
                    speaker: String::new(),
                });
            }
        }
        pending = waiting;
    }
    Ok(())
}

/// Orders references to one parent by their PREVIOUS_ANNOTATION chain (the
/// file's order where the chain says nothing).
fn order_chain(chain: &mut Vec<Reference>) {
    let mut ordered: Vec<Reference> = Vec::with_capacity(chain.len());
    let mut previous: Option<String> = None;
    while !chain.is_empty() {
        let next = chain
            .iter()
            .position(|r| r.previous == previous)
            .or_else(|| chain.iter().position(|r| r.previous.is_none()))
            .unwrap_or(0);
        let r = chain.remove(next);
        previous = Some(r.id.clone());
        ordered.push(r);
    }
    *chain = ordered;
}
