//! An action grammar as the studio shows and exports it: drawn as an And-Or
//! graph (its rules, without uses: a grammar the teacher wrote has no
//! training corpus), and as text (JSON body, NLTK's PCFG, the teacher's
//! SCFG text).

use crate::http::error::{ApiError, ApiResult};
use crate::methods::grammar_graph::{export_grammar, grammar_graph};
use crate::methods::scfg::studio::SCFG_KIND;
use crate::routes::models::{ModelExport, ModelKind};
use taskstudio_learn::grammar::Scfg;
use taskstudio_storage::Model;

/// The model kind of a stochastic action grammar.
pub const MODEL_KIND: ModelKind = ModelKind {
    name: SCFG_KIND,
    graph: Some(|model| Ok(grammar_graph(&grammar_of(model)?, &[]))),
    export,
};

fn grammar_of(model: &Model) -> ApiResult<Scfg> {
    serde_json::from_value(model.body["grammar"].clone())
        .map_err(|e| ApiError::internal(format!("an scfg model without a grammar: {e}")))
}

/// The model as `json` (its body), `pcfg` (NLTK's text) or `scfg` (the
/// grammar's text as the teacher wrote it).
pub fn export(model: &Model, format: &str) -> ApiResult<ModelExport> {
    let grammar = grammar_of(model)?;
    let text = match model.body["text"].as_str() {
        Some(text) => text.to_string(),
        None => grammar.to_text(),
    };
    export_grammar(model, &grammar, text, format, ("scfg", "an action grammar"))
}
