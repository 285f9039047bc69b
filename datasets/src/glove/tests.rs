//! Tests of the glove simulator: determinism, the hand's kinematics, the
//! sensors, the force vectors, the bottles' sequences and force patterns,
//! the frame rates and the bundle.

use super::bottles::Primitive;
use super::forces::{
    FINGER_SENSORS, finger_channel, finger_force_vectors, reading, saturate, sensor_joint,
};
use super::hand::*;
use super::*;
use rand::{Rng, SeedableRng};
use std::sync::OnceLock;

const SEED: u64 = 2018;

fn demos() -> &'static [GloveDemo] {
    static DEMOS: OnceLock<Vec<GloveDemo>> = OnceLock::new();
    DEMOS.get_or_init(|| simulate(&GloveConfig::default(), SEED))
}

fn small() -> GloveConfig {
    GloveConfig {
        subjects: 2,
        demonstrations_per_bottle: 2,
        ..GloveConfig::default()
    }
}

fn random_euler(rng: &mut impl Rng) -> [[f64; 3]; JOINTS] {
    std::array::from_fn(|_| [0; 3].map(|_| rng.random_range(-1.5..1.5)))
}

fn close(a: &Mat3, b: &Mat3) -> bool {
    (0..3).all(|i| (0..3).all(|j| (a[i][j] - b[i][j]).abs() < 1e-12))
}

fn close3(a: Vec3, b: Vec3) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() < 1e-12)
}

#[test]
fn simulation_is_deterministic_per_seed() {
    let a = simulate(&small(), 5);
    assert_eq!(a, simulate(&small(), 5));
    assert_ne!(a, simulate(&small(), 6));
    assert_eq!(a.len(), 6);
    assert_eq!(demos().len(), 30);
    let ids: std::collections::HashSet<_> = demos().iter().map(|d| d.id.as_str()).collect();
    assert_eq!(ids.len(), 30);
}

#[test]
fn zero_angles_give_the_rest_pose() {
    let rest = rest_pose();
    assert!(close(&rest.orientation[0], &IDENTITY));
    for f in 0..5 {
        let mut p = FINGER_BASES_M[f];
        for (s, &length) in BONE_LENGTHS_M[f].iter().enumerate() {
            let j = joint(f, s);
            assert!(close(&rest.orientation[j], &mount(f)), "{}", joint_name(j));
            assert!(close3(rest.position[j], p));
            let bone = apply(&mount(f), [length, 0.0, 0.0]);
            p = [p[0] + bone[0], p[1] + bone[1], p[2] + bone[2]];
        }
        assert!(close3(rest.tips[f], p));
    }
    // Straight fingers point forwards, the non-thumb palm sides face −z.
    for f in 1..5 {
        assert!(bone_axis(&rest.orientation[joint(f, 2)])[0] > 0.95);
        assert!(close3(
            palm_side_normal(&rest.orientation[joint(f, 2)]),
            [0.0, 0.0, -1.0]
        ));
    }
}

#[test]
fn chain_structure_is_right() {
    assert_eq!(parent(0), None);
    for f in 0..5 {
        assert_eq!(parent(joint(f, 0)), Some(0));
        assert_eq!(parent(joint(f, 1)), Some(joint(f, 0)));
        assert_eq!(parent(joint(f, 2)), Some(joint(f, 1)));
    }
    assert_eq!(joint_name(joint(1, 2)), "index_distal");
    assert_eq!(export::pose_names()[0], "wrist_roll");
    assert_eq!(export::pose_names()[5], "thumb_proximal_yaw");
    assert_eq!(channel_names()[3], "index_distal");
    assert_eq!(channel_names()[10], "palm_r0c0");
    assert_eq!(channel_names().len(), FORCE_CHANNELS);
}

#[test]
fn rotating_a_proximal_joint_carries_its_distal_phalanges() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    for _ in 0..20 {
        let e = random_euler(&mut rng);
        let before = forward_kinematics(&e);
        let f = rng.random_range(0..5);
        let p = joint(f, 0);
        let mut e2 = e;
        e2[p] = [0; 3].map(|_| rng.random_range(-1.5..1.5));
        let after = forward_kinematics(&e2);
        // The change of the proximal phalanx's orientation applies to the
        // whole rest of the finger: O'_j = O'_p · O_pᵀ · O_j.
        let change = mat_mul(&after.orientation[p], &transpose(&before.orientation[p]));
        for s in 1..3 {
            let j = joint(f, s);
            assert!(close(
                &after.orientation[j],
                &mat_mul(&change, &before.orientation[j])
            ));
        }
        // Other fingers do not move.
        for g in (0..5).filter(|&g| g != f) {
            for s in 0..3 {
                assert_eq!(
                    after.orientation[joint(g, s)],
                    before.orientation[joint(g, s)]
                );
            }
            assert_eq!(after.tips[g], before.tips[g]);
        }
    }
    // Flexing the index's proximal joint alone by θ pitches all three
    // phalanges by θ, curling the finger towards the palm.
    let mut e = [[0.0; 3]; JOINTS];
    e[joint(1, 0)] = [0.0, 0.5, 0.0];
    let pose = forward_kinematics(&e);
    let expected = mat_mul(&mount(1), &euler_matrix([0.0, 0.5, 0.0]));
    for s in 0..3 {
        assert!(close(&pose.orientation[joint(1, s)], &expected));
    }
    assert!(pose.tips[1][2] < rest_pose().tips[1][2] - 0.03);
}

#[test]
fn rotation_matrices_are_orthonormal() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    for _ in 0..20 {
        let pose = forward_kinematics(&random_euler(&mut rng));
        for r in pose.orientation.iter().chain([&pose.wrist_in_room]) {
            assert!((0..3).all(|i| (0..3).all(|j| {
                let rrt = mat_mul(r, &transpose(r))[i][j];
                (rrt - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12
            })));
            let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
                - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
                + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
            assert!((det - 1.0).abs() < 1e-12);
        }
    }
}

#[test]
fn force_saturates_below_one_and_rises_with_pressure() {
    let mut last = -1.0;
    for i in 0..=200 {
        let f = reading(i as f64 * 0.05, 1.0, 1.0, 0.0);
        assert!((0.0..1.0).contains(&f));
        assert!(f > last);
        last = f;
    }
    assert!(saturate(1e6) < 1.0);
    assert_eq!(saturate(-0.3), 0.0);
    assert_eq!(reading(0.0, 1.0, 1.0, -0.1), 0.0);
    // Saturating: the same step adds less at higher pressure.
    assert!(saturate(0.5) - saturate(0.0) > saturate(3.0) - saturate(2.5));
    for d in demos() {
        for row in &d.forces {
            assert!(row.iter().all(|f| (0.0..1.0).contains(f)));
        }
    }
}

#[test]
fn force_vectors_are_perpendicular_to_their_phalanx() {
    let d = &demos()[17];
    for (euler, force) in d.euler.iter().zip(&d.forces) {
        let pose = forward_kinematics(euler);
        let vectors = finger_force_vectors(&pose, force);
        for (i, v) in vectors.iter().enumerate() {
            let axis = bone_axis(&pose.orientation[sensor_joint(i)]);
            assert!(dot(*v, axis).abs() < 1e-12);
            assert!((dot(*v, *v).sqrt() - force[i]).abs() < 1e-12);
        }
    }
}

#[test]
fn feature_sets_have_their_dimensions() {
    let d = &demos()[0];
    assert_eq!(
        FeatureSet::ALL.map(FeatureSet::dim),
        [48, 26, 78],
        "pose, force, force vectors"
    );
    for set in FeatureSet::ALL {
        let x = d.features(set);
        assert_eq!(x.len(), d.len());
        assert!(x.iter().all(|row| row.len() == set.dim()));
    }
    // Each force vector is as long as its reading (rotations keep lengths),
    // and points along its surface's normal in the room.
    let fv = d.features(FeatureSet::ForceVectors);
    for (t, row) in fv.iter().enumerate().step_by(17) {
        for i in 0..26 {
            let v = &row[3 * i..3 * i + 3];
            let length = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            assert!(
                (length - d.forces[t][i]).abs() < 1e-12,
                "frame {t}, channel {i}"
            );
        }
        let palm = forward_kinematics(&d.euler[t]).wrist_in_room;
        let expected = crate::glove::hand::apply(&palm, [0.0, 0.0, -d.forces[t][FINGER_SENSORS]]);
        for (a, b) in row[30..33].iter().zip(expected) {
            assert!((a - b).abs() < 1e-12);
        }
    }
}

fn runs(truth: &[&'static str]) -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for &t in truth {
        if out.last() != Some(&t) {
            out.push(t);
        }
    }
    out
}

#[test]
fn each_bottle_has_its_characteristic_primitive() {
    for d in demos() {
        let r = runs(&d.truth);
        assert_eq!(r.first(), Some(&"approach"), "{}", d.id);
        assert_eq!(r.last(), Some(&"pull"), "{}", d.id);
        assert!(d.truth.iter().all(|t| PRIMITIVES.contains(t)));
        let has = |p: &str| r.contains(&p);
        assert_eq!(has("push_twist"), d.bottle == Bottle::PushTwist, "{}", d.id);
        assert_eq!(
            has("pinch_twist"),
            d.bottle == Bottle::PinchTwist,
            "{}",
            d.id
        );
        if d.bottle == Bottle::Twist {
            assert!(has("twist") && has("grasp"));
        }
        // Strokes: 1–3 of the bottle's twisting primitive.
        let key = match d.bottle {
            Bottle::Twist => "twist",
            Bottle::PushTwist => "push_twist",
            Bottle::PinchTwist => "pinch_twist",
        };
        let strokes = d
            .truth
            .windows(2)
            .filter(|w| w[1] == key && w[0] != key)
            .count();
        assert!((1..=3).contains(&strokes), "{}: {strokes}", d.id);
    }
    // Consecutive strokes of bottles 2 and 3 are one run in the truth but
    // separate primitives in the sequence.
    assert_eq!(
        bottles::sequence(Bottle::PushTwist, 2, false),
        [
            Primitive::Approach,
            Primitive::Grasp,
            Primitive::PushTwist,
            Primitive::PushTwist,
            Primitive::Pull
        ]
    );
    assert_eq!(
        bottles::sequence(Bottle::Twist, 2, false),
        [
            Primitive::Approach,
            Primitive::Grasp,
            Primitive::Twist,
            Primitive::Ungrasp,
            Primitive::Grasp,
            Primitive::Twist,
            Primitive::Pull
        ]
    );
}

/// The mean of the channels `channels` over the frames whose truth is `primitive`.
fn mean_force(channels: &[usize], primitive: &str) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for d in demos() {
        for (row, t) in d.forces.iter().zip(&d.truth) {
            if *t == primitive {
                sum += channels.iter().map(|&c| row[c]).sum::<f64>() / channels.len() as f64;
                n += 1;
            }
        }
    }
    assert!(n > 0, "no {primitive} frames");
    sum / n as f64
}

#[test]
fn palm_presses_in_push_twist_and_thumb_and_index_pinch() {
    let palm: Vec<usize> = (FINGER_SENSORS..FORCE_CHANNELS).collect();
    let push = mean_force(&palm, "push_twist");
    let twist = mean_force(&palm, "twist");
    assert!(
        push > twist + 0.3,
        "palm: push_twist {push:.3}, twist {twist:.3}"
    );
    let pinchers = [finger_channel(0, true), finger_channel(1, true)];
    let others: Vec<usize> = (2..5).map(|f| finger_channel(f, true)).collect();
    let pinch = mean_force(&pinchers, "pinch_twist");
    for p in ["twist", "push_twist", "grasp"] {
        let other = mean_force(&pinchers, p);
        assert!(
            pinch > other + 0.05,
            "thumb+index: pinch {pinch:.3}, {p} {other:.3}"
        );
    }
    assert!(pinch > mean_force(&others, "pinch_twist") + 0.2);
    assert!(mean_force(&palm, "approach") < 0.05);
}

#[test]
fn frame_rates_and_lengths_are_in_range() {
    let config = GloveConfig::default();
    let mut rates = Vec::new();
    for d in demos() {
        assert!(d.fps >= config.fps_range.0 && d.fps <= config.fps_range.1);
        rates.push(d.fps);
        assert_eq!(d.t_ms[0], 0);
        assert!(d.t_ms.windows(2).all(|w| w[1] > w[0]));
        assert_eq!(d.euler.len(), d.len());
        assert_eq!(d.forces.len(), d.len());
        assert_eq!(d.truth.len(), d.len());
        let seconds = d.len() as f64 / d.fps;
        assert!((2.0..30.0).contains(&seconds), "{}: {seconds:.1} s", d.id);
    }
    rates.sort_by(f64::total_cmp);
    assert!(rates[rates.len() - 1] - rates[0] > 10.0, "frame rates vary");
}

#[test]
fn the_bundle_reads_back() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("glove");
    let demos = simulate(&small(), 9);
    let manifest = write_bundle(&dir, &demos).unwrap();
    assert_eq!(manifest.project.name, PROJECT_NAME);
    let bundle = crate::bundle::read(&dir).unwrap();
    assert_eq!(bundle.manifest, manifest);
    assert_eq!(bundle.manifest.demonstrations.len(), demos.len());
    for (d, (entry, streams)) in demos
        .iter()
        .zip(bundle.manifest.demonstrations.iter().zip(&bundle.streams))
    {
        assert_eq!(entry.streams[0].name, POSE_STREAM);
        assert_eq!(entry.streams[1].name, FORCE_STREAM);
        assert_eq!(streams[0].samples.dim, 48);
        assert_eq!(streams[1].samples.dim, 26);
        assert_eq!(streams[0].samples.len(), d.len());
        let bottle: Vec<_> = entry.labels.iter().filter(|l| l.tier == "bottle").collect();
        assert_eq!(bottle.len(), 1);
        assert_eq!(bottle[0].value, d.bottle.name());
        let primitives: Vec<&str> = entry
            .labels
            .iter()
            .filter(|l| l.tier == "primitive")
            .map(|l| l.value.as_str())
            .collect();
        assert_eq!(primitives, runs(&d.truth));
        let spans: Vec<_> = entry
            .labels
            .iter()
            .filter(|l| l.tier == "primitive")
            .collect();
        assert!(spans.windows(2).all(|w| w[0].end == w[1].start));
        assert_eq!(spans.last().unwrap().end, bottle[0].end);
    }
}
