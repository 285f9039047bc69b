//! The bottles' primitive sequences, each primitive's pose trajectory and
//! force pattern, the subjects, and the synthesis of one demonstration.
//!
//! Sequences ([`sequence`], `n` strokes, 1–3):
//! - bottle 1: approach, grasp, twist, then `n − 1` times ungrasp, grasp,
//!   twist (re-gripping between strokes), pull;
//! - bottle 2: approach, grasp, `n` push_twists (the lid stays pressed),
//!   sometimes one plain twist once the lock is past (Fig. 1), pull;
//! - bottle 3: approach, `n` pinch_twists (the pinch is the grip), pull.
//!
//! Every demonstration starts with approach and ends with pull (the lid
//! comes off in the hand). A primitive moves the hand from where the last
//! one left it to its own target shape ([`Shape`]) along a smooth-step, and
//! its pressures from the last one's to its own pattern: grasp and ungrasp
//! over their whole length, the others over their first 30 %. Targets:
//! - approach: fingers open (flexion 0.25 rad), wrist pitched 0.45 rad
//!   down to the lid; no force;
//! - grasp: fingers wrapped (0.95; thumb 0.7); finger pressures 0.5
//!   proximal, 1.0 distal, the palm 0.15;
//! - twist: the wrist yaws by the subject's stroke angle (0.7 rad); grip
//!   0.8 / 1.3, palm 0.2;
//! - push_twist: the wrist pitched further (0.6), fingers less wrapped
//!   (0.75), the yaw as twist; the palm presses (1.6 at the 2 × 2 centre,
//!   1.1 around it), fingers 0.6 / 0.9;
//! - pinch_twist: thumb and index pinch (flexion 0.85, 1.0; distal
//!   pressures 2.2, proximal 0.4, 0.5), the other fingers loosely round the
//!   lid (0.5; 0.3 / 0.4), palm 0.1; the yaw as twist;
//! - pull: the wrist lifts (pitch 0.15), the grip tightens (0.9 / 1.4),
//!   palm 0.05; the last shape's fingers kept;
//! - ungrasp: fingers open (0.3), the wrist turns back (yaw 0); no force.
//!
//! Pressures are multiplied by the subject's grip and read through the
//! sensors of [`super::forces`]; angles get the subject's posture offset
//! and IMU noise.

use super::forces::{FORCE_CHANNELS, finger_channel, palm_channel, reading};
use super::hand::JOINTS;
use super::{Bottle, GloveConfig, GloveDemo, PRIMITIVES};
use crate::random::normal;
use rand::Rng;

/// One motion primitive; `name()` is its entry in [`PRIMITIVES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Primitive {
    Approach,
    Grasp,
    Twist,
    PushTwist,
    PinchTwist,
    Pull,
    Ungrasp,
}

impl Primitive {
    pub const ALL: [Primitive; 7] = [
        Primitive::Approach,
        Primitive::Grasp,
        Primitive::Twist,
        Primitive::PushTwist,
        Primitive::PinchTwist,
        Primitive::Pull,
        Primitive::Ungrasp,
    ];

    /// Its index in [`PRIMITIVES`].
    pub fn index(self) -> usize {
        Primitive::ALL.iter().position(|&p| p == self).unwrap_or(0)
    }

    pub fn name(self) -> &'static str {
        PRIMITIVES[self.index()]
    }
}

/// The primitives of opening `bottle` with `strokes` twisting strokes
/// (at least 1), with or without bottle 2's closing plain twist.
pub fn sequence(bottle: Bottle, strokes: usize, final_twist: bool) -> Vec<Primitive> {
    use Primitive::*;
    let strokes = strokes.max(1);
    let mut seq = vec![Approach];
    match bottle {
        Bottle::Twist => {
            seq.extend([Grasp, Twist]);
            for _ in 1..strokes {
                seq.extend([Ungrasp, Grasp, Twist]);
            }
        }
        Bottle::PushTwist => {
            seq.push(Grasp);
            seq.extend(std::iter::repeat_n(PushTwist, strokes));
            if final_twist {
                seq.push(Twist);
            }
        }
        Bottle::PinchTwist => seq.extend(std::iter::repeat_n(PinchTwist, strokes)),
    }
    seq.push(Pull);
    seq
}

/// What a hand posture is made of: each finger's flexion (thumb first), the
/// fingers' spread and the wrist's roll, pitch and yaw (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    pub flex: [f64; 5],
    pub spread: f64,
    pub wrist: [f64; 3],
}

impl Shape {
    /// The hand relaxed before the approach.
    pub const REST: Shape = Shape {
        flex: [0.2; 5],
        spread: 0.05,
        wrist: [0.0; 3],
    };

    fn lerp(&self, to: &Shape, s: f64) -> Shape {
        let l = |a: f64, b: f64| a + (b - a) * s;
        Shape {
            flex: std::array::from_fn(|f| l(self.flex[f], to.flex[f])),
            spread: l(self.spread, to.spread),
            wrist: std::array::from_fn(|k| l(self.wrist[k], to.wrist[k])),
        }
    }

    /// The joints' angles: a finger's proximal, middle and distal phalanx
    /// flex by 1.0, 1.1 and 0.8 times its flexion (the thumb 0.6, 0.8,
    /// 0.9), the proximal ones yawed apart by the spread (index +1, ring
    /// −1, little −1.5 times it).
    pub fn euler(&self) -> [[f64; 3]; JOINTS] {
        let mut e = [[0.0; 3]; JOINTS];
        e[0] = self.wrist;
        for f in 0..5 {
            let (ratios, spread) = if f == 0 {
                ([0.6, 0.8, 0.9], 0.0)
            } else {
                (
                    [1.0, 1.1, 0.8],
                    [0.0, 1.0, 0.0, -1.0, -1.5][f] * self.spread,
                )
            };
            for s in 0..3 {
                e[1 + 3 * f + s] = [0.0, ratios[s] * self.flex[f], 0.0];
            }
            e[1 + 3 * f][2] = spread;
        }
        e
    }
}

/// Where `primitive` takes the hand from `from`; `stroke` is the subject's
/// twisting angle.
pub fn target_shape(primitive: Primitive, from: &Shape, stroke: f64) -> Shape {
    use Primitive::*;
    let yaw = from.wrist[2];
    let shape = |flex: [f64; 5], spread: f64, pitch: f64, yaw: f64| Shape {
        flex,
        spread,
        wrist: [0.0, pitch, yaw],
    };
    match primitive {
        Approach => shape([0.25; 5], 0.15, 0.45, yaw),
        Grasp => shape([0.7, 0.95, 0.95, 0.95, 0.9], 0.1, 0.45, yaw),
        Twist => shape([0.7, 0.95, 0.95, 0.95, 0.9], 0.1, 0.45, yaw - stroke),
        PushTwist => shape([0.6, 0.75, 0.75, 0.75, 0.75], 0.15, 0.6, yaw - stroke),
        PinchTwist => shape([0.85, 1.0, 0.5, 0.5, 0.5], 0.05, 0.45, yaw - stroke),
        Pull => Shape {
            wrist: [0.0, 0.15, yaw],
            ..*from
        },
        Ungrasp => shape([0.3; 5], 0.15, 0.45, 0.0),
    }
}

/// `primitive`'s pressures (before the subject's grip), in channel order.
pub fn pressure_pattern(primitive: Primitive) -> [f64; FORCE_CHANNELS] {
    use Primitive::*;
    let mut p = [0.0; FORCE_CHANNELS];
    let mut fingers = |proximal: f64, distal: f64| {
        for f in 0..5 {
            p[finger_channel(f, false)] = proximal;
            p[finger_channel(f, true)] = distal;
        }
    };
    let (palm_centre, palm_rim) = match primitive {
        Approach | Ungrasp => (0.0, 0.0),
        Grasp => {
            fingers(0.5, 1.0);
            (0.15, 0.15)
        }
        Twist => {
            fingers(0.8, 1.3);
            (0.2, 0.2)
        }
        PushTwist => {
            fingers(0.6, 0.9);
            (1.6, 1.1)
        }
        PinchTwist => {
            fingers(0.3, 0.4);
            (0.1, 0.1)
        }
        Pull => {
            fingers(0.9, 1.4);
            (0.05, 0.05)
        }
    };
    if primitive == PinchTwist {
        p[finger_channel(0, true)] = 2.2;
        p[finger_channel(1, true)] = 2.2;
        p[finger_channel(0, false)] = 0.4;
        p[finger_channel(1, false)] = 0.5;
    }
    for r in 0..4 {
        for c in 0..4 {
            let centre = (1..=2).contains(&r) && (1..=2).contains(&c);
            p[palm_channel(r, c)] = if centre { palm_centre } else { palm_rim };
        }
    }
    p
}

/// A subject: how they move and how the glove fits them.
#[derive(Debug, Clone, PartialEq)]
pub struct Subject {
    /// Durations are multiplied by this.
    pub speed: f64,
    /// Pressures are multiplied by this.
    pub grip: f64,
    /// IMU and force noise are multiplied by this.
    pub noise: f64,
    /// One twisting stroke, rad.
    pub stroke_rad: f64,
    /// Added to every joint angle.
    pub posture_offset: [[f64; 3]; JOINTS],
    /// Each force sensor's gain `k`.
    pub gains: [f64; FORCE_CHANNELS],
}

impl Subject {
    /// Draws a subject.
    pub fn draw(config: &GloveConfig, rng: &mut impl Rng) -> Subject {
        let speed = (config.speed_log_sd * normal(rng)).exp();
        let grip = (config.grip_log_sd * normal(rng)).exp();
        let noise = (config.noise_log_sd * normal(rng)).exp();
        let stroke_rad =
            (config.twist_angle_rad + config.twist_angle_sd_rad * normal(rng)).max(0.1);
        let posture_offset =
            std::array::from_fn(|_| [0; 3].map(|_| config.posture_sd_rad * normal(rng)));
        let gains = std::array::from_fn(|_| {
            config.sensor_gain * (config.sensor_gain_log_sd * normal(rng)).exp()
        });
        Subject {
            speed,
            grip,
            noise,
            stroke_rad,
            posture_offset,
            gains,
        }
    }
}

/// `3s² − 2s³`.
fn smooth(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// Uniform in `lo..hi` (`lo` when the range is empty).
fn uniform(rng: &mut impl Rng, (lo, hi): (f64, f64)) -> f64 {
    lo + (hi - lo).max(0.0) * rng.random::<f64>()
}

/// One primitive laid out in time.
struct Segment {
    primitive: Primitive,
    start_s: f64,
    duration_s: f64,
    from: Shape,
    to: Shape,
    from_p: [f64; FORCE_CHANNELS],
    to_p: [f64; FORCE_CHANNELS],
    /// The share of the primitive over which its pressures change.
    ramp: f64,
}

/// One demonstration of `bottle` by `subject` (id and subject number are
/// left for the caller).
pub fn demonstrate(
    config: &GloveConfig,
    bottle: Bottle,
    subject: &Subject,
    rng: &mut impl Rng,
) -> GloveDemo {
    let (lo, hi) = config.repetitions;
    let strokes = rng.random_range(lo.max(1)..=hi.max(lo.max(1)));
    let final_twist =
        bottle == Bottle::PushTwist && rng.random::<f64>() < config.final_twist_probability;
    let fps = uniform(rng, config.fps_range).max(1.0);
    let mut segments = Vec::new();
    let (mut shape, mut pressure, mut start_s) = (Shape::REST, [0.0; FORCE_CHANNELS], 0.0);
    for primitive in sequence(bottle, strokes, final_twist) {
        let duration_s = (config.durations_s[primitive.index()]
            * subject.speed
            * (config.duration_log_sd * normal(rng)).exp())
        .max(0.2);
        let to = target_shape(primitive, &shape, subject.stroke_rad);
        let to_p = pressure_pattern(primitive).map(|p| p * subject.grip);
        let ramp = match primitive {
            Primitive::Grasp | Primitive::Ungrasp => 1.0,
            _ => 0.3,
        };
        segments.push(Segment {
            primitive,
            start_s,
            duration_s,
            from: shape,
            to,
            from_p: pressure,
            to_p,
            ramp,
        });
        (shape, pressure) = (to, to_p);
        start_s += duration_s;
    }
    let frames = (start_s * fps).ceil() as usize;
    let drift: [(f64, f64); FORCE_CHANNELS] = std::array::from_fn(|_| {
        (
            config.drift_sd * normal(rng),
            config.drift_rate_sd * normal(rng),
        )
    });
    let imu_sd = config.imu_noise_sd_rad * subject.noise;
    let force_sd = config.force_noise_sd * subject.noise;
    let mut demo = GloveDemo {
        id: String::new(),
        bottle,
        subject: 0,
        fps,
        t_ms: Vec::with_capacity(frames),
        euler: Vec::with_capacity(frames),
        forces: Vec::with_capacity(frames),
        truth: Vec::with_capacity(frames),
    };
    let mut k = 0;
    for i in 0..frames {
        let t = i as f64 / fps;
        while k + 1 < segments.len() && t >= segments[k + 1].start_s {
            k += 1;
        }
        let seg = &segments[k];
        let u = ((t - seg.start_s) / seg.duration_s).clamp(0.0, 1.0);
        let mut euler = seg.from.lerp(&seg.to, smooth(u)).euler();
        for (angles, offset) in euler.iter_mut().zip(&subject.posture_offset) {
            for (a, o) in angles.iter_mut().zip(offset) {
                *a += o + imu_sd * normal(rng);
            }
        }
        let s = smooth(u / seg.ramp);
        let forces = std::array::from_fn(|c| {
            let p = seg.from_p[c] + (seg.to_p[c] - seg.from_p[c]) * s;
            let (a, b) = drift[c];
            reading(
                p,
                subject.gains[c],
                (a + b * t).exp(),
                force_sd * normal(rng),
            )
        });
        demo.t_ms.push((1000.0 * t).round() as i64);
        demo.euler.push(euler);
        demo.forces.push(forces);
        demo.truth.push(seg.primitive.name());
    }
    demo
}
