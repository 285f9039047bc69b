//! The seven low-level detectors of §III-C, each a probability per step,
//! in [`super::TERMINALS`] order.
//!
//! - `abox` / `lbox` (object approaching / leaving the box) and `aobj` /
//!   `lobj` (hand approaching / leaving the object): two general discrete
//!   HMMs, "approaching" and "moving away", over the sign of the change of
//!   a distance between two steps, {−, +, 0} ([`DECREASE`], [`INCREASE`],
//!   [`STILL`]; 0 when the change is under a dead band). Each is trained by
//!   Baum–Welch (`taskstudio_learn::hmm`) on [`StudyConfig::hmm_training_samples`]
//!   simulated tracked samples ([`super::tracks::motion_sample`]) from a
//!   starting point drawn at random. At step `t` the detector reads the
//!   signs of the last [`StudyConfig::window`] changes up to `t` and
//!   reports the posterior of each HMM against *three* hypotheses with
//!   equal priors: approaching, moving away, and still — an i.i.d. uniform
//!   model over the three signs, which explains a window of noise better
//!   than either motion model does. So `aobj + lobj` is at most 1 and is
//!   well below it when nothing moves (Table II's rows do not sum to 1
//!   either). At step 0 there is no change yet: every hypothesis gets ⅓.
//! - `contact`: `exp(−(d − μ)² / 2σ²)` of the hand–object distance `d`,
//!   with μ and σ the mean and standard deviation of
//!   [`StudyConfig::contact_samples`] simulated distances while holding
//!   ([`super::tracks::holding_distance`]), so it is 1 at μ.
//! - `ogone` / `hgone`: the Bhattacharyya distance in its Hellinger form,
//!   [`hellinger`], between the colour histogram in the object's (hand's)
//!   tracking window and the one learned when the object was shown (from
//!   the face patch): 0 for identical histograms, 1 for disjoint ones.

use super::StudyConfig;
use super::tracks::{Track, distance, holding_distance, motion_sample};
use rand::Rng;
use taskstudio_learn::hmm::DiscreteHmm;

/// The sign symbol of a distance that shrank by more than the dead band.
pub const DECREASE: usize = 0;
/// … that grew by more than the dead band.
pub const INCREASE: usize = 1;
/// … that changed by less.
pub const STILL: usize = 2;
/// The number of sign symbols.
pub const SIGNS: usize = 3;

/// The trained detectors.
#[derive(Debug, Clone, PartialEq)]
pub struct Detectors {
    /// The "approaching" HMM over signs.
    pub approach: DiscreteHmm,
    /// The "moving away" HMM.
    pub away: DiscreteHmm,
    /// Baum–Welch's log-likelihood history training each (see
    /// [`DiscreteHmm::baum_welch`]).
    pub approach_training: Vec<f64>,
    pub away_training: Vec<f64>,
    /// The contact Gaussian's mean and standard deviation (px).
    pub contact_mu_px: f64,
    pub contact_sigma_px: f64,
    /// How many signs the motion detectors read.
    pub window: usize,
    /// The dead band of a sign (px per step).
    pub dead_band_px: f64,
}

/// `sqrt(1 − Σ sqrt(p_i q_i))` of the two histograms (each normalised
/// first): 0 when identical, 1 when disjoint or when either is empty.
pub fn hellinger(p: &[f64], q: &[f64]) -> f64 {
    let (sp, sq): (f64, f64) = (p.iter().sum(), q.iter().sum());
    if sp <= 0.0 || sq <= 0.0 {
        return 1.0;
    }
    let bc: f64 = p
        .iter()
        .zip(q)
        .map(|(a, b)| (a.max(0.0) / sp * b.max(0.0) / sq).sqrt())
        .sum();
    (1.0 - bc).max(0.0).sqrt().min(1.0)
}

/// The sign of every change of `distances` between consecutive steps
/// (one fewer than the distances).
pub fn signs(distances: &[f64], dead_band: f64) -> Vec<usize> {
    distances
        .windows(2)
        .map(|w| {
            let d = w[1] - w[0];
            if d.abs() < dead_band {
                STILL
            } else if d < 0.0 {
                DECREASE
            } else {
                INCREASE
            }
        })
        .collect()
}

/// A random distribution with no zeros (each entry 0.5..1.5 before normalising).
fn random_row(len: usize, rng: &mut impl Rng) -> Vec<f64> {
    let raw: Vec<f64> = (0..len).map(|_| 0.5 + rng.random::<f64>()).collect();
    let sum: f64 = raw.iter().sum();
    raw.into_iter().map(|x| x / sum).collect()
}

fn random_hmm(states: usize, rng: &mut impl Rng) -> DiscreteHmm {
    DiscreteHmm::new(
        random_row(states, rng),
        (0..states).map(|_| random_row(states, rng)).collect(),
        (0..states).map(|_| random_row(SIGNS, rng)).collect(),
    )
    .expect("random rows are distributions")
}

/// Trains the two motion HMMs and fits the contact Gaussian, all on
/// freshly simulated samples.
pub fn train(config: &StudyConfig, rng: &mut impl Rng) -> Detectors {
    let fit = |approaching: bool, rng: &mut _| {
        let data: Vec<Vec<usize>> = (0..config.hmm_training_samples)
            .map(|_| {
                signs(
                    &motion_sample(config, approaching, rng),
                    config.dead_band_px,
                )
            })
            .collect();
        let mut hmm = random_hmm(config.hmm_states.max(1), rng);
        let history = hmm.baum_welch(&data, config.hmm_iterations, config.hmm_tolerance);
        (hmm, history)
    };
    let (approach, approach_training) = fit(true, rng);
    let (away, away_training) = fit(false, rng);
    let holding: Vec<f64> = (0..config.contact_samples.max(2))
        .map(|_| holding_distance(config, rng))
        .collect();
    let n = holding.len() as f64;
    let mu = holding.iter().sum::<f64>() / n;
    let var = holding.iter().map(|d| (d - mu).powi(2)).sum::<f64>() / (n - 1.0);
    Detectors {
        approach,
        away,
        approach_training,
        away_training,
        contact_mu_px: mu,
        contact_sigma_px: var.sqrt().max(1e-6),
        window: config.window.max(1),
        dead_band_px: config.dead_band_px,
    }
}

impl Detectors {
    /// P(approaching) and P(moving away) of a window of signs, against
    /// approaching, moving away and still (uniform i.i.d.), equal priors.
    pub fn motion(&self, window: &[usize]) -> (f64, f64) {
        let still = window.len() as f64 * (1.0 / SIGNS as f64).ln();
        let a = self.approach.log_likelihood(window);
        let m = self.away.log_likelihood(window);
        let top = a.max(m).max(still);
        let (ea, em, es) = ((a - top).exp(), (m - top).exp(), (still - top).exp());
        let total = ea + em + es;
        (ea / total, em / total)
    }

    /// Per step, (P(approaching), P(moving away)) of a distance sequence.
    pub fn relation(&self, distances: &[f64]) -> Vec<(f64, f64)> {
        let s = signs(distances, self.dead_band_px);
        (0..distances.len())
            .map(|t| self.motion(&s[t.saturating_sub(self.window)..t]))
            .collect()
    }

    /// The contact Gaussian at a hand–object distance.
    pub fn contact(&self, distance_px: f64) -> f64 {
        let z = (distance_px - self.contact_mu_px) / self.contact_sigma_px;
        (-0.5 * z * z).exp()
    }

    /// The seven detectors on a clip's tracks, per step in
    /// [`super::TERMINALS`] order.
    pub fn detect(&self, track: &Track) -> Vec<[f64; 7]> {
        let hand_object: Vec<f64> = track
            .hand
            .iter()
            .zip(&track.object)
            .map(|(h, o)| distance(*h, *o))
            .collect();
        let object_box: Vec<f64> = track
            .object
            .iter()
            .map(|o| distance(*o, track.box_position))
            .collect();
        let to_box = self.relation(&object_box);
        let to_object = self.relation(&hand_object);
        (0..hand_object.len())
            .map(|t| {
                [
                    to_box[t].0,
                    to_box[t].1,
                    to_object[t].0,
                    to_object[t].1,
                    self.contact(hand_object[t]),
                    hellinger(&track.object_window[t], &track.learned_object),
                    hellinger(&track.hand_window[t], &track.learned_skin),
                ]
                .map(|v| v.clamp(0.0, 1.0))
            })
            .collect()
    }
}
