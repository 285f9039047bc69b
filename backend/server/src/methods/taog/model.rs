//! A T-AOG model as the studio shows and exports it: its grammar drawn as
//! an And-Or graph, and its text formats (JSON body, NLTK's PCFG, SCFG text).

use crate::http::error::{ApiError, ApiResult};
use crate::methods::grammar_graph::grammar_graph;
use crate::methods::taog::studio::{TAOG_KIND, taog_corpus, taog_grammar};
use crate::routes::models::{ModelExport, ModelKind};
use taskstudio_storage::Model;

/// The model kind of a temporal And-Or graph.
pub const MODEL_KIND: ModelKind = ModelKind {
    name: TAOG_KIND,
    graph: |model| {
        Ok(grammar_graph(
            &taog_grammar(&model.body)?,
            &taog_corpus(&model.body),
        ))
    },
    export,
};

/// The model as `json` (its body), `pcfg` (NLTK's text) or `scfg` (the
/// studio's action-grammar text).
pub fn export(model: &Model, format: &str) -> ApiResult<ModelExport> {
    let grammar = taog_grammar(&model.body)?;
    let (text, ext) = match format {
        "json" => (
            serde_json::to_string_pretty(&model.body).map_err(ApiError::internal)?,
            "json",
        ),
        "pcfg" => (grammar.to_nltk(), "pcfg"),
        "scfg" => (grammar.to_text(), "scfg"),
        other => {
            return Err(ApiError::bad_request(format!(
                "unknown export format {other:?} for a T-AOG; use json, pcfg or scfg"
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
        file_name: format!("taog-v{}.{ext}", model.summary.version),
    })
}
