//! The cloth-folding simulator: T-shirt-folding demonstrations in the manner
//! of Liu et al. (2016), "Jointly learning grounded task structures from
//! language instruction and visual demonstration", whose 45 Kinect
//! recordings are not public.
//!
//! The difficulty comes from geometry. A T-shirt outline ([`shape`]) is
//! folded along lines that the teacher places imprecisely; the camera
//! measures the visible outline ([`features`]) from a viewpoint that changes
//! per demonstration, with the cloth shifting a little at every state,
//! segmentation noise on the outline and sensor noise on the measurements.
//! The vision system also errs: a fold goes undetected (two changes seen as
//! one) or a half-done fold is reported as a key state. Six teachers
//! ([`teachers`]) follow ten strategies ([`task`]) through 19 statuses, and
//! talk while they fold ([`language`]); Δ comes from timing alone.
//!
//! Modules: [`shape`] (polygons and folds), [`features`] (the state vector),
//! [`task`] (folds, statuses, strategies), [`teachers`], [`language`]
//! (phrasing and the alignment rule), `demo` (one demonstration),
//! [`calibration`] (the documented clustering stand-in), [`render`] (video
//! frames) and `export` ([`write_bundle`]).
//!
//! # Calibration
//!
//! The paper reports that clustering the visual states of the 36 training
//! demonstrations of a fold gives "more than 30" clusters from 18 true
//! statuses. The defaults of [`ClothConfig`] were set so that the learner's
//! own clustering lands there, never by looking at any learning result
//! (MED, F): [`calibration::fold_cluster_counts`] trains the learner's
//! similarity model on the similarity set ([`calibration::learned_similarity`])
//! and clusters the 36 training demonstrations of each of the 5 folds (fold
//! f tests demonstrations 9f..9f+9) with `taskstudio_learn::aog::greedy_cluster`
//! at the default threshold. With the defaults and seed 2016:
//!
//! | fold (test block) | 1 | 2 | 3 | 4 | 5 | mean |
//! | --- | --- | --- | --- | --- | --- | --- |
//! | clusters | 25 | 28 | 26 | 25 | 25 | **25.8** |
//!
//! (19 statuses; about 190 states per training fold.) Over seeds 1–9 the
//! mean is 30.0, 33.4, 29.4, 30.8, 29.8, 28.0, 33.2, 28.4 and 24.2 (29.3
//! with 2016), so the range is not a property of one seed. Over all 45
//! demonstrations (seed 2016) the 28 clusters are not a clean refinement of
//! the statuses: 11 statuses are split over several clusters and 8 clusters
//! hold states of several statuses.
//!
//! What the calibration taught, for whoever changes the noise. A learned
//! similarity discounts whatever varies within a status in its training
//! pairs, so turning up sensor, contour, viewpoint or occlusion noise barely
//! moves the count (without habits, over seeds 2016, 1–4: 18–24 clusters
//! at the default noise, 17–22 with every noise magnitude tripled): the
//! model widens its notion of "same" and merges as much as it splits. What a similarity model trained elsewhere
//! cannot discount is variation it has not seen. Two things model that:
//! teachers' fold habits ([`Teacher::fold_habit_cm`],
//! [`Teacher::sleeve_fold_deg`]: where a line goes and whether a sleeve goes
//! across or down, so one status has several outlines), and a similarity set
//! recorded as a separate session by careful folders
//! (`similarity_fold_habit_scale` 0), the paper's "separate dataset". With
//! habits in both sets the model learns them (20–24 clusters at scale 1); with
//! habits only in the main set, `fold_habit_scale` 1 gives a mean of 26.4
//! over seeds 2016, 1–4 and 1.5 gives 29.9, the default. Half-done folds
//! ([`SPURIOUS`]) mostly join real clusters (2–8 clusters hold nothing else).
//!
//! The test `calibration_lands_in_the_papers_range` re-runs this and checks
//! the mean lies in 25–45; `cargo run -p taskstudio-datasets --example
//! cloth_calibration [SEED] [-p]` prints the table (`-p`: the split and
//! merge counts above).

pub mod calibration;
mod demo;
mod export;
pub mod features;
pub mod language;
pub mod render;
pub mod shape;
pub mod task;
pub mod teachers;

pub use demo::Recording;
pub use export::write_bundle;
pub use task::{STRATEGIES, Status, Step, Strategy};
pub use teachers::{Style, Teacher};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use taskstudio_learn::{Samples, VerbFrame};

/// Everything the simulator can vary. Magnitudes are standard deviations of
/// normal draws unless said otherwise; lengths are centimetres.
#[derive(Debug, Clone, PartialEq)]
pub struct ClothConfig {
    /// Demonstrations in the main set (the paper: 45).
    pub demonstrations: usize,
    /// Demonstrations in the separate set for training the state-similarity
    /// model (the paper: 22). This set cycles through the strategies
    /// (demonstration i follows strategy i mod 10) so that every status is
    /// represented; the main set follows the teachers' preferences.
    pub similarity_demonstrations: usize,
    /// The teachers, used in turn (demonstration i is by teacher i mod 6).
    pub teachers: Vec<Teacher>,
    /// Where a teacher puts a fold line: shift along its normal (default 0.4 cm)…
    pub fold_offset_jitter_cm: f64,
    /// … and turn (default 0.5°); both scaled by the teacher's `noise`.
    pub fold_angle_jitter_deg: f64,
    /// Multiplier on every teacher's fold habits ([`Teacher::fold_habit_cm`],
    /// [`Teacher::sleeve_fold_deg`]) in the main set (default 1.5, see
    /// Calibration); 0 makes all teachers fold as drawn.
    pub fold_habit_scale: f64,
    /// The same multiplier for the similarity set (default 0): the paper's
    /// 22 similarity videos are a separate dataset; here they stand for a
    /// session recorded by careful folders, so the main set's habits are
    /// new to the similarity model, as a separately collected set's are.
    pub similarity_fold_habit_scale: f64,
    /// Per demonstration: the camera's distance, as a scale factor (default 0.015).
    pub viewpoint_scale_sd: f64,
    /// … its rotation about the optical axis (default 0.3°).
    pub viewpoint_rotation_sd_deg: f64,
    /// … where the shirt lies in the image (default 5 cm).
    pub viewpoint_offset_sd_cm: f64,
    /// Per state: the cloth turns a little as it is handled (default 0.15°)…
    pub placement_rotation_sd_deg: f64,
    /// … and shifts (default 2 cm).
    pub placement_offset_sd_cm: f64,
    /// Per state: segmentation noise on every outline vertex (default 0.15 cm,
    /// scaled by the teacher's `noise`).
    pub contour_noise_cm: f64,
    /// Per state: relative noise on lengths and the area (default 0.008).
    pub sensor_noise_rel: f64,
    /// … absolute noise on the rectangle's angle (default 0.5°).
    pub sensor_noise_angle_deg: f64,
    /// … on the solidity (default 0.01).
    pub sensor_noise_solidity: f64,
    /// … on the centroid offset (default 0.15 cm).
    pub sensor_noise_offset_cm: f64,
    /// Probability that an intermediate state goes undetected, so two
    /// changes are seen as one (default 0.08; the first and the last state
    /// are always seen).
    pub missed_detection_rate: f64,
    /// Probability that the teacher's arm still covers part of the cloth
    /// when a state (other than the first) is detected, so a strip of the
    /// outline is missing (default 0.02).
    pub occlusion_rate: f64,
    /// The width of that strip (default 9 cm).
    pub occlusion_width_cm: f64,
    /// Probability that a fold is also seen half-done, an extra state
    /// between two real ones (default 0.2).
    pub spurious_state_rate: f64,
    /// How far such a half-done fold has gone, uniform in this range
    /// (default 0.25..0.75; 1 is a finished fold).
    pub spurious_progress: (f64, f64),
    /// A state is reported this long after the hand lets go, uniform (default 100..=400 ms).
    pub detection_delay_ms: (i64, i64),
    /// Speech onset jitter around the teacher's lead (default 350 ms).
    pub speech_jitter_ms: f64,
    /// The overlap an utterance needs with a change to cover it, as a
    /// fraction of the shorter of the two (default 0.3; see [`language::align`]).
    pub alignment_min_overlap: f64,
    /// Grid cells along the longer side in the inscribed-rectangle search (default 32).
    pub inscribed_grid: usize,
}

impl Default for ClothConfig {
    fn default() -> Self {
        ClothConfig {
            demonstrations: 45,
            similarity_demonstrations: 22,
            teachers: teachers::default_teachers(),
            fold_offset_jitter_cm: 0.4,
            fold_angle_jitter_deg: 0.5,
            fold_habit_scale: 1.5,
            similarity_fold_habit_scale: 0.0,
            viewpoint_scale_sd: 0.015,
            viewpoint_rotation_sd_deg: 0.3,
            viewpoint_offset_sd_cm: 5.0,
            placement_rotation_sd_deg: 0.15,
            placement_offset_sd_cm: 2.0,
            contour_noise_cm: 0.15,
            sensor_noise_rel: 0.008,
            sensor_noise_angle_deg: 0.5,
            sensor_noise_solidity: 0.01,
            sensor_noise_offset_cm: 0.15,
            missed_detection_rate: 0.08,
            occlusion_rate: 0.02,
            occlusion_width_cm: 9.0,
            spurious_state_rate: 0.2,
            spurious_progress: (0.25, 0.75),
            detection_delay_ms: (100, 400),
            speech_jitter_ms: 350.0,
            alignment_min_overlap: 0.3,
            inscribed_grid: 32,
        }
    }
}

impl ClothConfig {
    /// The defaults with every viewpoint, placement, contour and sensor noise
    /// magnitude multiplied by `factor` (error rates unchanged): for studying
    /// how a method degrades as vision gets worse.
    pub fn with_noise_scale(factor: f64) -> Self {
        let d = ClothConfig::default();
        ClothConfig {
            viewpoint_scale_sd: d.viewpoint_scale_sd * factor,
            viewpoint_rotation_sd_deg: d.viewpoint_rotation_sd_deg * factor,
            viewpoint_offset_sd_cm: d.viewpoint_offset_sd_cm * factor,
            placement_rotation_sd_deg: d.placement_rotation_sd_deg * factor,
            placement_offset_sd_cm: d.placement_offset_sd_cm * factor,
            contour_noise_cm: d.contour_noise_cm * factor,
            sensor_noise_rel: d.sensor_noise_rel * factor,
            sensor_noise_angle_deg: d.sensor_noise_angle_deg * factor,
            sensor_noise_solidity: d.sensor_noise_solidity * factor,
            sensor_noise_offset_cm: d.sensor_noise_offset_cm * factor,
            ..d
        }
    }
}

/// The simulated data: the main set and the separate similarity set.
#[derive(Debug, Clone, PartialEq)]
pub struct ClothDataset {
    pub demonstrations: Vec<ClothDemonstration>,
    pub similarity_set: Vec<ClothDemonstration>,
}

/// One demonstration: observed key states, speech, and the ground truth.
#[derive(Debug, Clone, PartialEq)]
pub struct ClothDemonstration {
    pub id: String,
    pub teacher: String,
    pub strategy: String,
    /// Observed key states: `t_ms` = when each was detected, values = the
    /// feature vector ([`features::NAMES`]).
    pub states: Samples,
    pub feature_names: Vec<String>,
    /// Per observed state, the id of its true status ([`Status::id`]), or
    /// [`SPURIOUS`] for a half-done fold the vision system mistook for a key
    /// state (it is no status: an annotator would not call it the same as
    /// anything, and it is never the same as another spurious state).
    pub true_status: Vec<usize>,
    pub utterances: Vec<ClothUtterance>,
    /// The true steps in order. A step spans from the last real (not
    /// spurious) observed state at or before it to the first one at or after
    /// it, so a missed state gives two steps the same span and a spurious
    /// state lies strictly inside one.
    pub primitive_actions: Vec<GroundTruthAction>,
    /// The strategy's sub-procedures of two or more steps, described or not.
    pub complex_actions: Vec<GroundTruthAction>,
}

/// The `true_status` of a spurious state (a fold seen half-done): no status.
pub const SPURIOUS: usize = usize::MAX;

/// What the teacher said, when, and the observed states it is aligned to.
#[derive(Debug, Clone, PartialEq)]
pub struct ClothUtterance {
    pub start_ms: i64,
    pub end_ms: i64,
    pub text: String,
    pub frame: VerbFrame,
    /// Δ: observed state indices `i < j` ([`language::align`]).
    pub span: (usize, usize),
}

/// An annotated action: its frame and observed-state span `(i, j)`, `i < j`.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundTruthAction {
    pub frame: VerbFrame,
    pub span: (usize, usize),
}

/// The RNG of demonstration `stream`: every demonstration has its own
/// stream of the seed, so the first ten of a set do not depend on its size.
fn rng_for(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

const SIMILARITY_STREAMS: u64 = 1 << 32;

/// Simulates demonstration `i` of the main set (0-based), with its recording.
fn main_demo(config: &ClothConfig, seed: u64, i: usize) -> (ClothDemonstration, demo::Recording) {
    let teacher = &config.teachers[i % config.teachers.len()];
    demo::simulate_one(
        config,
        format!("cloth-{:02}", i + 1),
        teacher,
        None,
        &mut rng_for(seed, i as u64),
    )
}

/// Demonstration `i` of the main set as the sample exports it, with how
/// long its recording lasts (ms): what its speech track spans.
pub fn main_demonstration(config: &ClothConfig, seed: u64, i: usize) -> (ClothDemonstration, i64) {
    let (demo, recording) = main_demo(config, seed, i);
    (demo, recording.end_ms)
}

/// Simulates the dataset. The same config and seed give the same dataset.
pub fn simulate(config: &ClothConfig, seed: u64) -> ClothDataset {
    let demonstrations = (0..config.demonstrations)
        .map(|i| main_demo(config, seed, i).0)
        .collect();
    let similarity_set = (0..config.similarity_demonstrations)
        .map(|i| {
            let teacher = &config.teachers[i % config.teachers.len()];
            demo::simulate_one(
                &ClothConfig {
                    fold_habit_scale: config.similarity_fold_habit_scale,
                    ..config.clone()
                },
                format!("similarity-{:02}", i + 1),
                teacher,
                Some(i % STRATEGIES.len()),
                &mut rng_for(seed, SIMILARITY_STREAMS + i as u64),
            )
            .0
        })
        .collect();
    ClothDataset {
        demonstrations,
        similarity_set,
    }
}

/// The number of distinct statuses the strategies reach.
pub fn status_count() -> usize {
    task::statuses().len()
}

/// The name of status `id` (as in [`ClothDemonstration::true_status`]),
/// "spurious (fold seen half-done)" for [`SPURIOUS`].
pub fn status_name(id: usize) -> String {
    task::statuses()
        .get(id)
        .map_or_else(|| "spurious (fold seen half-done)".into(), |s| s.name())
}

#[cfg(test)]
mod tests;
