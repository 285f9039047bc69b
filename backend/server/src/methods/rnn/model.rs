//! An `rnn` model as the studio exports it: `json`, the model file that
//! `taskstudio rnn forward` reads (its weights only; the body adds the
//! task, vocabulary, loss curve and scores). It has no graph to draw.

use crate::http::error::{ApiError, ApiResult};
use crate::methods::rnn::studio::{RNN_KIND, RnnBody};
use crate::routes::models::{ModelExport, ModelKind};
use taskstudio_storage::Model;

pub const MODEL_KIND: ModelKind = ModelKind {
    name: RNN_KIND,
    graph: None,
    export,
};

/// The model as `json`: the model file.
pub fn export(model: &Model, format: &str) -> ApiResult<ModelExport> {
    if format != "json" {
        return Err(ApiError::bad_request(format!(
            "unknown export format {format:?} for an rnn model; use json"
        ))
        .with_field("format"));
    }
    let (body, _) = RnnBody::of(model)?;
    Ok(ModelExport {
        text: serde_json::to_string_pretty(&body.model).map_err(ApiError::internal)?,
        media_type: "application/json",
        file_name: format!("rnn-v{}.json", model.summary.version),
    })
}
