//! Replaying a stream of poses in meshcat's viewer: each animated path's
//! matrices over time become one `set_animation` command (meshcat-python's
//! shape: a clip per path with `.position` and `.quaternion` tracks), which
//! the viewer holds paused and the page seeks as its time moves.

use super::protocol::{Command, Matrix};
use bytes::Bytes;
use serde_json::{Value, json};

/// The clips' frame rate: key times are the stream's milliseconds.
const FPS: f64 = 1000.0;

/// A rotation matrix's quaternion as three.js orders it, `[x, y, z, w]`,
/// with each column's scale divided out first.
pub fn quaternion(m: &Matrix) -> [f64; 4] {
    let column = |c: usize| {
        let v = [m[4 * c], m[4 * c + 1], m[4 * c + 2]];
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if n > 0.0 { v.map(|x| x / n) } else { v }
    };
    let (x, y, z) = (column(0), column(1), column(2));
    // r[row][col]: column c is where axis c goes.
    let r = |row: usize, col: usize| [x, y, z][col][row];
    let trace = r(0, 0) + r(1, 1) + r(2, 2);
    let q = if trace > 0.0 {
        let s = 0.5 / (trace + 1.0).sqrt();
        [
            (r(2, 1) - r(1, 2)) * s,
            (r(0, 2) - r(2, 0)) * s,
            (r(1, 0) - r(0, 1)) * s,
            0.25 / s,
        ]
    } else if r(0, 0) > r(1, 1) && r(0, 0) > r(2, 2) {
        let s = 2.0 * (1.0 + r(0, 0) - r(1, 1) - r(2, 2)).sqrt();
        [
            0.25 * s,
            (r(0, 1) + r(1, 0)) / s,
            (r(0, 2) + r(2, 0)) / s,
            (r(2, 1) - r(1, 2)) / s,
        ]
    } else if r(1, 1) > r(2, 2) {
        let s = 2.0 * (1.0 + r(1, 1) - r(0, 0) - r(2, 2)).sqrt();
        [
            (r(0, 1) + r(1, 0)) / s,
            0.25 * s,
            (r(1, 2) + r(2, 1)) / s,
            (r(0, 2) - r(2, 0)) / s,
        ]
    } else {
        let s = 2.0 * (1.0 + r(2, 2) - r(0, 0) - r(1, 1)).sqrt();
        [
            (r(0, 2) + r(2, 0)) / s,
            (r(1, 2) + r(2, 1)) / s,
            0.25 * s,
            (r(1, 0) - r(0, 1)) / s,
        ]
    };
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    q.map(|v| v / n)
}

/// One path's poses, a matrix per time of the stream.
#[derive(Debug)]
pub struct PathPoses {
    pub path: String,
    pub matrices: Vec<Matrix>,
}

/// The `set_animation` command that moves each path through its poses at
/// `t_ms`, loaded paused (the page seeks it), with keys only where a
/// path's pose changes. Needs at least one time.
pub fn animation(t_ms: &[i64], poses: &[PathPoses]) -> Command {
    let animations: Vec<Value> = poses
        .iter()
        .map(|p| {
            // A key where the pose changes: the first and last of each run
            // of equal poses, so the viewer's linear interpolation holds it
            // still between them.
            let m = &p.matrices;
            let n = m.len().min(t_ms.len());
            let kept: Vec<usize> = (0..n)
                .filter(|&k| k == 0 || k + 1 == n || m[k] != m[k - 1] || m[k] != m[k + 1])
                .collect();
            let keys = |value: &dyn Fn(&Matrix) -> Vec<f64>| -> Vec<Value> {
                kept.iter()
                    .map(|&k| json!({"time": t_ms[k], "value": value(&m[k])}))
                    .collect()
            };
            json!({
                "path": p.path,
                "clip": {"fps": FPS, "name": "default", "tracks": [
                    {"name": ".position", "type": "vector3", "keys": keys(&|m| m[12..15].to_vec())},
                    {"name": ".quaternion", "type": "quaternion", "keys": keys(&|m| quaternion(m).to_vec())},
                ]},
            })
        })
        .collect();
    let command = json!({"type": "set_animation", "path": "", "animations": animations,
        "options": {"play": false, "repetitions": 1}});
    let data = Bytes::from(rmp_serde::to_vec_named(&command).expect("JSON values pack as msgpack"));
    ("set_animation", String::new(), data)
}

/// The matrix of a `set_transform` command's bytes (a list of 16 numbers).
pub fn transform_matrix(data: &[u8]) -> Option<Matrix> {
    #[derive(serde::Deserialize)]
    struct SetTransform {
        matrix: Vec<f64>,
    }
    let command: SetTransform = rmp_serde::from_slice(data).ok()?;
    command.matrix.try_into().ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::meshcat::protocol::{IDENTITY, rotation_x, rotation_y, set_transform, translation};

    fn close(a: [f64; 4], b: [f64; 4]) -> bool {
        // q and −q are the same turn.
        let d = |s: f64| a.iter().zip(&b).all(|(x, y)| (x - s * y).abs() < 1e-9);
        d(1.0) || d(-1.0)
    }

    #[test]
    fn quaternions_of_known_turns() {
        assert!(close(quaternion(&IDENTITY), [0.0, 0.0, 0.0, 1.0]));
        let h = std::f64::consts::FRAC_PI_4; // half of a quarter turn
        let y = rotation_y(std::f64::consts::FRAC_PI_2, [1.0, 2.0, 3.0]);
        assert!(close(quaternion(&y), [0.0, h.sin(), 0.0, h.cos()]));
        // A half turn about x takes the branch where the trace is negative.
        let x = rotation_x(std::f64::consts::PI, [0.0; 3]);
        assert!(close(quaternion(&x), [1.0, 0.0, 0.0, 0.0]));
        // Scale does not change the turn.
        let mut scaled = rotation_y(-1.0, [0.0; 3]);
        scaled[..12].iter_mut().for_each(|v| *v *= 2.5);
        let half: f64 = -0.5;
        assert!(close(
            quaternion(&scaled),
            [0.0, half.sin(), 0.0, half.cos()]
        ));
    }

    #[test]
    fn an_animation_has_a_clip_per_path_with_keys_at_the_stream_times() {
        let poses = [PathPoses {
            path: "/meshcat/arm".into(),
            matrices: vec![
                translation([0.0, 0.0, 1.0]),
                rotation_y(0.5, [0.0, 0.0, 1.0]),
            ],
        }];
        let (kind, _, data) = animation(&[0, 250], &poses);
        assert_eq!(kind, "set_animation");
        let back: Value = rmp_serde::from_slice(&data).unwrap();
        assert_eq!(back["options"]["play"], false);
        let clip = &back["animations"][0]["clip"];
        assert_eq!(back["animations"][0]["path"], "/meshcat/arm");
        assert_eq!(clip["fps"], 1000.0);
        assert_eq!(clip["tracks"][0]["name"], ".position");
        assert_eq!(clip["tracks"][0]["keys"][1]["time"], 250);
        assert_eq!(clip["tracks"][0]["keys"][1]["value"][2], 1.0);
        let q = &clip["tracks"][1]["keys"][1]["value"];
        assert!((q[1].as_f64().unwrap() - 0.25f64.sin()).abs() < 1e-9);
    }

    #[test]
    fn a_path_that_holds_still_gets_keys_only_where_its_run_starts_and_ends() {
        let still = translation([0.0, 0.0, 1.0]);
        let moved = translation([1.0, 0.0, 1.0]);
        let poses = [PathPoses {
            path: "/meshcat/a".into(),
            matrices: vec![still, still, still, moved, moved],
        }];
        let (_, _, data) = animation(&[0, 10, 20, 30, 40], &poses);
        let back: Value = rmp_serde::from_slice(&data).unwrap();
        let times: Vec<i64> = back["animations"][0]["clip"]["tracks"][0]["keys"]
            .as_array()
            .unwrap()
            .iter()
            .map(|k| k["time"].as_i64().unwrap())
            .collect();
        // 10 goes (it is inside the still run); 20 stays, so 20 → 30 is the move.
        assert_eq!(times, [0, 20, 30, 40]);
    }

    #[test]
    fn a_transform_command_gives_its_matrix() {
        let m = rotation_y(0.3, [1.0, 2.0, 3.0]);
        let (_, _, data) = set_transform("/meshcat/a", &m);
        assert_eq!(transform_matrix(&data), Some(m));
        assert_eq!(transform_matrix(b"\x80"), None);
    }
}
