//! The ZeroMQ endpoint of meshcat's server (a REP socket), so that
//! meshcat-python's `Visualizer(zmq_url=…)`, Drake's and Pinocchio's
//! meshcat clients draw into the studio. Each request is answered as
//! meshcat's own server answers it:
//!
//! - `url` → the address of the robot page where the scene is shown;
//! - `wait` → `ok` once a viewer has the scene open, or an error after
//!   [`WAIT_LIMIT`] (meshcat's own server waits for ever; the socket answers
//!   no one else meanwhile);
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

/// How long `wait` waits for a viewer before it answers with an error.
pub const WAIT_LIMIT: Duration = Duration::from_secs(120);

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
            let reply = answer(&hub, &page_base, request, WAIT_LIMIT).await;
            if let Err(e) = socket.send(ZmqMessage::from(reply)).await {
                tracing::warn!("meshcat ZeroMQ endpoint: cannot reply: {e}");
            }
        }
    }))
}

async fn answer(
    hub: &MeshcatHub,
    page_base: &str,
    request: ZmqMessage,
    wait_limit: Duration,
) -> String {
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
            let deadline = tokio::time::Instant::now() + wait_limit;
            loop {
                if let Some(p) = hub.client_project()
                    && hub.scene(&p).viewers() > 0
                {
                    return "ok".into();
                }
                if tokio::time::Instant::now() >= deadline {
                    return format!(
                        "error: no browser opened the scene within {} s; open the project's robot page",
                        wait_limit.as_secs()
                    );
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

#[cfg(test)]
mod tests {
    use super::*;

    fn request(frames: &[&[u8]]) -> ZmqMessage {
        let mut m = ZmqMessage::from(frames[0].to_vec());
        for f in &frames[1..] {
            m.push_back(f.to_vec().into());
        }
        m
    }

    #[tokio::test]
    async fn wait_gives_up_without_a_viewer_and_commands_need_a_project() {
        let hub = MeshcatHub::new(None);
        let limit = Duration::from_millis(250);
        let reply = answer(&hub, "http://s", request(&[b"wait"]), limit).await;
        assert!(reply.starts_with("error: no browser"), "{reply}");
        let reply = answer(&hub, "http://s", request(&[b"url"]), limit).await;
        assert_eq!(reply, "http://s/");
        let set = request(&[b"set_transform", b"/meshcat/a", b"\x80"]);
        let reply = answer(&hub, "http://s", set, limit).await;
        assert!(reply.contains("open one first"), "{reply}");
        // With a project and a viewer there, wait answers at once.
        let hub = MeshcatHub::new(Some("p".into()));
        let _viewer = hub.scene("p").subscribe();
        assert_eq!(
            answer(&hub, "http://s", request(&[b"wait"]), limit).await,
            "ok"
        );
    }
}
