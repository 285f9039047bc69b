//! The tactile-glove simulator: the bottle-opening demonstrations of the
//! T-AOG paper ("Unsupervised Learning of Hierarchical Models for
//! Hand-Object Interactions", §I and §V-A), whose recordings are not public.
//!
//! Subjects wearing the glove open three medicine bottles ([`Bottle`]):
//! bottle 1 opens by twisting the lid, bottle 2 by pressing it down while
//! twisting, bottle 3 by pinching its safety lock while twisting. Each
//! demonstration is a sequence of the motion primitives [`PRIMITIVES`]
//! ([`bottles::sequence`]), each with its own pose trajectory and force
//! pattern ([`bottles`]), sampled at a frame rate drawn per demonstration.
//!
//! Per frame the glove gives the IMU angles of the wrist and the 15
//! phalanges relative to their parents ([`hand`]; forward kinematics
//! reconstructs the hand) and 26 saturating, drifting force readings
//! ([`forces`]: two per finger, a 4 × 4 palm grid), and the simulator gives
//! the true primitive. [`GloveDemo::features`] computes Table I's three
//! feature sets. The difficulty comes from the subjects (speed, grip,
//! posture, IMU and sensor noise, repetitions) and the sensors, never from
//! looking at a clustering result.
//!
//! Deterministic per seed: each subject and each demonstration draws from
//! its own stream of a ChaCha generator.

pub mod bottles;
pub mod export;
pub mod forces;
pub mod hand;

pub use bottles::{Primitive, Subject, sequence};
pub use export::{FORCE_STREAM, POSE_STREAM, write_bundle};
pub use forces::{FORCE_CHANNELS, channel_names};
pub use hand::{JOINTS, forward_kinematics, joint_name};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The motion primitives, in [`Primitive`] order; every [`GloveDemo::truth`]
/// entry is one of these.
pub const PRIMITIVES: [&str; 7] = [
    "approach",
    "grasp",
    "twist",
    "push_twist",
    "pinch_twist",
    "pull",
    "ungrasp",
];

/// The name of the project [`write_bundle`] writes.
pub const PROJECT_NAME: &str = "Glove: opening bottles";

/// The three medicine bottles of §I.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Bottle {
    /// Bottle 1: no safety lock, twist the lid.
    Twist,
    /// Bottle 2: press the lid down while twisting.
    PushTwist,
    /// Bottle 3: pinch the safety lock while twisting.
    PinchTwist,
}

impl Bottle {
    pub const ALL: [Bottle; 3] = [Bottle::Twist, Bottle::PushTwist, Bottle::PinchTwist];

    /// The paper's number: 1, 2, 3.
    pub fn number(self) -> usize {
        match self {
            Bottle::Twist => 1,
            Bottle::PushTwist => 2,
            Bottle::PinchTwist => 3,
        }
    }

    /// "bottle1", "bottle2", "bottle3".
    pub fn name(self) -> &'static str {
        match self {
            Bottle::Twist => "bottle1",
            Bottle::PushTwist => "bottle2",
            Bottle::PinchTwist => "bottle3",
        }
    }
}

/// Everything the simulator can vary. "sd" is the standard deviation of a
/// normal draw; a "log sd" that of the log of a multiplier (a lognormal with
/// median 1). Angles are radians, durations seconds at speed 1.
#[derive(Debug, Clone, PartialEq)]
pub struct GloveConfig {
    /// Subjects (default 6), each with their own speed, grip, posture and noise.
    pub subjects: usize,
    /// Demonstrations of each bottle (default 10), dealt to the subjects in
    /// turn (demonstration `d` by subject `d mod subjects`).
    pub demonstrations_per_bottle: usize,
    /// The frame rate of a demonstration, uniform in this range (default
    /// 30..60 Hz).
    pub fps_range: (f64, f64),
    /// How many twisting strokes a bottle takes, uniform in this inclusive
    /// range (default 1..=3).
    pub repetitions: (usize, usize),
    /// Bottle 2: the chance of a plain twist after the push-twists, once the
    /// lock is past (Fig. 1's sequence; default 0.5).
    pub final_twist_probability: f64,
    /// Each primitive's duration at speed 1, in [`PRIMITIVES`] order
    /// (default approach 1.5, grasp 0.8, twist 1.5, push_twist 1.8,
    /// pinch_twist 1.8, pull 1.2, ungrasp 0.7 s).
    pub durations_s: [f64; 7],
    /// A subject's slowness: durations are multiplied by a lognormal with
    /// this log sd (default 0.25)…
    pub speed_log_sd: f64,
    /// … and each primitive's by one more (default 0.15); never under 0.2 s.
    pub duration_log_sd: f64,
    /// How far one stroke turns the wrist (yaw; default 0.7 rad)…
    pub twist_angle_rad: f64,
    /// … per subject (default 0.1 rad sd).
    pub twist_angle_sd_rad: f64,
    /// A subject's posture: an offset on every joint angle (default 0.05 rad sd).
    pub posture_sd_rad: f64,
    /// The IMUs' noise on every angle of every frame (default 0.02 rad sd)…
    pub imu_noise_sd_rad: f64,
    /// … and the force sensors' noise inside the saturation (default 0.04);
    /// both scaled per subject by a lognormal with log sd `noise_log_sd`…
    pub force_noise_sd: f64,
    /// … (default 0.3; how well the glove fits).
    pub noise_log_sd: f64,
    /// A subject's grip strength: pressures are multiplied by a lognormal
    /// with this log sd (default 0.2).
    pub grip_log_sd: f64,
    /// The force sensors' gain `k` (default 1.0)…
    pub sensor_gain: f64,
    /// … varying per sensor and subject (the glove's fit; default log sd 0.15).
    pub sensor_gain_log_sd: f64,
    /// Sensor drift `exp(a + b t)` per sensor and demonstration: the sd of
    /// `a` (default 0.1)…
    pub drift_sd: f64,
    /// … and of `b`, per second (default 0.01).
    pub drift_rate_sd: f64,
}

impl Default for GloveConfig {
    fn default() -> Self {
        GloveConfig {
            subjects: 6,
            demonstrations_per_bottle: 10,
            fps_range: (30.0, 60.0),
            repetitions: (1, 3),
            final_twist_probability: 0.5,
            durations_s: [1.5, 0.8, 1.5, 1.8, 1.8, 1.2, 0.7],
            speed_log_sd: 0.25,
            duration_log_sd: 0.15,
            twist_angle_rad: 0.7,
            twist_angle_sd_rad: 0.1,
            posture_sd_rad: 0.05,
            imu_noise_sd_rad: 0.02,
            force_noise_sd: 0.04,
            noise_log_sd: 0.3,
            grip_log_sd: 0.2,
            sensor_gain: 1.0,
            sensor_gain_log_sd: 0.15,
            drift_sd: 0.1,
            drift_rate_sd: 0.01,
        }
    }
}

/// One simulated demonstration.
#[derive(Debug, Clone, PartialEq)]
pub struct GloveDemo {
    /// `bottle<n>-d<dd>`, e.g. `bottle2-d03`.
    pub id: String,
    pub bottle: Bottle,
    /// 0-based.
    pub subject: usize,
    /// Frames per second.
    pub fps: f64,
    /// Each frame's time, ms from the start (frame `i` at `round(1000 i / fps)`).
    pub t_ms: Vec<i64>,
    /// Per frame the 16 joints' angles relative to their parents ([`hand`]).
    pub euler: Vec<[[f64; 3]; JOINTS]>,
    /// Per frame the 26 force readings in [0, 1) ([`forces`]).
    pub forces: Vec<[f64; FORCE_CHANNELS]>,
    /// Per frame the true primitive, one of [`PRIMITIVES`].
    pub truth: Vec<&'static str>,
}

/// Table I's three feature sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FeatureSet {
    /// The 16 joints' Euler angles as the IMUs give them (48 = 16 × roll,
    /// pitch, yaw).
    Pose,
    /// The 26 force readings (already normalised to [0, 1)).
    Force,
    /// Pose and force as force vectors (§V-A(c)), 78 numbers: every one of
    /// the 26 readings times the normal of its surface (a phalanx's palm
    /// side, or the palm), expressed in one fixed frame — the room — through
    /// the chain of transforms from the wrist. As the paper says, the
    /// vectors' directions carry the pose and their lengths the force, "one
    /// compact form of feature vector"; the raw angles are not added.
    ForceVectors,
}

impl FeatureSet {
    pub const ALL: [FeatureSet; 3] = [
        FeatureSet::Pose,
        FeatureSet::Force,
        FeatureSet::ForceVectors,
    ];

    /// Numbers per frame: 48, 26, 78.
    pub fn dim(self) -> usize {
        match self {
            FeatureSet::Pose => 3 * JOINTS,
            FeatureSet::Force => FORCE_CHANNELS,
            FeatureSet::ForceVectors => 3 * FORCE_CHANNELS,
        }
    }

    /// The feature set named `name` ([`FeatureSet::name`]).
    pub fn from_name(name: &str) -> Option<FeatureSet> {
        FeatureSet::ALL.into_iter().find(|f| f.name() == name)
    }

    /// "pose", "force", "force_vectors".
    pub fn name(self) -> &'static str {
        match self {
            FeatureSet::Pose => "pose",
            FeatureSet::Force => "force",
            FeatureSet::ForceVectors => "force_vectors",
        }
    }
}

impl GloveDemo {
    /// Frames.
    pub fn len(&self) -> usize {
        self.t_ms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t_ms.is_empty()
    }

    /// Per frame the feature vector of `set` ([`FeatureSet::dim`] numbers).
    pub fn features(&self, set: FeatureSet) -> Vec<Vec<f64>> {
        features(&self.euler, &self.forces, set)
    }
}

/// Per frame the feature vector of `set` from the glove's angles and
/// force readings (frame by frame; the shorter of the two decides).
pub fn features(
    euler: &[[[f64; 3]; JOINTS]],
    forces: &[[f64; FORCE_CHANNELS]],
    set: FeatureSet,
) -> Vec<Vec<f64>> {
    euler
        .iter()
        .zip(forces)
        .map(|(euler, force)| {
            let mut row = Vec::with_capacity(set.dim());
            match set {
                FeatureSet::Pose => row.extend(euler.iter().flatten()),
                FeatureSet::Force => row.extend_from_slice(force),
                FeatureSet::ForceVectors => {
                    let pose = forward_kinematics(euler);
                    let room = |v: [f64; 3]| hand::apply(&pose.wrist_in_room, v);
                    for v in forces::finger_force_vectors(&pose, force) {
                        row.extend(room(v));
                    }
                    for m in &force[forces::FINGER_SENSORS..] {
                        row.extend(room(forces::PALM_NORMAL.map(|n| n * m)));
                    }
                }
            }
            row
        })
        .collect()
}

const SUBJECT_STREAMS: u64 = 1 << 32;
const DEMO_STREAMS: u64 = 2 << 32;

/// The RNG of stream `stream` of `seed`.
fn rng_for(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

/// The subjects of `config` with `seed`.
pub fn subjects(config: &GloveConfig, seed: u64) -> Vec<Subject> {
    (0..config.subjects)
        .map(|s| Subject::draw(config, &mut rng_for(seed, SUBJECT_STREAMS + s as u64)))
        .collect()
}

/// Every demonstration: bottle by bottle, `demonstrations_per_bottle` each.
pub fn simulate(config: &GloveConfig, seed: u64) -> Vec<GloveDemo> {
    let who = subjects(config, seed);
    let mut demos = Vec::new();
    if who.is_empty() {
        return demos;
    }
    for bottle in Bottle::ALL {
        for d in 0..config.demonstrations_per_bottle {
            let stream = DEMO_STREAMS + ((bottle.number() as u64) << 20) + d as u64;
            let subject = d % who.len();
            let mut demo =
                bottles::demonstrate(config, bottle, &who[subject], &mut rng_for(seed, stream));
            demo.id = format!("{}-d{d:02}", bottle.name());
            demo.subject = subject;
            demos.push(demo);
        }
    }
    demos
}

#[cfg(test)]
mod tests;
