//! Glue between demonstrations (in a bundle or in the database) and the
//! learners in `taskstudio_learn`: turning stored streams, utterances,
//! alignments and label tiers into the learners' plain inputs.
//!
//! Conventions read here: a demonstration's key states are its `states`
//! stream; an utterance contributes its verb frame over the state span of its
//! alignment to `states` (an alignment to a single state describes no change
//! and is skipped); a label tier named `status` (unit `state`) gives the true
//! status of states, which the learned state similarity trains on.

use crate::http::error::ApiError;
use crate::methods::aog::parse_body::Occurrence;
use anyhow::{Context, bail};
use std::collections::HashMap;
use taskstudio_datasets::bundle::Bundle;
use taskstudio_learn::aog::{
    self, AlignedFrame, AndOrGraph, AogConfig, Similarity, SimilarityConfig, SimilarityKind,
};
use taskstudio_learn::parse::{Lattice, ParseConfig, ParseTree};
use taskstudio_learn::{Samples, VerbFrame};
use taskstudio_storage::{DemonstrationFilter, LabelUnit, PageRequest, Store, UtteranceFilter};

/// Demonstrations ready for learning.
#[derive(Debug, Clone, Default)]
pub struct LearnInput {
    pub demonstrations: Vec<aog::Demonstration>,
    /// Per demonstration, the status name of each state, where a `status` tier gives one.
    pub statuses: Vec<Vec<Option<String>>>,
    /// (demonstration id, revision) of each, for the model's provenance.
    pub provenance: Vec<(String, i64)>,
    /// Per demonstration, the time of each state (ms).
    pub t_ms: Vec<Vec<i64>>,
}

impl LearnInput {
    /// Keeps only the demonstrations whose id passes `keep`.
    pub fn retain(&mut self, keep: impl Fn(&str) -> bool) {
        fn by<T>(items: &mut Vec<T>, kept: &[bool]) {
            let mut k = kept.iter();
            items.retain(|_| *k.next().expect("one flag per item"));
        }
        let kept: Vec<bool> = self.provenance.iter().map(|(id, _)| keep(id)).collect();
        by(&mut self.demonstrations, &kept);
        by(&mut self.statuses, &kept);
        by(&mut self.t_ms, &kept);
        by(&mut self.provenance, &kept);
    }
}

/// The samples as one vector per state.
pub(crate) fn rows(samples: &Samples) -> Vec<Vec<f32>> {
    (0..samples.len())
        .map(|i| samples.row(i).to_vec())
        .collect()
}

/// The verb frames of utterances over the `states` spans they are aligned to:
/// `frames` maps an utterance id to its frame, `alignments` yields (stream,
/// utterance id, first state, last state).
fn aligned_frames<'a>(
    frames: &HashMap<&str, Option<VerbFrame>>,
    alignments: impl Iterator<Item = (&'a str, &'a str, i64, i64)>,
) -> Vec<AlignedFrame> {
    alignments
        .filter(|(stream, _, i, j)| *stream == "states" && *i >= 0 && i < j)
        .filter_map(|(_, utterance, i, j)| {
            let frame = frames.get(utterance)?.clone()?;
            Some(AlignedFrame {
                frame,
                span: (i as usize, j as usize),
            })
        })
        .collect()
}

fn status_of(n: usize, tiers: impl Iterator<Item = (i64, i64, String)>) -> Vec<Option<String>> {
    let mut out = vec![None; n];
    for (start, end, value) in tiers {
        for s in out
            .iter_mut()
            .take((end + 1).max(0) as usize)
            .skip(start.max(0) as usize)
        {
            *s = Some(value.clone());
        }
    }
    out
}

impl LearnInput {
    /// Reads a checked bundle.
    pub fn from_bundle(b: &Bundle) -> anyhow::Result<LearnInput> {
        let mut input = LearnInput::default();
        for (d, demo) in b.manifest.demonstrations.iter().enumerate() {
            let Some(s) = demo.streams.iter().position(|s| s.name == "states") else {
                bail!("demonstration {:?} has no `states` stream", demo.name);
            };
            let states = rows(&b.streams[d][s].samples);
            let frames: HashMap<&str, Option<VerbFrame>> = demo
                .utterances
                .iter()
                .map(|u| (u.id.as_str(), u.verb_frame.clone()))
                .collect();
            let aligned = aligned_frames(
                &frames,
                demo.alignments.iter().map(|a| {
                    (
                        a.stream.as_str(),
                        a.utterance_id.as_str(),
                        a.start_index,
                        a.end_index,
                    )
                }),
            );
            let status = status_of(
                states.len(),
                demo.labels
                    .iter()
                    .filter(|l| l.tier == "status" && l.unit == "state")
                    .map(|l| (l.start, l.end, l.value.clone())),
            );
            input.demonstrations.push(aog::Demonstration {
                states,
                utterances: aligned,
            });
            input.statuses.push(status);
            input.provenance.push((demo.id.clone(), 0));
            input.t_ms.push(b.streams[d][s].samples.t_ms.clone());
        }
        Ok(input)
    }

    /// Reads every demonstration of a project that has a `states` stream.
    pub async fn from_project(store: &Store, project_id: &str) -> anyhow::Result<LearnInput> {
        let all = PageRequest {
            cursor: None,
            limit: Some(500),
        };
        let mut input = LearnInput::default();
        let mut cursor = None;
        loop {
            let page = store
                .demonstrations(
                    project_id,
                    &DemonstrationFilter::default(),
                    &PageRequest {
                        cursor,
                        ..all.clone()
                    },
                )
                .await?;
            for demo in &page.items {
                if !demo.streams.iter().any(|s| s.name == "states") {
                    continue;
                }
                let (_, samples) = store.stream(&demo.id, "states").await?;
                let states = rows(&samples);
                let utterances = store
                    .utterances(&demo.id, &UtteranceFilter::default(), &all)
                    .await?
                    .items;
                let alignments = store.alignments(&demo.id, &all).await?.items;
                let labels = store.labels(&demo.id, Some("status"), &all).await?.items;
                let corrections = store.labels(&demo.id, Some("action"), &all).await?.items;
                let frames: HashMap<&str, Option<VerbFrame>> = utterances
                    .iter()
                    .map(|u| (u.id.as_str(), u.verb_frame.clone()))
                    .collect();
                let mut aligned = aligned_frames(
                    &frames,
                    alignments.iter().map(|a| {
                        (
                            a.stream.as_str(),
                            a.utterance_id.as_str(),
                            a.start_index,
                            a.end_index,
                        )
                    }),
                );
                aligned.extend(corrected_frames(&corrections));
                let status = status_of(
                    states.len(),
                    labels
                        .iter()
                        .filter(|l| l.unit == LabelUnit::State)
                        .map(|l| (l.start, l.end, l.value.clone())),
                );
                input.demonstrations.push(aog::Demonstration {
                    states,
                    utterances: aligned,
                });
                input.statuses.push(status);
                input.provenance.push((demo.id.clone(), demo.revision));
                input.t_ms.push(samples.t_ms.clone());
            }
            match page.next_cursor {
                Some(c) => cursor = Some(c),
                None => break,
            }
        }
        if input.demonstrations.is_empty() {
            bail!("project {project_id} has no demonstration with a `states` stream to learn from");
        }
        Ok(input)
    }

    /// The states that have a status, with its id (statuses numbered by first
    /// appearance); states without one (e.g. a half-done fold) are left out.
    /// Fails when fewer than two states have one.
    pub fn labelled_states(&self) -> anyhow::Result<(Vec<&[f32]>, Vec<usize>)> {
        let mut ids: HashMap<&str, usize> = HashMap::new();
        let mut states = Vec::new();
        let mut status = Vec::new();
        for (demo, names) in self.demonstrations.iter().zip(&self.statuses) {
            for (s, name) in demo.states.iter().zip(names) {
                let Some(name) = name.as_deref() else {
                    continue;
                };
                let next = ids.len();
                status.push(*ids.entry(name).or_insert(next));
                states.push(s.as_slice());
            }
        }
        if states.len() < 2 {
            bail!(
                "the learned similarity needs `status` labels (unit state) on the similarity set's states"
            );
        }
        Ok((states, status))
    }
}

/// The teacher's `action` labels (unit state; confirmed, relabelled or named
/// in a correction dialogue, or typed) as frames over their spans: the learner
/// reads them like aligned utterances.
fn corrected_frames(labels: &[taskstudio_storage::Label]) -> Vec<AlignedFrame> {
    labels
        .iter()
        .filter(|l| l.unit == LabelUnit::State && l.start < l.end)
        .filter_map(|l| {
            Some(AlignedFrame {
                frame: VerbFrame::parse(&l.value).ok()?,
                span: (l.start as usize, l.end as usize),
            })
        })
        .collect()
}

/// Where each node of `g` occurs when the training demonstrations are
/// parsed with it (the inspector's occurrences).
pub fn occurrences(g: &AndOrGraph, training: &LearnInput) -> Vec<Occurrence> {
    fn walk(t: &ParseTree, demo: &str, t_ms: &[i64], out: &mut Vec<Occurrence>) {
        if let Some(node) = t.node {
            let at = |i: usize| t_ms.get(i).copied();
            out.push(Occurrence {
                node,
                demonstration_id: demo.to_string(),
                state_span: t.span,
                time_span_ms: (at(t.span.0), at(t.span.1)),
            });
        }
        for c in &t.children {
            walk(c, demo, t_ms, out);
        }
    }
    let config = ParseConfig::default();
    let mut out = Vec::new();
    for (d, demo) in training.demonstrations.iter().enumerate() {
        let lattice = Lattice::from_states(&g.states, &demo.states, config.k, config.temperature);
        let parse = taskstudio_learn::parse::parse(g, &lattice, &config);
        let t_ms = training.t_ms.get(d).map_or(&[][..], Vec::as_slice);
        for t in &parse.trees {
            walk(t, &training.provenance[d].0, t_ms, &mut out);
        }
    }
    out
}

/// Fits the state similarity: the distance one on the training states, or the
/// "same status?" classifier on `similarity_set` (the paper's separate set).
pub fn fit_similarity(
    training: &LearnInput,
    similarity_set: Option<&LearnInput>,
    config: &SimilarityConfig,
) -> anyhow::Result<Similarity> {
    match config.kind {
        SimilarityKind::Distance => {
            let states: Vec<&[f32]> = training
                .demonstrations
                .iter()
                .flat_map(|d| d.states.iter().map(Vec::as_slice))
                .collect();
            Ok(Similarity::fit_distance(&states, config.bandwidth))
        }
        SimilarityKind::Learned => {
            let set = similarity_set.context(
                "the learned similarity needs a separate set of demonstrations with status labels",
            )?;
            let (states, status) = set.labelled_states()?;
            Ok(Similarity::fit_learned(&states, &status, config))
        }
    }
}

/// Learns an AoG from `training`.
pub fn learn_aog(
    training: &LearnInput,
    similarity_set: Option<&LearnInput>,
    similarity: &SimilarityConfig,
    config: &AogConfig,
) -> anyhow::Result<AndOrGraph> {
    let sim = fit_similarity(training, similarity_set, similarity)?;
    Ok(aog::fit(&training.demonstrations, &sim, config))
}

/// The And-Or graph of a stored `aog` model.
pub fn aog_of(model: &taskstudio_storage::Model) -> Result<AndOrGraph, ApiError> {
    if model.summary.kind != "aog" {
        return Err(ApiError::bad_request(format!(
            "model {} is a {} model, not an aog",
            model.summary.id, model.summary.kind
        )));
    }
    serde_json::from_value(model.body.clone()).map_err(|e| {
        ApiError::internal(format!(
            "model {} has an unreadable body: {e}",
            model.summary.id
        ))
    })
}

/// An AoG model's graph and the key states of a demonstration of the same
/// project: what parsing the demonstration with the model needs.
#[derive(Debug)]
pub struct ParseInput {
    pub g: AndOrGraph,
    pub states: Vec<Vec<f32>>,
    pub t_ms: Vec<i64>,
}

/// Reads a model and a demonstration for parsing; refuses a model that is no
/// AoG, one of another project, and a demonstration without `states`.
pub async fn parse_input(
    store: &Store,
    demonstration_id: &str,
    model_id: &str,
) -> Result<ParseInput, ApiError> {
    let model = store.model(model_id).await?;
    let g = aog_of(&model)?;
    let demo = store.demonstration(demonstration_id).await?;
    if demo.project_id != model.summary.project_id {
        return Err(ApiError::bad_request(
            "the model belongs to another project than the demonstration",
        ));
    }
    if !demo.streams.iter().any(|s| s.name == "states") {
        return Err(ApiError::bad_request(
            "the demonstration has no `states` stream to parse",
        ));
    }
    let (_, samples) = store.stream(demonstration_id, "states").await?;
    Ok(ParseInput {
        g,
        states: rows(&samples),
        t_ms: samples.t_ms,
    })
}

/// Stores a learned AoG as the project's next `aog` model, with the exact
/// training data (demonstration ids and revisions) it came from.
pub async fn store_aog_model(
    store: &Store,
    actor: &str,
    project_id: &str,
    training: &LearnInput,
    config: serde_json::Value,
    g: &AndOrGraph,
    parent_id: Option<String>,
) -> anyhow::Result<taskstudio_storage::ModelSummary> {
    let training_data: Vec<serde_json::Value> = training
        .provenance
        .iter()
        .map(|(id, rev)| serde_json::json!({"demonstration_id": id, "revision": rev}))
        .collect();
    let labelled = g
        .nodes
        .iter()
        .filter(|n| !n.is_terminal() && !n.labels.is_empty())
        .count();
    let non_terminals = g.nodes.iter().filter(|n| !n.is_terminal()).count();
    // Parsing the training set is CPU work: off the async runtime.
    let (g2, t2) = (g.clone(), training.clone());
    let occurrences = tokio::task::spawn_blocking(move || occurrences(&g2, &t2)).await?;
    let mut tx = store.write(actor).await?;
    let m = tx
        .create_model(
            project_id,
            taskstudio_storage::NewModel {
                kind: "aog".into(),
                parent_id,
                config,
                body: serde_json::to_value(g)?,
                metrics: serde_json::json!({
                    "states": g.states.len(),
                    "nodes": g.nodes.len(),
                    "labelled_nonterminals": labelled,
                    "nonterminals": non_terminals,
                    "demonstrations": training.demonstrations.len(),
                }),
                training_data: serde_json::Value::Array(training_data),
                occurrences: serde_json::to_value(occurrences)?,
            },
        )
        .await?;
    tx.commit().await?;
    Ok(m)
}
