//! The tactile-glove studio's routes: a glove demonstration's view (heat
//! maps and the reconstructed hand) and importing jAOG corpora and grammars
//! as T-AOG models. Segmentation and grammar learning run as the
//! `segment-glove` and `learn-taog` jobs.

use crate::cli::grammar::{CorpusError, corpus_from_text, parse_names};
use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::{Actor, ApiJson, ApiQuery};
use crate::methods::taog::studio::{
    GloveView, glove_view, jaog_to_scfg, read_recording, save_taog,
};
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use taskstudio_datasets::glove::POSE_STREAM;
use taskstudio_learn::taog::induce::{InductionConfig, induce};
use taskstudio_storage::ModelSummary;
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(get_glove))
        .routes(routes!(import_jaog))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct GloveQuery {
    /// Frames per second to send at most (default 20).
    rate_hz: Option<f64>,
}

/// A glove demonstration as the view draws it: `t_ms`, `pose` and `force`
/// (`names`, `values[channel][frame]`), and `hand` (`points[frame][p]` in
/// the room frame, metres: the wrist, the 15 phalanx joints, the 5
/// fingertips; `bones` as point pairs; `bone_sensor`: the force channel on
/// each bone; `palm_sensors`).
#[utoipa::path(get, path = "/demonstrations/{id}/glove", tag = "taog",
    params(("id" = String, Path), GloveQuery),
    responses((status = 200, body = GloveView), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn get_glove(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<GloveQuery>,
) -> ApiResult<Json<GloveView>> {
    let rec = read_recording(&app.store, &id).await?.ok_or_else(|| {
        ApiError::not_found(format!(
            "demonstration {id} has no {POSE_STREAM} stream (it is not a glove recording)"
        ))
    })?;
    let rate = q.rate_hz.unwrap_or(20.0).clamp(1.0, 120.0);
    Ok(Json(glove_view(&rec, rate)))
}

#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct JaogImport {
    /// A jAOG grammar (`grammar.txt`); without it, a grammar is induced from the corpus.
    pub grammar: Option<String>,
    /// A jAOG corpus (`sentences.txt`) or one sequence per line; the model is scored on it.
    pub corpus: Option<String>,
    /// Names for the ids: lines `name,id` with 1-based ids (OpenBottle's
    /// `annotation_mapping_iros2017.txt`).
    pub names: Option<String>,
    /// Induction's seed (default 2013) when there is no grammar.
    pub seed: Option<u64>,
}

/// Import a jAOG grammar and/or corpus as the project's next `taog` model:
/// the grammar as given (scored on the corpus when there is one), or one
/// induced from the corpus. 400 says what is wrong and where.
#[utoipa::path(post, path = "/projects/{id}/taog/import", tag = "taog", params(("id" = String, Path)),
    request_body = JaogImport,
    responses((status = 201, body = ModelSummary), (status = 400, body = Problem), (status = 404, body = Problem),
        (status = 408, body = Problem)))]
async fn import_jaog(
    State(app): State<AppState>,
    Path(id): Path<String>,
    Actor(actor): Actor,
    ApiJson(body): ApiJson<JaogImport>,
) -> ApiResult<(StatusCode, Json<ModelSummary>)> {
    app.store.project(&id).await?;
    let started = std::time::Instant::now();
    let limit = app.config.request_timeout;
    let (names, corpus, grammar_text, seed) = (body.names, body.corpus, body.grammar, body.seed);
    // Parsing and induction run off the async workers, and induction stops
    // when the request's time is up.
    let (grammar, source, corpus) = crate::http::blocking::off_runtime(move || {
        let problem = |e: CorpusError| {
            let at = if e.in_names { "names" } else { "corpus" };
            ApiError::bad_request(format!("{at}:{}", e.message))
        };
        let names = match &names {
            Some(text) => Some(parse_names(text).map_err(problem)?),
            None => None,
        };
        let corpus = match &corpus {
            Some(text) => corpus_from_text(text, names.as_ref()).map_err(problem)?,
            None => Vec::new(),
        };
        let (grammar, source) = match &grammar_text {
            Some(text) => (jaog_to_scfg(text, &names.unwrap_or_default())?, "jaog"),
            None if !corpus.is_empty() => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed.unwrap_or(2013));
                let config = InductionConfig {
                    interrupt: taskstudio_learn::Interrupt::new(move || started.elapsed() > limit),
                    ..InductionConfig::default()
                };
                (induce(&corpus, &config, &mut rng).to_scfg(), "induced")
            }
            None => {
                return Err(ApiError::bad_request(
                    "give a grammar, a corpus, or both".to_string(),
                ));
            }
        };
        Ok((grammar, source, corpus))
    })
    .await?;
    if started.elapsed() > limit {
        return Err(ApiError::new(
            StatusCode::REQUEST_TIMEOUT,
            "request-timeout",
            "inducing a grammar from this corpus takes longer than a request may; \
             run a learn-taog job instead",
        ));
    }
    let model = save_taog(
        &app.store,
        &actor,
        &id,
        &grammar,
        &corpus,
        serde_json::json!({"source": source}),
        serde_json::json!({"imported_by": actor, "sequences": corpus.len()}),
    )
    .await?;
    Ok((StatusCode::CREATED, Json(model)))
}
