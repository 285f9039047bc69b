//! The ZeroMQ endpoint of meshcat's server (a REP socket), so that
//! meshcat-python's `Visualizer(zmq_url=…)`, Drake's and Pinocchio's
//! meshcat clients draw into the studio. Each request is answered as
//! meshcat's own server answers it:
//!
//! - `url` → the address of the robot page where the scene is shown;
//! - `wait` → `ok` once a viewer has the scene open;
//! - `[command, path, msgpack]` with a command of `scene::COMMANDS` →
//!   stored in and sent to the scene of the project clients draw into
//!   (`MeshcatHub::client_project`: `--meshcat-project`, or the project
//!   whose robot a teacher drew last), then `ok`;
//! - anything else → `error: …`.

use crate::meshcat::MeshcatHub;
use crate::meshcat::scene::COMMANDS;
use std::sync::Arc;
use std::time::Duration;
use zeromq::{RepSocket, Socket, SocketRecv, SocketSend, ZmqMessage};

/// Binds `endpoint` (`tcp://127.0.0.1:6000`) and answers clients until
/// the server stops. `page_base` is the studio's address (`http://…`).
pub async fn bind(
    endpoint: &str,
    hub: Arc<MeshcatHub>,
    page_base: String,
) -> anyhow::Result<tokio::task::JoinHandle<()>> {
    let mut socket = RepSocket::new();
    socket
        .bind(endpoint)
        .await
        .map_err(|e| anyhow::anyhow!("cannot bind meshcat's ZeroMQ endpoint {endpoint}: {e}"))?;
    tracing::info!("meshcat clients may connect to {endpoint}");
    Ok(tokio::spawn(async move {
        loop {
            let request = match socket.recv().await {
                Ok(m) => m,
                Err(e) => {
                    tracing::warn!("meshcat ZeroMQ endpoint: {e}");
                    continue;
                }
            };
            let reply = answer(&hub, &page_base, request).await;
            if let Err(e) = socket.send(ZmqMessage::from(reply)).await {
                tracing::warn!("meshcat ZeroMQ endpoint: cannot reply: {e}");
            }
        }
    }))
}

async fn answer(hub: &MeshcatHub, page_base: &str, request: ZmqMessage) -> String {
    let frames = request.into_vec();
    let command = frames
        .first()
        .map(|f| String::from_utf8_lossy(f).into_owned())
        .unwrap_or_default();
    match command.as_str() {
        "url" => match hub.client_project() {
            Some(p) => format!("{page_base}/projects/{p}/robot"),
            None => format!("{page_base}/"),
        },
        "wait" => {
            // meshcat's server answers once a browser has the scene open.
            loop {
                if let Some(p) = hub.client_project()
                    && hub.scene(&p).viewers() > 0
                {
                    return "ok".into();
                }
                tokio::time::sleep(Duration::from_millis(100)).await;
            }
        }
        c if COMMANDS.contains(&c) => {
            if frames.len() != 3 {
                return "error: expected 3 frames".into();
            }
            let Some(project) = hub.client_project() else {
                return "error: no studio project has its robot page open; open one first".into();
            };
            let path = String::from_utf8_lossy(&frames[1]).into_owned();
            match hub.scene(&project).apply(c, &path, frames[2].clone()) {
                Ok(()) => "ok".into(),
                Err(e) => format!("error: {e}"),
            }
        }
        other => format!("error: unrecognized command {other:?}"),
    }
}
