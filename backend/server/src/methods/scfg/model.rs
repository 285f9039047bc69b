//! An action grammar as the studio shows and exports it: drawn as an And-Or
//! graph (its rules, without uses: a grammar the teacher wrote has no
//! training corpus), and as text (JSON body, NLTK's PCFG, the teacher's
//! SCFG text).

use crate::http::error::{ApiError, ApiResult};
use crate::methods::grammar_graph::grammar_graph;
use crate::methods::scfg::studio::SCFG_KIND;
use crate::routes::models::{ModelExport, ModelKind};
use taskstudio_learn::grammar::Scfg;
use taskstudio_storage::Model;

/// The model kind of a stochastic action grammar.
pub const MODEL_KIND: ModelKind = ModelKind {
    name: SCFG_KIND,
    graph: |model| Ok(grammar_graph(&grammar_of(model)?, &[])),
    export,
};

fn grammar_of(model: &Model) -> ApiResult<Scfg> {
    serde_json::from_value(model.body["grammar"].clone())
        .map_err(|e| ApiError::internal(format!("an scfg model without a grammar: {e}")))
}

/// The model as `json` (its body), `pcfg` (NLTK's text) or `scfg` (the
/// grammar's text as the teacher wrote it).
pub fn export(model: &Model, format: &str) -> ApiResult<ModelExport> {
    let (text, ext) = match format {
        "json" => (
            serde_json::to_string_pretty(&model.body).map_err(ApiError::internal)?,
            "json",
        ),
        "pcfg" => (grammar_of(model)?.to_nltk(), "pcfg"),
        "scfg" => match model.body["text"].as_str() {
            Some(text) => (text.to_string(), "scfg"),
            None => (grammar_of(model)?.to_text(), "scfg"),
        },
        other => {
            return Err(ApiError::bad_request(format!(
                "unknown export format {other:?} for an action grammar; use json, pcfg or scfg"
            ))
            .with_field("format"));
        }
    };
    let media_type = if ext == "json" {
        "application/json"
    } else {
        "text/plain; charset=utf-8"
    };
    Ok(ModelExport {
        text,
        media_type,
        file_name: format!("scfg-v{}.{ext}", model.summary.version),
    })
}
