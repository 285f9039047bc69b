//! `GET /projects/{id}/scene`: the WebSocket over which a meshcat viewer
//! receives the project's scene — every stored command first, then each new
//! one as it comes (binary msgpack frames, meshcat's protocol).

use crate::http::error::{ApiError, Problem};
use crate::state::AppState;
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{Path, State};
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use tokio::sync::broadcast::error::RecvError;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(scene_socket))
}

/// The project's live 3D scene as a WebSocket, for the meshcat viewer (the
/// robot page embeds it). Not a WebSocket request: 400.
#[utoipa::path(get, path = "/projects/{id}/scene", tag = "rnn", params(("id" = String, Path)),
    responses(
        (status = 101, description = "Switching to the WebSocket: binary msgpack frames, meshcat's commands"),
        (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn scene_socket(
    State(app): State<AppState>,
    Path(id): Path<String>,
    upgrade: Result<WebSocketUpgrade, axum::extract::ws::rejection::WebSocketUpgradeRejection>,
) -> Result<Response, ApiError> {
    app.store.project(&id).await?;
    let upgrade = upgrade.map_err(|e| {
        ApiError::bad_request(format!(
            "this is the scene's WebSocket; open it as one ({e})"
        ))
    })?;
    let scene = app.meshcat.scene(&id);
    Ok(upgrade
        .on_upgrade(move |socket| serve_viewer(socket, scene))
        .into_response())
}

async fn serve_viewer(mut socket: WebSocket, scene: Arc<crate::meshcat::Scene>) {
    // Subscribed before the snapshot, so nothing falls between the two.
    let mut updates = scene.subscribe();
    for data in scene.snapshot() {
        if socket.send(Message::Binary(data)).await.is_err() {
            return;
        }
    }
    loop {
        tokio::select! {
            update = updates.recv() => match update {
                Ok(data) => {
                    if socket.send(Message::Binary(data)).await.is_err() {
                        return;
                    }
                }
                // Too slow to keep up: send the whole scene again.
                Err(RecvError::Lagged(_)) => {
                    for data in scene.snapshot() {
                        if socket.send(Message::Binary(data)).await.is_err() {
                            return;
                        }
                    }
                }
                Err(RecvError::Closed) => return,
            },
            incoming = socket.recv() => match incoming {
                Some(Ok(Message::Close(_))) | None | Some(Err(_)) => return,
                Some(Ok(_)) => {} // the viewer's own messages (image captures) are not used
            },
        }
    }
}
