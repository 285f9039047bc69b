//! A project's frame grammar: read it, check a draft (for live errors in the
//! editor), try a sentence, save it, and parse every utterance again with it.

use crate::frame_grammar::{frame_of, parse_grammar, project_grammar};
use crate::http::error::{ApiResult, Problem};
use crate::http::extract::{Actor, ApiJson};
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use serde::{Deserialize, Serialize};
use taskstudio_learn::VerbFrame;
use taskstudio_learn::frames::{FrameGrammar, default_cloth_grammar};
use taskstudio_storage::UtterancePatch;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(get_grammar, put_grammar))
        .routes(routes!(check_grammar))
        .routes(routes!(try_grammar))
        .routes(routes!(apply_grammar))
}

/// A project's grammar.
#[derive(Debug, Serialize, ToSchema)]
pub struct GrammarView {
    pub text: String,
    /// True while the project uses the default (cloth-folding) grammar.
    pub is_default: bool,
    pub frames: usize,
    pub nets: usize,
}

#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct GrammarText {
    /// The grammar; `null` (on PUT) goes back to the default grammar.
    pub text: Option<String>,
}

/// Whether a draft grammar parses, and where it does not.
#[derive(Debug, Serialize, ToSchema)]
pub struct GrammarCheck {
    pub ok: bool,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub message: Option<String>,
    pub frames: usize,
    pub nets: usize,
}

#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TrySentence {
    pub sentence: String,
    /// A draft grammar to try instead of the saved one.
    pub grammar: Option<String>,
}

#[derive(Debug, Serialize, ToSchema)]
pub struct TryResult {
    /// `null` when the grammar does not parse the sentence.
    pub verb_frame: Option<VerbFrame>,
    /// The frame in the text form, e.g. `FOLD [PART: right sleeve]`.
    pub text: Option<String>,
}

/// What re-parsing the project's utterances did.
#[derive(Debug, Serialize, ToSchema)]
pub struct ApplyResult {
    pub utterances: usize,
    pub parsed: usize,
    pub unparsed: usize,
    pub changed: usize,
}

fn view(g: &FrameGrammar, is_default: bool) -> GrammarView {
    GrammarView {
        text: g.to_string(),
        is_default,
        frames: g.frames().len(),
        nets: g.nets().len(),
    }
}

/// The project's frame grammar.
#[utoipa::path(get, path = "/projects/{id}/frame-grammar", tag = "frames", params(("id" = String, Path)),
    responses((status = 200, body = GrammarView), (status = 404, body = Problem)))]
async fn get_grammar(
    State(app): State<AppState>,
    Path(id): Path<String>,
) -> ApiResult<Json<GrammarView>> {
    match app.store.frame_grammar(&id).await? {
        Some(text) => {
            let g = parse_grammar(text.clone()).await?;
            Ok(Json(GrammarView {
                text,
                ..view(&g, false)
            }))
        }
        None => Ok(Json(view(&default_cloth_grammar(), true))),
    }
}

/// Save the project's grammar (400 with line and column when it does not
/// parse; nothing is saved then). Utterances keep their frames until
/// `POST …/frame-grammar/apply`.
#[utoipa::path(put, path = "/projects/{id}/frame-grammar", tag = "frames", params(("id" = String, Path)),
    request_body = GrammarText,
    responses((status = 200, body = GrammarView), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn put_grammar(
    State(app): State<AppState>,
    Path(id): Path<String>,
    Actor(actor): Actor,
    ApiJson(body): ApiJson<GrammarText>,
) -> ApiResult<Json<GrammarView>> {
    let parsed = match &body.text {
        Some(text) => Some(parse_grammar(text.clone()).await?),
        None => None,
    };
    let mut tx = app.store.write(&actor).await?;
    tx.set_frame_grammar(&id, body.text.as_deref()).await?;
    tx.commit().await?;
    Ok(Json(match (parsed, body.text) {
        (Some(g), Some(text)) => GrammarView {
            text,
            ..view(&g, false)
        },
        _ => view(&default_cloth_grammar(), true),
    }))
}

/// Check a draft grammar without saving it (always 200; `ok` says whether it parses).
#[utoipa::path(post, path = "/frame-grammar/check", tag = "frames", request_body = GrammarText,
    responses((status = 200, body = GrammarCheck)))]
async fn check_grammar(ApiJson(body): ApiJson<GrammarText>) -> ApiResult<Json<GrammarCheck>> {
    let text = body.text.unwrap_or_default();
    let parsed = crate::http::blocking::off_runtime(move || Ok(FrameGrammar::parse(&text))).await?;
    Ok(Json(match parsed {
        Ok(g) => GrammarCheck {
            ok: true,
            line: None,
            column: None,
            message: None,
            frames: g.frames().len(),
            nets: g.nets().len(),
        },
        Err(e) => GrammarCheck {
            ok: false,
            line: Some(e.line),
            column: Some(e.column),
            message: Some(e.message),
            frames: 0,
            nets: 0,
        },
    }))
}

/// Parse one sentence with the project's grammar (or a draft).
#[utoipa::path(post, path = "/projects/{id}/frame-grammar/try", tag = "frames", params(("id" = String, Path)),
    request_body = TrySentence,
    responses((status = 200, body = TryResult), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn try_grammar(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiJson(body): ApiJson<TrySentence>,
) -> ApiResult<Json<TryResult>> {
    let grammar = match body.grammar {
        Some(text) => {
            app.store.project(&id).await?;
            parse_grammar(text).await?
        }
        None => project_grammar(&app.store, &id).await?,
    };
    let verb_frame = frame_of(&grammar, &body.sentence);
    Ok(Json(TryResult {
        text: verb_frame.as_ref().map(ToString::to_string),
        verb_frame,
    }))
}

/// Parse every utterance of the project again with its grammar, in one
/// transaction (each changed utterance gets a new revision and an event).
#[utoipa::path(post, path = "/projects/{id}/frame-grammar/apply", tag = "frames", params(("id" = String, Path)),
    responses((status = 200, body = ApplyResult), (status = 404, body = Problem)))]
async fn apply_grammar(
    State(app): State<AppState>,
    Path(id): Path<String>,
    Actor(actor): Actor,
) -> ApiResult<Json<ApplyResult>> {
    let grammar = project_grammar(&app.store, &id).await?;
    let all = crate::http::listing::project_utterances(&app.store, &id).await?;
    let mut result = ApplyResult {
        utterances: all.len(),
        parsed: 0,
        unparsed: 0,
        changed: 0,
    };
    let mut tx = app.store.write(&actor).await?;
    for u in all {
        let frame = frame_of(&grammar, &u.text);
        if frame.is_some() {
            result.parsed += 1;
        } else {
            result.unparsed += 1;
        }
        if frame != u.verb_frame {
            result.changed += 1;
            let patch = UtterancePatch {
                verb_frame: Some(frame),
                ..UtterancePatch::default()
            };
            tx.update_utterance(&u.id, u.revision, patch).await?;
        }
    }
    tx.commit().await?;
    Ok(Json(result))
}
