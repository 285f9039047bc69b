//! `GET /demonstrations/{id}/scene`: a demonstration in meshcat's viewer,
//! for its page to play in step with its time. A stream recorded from the
//! project's scene (kind `meshcat_poses`) replays the objects it was
//! recorded with; a `joints` stream poses the flag robot (holding the flags
//! of its `vision` stream, if it has one), or with ten joints the bell robot
//! (before the bells of its six-value `vision` stream). Either way the motion is one
//! `set_animation`, loaded paused, which the page seeks.

use crate::http::error::{ApiError, Problem};
use crate::meshcat::Scene;
use crate::meshcat::record::{POSES_KIND, poses_of};
use crate::meshcat::replay::{PathPoses, animation};
use crate::methods::rnn::{bell_robot, robot};
use crate::state::AppState;
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{Path, State};
use axum::response::{IntoResponse, Response};
use bytes::Bytes;
use taskstudio_datasets::logic_words::Colour;
use taskstudio_datasets::logic_words::bell::{self, Bells};
use taskstudio_datasets::logic_words::flag::Flags;
use taskstudio_datasets::scene::unpack_commands;
use taskstudio_learn::Samples;
use taskstudio_storage::Store;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(demonstration_scene))
}

/// The demonstration's 3D replay as a WebSocket for meshcat's viewer: the
/// scene's commands, then one paused `set_animation` over the stream's
/// times (seconds = `t_ms` / 1000). 404 when the demonstration has neither
/// a `meshcat_poses` nor a `joints` stream; 400 when not a WebSocket request.
#[utoipa::path(get, path = "/demonstrations/{id}/scene", tag = "rnn", params(("id" = String, Path)),
    responses(
        (status = 101, description = "Switching to the WebSocket: binary msgpack frames, meshcat's commands"),
        (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn demonstration_scene(
    State(app): State<AppState>,
    Path(id): Path<String>,
    upgrade: Result<WebSocketUpgrade, axum::extract::ws::rejection::WebSocketUpgradeRejection>,
) -> Result<Response, ApiError> {
    let commands = replay_commands(&app.store, &id).await?;
    let upgrade = upgrade.map_err(|e| {
        ApiError::bad_request(format!(
            "this is the demonstration's 3D replay, a WebSocket; open it as one ({e})"
        ))
    })?;
    Ok(upgrade
        .on_upgrade(move |socket| send_all(socket, commands))
        .into_response())
}

async fn send_all(mut socket: WebSocket, commands: Vec<Bytes>) {
    for data in commands {
        if socket.send(Message::Binary(data)).await.is_err() {
            return;
        }
    }
    // Held open until the viewer leaves, so it does not report a lost scene.
    while let Some(Ok(message)) = socket.recv().await {
        if matches!(message, Message::Close(_)) {
            return;
        }
    }
}

/// What the viewer is sent for demonstration `id`.
pub async fn replay_commands(store: &Store, id: &str) -> Result<Vec<Bytes>, ApiError> {
    let demo = store.demonstration(id).await?;
    if let Some(recorded) = demo.streams.iter().find(|s| s.kind == POSES_KIND) {
        let (summary, samples) = store.stream(id, &recorded.name).await?;
        let scene = store
            .stream_scene(id, &recorded.name)
            .await?
            .unwrap_or_default();
        // A long recording makes a big animation: built off the async workers.
        return crate::http::blocking::off_runtime(move || {
            let commands: Vec<Bytes> = unpack_commands(&scene)
                .ok_or_else(|| {
                    ApiError::internal(format!(
                        "the scene stored with stream {} is cut short",
                        summary.name
                    ))
                })?
                .into_iter()
                .map(Bytes::from)
                .collect();
            let poses = summary
                .schema
                .as_deref()
                .and_then(|schema| poses_of(schema, &samples))
                .ok_or_else(|| {
                    ApiError::bad_request(format!(
                        "stream {} is of kind {POSES_KIND} but its schema does not name 16 matrix values per path",
                        summary.name
                    ))
                })?;
            Ok(with_animation(commands, &samples, &poses))
        })
        .await;
    }
    if demo.streams.iter().any(|s| s.name == "joints") {
        let (_, joints) = store.stream(id, "joints").await?;
        let vision = if demo.streams.iter().any(|s| s.name == "vision") {
            Some(store.stream(id, "vision").await?.1)
        } else {
            None
        };
        // Ten joints are the bell task's two arms (§4.2).
        if joints.dim == 2 * bell::ARM_JOINTS && !joints.is_empty() {
            let bells = vision
                .as_ref()
                .filter(|v| v.dim == 6)
                .and_then(|v| v.values.get(..6))
                .and_then(Bells::seen)
                .unwrap_or(DEFAULT_BELLS);
            return crate::http::blocking::off_runtime(move || {
                Ok(bell_robot_replay(bells, &joints))
            })
            .await;
        }
        if joints.dim < 2 || joints.is_empty() {
            return Err(ApiError::bad_request(
                "the joints stream needs both arms' values (2 dimensions) and a sample",
            ));
        }
        let flags = vision
            .as_ref()
            .and_then(flags_seen)
            .unwrap_or(DEFAULT_FLAGS);
        return crate::http::blocking::off_runtime(move || Ok(flag_robot_replay(flags, &joints)))
            .await;
    }
    Err(ApiError::not_found(format!(
        "demonstration {id} has no {POSES_KIND} or joints stream to show in 3D"
    )))
}

const DEFAULT_BELLS: Bells = Bells([Colour::Red, Colour::Green, Colour::Blue]);

/// The bell robot before `bells`, drawn at the first sample, its six links
/// animated over the rest.
fn bell_robot_replay(bells: Bells, joints: &Samples) -> Vec<Bytes> {
    let at = |k: usize| -> Vec<f64> {
        joints.values[k * joints.dim..(k + 1) * joints.dim]
            .iter()
            .map(|&v| f64::from(v))
            .collect()
    };
    let scene = Scene::default();
    bell_robot::draw(&scene, bells, &at(0));
    let per_sample: Vec<Vec<(String, crate::meshcat::protocol::Matrix)>> = (0..joints.len())
        .map(|k| bell_robot::link_poses(&at(k)))
        .collect();
    let poses: Vec<PathPoses> = (0..per_sample[0].len())
        .map(|link| PathPoses {
            path: per_sample[0][link].0.clone(),
            matrices: per_sample.iter().map(|p| p[link].1).collect(),
        })
        .collect();
    with_animation(scene.snapshot(), joints, &poses)
}

const DEFAULT_FLAGS: Flags = Flags {
    left: Colour::Red,
    right: Colour::Blue,
};

/// The flags whose vision vector (§3.2) is nearest the stream's first sample.
fn flags_seen(vision: &Samples) -> Option<Flags> {
    if vision.dim != 3 {
        return None;
    }
    Flags::seen(vision.values.get(..3)?)
}

/// The flag robot drawn at the first sample, its arms animated over the rest.
fn flag_robot_replay(flags: Flags, joints: &Samples) -> Vec<Bytes> {
    let at = |k: usize| -> [f64; 2] {
        let row = &joints.values[k * joints.dim..k * joints.dim + 2];
        [f64::from(row[0]), f64::from(row[1])]
    };
    let scene = Scene::default();
    robot::draw(&scene, flags, at(0));
    let poses: Vec<PathPoses> = (0..2)
        .map(|side| PathPoses {
            path: robot::arm_pose(side, 0.0).0,
            matrices: (0..joints.len())
                .map(|k| robot::arm_pose(side, at(k)[side]).1)
                .collect(),
        })
        .collect();
    with_animation(scene.snapshot(), joints, &poses)
}

fn with_animation(mut commands: Vec<Bytes>, samples: &Samples, poses: &[PathPoses]) -> Vec<Bytes> {
    commands.push(animation(&samples.t_ms, poses).2);
    commands
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flags_come_from_the_vision_seen_first() {
        let mut vision = Samples::new(3);
        vision.push(0, &[-0.8, 0.0, 0.8]); // blue left, red right
        vision.push(100, &[0.8, -0.8, 0.0]);
        let f = flags_seen(&vision).unwrap();
        assert_eq!((f.left, f.right), (Colour::Blue, Colour::Red));
        assert!(flags_seen(&Samples::new(2)).is_none());
    }

    #[test]
    fn ten_joints_replay_the_bell_robot_link_by_link() {
        let mut joints = Samples::new(10);
        joints.push(0, &[0.0; 10]);
        joints.push(400, &[0.5, 0.3, -0.4, 0.2, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let commands = bell_robot_replay(DEFAULT_BELLS, &joints);
        let last: serde_json::Value = rmp_serde::from_slice(commands.last().unwrap()).unwrap();
        assert_eq!(last["type"], "set_animation");
        let paths: Vec<&str> = last["animations"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a["path"].as_str().unwrap())
            .collect();
        assert_eq!(paths.len(), 6, "{paths:?}");
        assert!(paths.contains(&"/meshcat/robot/left_arm/forearm/hand"));
        let drawn: Vec<String> = commands
            .iter()
            .map(|c| rmp_serde::from_slice::<serde_json::Value>(c).unwrap())
            .filter(|c| c["type"] == "set_object")
            .map(|c| c["path"].as_str().unwrap().to_string())
            .collect();
        assert!(
            drawn.iter().any(|p| p.ends_with("bells/centre")),
            "{drawn:?}"
        );
    }

    #[test]
    fn a_joints_replay_draws_the_robot_then_animates_both_arms_over_the_stream() {
        let mut joints = Samples::new(2);
        joints.push(0, &[-0.8, -0.8]);
        joints.push(500, &[0.8, -0.8]);
        let commands = flag_robot_replay(DEFAULT_FLAGS, &joints);
        let last: serde_json::Value = rmp_serde::from_slice(commands.last().unwrap()).unwrap();
        assert_eq!(last["type"], "set_animation");
        assert_eq!(last["animations"][0]["path"], "/meshcat/robot/left_arm");
        let keys = &last["animations"][0]["clip"]["tracks"][1]["keys"];
        assert_eq!(keys[1]["time"], 500);
        // The left arm turns from below level to above: its quaternion's y flips sign.
        let qy = |k: usize| keys[k]["value"][1].as_f64().unwrap();
        assert!(qy(0) > 0.0 && qy(1) < 0.0, "{keys}");
        let paths: Vec<String> = commands
            .iter()
            .map(|c| rmp_serde::from_slice::<serde_json::Value>(c).unwrap())
            .filter(|c| c["type"] == "set_object")
            .map(|c| c["path"].as_str().unwrap().to_string())
            .collect();
        assert!(
            paths.iter().any(|p| p.ends_with("left_arm/flag")),
            "{paths:?}"
        );
    }
}
