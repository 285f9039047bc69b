//! The glove's force sensors and the force vectors of §V-A(c).
//!
//! 26 channels, in the order of every [`super::GloveDemo::forces`] row:
//! finger by finger ([`super::hand::FINGERS`]) a sensor on the proximal and
//! one on the distal phalanx (channels `2f` and `2f + 1`, 10 in all), then
//! the palm's 4 × 4 grid row by row (`10 + 4r + c`; row 0 nearest the
//! fingers, column 0 on the thumb side).
//!
//! A sensor is Velostat-like: piezoresistive, noisy and saturating. Its
//! reading of pressure `p` (arbitrary units, about 1 for a firm grip) is
//! `sat(k · d(t) · p + ε)`, where `sat(x) = 1 − exp(−x)` (0 for x ≤ 0),
//! `k` is the sensor's gain, `d(t) = exp(a + b t)` its multiplicative drift
//! over a demonstration and `ε` normal noise; so every reading lies in
//! [0, 1), already normalised.

use super::hand::{FINGERS, HandPose, SEGMENTS, Vec3, joint, palm_side_normal};

/// Force channels: 10 on the fingers, 16 on the palm.
pub const FORCE_CHANNELS: usize = 26;
/// The finger sensors (proximal and distal of each finger).
pub const FINGER_SENSORS: usize = 10;
/// The palm's normal (palm side) in the wrist frame.
pub const PALM_NORMAL: Vec3 = [0.0, 0.0, -1.0];

/// The channel of finger `finger`'s proximal (`distal == false`) or distal sensor.
pub fn finger_channel(finger: usize, distal: bool) -> usize {
    2 * finger + usize::from(distal)
}

/// The channel of palm cell row `r`, column `c`.
pub fn palm_channel(r: usize, c: usize) -> usize {
    FINGER_SENSORS + 4 * r + c
}

/// The joint (phalanx) a finger sensor sits on.
pub fn sensor_joint(channel: usize) -> usize {
    joint(channel / 2, if channel.is_multiple_of(2) { 0 } else { 2 })
}

/// The channels' names: `thumb_proximal`, `thumb_distal`, … `little_distal`,
/// `palm_r0c0` … `palm_r3c3`.
pub fn channel_names() -> Vec<String> {
    let mut names = Vec::with_capacity(FORCE_CHANNELS);
    for finger in FINGERS {
        for segment in [SEGMENTS[0], SEGMENTS[2]] {
            names.push(format!("{finger}_{segment}"));
        }
    }
    for r in 0..4 {
        for c in 0..4 {
            names.push(format!("palm_r{r}c{c}"));
        }
    }
    names
}

/// `1 − exp(−x)` for x > 0, else 0; never 1 (the largest f64 below 1 at most).
pub fn saturate(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        0.0
    } else {
        (-(-x).exp_m1()).min(f64::from_bits(1.0f64.to_bits() - 1))
    }
}

/// One sensor's reading of `pressure` with gain `gain`, drift multiplier
/// `drift` and noise draw `noise`: `sat(gain · drift · pressure + noise)`.
pub fn reading(pressure: f64, gain: f64, drift: f64, noise: f64) -> f64 {
    saturate(gain * drift * pressure + noise)
}

/// The force vectors of the 10 finger sensors in the wrist frame: the
/// (already normalised) reading times the palm-side normal of the phalanx
/// it sits on, so each is perpendicular to its phalanx.
pub fn finger_force_vectors(pose: &HandPose, forces: &[f64; FORCE_CHANNELS]) -> [Vec3; 10] {
    std::array::from_fn(|i| {
        let n = palm_side_normal(&pose.orientation[sensor_joint(i)]);
        n.map(|v| v * forces[i])
    })
}
