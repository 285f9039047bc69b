//! The bell task's robot in the project's meshcat scene: the flag robot's
//! body with narrower shoulders, two arms of five joints (§4.2: shoulder
//! pitch and roll, elbow roll and yaw, wrist yaw) as a chain of nodes
//! (upper arm → forearm → hand), and three bells on a table in front.
//!
//! The kinematics are ours, like the trajectories they draw (the paper's
//! come from a real robot): at 0 the arms hang down; a joint value turns its
//! joint by the flag robot's [`RADIANS_PER_UNIT`] times itself. The signs
//! are the NAO's, mirrored between the arms as the bell sequences give them:
//! a positive shoulder pitch lifts either arm forward; shoulder roll swings
//! the left arm out for a positive value and the right arm out for a
//! negative one; elbow roll bends the forearm forward for a negative value on
//! the left and a positive one on the right; a positive elbow yaw turns
//! either forearm inward; wrist yaw turns the hand. The bells stand where a
//! hit of `datasets`' synthesised trajectories brings the hand (see the test).

use super::robot::{RADIANS_PER_UNIT, ROOT, SHOULDER_HEIGHT, apply, draw_body, rgb};
use crate::meshcat::Scene;
use crate::meshcat::protocol::{
    Command, Matrix, Shape, mesh, multiply, rotation_x, rotation_y, rotation_z, set_object,
    set_transform, translation,
};
use taskstudio_datasets::logic_words::bell::{ARM_JOINTS, Bells, Place};

/// The node holding the bells and their table.
pub const BELLS: &str = "bells";

const SHOULDER_SIDE: f64 = 0.12;
const UPPER_ARM: f64 = 0.22;
const FOREARM: f64 = 0.2;
const HAND: f64 = 0.08;
const TABLE_TOP: f64 = 0.38;
const BELL_HEIGHT: f64 = 0.1;

/// Where a bell stands: the middle of its top.
pub fn bell_top(place: Place) -> [f64; 3] {
    let y = match place {
        Place::Left => 0.31,
        Place::Centre => 0.0,
        Place::Right => -0.31,
    };
    [0.44, y, TABLE_TOP + BELL_HEIGHT]
}

/// The paths of an arm's three links (0 left, 1 right), root first.
fn links(side: usize) -> [String; 3] {
    let arm = format!("{ROOT}/{}_arm", ["left", "right"][side]);
    let forearm = format!("{arm}/forearm");
    let hand = format!("{forearm}/hand");
    [arm, forearm, hand]
}

/// Each link's transform in its parent's frame, for one arm's five joints.
fn link_transforms(side: usize, j: &[f64]) -> [Matrix; 3] {
    let a = RADIANS_PER_UNIT;
    // +1 for the left arm, −1 for the right: its mirrored joints.
    let s = if side == 0 { 1.0 } else { -1.0 };
    let shoulder = [0.0, s * SHOULDER_SIDE, SHOULDER_HEIGHT];
    // A negative turn about y takes the hanging arm (−z) forward (+x).
    let upper = multiply(
        &rotation_y(-a * j[0], shoulder),
        &rotation_x(a * j[1], [0.0; 3]),
    );
    let forearm = multiply(
        &rotation_z(-s * a * j[3], [0.0, 0.0, -UPPER_ARM]),
        &rotation_y(s * a * j[2], [0.0; 3]),
    );
    let hand = rotation_z(a * j[4], [0.0, 0.0, -FOREARM]);
    [upper, forearm, hand]
}

/// Where the hand's tip is, in the robot's frame (0 left, 1 right).
pub fn hand_tip(side: usize, j: &[f64]) -> [f64; 3] {
    let [upper, forearm, hand] = link_transforms(side, j);
    let m = multiply(&multiply(&upper, &forearm), &hand);
    crate::meshcat::protocol::apply_to_point(&m, [0.0, 0.0, -HAND])
}

/// Draws the robot before `bells`, arms at `joints` (10: left, then right).
pub fn draw(scene: &Scene, bells: Bells, joints: &[f64]) {
    draw_body(scene, 0.2, "left_arm/flag");
    let table = mesh(
        "table",
        &Shape::Box([0.3, 0.9, 0.04]),
        0x9c7a54,
        &translation([0.45, 0.0, TABLE_TOP - 0.02]),
    );
    apply(scene, set_object(&format!("{ROOT}/{BELLS}/table"), table));
    // three.js cylinders stand along their y axis: turned a quarter about x.
    let upright = std::f64::consts::FRAC_PI_2;
    for (place, colour) in [Place::Left, Place::Centre, Place::Right]
        .into_iter()
        .zip(bells.0)
    {
        let [x, y, z] = bell_top(place);
        let name = format!("{place:?}").to_lowercase();
        let bell = mesh(
            &format!("bell-{name}"),
            &Shape::Cylinder(0.06, BELL_HEIGHT),
            rgb(colour),
            &rotation_x(upright, [x, y, z - BELL_HEIGHT / 2.0]),
        );
        apply(scene, set_object(&format!("{ROOT}/{BELLS}/{name}"), bell));
    }
    for side in 0..2 {
        let [arm, forearm, hand] = links(side);
        for (path, length, id) in [
            (&arm, UPPER_ARM, "upper"),
            (&forearm, FOREARM, "fore"),
            (&hand, HAND, "hand"),
        ] {
            let link = mesh(
                &format!("{id}{side}"),
                &Shape::Box([0.06, 0.06, length]),
                0x8a9096,
                &translation([0.0, 0.0, -length / 2.0]),
            );
            apply(scene, set_object(&format!("{path}/link"), link));
        }
    }
    for command in pose_commands(joints) {
        apply(scene, command);
    }
}

/// Each link's path and transform for both arms at `joints` (10: left,
/// then right; missing ones are 0).
pub fn link_poses(joints: &[f64]) -> Vec<(String, Matrix)> {
    let mut out = Vec::with_capacity(6);
    for side in 0..2 {
        let j: Vec<f64> = (0..ARM_JOINTS)
            .map(|k| joints.get(side * ARM_JOINTS + k).copied().unwrap_or(0.0))
            .collect();
        out.extend(links(side).into_iter().zip(link_transforms(side, &j)));
    }
    out
}

/// The commands that move both arms to `joints`.
pub fn pose_commands(joints: &[f64]) -> Vec<Command> {
    link_poses(joints)
        .iter()
        .map(|(path, m)| set_transform(path, m))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use taskstudio_datasets::logic_words::Colour;
    use taskstudio_datasets::logic_words::bell::{Adverb, Hand, Verb, action_steps, joints_at};

    fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    #[test]
    fn a_hit_brings_the_acting_hand_down_on_its_bell() {
        let steps = action_steps(Adverb::Quickly);
        for (hand, place) in [
            (Hand::Left, Place::Left),
            (Hand::Left, Place::Centre),
            (Hand::Right, Place::Centre),
            (Hand::Right, Place::Right),
        ] {
            let action = vec![(hand, place)];
            let side = usize::from(hand == Hand::Right);
            let apex = joints_at(&action, Verb::Hit, steps / 2, steps);
            let at = &apex[side * ARM_JOINTS..(side + 1) * ARM_JOINTS];
            let tip = hand_tip(side, at);
            let near = distance(tip, bell_top(place));
            assert!(
                near < 0.1,
                "{hand:?} → {place:?}: tip {tip:?}, {near:.3} from the bell"
            );
            for other in [Place::Left, Place::Centre, Place::Right] {
                if other != place {
                    assert!(
                        distance(tip, bell_top(other)) > near + 0.1,
                        "{hand:?} → {place:?} near {other:?}"
                    );
                }
            }
            // At home the hand hangs beside the body, far from every bell.
            let home = hand_tip(side, &[0.0; ARM_JOINTS]);
            assert!(distance(home, bell_top(place)) > 0.4, "{home:?}");
            assert!(home[2] < SHOULDER_HEIGHT - UPPER_ARM);
        }
    }

    #[test]
    fn the_robot_is_drawn_with_its_bells_and_replaces_the_flag_robot() {
        let scene = Scene::default();
        let flags = taskstudio_datasets::logic_words::flag::Flags {
            left: Colour::Red,
            right: Colour::Blue,
        };
        super::super::robot::draw(&scene, flags, [0.0, 0.0]);
        draw(
            &scene,
            Bells([Colour::Red, Colour::Green, Colour::Blue]),
            &[0.0; 10],
        );
        let paths = scene.object_paths();
        for part in [
            "bells/left",
            "bells/centre",
            "bells/table",
            "left_arm/forearm/hand/link",
            "torso",
        ] {
            assert!(
                paths.contains(&format!("{ROOT}/{part}")),
                "{part}: {paths:?}"
            );
        }
        assert!(!paths.iter().any(|p| p.ends_with("/flag")), "{paths:?}");
        // And back: the flag robot takes the bells away.
        super::super::robot::draw(&scene, flags, [0.0, 0.0]);
        let paths = scene.object_paths();
        assert!(!paths.iter().any(|p| p.contains("/bells/")), "{paths:?}");
        assert_eq!(pose_commands(&[0.1; 10]).len(), 6);
        let seen = Bells([Colour::Blue, Colour::Red, Colour::Green]);
        let vision: Vec<f32> = seen.vision().iter().map(|&v| v as f32).collect();
        assert_eq!(Bells::seen(&vision), Some(seen));
        assert_eq!(Bells::seen(&vision[..3]), None);
    }
}
