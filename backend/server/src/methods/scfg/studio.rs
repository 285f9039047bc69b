//! Action recognition in the studio: grammars stored as models of kind
//! `scfg`, each demonstration's `detectors` stream parsed with one (the
//! result stored as a parse, with what the timeline draws), the confusion
//! matrix of a project against its `action` labels (the paper's Tables
//! III and IV), and the association of each recognised action with the
//! object's colour ("the blue object goes into the box gently — PLACE").

use crate::http::error::ApiError;
use crate::methods::scfg::grammar::{
    DETECTORS_STREAM, ScfgParse, describe, prefix_by_action, weights,
};
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::collections::BTreeMap;
use taskstudio_learn::grammar::{Diagnostic, Scfg, ScfgOptions, Severity, check_scfg};
use taskstudio_learn::parse::{EarleyGrammar, EarleyParse, RecognitionConfig, parse_weights};
use taskstudio_storage::{Model, ModelSummary, NewModel, NotFoundAsNone, PageRequest, Store};
use utoipa::ToSchema;

/// The model kind of a stochastic action grammar.
pub const SCFG_KIND: &str = "scfg";
/// The label tier that holds a demonstration's true action.
pub const ACTION_TIER: &str = "action";
pub use taskstudio_datasets::boxes::export::OBJECT_COLOUR_STREAM;

/// The body of an `scfg` model: the text as written and the grammar it reads as.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct GrammarBody {
    pub text: String,
    pub grammar: Scfg,
}

/// A stored grammar: the model, its grammar and the text the teacher wrote.
#[derive(Debug, Clone)]
pub struct GrammarModel {
    pub model: Model,
    pub grammar: Scfg,
    pub text: String,
}

/// The `scfg` model `model_id`, read back.
pub async fn grammar_model(store: &Store, model_id: &str) -> Result<GrammarModel, ApiError> {
    let model = store.model(model_id).await?;
    if model.summary.kind != SCFG_KIND {
        return Err(ApiError::bad_request(format!(
            "model {model_id} is a {} model, not a stochastic action grammar ({SCFG_KIND})",
            model.summary.kind
        )));
    }
    let grammar: Scfg = serde_json::from_value(model.body["grammar"].clone()).map_err(|e| {
        ApiError::internal(format!("model {model_id} has no readable grammar: {e}"))
    })?;
    let text = model.body["text"].as_str().unwrap_or_default().to_string();
    Ok(GrammarModel {
        model,
        grammar,
        text,
    })
}

/// Saves `text` as the project's next `scfg` model (a 400 with the first
/// error's line and column, and every error in the detail, when it has errors).
pub async fn save_grammar(
    store: &Store,
    actor: &str,
    project_id: &str,
    text: &str,
    normalise: bool,
    parent_id: Option<&str>,
) -> Result<ModelSummary, ApiError> {
    let owned = text.to_string();
    let report = crate::http::blocking::off_runtime(move || {
        Ok(check_scfg(&owned, ScfgOptions { normalise }))
    })
    .await?;
    let Some(grammar) = report.grammar.clone() else {
        let errors: Vec<&Diagnostic> = report
            .diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .collect();
        let detail: Vec<String> = errors.iter().map(|d| d.to_string()).collect();
        let first = errors.first().map_or((1, 1), |d| (d.line, d.column));
        return Err(ApiError::bad_request(format!(
            "the grammar has errors:\n{}",
            detail.join("\n")
        ))
        .with_position(first.0 as u64, Some(first.1 as u64)));
    };
    EarleyGrammar::new(&grammar, false).map_err(ApiError::bad_request)?;
    if let Some(parent) = parent_id {
        grammar_model(store, parent).await?;
    }
    let mut tx = store.write(actor).await?;
    let model = tx
        .create_model(
            project_id,
            NewModel {
                kind: SCFG_KIND.into(),
                parent_id: parent_id.map(str::to_string),
                config: json!({"normalise": normalise}),
                metrics: json!({
                    "rules": grammar.rules.len(),
                    "actions": grammar.actions(),
                    "terminals": grammar.terminals(),
                    "warnings": report.diagnostics.len(),
                }),
                body: serde_json::to_value(GrammarBody {
                    text: text.to_string(),
                    grammar: grammar.clone(),
                })
                .map_err(ApiError::internal)?,
                training_data: json!({"written_by": actor}),
                occurrences: json!([]),
            },
        )
        .await?;
    tx.commit().await?;
    Ok(model)
}

/// A step's duration: the median gap between sample times (100 ms for one sample).
fn step_ms(t_ms: &[i64]) -> i64 {
    let mut gaps: Vec<i64> = t_ms.windows(2).map(|w| w[1] - w[0]).collect();
    gaps.sort_unstable();
    gaps.get(gaps.len() / 2).copied().unwrap_or(100).max(1)
}

/// A run of one terminal along the parsed path.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct PathSegment {
    pub terminal: String,
    pub start_ms: i64,
    pub end_ms: i64,
}

/// What a recognition stores: the parse, plus what the timeline draws.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct StoredRecognition {
    #[serde(flatten)]
    pub parse: ScfgParse,
    /// `scfg`.
    pub kind: String,
    /// The start time of each step (ms).
    pub t_ms: Vec<i64>,
    /// A step's duration (ms).
    pub step_ms: i64,
    /// The grammar's terminals: the order of each row of `detectors`.
    pub terminals: Vec<String>,
    /// Per step, per terminal, the detector's probability in [0, 1].
    pub detectors: Vec<Vec<f64>>,
    /// Per action, ln of the prefix probability after each step (null: 0).
    pub prefix: BTreeMap<String, Vec<Option<f64>>>,
    /// The runs of equal terminals along the path, in ms.
    pub segments: Vec<PathSegment>,
    /// The colour word of the object's learned histogram (the box study),
    /// when the demonstration has one.
    #[serde(default)]
    #[schema(required)]
    pub object_colour: Option<String>,
}

/// Runs of one terminal along the path, in ms.
fn segments(path: &[String], t_ms: &[i64], step: i64) -> Vec<PathSegment> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < path.len() {
        let mut j = i + 1;
        while j < path.len() && path[j] == path[i] {
            j += 1;
        }
        out.push(PathSegment {
            terminal: path[i].clone(),
            start_ms: t_ms[i],
            end_ms: t_ms[j - 1] + step,
        });
        i = j;
    }
    out
}

/// What a recognition stores: the parse as [`describe`] gives it, plus what
/// the timeline draws (times, the detector rows it read, the prefix
/// probabilities per action and the path's runs).
pub fn recognition_result(
    g: &EarleyGrammar,
    parse: &EarleyParse,
    recognition: &RecognitionConfig,
    t_ms: &[i64],
    rows: &[Vec<f64>],
) -> StoredRecognition {
    let step = step_ms(t_ms);
    StoredRecognition {
        parse: describe(parse, recognition),
        kind: SCFG_KIND.into(),
        t_ms: t_ms.to_vec(),
        step_ms: step,
        terminals: g.terminals().to_vec(),
        detectors: rows.to_vec(),
        prefix: prefix_by_action(g, parse),
        segments: segments(&parse.path(), t_ms, step),
        object_colour: None,
    }
}

/// A demonstration's `detectors` stream as the grammar's terminal
/// probabilities per step, with the steps' times; `Ok(None)` when it has no
/// such stream.
pub async fn detector_rows(
    store: &Store,
    demonstration_id: &str,
    g: &EarleyGrammar,
) -> Result<Option<(Vec<i64>, Vec<Vec<f64>>)>, ApiError> {
    let Some((summary, samples)) = store
        .stream(demonstration_id, DETECTORS_STREAM)
        .await
        .not_found_as_none()?
    else {
        return Ok(None);
    };
    let schema = summary.schema.unwrap_or_default();
    let rows = weights(g, &schema, &samples).map_err(|e| {
        ApiError::bad_request(format!(
            "demonstration {demonstration_id}, stream {DETECTORS_STREAM}: {e}"
        ))
    })?;
    Ok(Some((samples.t_ms, rows)))
}

/// Parses one demonstration's detectors; `Ok(None)` when it has no
/// `detectors` stream.
pub async fn recognise(
    store: &Store,
    demonstration_id: &str,
    g: std::sync::Arc<EarleyGrammar>,
    recognition: RecognitionConfig,
) -> Result<Option<StoredRecognition>, ApiError> {
    let Some((t_ms, rows)) = detector_rows(store, demonstration_id, &g).await? else {
        return Ok(None);
    };
    let mut result = tokio::task::spawn_blocking(move || {
        let parse = parse_weights(&g, &rows);
        recognition_result(&g, &parse, &recognition, &t_ms, &rows)
    })
    .await
    .map_err(|e| ApiError::internal(format!("parsing crashed: {e}")))?;
    result.object_colour = object_colour(store, demonstration_id).await?;
    Ok(Some(result))
}

/// The colour word of the demonstration's learned object histogram, if it has one.
async fn object_colour(store: &Store, demonstration_id: &str) -> Result<Option<String>, ApiError> {
    let stream = store
        .stream(demonstration_id, OBJECT_COLOUR_STREAM)
        .await
        .not_found_as_none()?;
    Ok(stream
        .filter(|(_, samples)| !samples.is_empty())
        .map(|(_, samples)| {
            let histogram: Vec<f64> = samples.row(0).iter().map(|&v| f64::from(v)).collect();
            taskstudio_datasets::boxes::colour_name(&histogram)
        }))
}

/// One row of the confusion matrix: a true action and what it was recognised as.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ConfusionRow {
    pub truth: String,
    /// One count per action of `actions`, then X (not recognised).
    pub counts: Vec<u64>,
    pub total: u64,
}

/// The paper's Tables III/IV for a project and a grammar.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Confusion {
    pub model_id: String,
    pub truth_tier: String,
    pub actions: Vec<String>,
    pub rows: Vec<ConfusionRow>,
    /// Share of labelled recognitions on the diagonal (`null`: none).
    #[schema(required)]
    pub accuracy: Option<f64>,
    /// Recognised demonstrations with no label in the truth tier.
    pub unlabelled: u64,
}

/// The true action of a demonstration: its longest label in the tier.
async fn truth(
    store: &Store,
    demonstration_id: &str,
    tier: &str,
) -> Result<Option<String>, ApiError> {
    let page = PageRequest {
        cursor: None,
        limit: Some(500),
    };
    let labels = store.labels(demonstration_id, Some(tier), &page).await?;
    Ok(labels
        .items
        .into_iter()
        .max_by_key(|l| l.end - l.start)
        .map(|l| l.value))
}

pub async fn confusion(
    store: &Store,
    project_id: &str,
    model_id: &str,
    tier: &str,
) -> Result<Confusion, ApiError> {
    store.project(project_id).await?;
    let g = grammar_model(store, model_id).await?;
    let actions: Vec<String> = g.grammar.actions().iter().map(|s| s.to_string()).collect();
    let mut rows: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    let mut unlabelled = 0;
    for p in store.latest_parses(project_id, model_id).await? {
        let Some(truth) = truth(store, &p.demonstration_id, tier).await? else {
            unlabelled += 1;
            continue;
        };
        let counts = rows
            .entry(truth)
            .or_insert_with(|| vec![0; actions.len() + 1]);
        let seen = p.result["action"].as_str();
        let column = seen
            .and_then(|a| actions.iter().position(|x| x == a))
            .unwrap_or(actions.len());
        counts[column] += 1;
    }
    // Rows in the grammar's action order, then other true labels.
    let mut ordered: Vec<ConfusionRow> = Vec::new();
    for a in &actions {
        if let Some(counts) = rows.remove(a) {
            ordered.push(row(a, counts));
        }
    }
    ordered.extend(rows.into_iter().map(|(t, c)| row(&t, c)));
    let labelled: u64 = ordered.iter().map(|r| r.total).sum();
    let right: u64 = ordered
        .iter()
        .filter_map(|r| {
            actions
                .iter()
                .position(|a| *a == r.truth)
                .map(|i| r.counts[i])
        })
        .sum();
    Ok(Confusion {
        model_id: model_id.to_string(),
        truth_tier: tier.to_string(),
        actions,
        rows: ordered,
        accuracy: (labelled > 0).then(|| right as f64 / labelled as f64),
        unlabelled,
    })
}

fn row(truth: &str, counts: Vec<u64>) -> ConfusionRow {
    ConfusionRow {
        truth: truth.to_string(),
        total: counts.iter().sum(),
        counts,
    }
}

/// What the studio has learned about one kind of object.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Association {
    /// The object's description: the colour its learned histogram shows.
    pub colour: String,
    /// The action most often recognised with objects of that colour.
    pub action: String,
    /// How many of the colour's recognised demonstrations showed that action.
    pub count: u64,
    pub total: u64,
    /// What the action does with the object, in words: "the blue object
    /// goes into the box gently".
    pub sentence: String,
}

/// How the studio says what an action does with the object.
fn phrase(action: &str) -> String {
    match action {
        "PLACE" => "goes into the box gently".into(),
        "DROP" => "is dropped into the box".into(),
        "NEXTBOX" => "goes next to the box".into(),
        other => format!("is handled as {}", other.to_lowercase()),
    }
}

/// Each object colour with the action recognised most often for it.
pub async fn associations(
    store: &Store,
    project_id: &str,
    model_id: &str,
) -> Result<Vec<Association>, ApiError> {
    store.project(project_id).await?;
    grammar_model(store, model_id).await?;
    let mut by_colour: BTreeMap<String, BTreeMap<String, u64>> = BTreeMap::new();
    for p in store.latest_parses(project_id, model_id).await? {
        let Some(action) = p.result["action"].as_str() else {
            continue;
        };
        let Some(colour) = object_colour(store, &p.demonstration_id).await? else {
            continue;
        };
        *by_colour
            .entry(colour)
            .or_default()
            .entry(action.to_string())
            .or_default() += 1;
    }
    Ok(by_colour
        .into_iter()
        .filter_map(|(colour, actions)| {
            let total = actions.values().sum();
            let (action, count) = actions
                .into_iter()
                .max_by_key(|(a, c)| (*c, std::cmp::Reverse(a.clone())))?;
            Some(Association {
                sentence: format!("the {colour} object {}", phrase(&action)),
                colour,
                action,
                count,
                total,
            })
        })
        .collect())
}
