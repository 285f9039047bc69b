//! A T-AOG model as the studio shows and exports it: its grammar drawn as
//! an And-Or graph, and its text formats (JSON body, NLTK's PCFG, SCFG text).

use crate::http::error::ApiResult;
use crate::methods::grammar_graph::{export_grammar, grammar_graph};
use crate::methods::taog::studio::{TAOG_KIND, taog_corpus, taog_grammar};
use crate::routes::models::{ModelExport, ModelKind};
use taskstudio_storage::Model;

/// The model kind of a temporal And-Or graph.
pub const MODEL_KIND: ModelKind = ModelKind {
    name: TAOG_KIND,
    graph: Some(|model| {
        Ok(grammar_graph(
            &taog_grammar(&model.body)?,
            &taog_corpus(&model.body),
        ))
    }),
    export,
};

/// The model as `json` (its body), `pcfg` (NLTK's text) or `scfg` (the
/// studio's action-grammar text).
pub fn export(model: &Model, format: &str) -> ApiResult<ModelExport> {
    let grammar = taog_grammar(&model.body)?;
    let text = grammar.to_text();
    export_grammar(model, &grammar, text, format, ("taog", "a T-AOG"))
}
