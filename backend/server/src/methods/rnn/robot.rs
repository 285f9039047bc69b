//! The flag task's robot in the project's meshcat scene (the bell task's is
//! [`super::bell_robot`]): a torso, a head
//! and two arms that pitch at the shoulder, each hand holding its flag
//! (§3.1: the NAO's shoulder pitch; our shapes and sizes). A joint value
//! of ±0.8 (UP / DOWN) turns the arm [`RADIANS_PER_UNIT`] × 0.8 above or
//! below the horizontal.

use crate::meshcat::Scene;
use crate::meshcat::protocol::{
    Command, Matrix, Shape, delete, mesh, rotation_y, set_object, set_property, set_transform,
    translation,
};
use taskstudio_datasets::logic_words::Colour;
use taskstudio_datasets::logic_words::flag::Flags;

/// Where the robot's parts live in the scene.
pub const ROOT: &str = "/meshcat/robot";

/// meshcat's default camera.
const CAMERA: &str = "/Cameras/default/rotated/<object>";

/// Arm pitch per unit of joint value (0.8 → about 80°).
pub const RADIANS_PER_UNIT: f64 = 1.75;

pub(super) const SHOULDER_HEIGHT: f64 = 0.6;
const SHOULDER_SIDE: f64 = 0.24;
const ARM_LENGTH: f64 = 0.45;

pub(super) fn rgb(c: Colour) -> u32 {
    match c {
        Colour::Red => 0xd62728,
        Colour::Green => 0x2ca02c,
        Colour::Blue => 0x1f77b4,
    }
}

/// The path of an arm's group (0 left, 1 right).
fn arm(side: usize) -> String {
    format!("{ROOT}/{}_arm", ["left", "right"][side])
}

/// Draws the torso, head and legs (`width` across the shoulders), and
/// puts meshcat's camera in front of the robot the first time. A robot of
/// the other task is taken away first.
pub(super) fn draw_body(scene: &Scene, width: f64, other_task_part: &str) {
    if scene
        .object_paths()
        .iter()
        .any(|p| p.starts_with(&format!("{ROOT}/{other_task_part}")))
    {
        apply(scene, delete(ROOT));
    }
    let grey = 0xb0b4b8;
    let parts = [
        (
            format!("{ROOT}/torso"),
            mesh(
                "torso",
                &Shape::Box([0.22, width, 0.45]),
                grey,
                &translation([0.0, 0.0, 0.375]),
            ),
        ),
        (
            format!("{ROOT}/head"),
            mesh(
                "head",
                &Shape::Sphere(0.12),
                grey,
                &translation([0.0, 0.0, 0.76]),
            ),
        ),
        (
            format!("{ROOT}/legs"),
            mesh(
                "legs",
                &Shape::Box([0.1, 0.26, 0.15]),
                0x8a9096,
                &translation([0.0, 0.0, 0.075]),
            ),
        ),
    ];
    for (path, object) in parts {
        apply(scene, set_object(&path, object));
    }
    // In front of the robot and a little to its left, looking at it, once
    // (the teacher may have moved it since). meshcat's camera sits in a y-up
    // frame: meshcat's (x, y, z) is its (x, z, −y).
    if !scene.has_properties(CAMERA) {
        apply(
            scene,
            set_property(CAMERA, "position", serde_json::json!([2.2, 1.1, -0.9])),
        );
    }
}

/// Draws the robot holding `flags`, arms at `joints`.
pub fn draw(scene: &Scene, flags: Flags, joints: [f64; 2]) {
    draw_body(scene, 0.36, super::bell_robot::BELLS);
    for (side, colour) in [flags.left, flags.right].into_iter().enumerate() {
        let group = arm(side);
        let link = mesh(
            &format!("arm{side}"),
            &Shape::Box([ARM_LENGTH, 0.07, 0.07]),
            0x8a9096,
            &translation([ARM_LENGTH / 2.0, 0.0, 0.0]),
        );
        apply(scene, set_object(&format!("{group}/link"), link));
        // The flag: its pole goes on from the hand, the cloth at its end.
        let pole = mesh(
            &format!("pole{side}"),
            &Shape::Box([0.3, 0.015, 0.015]),
            0x6b4f2a,
            &translation([ARM_LENGTH + 0.15, 0.0, 0.0]),
        );
        apply(scene, set_object(&format!("{group}/pole"), pole));
        let cloth = mesh(
            &format!("flag{side}"),
            &Shape::Box([0.2, 0.02, 0.15]),
            rgb(colour),
            &translation([ARM_LENGTH + 0.19, 0.0, 0.075]),
        );
        apply(scene, set_object(&format!("{group}/flag"), cloth));
    }
    pose(scene, joints);
}

/// The path of an arm's group and its transform at joint value `j`
/// (`side` 0 left, 1 right).
pub fn arm_pose(side: usize, j: f64) -> (String, Matrix) {
    let y = if side == 0 {
        SHOULDER_SIDE
    } else {
        -SHOULDER_SIDE
    };
    // A negative turn about y lifts the arm's +x toward +z.
    (
        arm(side),
        rotation_y(-j * RADIANS_PER_UNIT, [0.0, y, SHOULDER_HEIGHT]),
    )
}

/// The commands that move the arms to `joints` (left, right).
pub fn pose_commands(joints: [f64; 2]) -> Vec<Command> {
    joints
        .into_iter()
        .enumerate()
        .map(|(side, j)| {
            let (path, m) = arm_pose(side, j);
            set_transform(&path, &m)
        })
        .collect()
}

/// Moves the arms to `joints` (left, right).
pub fn pose(scene: &Scene, joints: [f64; 2]) {
    for command in pose_commands(joints) {
        apply(scene, command);
    }
}

pub(super) fn apply(scene: &Scene, (kind, path, data): Command) {
    // Only the studio's own commands come here, all of known kinds.
    let _ = scene.apply(kind, &path, data);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robot_is_drawn_with_its_flags_and_posed_by_its_arms() {
        let scene = Scene::default();
        let flags = Flags {
            left: Colour::Red,
            right: Colour::Blue,
        };
        draw(&scene, flags, [0.8, -0.8]);
        let paths = scene.object_paths();
        for part in ["torso", "head", "left_arm/flag", "right_arm/link"] {
            assert!(
                paths.contains(&format!("{ROOT}/{part}")),
                "{part}: {paths:?}"
            );
        }
        let mut rx = scene.subscribe();
        pose(&scene, [0.0, 0.8]);
        let left: serde_json::Value = rmp_serde::from_slice(&rx.try_recv().unwrap()).unwrap();
        assert_eq!(left["path"], format!("{ROOT}/left_arm"));
        // Level arm: no turn, at the left shoulder.
        assert_eq!(left["matrix"][0], 1.0);
        assert_eq!(left["matrix"][13], SHOULDER_SIDE);
        let right: serde_json::Value = rmp_serde::from_slice(&rx.try_recv().unwrap()).unwrap();
        // Raised: the arm's x axis points up (+z), column 0's z entry.
        assert!(right["matrix"][2].as_f64().unwrap() > 0.9);
    }
}
