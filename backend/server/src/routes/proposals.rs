//! A demonstration's proposed utterances (from speech detection or
//! recognition) accepted or rejected all at once, in one transaction: the
//! "accept all" and "reject all" of the editor.

use crate::http::error::{ApiResult, Problem};
use crate::http::extract::{Actor, ApiJson};
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use serde::{Deserialize, Serialize};
use taskstudio_storage::{UtterancePatch, UtteranceSource};
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(decide_proposals))
}

/// Keep the proposals as utterances, or delete them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum ProposalDecision {
    Accept,
    Reject,
}

/// Which proposals, and what to do with them.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct DecideProposals {
    pub decision: ProposalDecision,
    /// Only the proposals of this source (default: every proposal).
    pub source: Option<UtteranceSource>,
}

/// What was decided, about which utterances.
#[derive(Debug, Serialize, ToSchema)]
pub struct ProposalsDecided {
    pub decision: ProposalDecision,
    /// The utterances accepted (now plain utterances) or rejected (deleted).
    pub utterance_ids: Vec<String>,
}

/// Accept or reject every proposed utterance of a demonstration (or every
/// one from one source) at once. Each change is its own step of undo.
#[utoipa::path(post, path = "/demonstrations/{id}/proposals", tag = "utterances",
    params(("id" = String, Path)), request_body = DecideProposals,
    responses((status = 200, body = ProposalsDecided), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn decide_proposals(
    State(app): State<AppState>,
    Path(id): Path<String>,
    Actor(actor): Actor,
    ApiJson(body): ApiJson<DecideProposals>,
) -> ApiResult<Json<ProposalsDecided>> {
    app.store.demonstration(&id).await?;
    let proposals: Vec<_> = crate::http::listing::demonstration_utterances(&app.store, &id)
        .await?
        .into_iter()
        .filter(|u| u.proposed && body.source.is_none_or(|s| s == u.source))
        .collect();
    let mut tx = app.store.write(&actor).await?;
    let mut utterance_ids = Vec::with_capacity(proposals.len());
    for u in proposals {
        match body.decision {
            ProposalDecision::Accept => {
                let patch = UtterancePatch {
                    proposed: Some(false),
                    ..Default::default()
                };
                tx.update_utterance(&u.id, u.revision, patch).await?;
            }
            ProposalDecision::Reject => tx.delete_utterance(&u.id, u.revision).await?,
        }
        utterance_ids.push(u.id);
    }
    tx.commit().await?;
    Ok(Json(ProposalsDecided {
        decision: body.decision,
        utterance_ids,
    }))
}
