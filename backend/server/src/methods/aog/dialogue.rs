//! Correction dialogues between the studio and a teacher about one
//! demonstration and one model: start one (narrate the parse, ask the first
//! question), answer a turn (read the act, store its corrections as labels
//! with the turn as provenance, re-parse under all corrections, reply).
//!
//! The corrections are the demonstration's labels in the tiers `action`,
//! `not-action` and `segment` (unit state), whoever wrote them, applied in
//! the order they were made; so an undo anywhere (the editor's, or "undo" in
//! the dialogue) is seen by the next turn. The pure logic is
//! `taskstudio_learn::dialogue`.

use crate::http::error::ApiError;
use crate::methods::aog::learning::{ParseInput as Context, parse_input as load};
use crate::methods::aog::parse_body::{AogParse, describe_parse};
use serde::{Deserialize, Serialize};
use taskstudio_learn::dialogue::{
    self, Correction, Granularity, Outcome, Question, Reading, narrate,
};
use taskstudio_learn::parse::{ParseConfig, ParseResult};
use taskstudio_storage::{
    Dialogue, DialogueTurn, LabelUnit, NewLabel, PageRequest, Store, TurnEdit, UndoDirection,
};
use utoipa::ToSchema;

/// The label tiers that hold corrections.
pub const CORRECTION_TIERS: [&str; 3] = ["action", "not-action", "segment"];

/// Questions stop when every open item is at least this confident.
pub const DEFAULT_THRESHOLD: f64 = 0.9;

/// What the server keeps in `dialogue.state`.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct State {
    granularity: Granularity,
    question: Option<Question>,
    /// Spans the teacher skipped (not asked again).
    #[serde(default)]
    skipped: Vec<(usize, usize)>,
    threshold: f64,
    k: usize,
}

#[derive(Debug, Serialize, ToSchema)]
pub struct StepView {
    /// 1-based, as the teacher names steps.
    pub index: usize,
    pub node: Option<usize>,
    pub name: Option<String>,
    pub state_span: (usize, usize),
    pub time_span_ms: (i64, i64),
    /// How well the parse fits the step, in (0, 1]: the confidence the parse
    /// itself reports for the span (the parse panel shows the same figure).
    pub confidence: f64,
    /// How sure the studio is of the step's label: `confidence` times the
    /// label's share of the node's instances (0 without a label), 1 once the
    /// teacher answered. The studio asks about the lowest first.
    pub label_confidence: f64,
    pub corrected: bool,
}

#[derive(Debug, Serialize, ToSchema)]
pub struct QuestionView {
    pub state_span: (usize, usize),
    pub time_span_ms: (i64, i64),
    pub label: Option<String>,
    /// The step (1-based) it is, when it is one at the dialogue's granularity.
    pub step: Option<usize>,
}

#[derive(Debug, Serialize, ToSchema)]
pub struct DialogueView {
    pub id: String,
    pub demonstration_id: String,
    pub model_id: String,
    #[schema(value_type = DialogueStatus)]
    pub status: String,
    pub granularity: Granularity,
    pub created_at: chrono::DateTime<chrono::Utc>,
    pub updated_at: chrono::DateTime<chrono::Utc>,
    pub turns: Vec<DialogueTurn>,
    /// The parse under the corrections (as `GET /parses/{id}` describes one).
    pub parse: AogParse,
    pub steps: Vec<StepView>,
    pub question: Option<QuestionView>,
}

/// Whether a dialogue still takes turns.
#[derive(Debug, ToSchema)]
#[serde(rename_all = "lowercase")]
#[allow(dead_code)] // a schema only: the status is stored as its text
pub enum DialogueStatus {
    Open,
    Closed,
}

#[derive(Debug, Serialize, ToSchema)]
pub struct TurnResult {
    pub dialogue: DialogueView,
    pub reply: DialogueTurn,
    pub edits: Vec<TurnEdit>,
}

/// The demonstration's corrections, oldest first.
async fn corrections(store: &Store, demonstration_id: &str) -> Result<Vec<Correction>, ApiError> {
    let all = PageRequest {
        cursor: None,
        limit: Some(500),
    };
    let mut labels = Vec::new();
    for tier in CORRECTION_TIERS {
        labels.extend(
            store
                .labels(demonstration_id, Some(tier), &all)
                .await?
                .items,
        );
    }
    labels.sort_by(|a, b| (a.created_at, &a.id).cmp(&(b.created_at, &b.id)));
    Ok(labels
        .iter()
        .filter(|l| l.unit == LabelUnit::State)
        .filter_map(|l| {
            Correction::from_label(&l.tier, &l.value, (l.start as usize, l.end as usize))
        })
        .collect())
}

/// Parses under the corrections, off the async runtime.
async fn reparse(
    ctx: Context,
    k: usize,
    corrections: Vec<Correction>,
) -> Result<(Context, ParseResult, Reading), ApiError> {
    tokio::task::spawn_blocking(move || {
        let config = ParseConfig {
            k,
            ..ParseConfig::default()
        };
        let (parse, reading) = dialogue::reparse(&ctx.g, &ctx.states, &config, &corrections);
        (ctx, parse, reading)
    })
    .await
    .map_err(|e| ApiError::internal(format!("parsing crashed: {e}")))
}

/// The least sure of the steps the teacher sees (at the task granularity,
/// whose one step is the whole demonstration: of the intermediate steps).
fn next_question(reading: &Reading, state: &State) -> Option<Question> {
    let granularity = match state.granularity {
        Granularity::Task => Granularity::Intermediate,
        g => g,
    };
    let steps = reading.steps(granularity);
    reading
        .next_step_question(&steps, &state.skipped, state.threshold)
        .map(Question::of)
}

fn view(
    d: Dialogue,
    state: &State,
    ctx: &Context,
    parse: &ParseResult,
    reading: &Reading,
) -> DialogueView {
    let steps = reading.steps(state.granularity);
    let step_views = steps
        .iter()
        .enumerate()
        .map(|(i, s)| StepView {
            index: i + 1,
            node: s.node,
            name: s.frame.as_ref().map(ToString::to_string),
            state_span: s.span,
            time_span_ms: narrate::span_ms(s.span, &ctx.t_ms),
            confidence: s.fit,
            label_confidence: s.confidence,
            corrected: s.corrected,
        })
        .collect();
    let question = state.question.as_ref().map(|q| QuestionView {
        state_span: q.span,
        time_span_ms: narrate::span_ms(q.span, &ctx.t_ms),
        label: q.frame.as_ref().map(ToString::to_string),
        step: steps.iter().position(|s| s.span == q.span).map(|i| i + 1),
    });
    DialogueView {
        id: d.id,
        demonstration_id: d.demonstration_id,
        model_id: d.model_id,
        status: d.status,
        granularity: state.granularity,
        created_at: d.created_at,
        updated_at: d.updated_at,
        turns: d.turns,
        parse: describe_parse(&ctx.g, parse, &ctx.t_ms),
        steps: step_views,
        question,
    }
}

fn ask(state: &State, t_ms: &[i64]) -> String {
    match &state.question {
        Some(q) => narrate::question(q, t_ms),
        None => "I am confident about the rest. Say \u{201c}stop\u{201d} when you are done, or name steps to correct them (\u{201c}steps 2 and 3 together are called …\u{201d}).".into(),
    }
}

/// Starts a dialogue: parses under the existing corrections, narrates, asks.
pub async fn start(
    store: &Store,
    actor: &str,
    demonstration_id: &str,
    model_id: &str,
    granularity: Granularity,
) -> Result<DialogueView, ApiError> {
    let ctx = load(store, demonstration_id, model_id).await?;
    let k = ParseConfig::default().k;
    let (ctx, parse, reading) =
        reparse(ctx, k, corrections(store, demonstration_id).await?).await?;
    let mut state = State {
        granularity,
        question: None,
        skipped: Vec::new(),
        threshold: DEFAULT_THRESHOLD,
        k,
    };
    state.question = next_question(&reading, &state);
    let text = format!(
        "{} {}",
        narrate::narrate(&reading, granularity),
        ask(&state, &ctx.t_ms)
    );
    let state_json = serde_json::to_value(&state).map_err(|e| ApiError::internal(e.to_string()))?;
    let mut tx = store.write(actor).await?;
    let id = tx
        .create_dialogue(demonstration_id, model_id, &state_json)
        .await?
        .id;
    tx.add_turn(&id, "studio", &text, &serde_json::json!([]))
        .await?;
    tx.commit().await?;
    let d = store.dialogue(&id).await?;
    Ok(view(d, &state, &ctx, &parse, &reading))
}

fn read_state(d: &Dialogue) -> State {
    serde_json::from_value(d.state.clone()).unwrap_or(State {
        granularity: Granularity::default(),
        question: None,
        skipped: Vec::new(),
        threshold: DEFAULT_THRESHOLD,
        k: ParseConfig::default().k,
    })
}

/// A stored dialogue as it stands now (re-parsed under today's corrections).
pub async fn get(store: &Store, id: &str) -> Result<DialogueView, ApiError> {
    present(store, store.dialogue(id).await?).await
}

/// [`get`] of a dialogue already read.
pub async fn present(store: &Store, d: Dialogue) -> Result<DialogueView, ApiError> {
    let state = read_state(&d);
    let ctx = load(store, &d.demonstration_id, &d.model_id).await?;
    let (ctx, parse, reading) =
        reparse(ctx, state.k, corrections(store, &d.demonstration_id).await?).await?;
    Ok(view(d, &state, &ctx, &parse, &reading))
}

/// Reads one teacher turn and answers it.
pub async fn answer(
    store: &Store,
    actor: &str,
    id: &str,
    text: &str,
) -> Result<TurnResult, ApiError> {
    let d = store.dialogue(id).await?;
    if d.status != "open" {
        return Err(ApiError::conflict(
            "the dialogue is closed; start a new one",
        ));
    }
    let text = text.trim();
    if text.is_empty() {
        return Err(ApiError::bad_request(
            "say something: the turn's text is empty",
        ));
    }
    // Checked before the text is read as a dialogue act (that costs time per character).
    if text.chars().count() > taskstudio_storage::MAX_TEXT {
        return Err(ApiError::bad_request(format!(
            "the turn is longer than {} characters",
            taskstudio_storage::MAX_TEXT
        ))
        .with_field("text"));
    }
    let mut state = read_state(&d);
    let grammar = crate::frame_grammar::demonstration_grammar(store, &d.demonstration_id).await?;
    let ctx = load(store, &d.demonstration_id, &d.model_id).await?;
    let (ctx, _, reading) =
        reparse(ctx, state.k, corrections(store, &d.demonstration_id).await?).await?;
    let act = dialogue::parse_act(text, &|p| crate::frame_grammar::frame_of(&grammar, p));
    let outcome = dialogue::interpret(
        &act,
        state.question.as_ref(),
        &reading.steps(state.granularity),
    );

    let mut tx = store.write(actor).await?;
    let seq = tx
        .add_turn(id, "teacher", text, &serde_json::json!([]))
        .await?;
    let mut edits = Vec::new();
    let mut status = "open";
    let ack = match &outcome {
        Outcome::Correct(list) => {
            let mut said = Vec::new();
            for (c, act_name) in list {
                let label = tx
                    .create_label(
                        &d.demonstration_id,
                        NewLabel {
                            tier: c.tier().into(),
                            unit: LabelUnit::State,
                            start: c.span.0 as i64,
                            end: c.span.1 as i64,
                            value: c.value(),
                            source: format!("dialogue:{id}#{seq}"),
                        },
                    )
                    .await?;
                let event_seq = tx.last_event_seq(&label.id).await?;
                edits.push(TurnEdit {
                    act: act_name.to_string(),
                    label_id: label.id,
                    tier: label.tier,
                    value: label.value,
                    state_span: Some((c.span.0 as i64, c.span.1 as i64)),
                    event_seq,
                });
                said.push(acknowledge(act_name, c, &ctx.t_ms));
            }
            state.question = None;
            said.join(" ")
        }
        Outcome::Undo => match tx.undo(&d.demonstration_id, UndoDirection::Undo).await? {
            Some(r) => {
                edits.push(TurnEdit {
                    act: "undo".into(),
                    label_id: r.entity_id,
                    tier: r.entity,
                    value: String::new(),
                    state_span: None,
                    event_seq: Some(r.reversed_seq),
                });
                state.question = None;
                "Undone.".to_string()
            }
            None => "There is nothing of yours to undo.".to_string(),
        },
        Outcome::Stop => {
            status = "closed";
            state.question = None;
            "Thank you. Your corrections are stored as labels; \u{201c}Learn again\u{201d} trains a new model version with them.".to_string()
        }
        Outcome::Skip => {
            if let Some(q) = state.question.take() {
                state.skipped.push(q.span);
            }
            "OK, skipping that one.".to_string()
        }
        Outcome::Clarify(q) => q.clone(),
    };
    let edits_json = serde_json::to_value(&edits).map_err(|e| ApiError::internal(e.to_string()))?;
    tx.set_turn_edits(id, seq, &edits_json).await?;
    tx.commit().await?;

    // Re-parse under the corrections as they are now, and ask the next question.
    let (ctx, parse, reading) =
        reparse(ctx, state.k, corrections(store, &d.demonstration_id).await?).await?;
    let reply_text = if matches!(outcome, Outcome::Clarify(_)) || status == "closed" {
        ack
    } else {
        state.question = next_question(&reading, &state);
        format!("{ack} {}", ask(&state, &ctx.t_ms))
    };
    let state_json = serde_json::to_value(&state).map_err(|e| ApiError::internal(e.to_string()))?;
    let mut tx = store.write(actor).await?;
    let reply_seq = tx
        .add_turn(id, "studio", &reply_text, &serde_json::json!([]))
        .await?;
    let d = tx.update_dialogue(id, status, &state_json).await?;
    tx.commit().await?;
    let reply = d
        .turns
        .iter()
        .find(|t| t.seq == reply_seq)
        .cloned()
        .ok_or_else(|| ApiError::internal("the reply turn was not stored"))?;
    Ok(TurnResult {
        dialogue: view(d, &state, &ctx, &parse, &reading),
        reply,
        edits,
    })
}

fn acknowledge(act: &str, c: &Correction, t_ms: &[i64]) -> String {
    let when = narrate::span_clock(c.span, t_ms);
    let what = c.frame.as_ref().map(narrate::phrase).unwrap_or_default();
    match act {
        "confirm" => format!("Good: {when} was \u{201c}{what}\u{201d}."),
        "reject" => format!("OK, {when} was not \u{201c}{what}\u{201d}."),
        "relabel" => format!("Thanks: {when} was \u{201c}{what}\u{201d}."),
        "split" => format!("Noted: {when} was more than one step."),
        "merge" => format!("OK: {when} was one step."),
        "name" => format!("Got it: {when} is \u{201c}{what}\u{201d}."),
        _ => "Noted.".into(),
    }
}
