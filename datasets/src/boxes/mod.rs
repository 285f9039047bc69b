//! The box-handling study simulator: the experiment of the SCFG paper
//! ("Towards incremental learning of task-dependent action sequences using
//! probabilistic parsing", §IV), whose iCub recordings are not public.
//!
//! Ten participants sit across a table from the robot and, ten times each,
//! perform a *set*: the three object-handling actions NEXTBOX (set the
//! object down beside the box), PLACE (lower it into the box) and DROP (let
//! it fall in), once each in an order of their choosing, each with a
//! different object from six ([`objects::catalogue`]), saying what they do.
//! That is 100 sets and 300 clips. The paper lost 6 sets to recording
//! problems (94 per action); the simulator records all 100.
//!
//! What the robot sees is simulated at the level the paper's detectors read
//! ([`tracks`]): CamShift-style tracks of the hand, the object and the box
//! in the 320 × 240 image (pixels, y down) at 30 Hz, averaged over every 3
//! frames (§III-B), so one time step is 100 ms; and the colour histograms
//! (32 hue bins) inside the hand's and the object's tracking windows. The
//! difficulty comes from the performers and the trackers, never from
//! looking at a recognition result: participants differ in speed (a
//! typical action takes 2–6 s; a few are over in under 1 s or drag on past
//! 20 s) and in how much their tracks jitter (slow demonstrations jitter
//! more, §V); the hand is sometimes occluded; about 4 % of object patches
//! are learned wrong (§III-B: 4 of 100), so the object's histogram is
//! wrong for the whole clip; and reflections or lighting changes make the
//! object-visibility distance noisy (§V).
//!
//! The seven detectors of §III-C ([`detectors`], in [`TERMINALS`] order)
//! turn each step into a vector of probabilities, the terminals of the
//! action grammars in [`GRAMMAR`]; two of them are HMMs trained by
//! Baum–Welch (`taskstudio_learn::hmm`) on 20 simulated tracked samples
//! each, one is a Gaussian fitted to 50 simulated holding distances
//! ([`train_detectors`]). Every clip also carries its ground truth: the
//! action, and per step the true phase as a terminal name.
//!
//! Modules: [`objects`] (objects and hue histograms, [`colour_name`]),
//! [`tracks`] (participants and the simulated tracks of one clip),
//! [`detectors`] (the detectors and their training) and `export`
//! ([`write_bundle`]). Everything is deterministic per seed: the
//! detectors, every participant, every set and every clip draw from their
//! own stream of a ChaCha generator.

pub mod detectors;
pub mod export;
pub mod objects;
pub mod render;
pub mod tracks;

pub use detectors::{Detectors, hellinger};
pub use export::write_bundle;
pub use objects::{BoxObject, catalogue, colour_name};
pub use tracks::{Conditions, Extreme, Participant};

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use taskstudio_learn::{FrameArg, VerbFrame};

/// The terminals, one per low-level detector (§III-C), in the order of the
/// columns of Table II and of every [`Clip::detectors`] row: object
/// approaching / leaving the box, hand approaching / leaving the object,
/// hand in contact with the object, object gone, hand gone.
pub const TERMINALS: [&str; 7] = ["abox", "lbox", "aobj", "lobj", "contact", "ogone", "hgone"];

/// The three action grammars in taskstudio's SCFG text format (Table I for
/// DROP; see the file's comments for PLACE and NEXTBOX).
pub const GRAMMAR: &str = include_str!("boxes.scfg");

/// The name of the project [`write_bundle`] writes.
pub const PROJECT_NAME: &str = "Box handling";

/// Milliseconds per time step: 3 frames at 30 Hz, averaged (§III-B).
pub const STEP_MS: i64 = 100;
/// Camera frames per time step.
pub const FRAMES_PER_STEP: usize = 3;

/// One of the three object-handling actions (§II-B).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BoxAction {
    /// Set the object down next to the box (it does not fit in).
    NextBox,
    /// Lower the object into the box while holding it (fragile things).
    Place,
    /// Let the object fall into the box.
    Drop,
}

impl BoxAction {
    pub const ALL: [BoxAction; 3] = [BoxAction::NextBox, BoxAction::Place, BoxAction::Drop];

    /// The name the grammar and the paper use: "NEXTBOX", "PLACE", "DROP".
    pub fn name(self) -> &'static str {
        match self {
            BoxAction::NextBox => "NEXTBOX",
            BoxAction::Place => "PLACE",
            BoxAction::Drop => "DROP",
        }
    }

    /// The true phases of the action in order, as terminal names (what
    /// [`Clip::truth`] runs through, and the action's rule in [`GRAMMAR`]).
    pub fn phases(self) -> &'static [&'static str] {
        match self {
            BoxAction::NextBox => &["aobj", "contact", "abox", "lobj"],
            BoxAction::Place => &["aobj", "contact", "abox", "ogone", "lobj"],
            BoxAction::Drop => &["aobj", "contact", "abox", "lobj", "ogone"],
        }
    }
}

/// Everything the simulator can vary. Positions and lengths are pixels of
/// the robot's 320 × 240 camera image (y grows downwards, so "up" is a
/// smaller y; the participant sits beyond the table, at the top). "sd" is
/// the standard deviation of a normal draw; a "log sd" is that of the log
/// of a multiplier (a lognormal with median 1). Durations are at duration
/// scale 1 and are multiplied by the clip's scale (see
/// [`Conditions::duration_scale`]).
#[derive(Debug, Clone, PartialEq)]
pub struct StudyConfig {
    /// Participants (the paper: 10).
    pub participants: usize,
    /// Sets each participant performs (the paper: 10); a set is the three
    /// actions once each, in an order the participant picks (shuffled).
    pub sets_per_participant: usize,
    /// How much less likely the fragile ceramic doll is to be picked for
    /// DROP than any other object is (relative weight, default 0.2; every
    /// other pick has weight 1). Within a set the three objects differ.
    pub fragile_drop_weight: f64,

    /// Where the box stands: its centre (default (230, 160))…
    pub box_centre_px: [f64; 2],
    /// … the size of its front face, width and height (default 80 × 60);
    /// the top edge of the front is the rim an object disappears behind…
    pub box_size_px: [f64; 2],
    /// … how far it moves between sets (default 6 px sd per axis)…
    pub box_shift_sd_px: f64,
    /// … and the error of its detection per clip (default 1 px sd).
    pub box_detection_sd_px: f64,
    /// Where the object lies on the table when a clip starts (default
    /// (90, 175), left of the box)…
    pub object_start_px: [f64; 2],
    /// … and how that varies per clip (default 12 px sd per axis).
    pub object_start_sd_px: f64,
    /// The height of an object in the image (default 30 px): how far below
    /// the rim it must go to be hidden.
    pub object_size_px: f64,
    /// Where a participant's hand rests between actions (default (150, 55))…
    pub hand_rest_px: [f64; 2],
    /// … per participant (default 15 px sd per axis)…
    pub hand_rest_sd_px: f64,
    /// … and where it goes back to at the end of a clip (default 8 px sd
    /// around the rest).
    pub hand_return_sd_px: f64,
    /// The hand's tracked centre relative to the object's centre while
    /// holding it (default (0, −16): the hand is on top)…
    pub grip_offset_px: [f64; 2],
    /// … per participant (default 3 px sd per axis)…
    pub grip_participant_sd_px: f64,
    /// … and per clip (default 1.5 px sd per axis).
    pub grip_clip_sd_px: f64,
    /// How high above the rim an object is carried to before it is
    /// released (DROP) or lowered (PLACE) (default 30 px).
    pub release_height_px: f64,
    /// The gap between an object set down beside the box and the box's
    /// side (NEXTBOX; default 25 px).
    pub nextbox_gap_px: f64,
    /// How much a movement bows sideways, as a share of its length at its
    /// middle (default 0.08 sd).
    pub path_bow_sd: f64,
    /// The mean upward bow of a carry: objects are lifted in an arc
    /// (default 0.12).
    pub carry_lift: f64,

    /// Hand from rest to the object (default 1000 ms).
    pub approach_ms: f64,
    /// Grasping it, the hand at the object (default 400 ms).
    pub grasp_ms: f64,
    /// Carrying it to above the box (DROP, PLACE) or beside it (NEXTBOX)
    /// (default 1100 ms).
    pub carry_ms: f64,
    /// PLACE: lowering it into the box (default 500 ms)…
    pub lower_ms: f64,
    /// … and holding it there before letting go (default 300 ms).
    pub hold_inside_ms: f64,
    /// The hand going back to rest after letting go (default 900 ms).
    pub withdraw_ms: f64,
    /// The hand at rest before the observer stops the clip, uniform in this
    /// range (shortened for fast clips, not lengthened for slow ones). The
    /// paper segments each action by hand (§VI: "it is necessary to know
    /// when to start and stop observing") without saying where; Table II's
    /// last rows show the hand–object detectors dying down (lobj 0.34,
    /// 0.28, 0.02) as if the hand came to rest. Default 0..0: the clip ends
    /// when the hand is back; `bench boxes` also runs 300..1000 ms, as
    /// recognition turns on it.
    pub rest_after_ms: (f64, f64),
    /// DROP: the object's fall from the release point to the bottom of the
    /// box (default 250 ms; physics, not scaled by the clip's speed)…
    pub fall_ms: f64,
    /// … which starts up to this long after the hand opens, uniform
    /// (default 80 ms).
    pub release_slip_ms: f64,
    /// No phase is shorter than this (default 120 ms: more than 3 frames,
    /// so every phase holds the middle frame of at least one step).
    pub min_phase_ms: f64,
    /// Per phase, the log sd of its duration multiplier (default 0.2).
    pub phase_sd: f64,
    /// Per participant, the log sd of the duration multiplier (their
    /// pace; default 0.3: with the other defaults the median clip takes
    /// about 3.8 s and the middle 80 % about 2.4–6.4 s)…
    pub participant_speed_sd: f64,
    /// … and per clip around the participant's pace (default 0.12).
    pub clip_speed_sd: f64,
    /// The share of clips that are extremely fast (default 0.03)…
    pub fast_clip_rate: f64,
    /// … with their duration scale uniform in this range instead (default
    /// 0.1..0.18: about 1 s or less, mostly 0.5–0.9 s)…
    pub fast_scale: (f64, f64),
    /// … and extremely slow (default 0.03)…
    pub slow_clip_rate: f64,
    /// … with their scale uniform in this range (default 7..10: about 20 s
    /// and more, up to some 45 s).
    pub slow_scale: (f64, f64),

    /// Tracker jitter per camera frame, the stationary sd of an AR(1)
    /// process per axis (default 1.5 px; averaging 3 frames shrinks it)…
    pub jitter_px: f64,
    /// … its frame-to-frame correlation (default 0.6)…
    pub jitter_correlation: f64,
    /// … the log sd of a participant's jitter multiplier (default 0.3)…
    pub participant_jitter_sd: f64,
    /// … and how it grows with slowness: × max(1, scale)^this (default 0.5;
    /// §V: slow demonstrations jitter more).
    pub slow_jitter_exponent: f64,
    /// Once the object is hidden in the box its tracker has nothing to
    /// follow: CamShift's window drifts over whatever the back-projection
    /// finds near where it lost the object: an AR(1) offset with this sd
    /// per frame and axis (default 4 px; about 9 px in the long run).
    /// The relation detectors then see noise, as Table II's last rows show
    /// (aobj 0.03–0.14, lobj 0.02–0.34, abox and lbox 0.25–0.48 once the
    /// object has gone).
    pub lost_object_drift_px: f64,
    /// The share of clips in which the hand is occluded once (default 0.15)…
    pub hand_occlusion_rate: f64,
    /// … for a time uniform in this range (default 300..1200 ms), during
    /// which the hand tracker stays where it lost the hand and its window
    /// sees little skin.
    pub occlusion_ms: (f64, f64),
    /// The share of clips whose object patch was learned wrong (default
    /// 0.04, §III-B): the learned histogram is wrong for the whole clip…
    pub tracker_error_rate: f64,
    /// … holding only this share of the object, uniform (default 0.1..0.4),
    /// the rest table and fingers…
    pub wrong_patch_object_share: (f64, f64),
    /// … and the window tracking it sits this far off the object (default
    /// 12 px, in a random direction)…
    pub tracker_error_offset_px: f64,
    /// … so this much more of it is table (default 0.3).
    pub tracker_error_background: f64,
    /// The share of clips with reflections or a lighting change on the
    /// object (default 0.1): a white share in the object's window…
    pub reflection_rate: f64,
    /// … with this mean (default 0.25)…
    pub reflection_mean: f64,
    /// … sd (default 0.15, clipped to 0..0.8)…
    pub reflection_sd: f64,
    /// … and step-to-step correlation (default 0.7).
    pub reflection_correlation: f64,
    /// Per step and bin, the log sd of the multiplicative noise on a
    /// window's histogram (default 0.25).
    pub histogram_noise: f64,
    /// The same for the learned histograms, once (default 0.1).
    pub learning_noise: f64,
    /// The table's share of the object's tracking window (default 0.15).
    pub object_window_background: f64,
    /// The fingers' share of it while the object is held (default 0.2).
    pub held_skin_share: f64,
    /// The table's share of the hand's tracking window (default 0.2).
    pub hand_window_background: f64,
    /// The held object's share of the hand's window (default 0.35).
    pub held_object_share: f64,
    /// The skin left in the hand's window while it is occluded, as a share
    /// of the usual (default 0.15).
    pub occluded_skin_share: f64,
    /// Per participant, how far the hand's hue is from the face's, from
    /// which the skin histogram is learned (default 4° sd).
    pub skin_hue_sd_deg: f64,

    /// Hidden states of each motion HMM (default 3).
    pub hmm_states: usize,
    /// Simulated tracked samples each motion HMM is trained on (default 20, §III-C).
    pub hmm_training_samples: usize,
    /// Baum–Welch's iteration limit (default 100)…
    pub hmm_iterations: usize,
    /// … and the log-likelihood gain below which it stops (default 1e-6).
    pub hmm_tolerance: f64,
    /// A training sample is still for a time uniform in this range before
    /// and after its movement (default 0..300 ms), as a cut video would be.
    pub training_still_ms: (f64, f64),
    /// The distance a training sample closes or opens, uniform (default 80..180 px).
    pub training_distance_px: (f64, f64),
    /// Simulated holding distances the contact Gaussian is fitted to (default 50, §III-C).
    pub contact_samples: usize,
    /// The motion detectors look at the signs of the last this many steps
    /// (default 6).
    pub window: usize,
    /// A distance change under this per step is sign 0 (default 1 px per
    /// 100 ms, i.e. 10 px/s).
    pub dead_band_px: f64,
}

impl Default for StudyConfig {
    fn default() -> Self {
        StudyConfig {
            participants: 10,
            sets_per_participant: 10,
            fragile_drop_weight: 0.2,
            box_centre_px: [230.0, 160.0],
            box_size_px: [80.0, 60.0],
            box_shift_sd_px: 6.0,
            box_detection_sd_px: 1.0,
            object_start_px: [90.0, 175.0],
            object_start_sd_px: 12.0,
            object_size_px: 30.0,
            hand_rest_px: [150.0, 55.0],
            hand_rest_sd_px: 15.0,
            hand_return_sd_px: 8.0,
            grip_offset_px: [0.0, -16.0],
            grip_participant_sd_px: 3.0,
            grip_clip_sd_px: 1.5,
            release_height_px: 30.0,
            nextbox_gap_px: 25.0,
            path_bow_sd: 0.08,
            carry_lift: 0.12,
            approach_ms: 1000.0,
            grasp_ms: 400.0,
            carry_ms: 1100.0,
            lower_ms: 500.0,
            hold_inside_ms: 300.0,
            withdraw_ms: 900.0,
            rest_after_ms: (0.0, 0.0),
            fall_ms: 250.0,
            release_slip_ms: 80.0,
            min_phase_ms: 120.0,
            phase_sd: 0.2,
            participant_speed_sd: 0.3,
            clip_speed_sd: 0.12,
            fast_clip_rate: 0.03,
            fast_scale: (0.1, 0.18),
            slow_clip_rate: 0.03,
            slow_scale: (7.0, 10.0),
            jitter_px: 1.5,
            jitter_correlation: 0.6,
            participant_jitter_sd: 0.3,
            slow_jitter_exponent: 0.5,
            lost_object_drift_px: 4.0,
            hand_occlusion_rate: 0.15,
            occlusion_ms: (300.0, 1200.0),
            tracker_error_rate: 0.04,
            wrong_patch_object_share: (0.1, 0.4),
            tracker_error_offset_px: 12.0,
            tracker_error_background: 0.3,
            reflection_rate: 0.1,
            reflection_mean: 0.25,
            reflection_sd: 0.15,
            reflection_correlation: 0.7,
            histogram_noise: 0.25,
            learning_noise: 0.1,
            object_window_background: 0.15,
            held_skin_share: 0.2,
            hand_window_background: 0.2,
            held_object_share: 0.35,
            occluded_skin_share: 0.15,
            skin_hue_sd_deg: 4.0,
            hmm_states: 3,
            hmm_training_samples: 20,
            hmm_iterations: 100,
            hmm_tolerance: 1e-6,
            training_still_ms: (0.0, 300.0),
            training_distance_px: (80.0, 180.0),
            contact_samples: 50,
            window: 6,
            dead_band_px: 1.0,
        }
    }
}

/// One recorded action: what was done with what, what the detectors
/// reported at every step, and the ground truth.
#[derive(Debug, Clone, PartialEq)]
pub struct Clip {
    /// "p03-s07-place": participant and set counted from 1.
    pub id: String,
    /// The participant, counted from 0.
    pub participant: usize,
    /// The set within the participant's, counted from 0.
    pub set: usize,
    pub action: BoxAction,
    /// The object handled, with its true histogram.
    pub object: BoxObject,
    /// The histogram the robot learned when the object was shown: the
    /// object's, up to noise, except on a tracker error ([`Conditions::tracker_error`]).
    pub learned_histogram: Vec<f64>,
    /// One time per step, from 0, every [`STEP_MS`].
    pub t_ms: Vec<i64>,
    /// Per step, the detectors' outputs in [`TERMINALS`] order, each in [0, 1].
    pub detectors: Vec<[f64; 7]>,
    /// Per step, the true phase as a terminal name; the runs follow
    /// [`BoxAction::phases`].
    pub truth: Vec<&'static str>,
    /// Per step, the tracked centres (3-frame averages) of the hand…
    pub hand: Vec<[f64; 2]>,
    /// … and of the object's tracking window (which stays where it lost
    /// the object once the object is in the box).
    pub object_track: Vec<[f64; 2]>,
    /// The box's detected centre.
    pub box_position: [f64; 2],
    /// What the participant says, over the whole clip.
    pub utterance: String,
    /// How this clip was performed and tracked.
    pub conditions: Conditions,
}

/// The simulated study: the trained detectors, the participants and the clips.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    pub detectors: Detectors,
    pub participants: Vec<Participant>,
    /// Participant by participant, set by set, in the order performed.
    pub clips: Vec<Clip>,
}

const DETECTOR_STREAM: u64 = 0;
const PARTICIPANT_STREAMS: u64 = 1 << 32;
const SET_STREAMS: u64 = 2 << 32;
const CLIP_STREAMS: u64 = 3 << 32;

/// The RNG of stream `stream` of `seed`: the detectors, each participant,
/// set and clip have their own, so one part does not shift another.
fn rng_for(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

use crate::random::normal;

/// Uniform in `lo..hi` (`lo` when the range is empty).
fn uniform(rng: &mut impl Rng, (lo, hi): (f64, f64)) -> f64 {
    lo + (hi - lo).max(0.0) * rng.random::<f64>()
}

/// Trains the detectors with `seed`: the two motion HMMs and the contact
/// Gaussian, each on its own simulated samples ([`detectors::train`]).
pub fn train_detectors(config: &StudyConfig, seed: u64) -> Detectors {
    detectors::train(config, &mut rng_for(seed, DETECTOR_STREAM))
}

/// The participants of the study with `seed`.
pub fn participants(config: &StudyConfig, seed: u64) -> Vec<Participant> {
    (0..config.participants)
        .map(|p| {
            tracks::participant(
                config,
                p,
                &mut rng_for(seed, PARTICIPANT_STREAMS + p as u64),
            )
        })
        .collect()
}

/// Simulates the study. The same config and seed give the same study.
pub fn simulate_study(config: &StudyConfig, seed: u64) -> Study {
    let detectors = train_detectors(config, seed);
    let participants = participants(config, seed);
    let clips = first_clips(config, &detectors, &participants, seed, usize::MAX);
    Study {
        detectors,
        participants,
        clips,
    }
}

/// The first `limit` clips of the study, set by set (a set's clips depend
/// only on its own streams, so a prefix is the same as in the full study).
fn first_clips(
    config: &StudyConfig,
    detectors: &Detectors,
    participants: &[Participant],
    seed: u64,
    limit: usize,
) -> Vec<Clip> {
    let mut clips = Vec::new();
    for who in participants {
        for set in 0..config.sets_per_participant {
            if clips.len() >= limit {
                clips.truncate(limit);
                return clips;
            }
            clips.extend(simulate_set(config, detectors, who, seed, set));
        }
    }
    clips.truncate(limit);
    clips
}

/// One set: the three actions in the participant's order, each with an
/// object not yet used in the set.
fn simulate_set(
    config: &StudyConfig,
    detectors: &Detectors,
    who: &Participant,
    seed: u64,
    set: usize,
) -> Vec<Clip> {
    let index = (who.index * config.sets_per_participant + set) as u64;
    let rng = &mut rng_for(seed, SET_STREAMS + index);
    let box_centre = [
        config.box_centre_px[0] + config.box_shift_sd_px * normal(rng),
        config.box_centre_px[1] + config.box_shift_sd_px * normal(rng),
    ];
    let mut order = BoxAction::ALL;
    order.shuffle(rng);
    let mut left = catalogue();
    let mut chosen = Vec::new();
    for action in order {
        let weights: Vec<f64> = left
            .iter()
            .map(|o| {
                if o.fragile && action == BoxAction::Drop {
                    config.fragile_drop_weight
                } else {
                    1.0
                }
            })
            .collect();
        let mut u = rng.random::<f64>() * weights.iter().sum::<f64>();
        let mut pick = left.len() - 1;
        for (k, w) in weights.iter().enumerate() {
            if u < *w {
                pick = k;
                break;
            }
            u -= w;
        }
        chosen.push((action, left.remove(pick)));
    }
    chosen
        .into_iter()
        .enumerate()
        .map(|(k, (action, object))| {
            let rng = &mut rng_for(seed, CLIP_STREAMS + index * 3 + k as u64);
            let track = tracks::simulate(config, who, action, &object, box_centre, rng);
            let detectors_out = detectors.detect(&track);
            let utterance = utterance(who.phrasing, action, &object, rng);
            let steps = track.truth.len();
            Clip {
                id: format!(
                    "p{:02}-s{:02}-{}",
                    who.index + 1,
                    set + 1,
                    action.name().to_lowercase()
                ),
                participant: who.index,
                set,
                action,
                learned_histogram: track.learned_object.clone(),
                t_ms: (0..steps as i64).map(|i| i * STEP_MS).collect(),
                detectors: detectors_out,
                truth: track.truth,
                hand: track.hand,
                object_track: track.object,
                box_position: track.box_position,
                utterance,
                conditions: track.conditions,
                object,
            }
        })
        .collect()
}

/// The verb frame of what a participant says about a clip:
/// `DROP [OBJECT: red apple]`.
pub fn verb_frame(action: BoxAction, object: &BoxObject) -> VerbFrame {
    VerbFrame {
        verb: action.name().into(),
        args: vec![FrameArg {
            role: "OBJECT".into(),
            value: object.spoken(),
        }],
    }
}

/// What a participant says while doing `action` with `object`: one of
/// three phrasings, the participant's habit two times in three.
fn utterance(habit: usize, action: BoxAction, object: &BoxObject, rng: &mut impl Rng) -> String {
    let phrasings: [&str; 3] = match action {
        BoxAction::Drop => [
            "I drop the {} into the box",
            "this one I just drop in, the {}",
            "the {} can be dropped into the box",
        ],
        BoxAction::Place => [
            "I put the {} in the box gently",
            "the {} goes carefully inside the box",
            "place the {} in the box, gently",
        ],
        BoxAction::NextBox => [
            "I put the {} next to the box",
            "the {} goes beside the box",
            "the {} stays next to the box",
        ],
    };
    let k = if rng.random::<f64>() < 2.0 / 3.0 {
        habit % 3
    } else {
        rng.random_range(0..3)
    };
    phrasings[k].replace("{}", &object.spoken())
}

#[cfg(test)]
mod tests;
