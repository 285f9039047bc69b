//! Participants and what the trackers report during one clip.
//!
//! The scene is the robot's 320 × 240 camera image (pixels, y down): the
//! participant's hand rests near the top, the object lies on the table to
//! the left of the box, and the box's front face hides whatever goes below
//! its rim. A clip is planned as the hand's and the object's true paths at
//! 30 Hz — minimum-jerk movements (`10τ³ − 15τ⁴ + 6τ⁵`) that bow a little
//! sideways, carries lifted in an arc — through the phases of the action:
//!
//! | action | phases (the ground truth, [`super::BoxAction::phases`]) |
//! | --- | --- |
//! | DROP | hand to the object (`aobj`), grasp (`contact`), carry to above the box (`abox`), open the hand as it withdraws while the object falls (`lobj`), the object lies in the box (`ogone`) |
//! | PLACE | `aobj`, `contact`, `abox` (carry, then lower until the object's centre passes the rim), `ogone` (further down and held inside), the hand lets go and withdraws (`lobj`) |
//! | NEXTBOX | `aobj`, `contact`, `abox` (carry to the table beside the box), the hand lets go and withdraws (`lobj`) |
//!
//! The trackers then see those paths through their own errors: each adds
//! AR(1) jitter per frame (more for a jittery participant and for slow
//! demonstrations), the hand tracker freezes where it lost the hand during
//! an occlusion, the object tracker drifts at random from where it lost
//! the object once the object is hidden in the box, and on a tracker error (a wrong object
//! patch) the object window sits off the object. Positions are averaged
//! over every 3 frames (one 100 ms step, §III-B). Per step the hand's and
//! the object's windows also yield a colour histogram: a mix of what lies
//! in them (skin, the object, table, the inside of the box, a reflection)
//! with multiplicative noise per bin.
//!
//! The same tracker model makes the detectors' training samples
//! ([`motion_sample`], [`holding_distance`]).

use super::objects::{self, BoxObject, mix, normalised};
use super::{BoxAction, FRAMES_PER_STEP, STEP_MS, StudyConfig, normal, uniform};
use rand::Rng;

type P = [f64; 2];

fn add(a: P, b: P) -> P {
    [a[0] + b[0], a[1] + b[1]]
}

fn sub(a: P, b: P) -> P {
    [a[0] - b[0], a[1] - b[1]]
}

/// The Euclidean distance between two points.
pub fn distance(a: P, b: P) -> f64 {
    let d = sub(a, b);
    d[0].hypot(d[1])
}

fn jittered(rng: &mut impl Rng, p: P, sd: f64) -> P {
    [p[0] + sd * normal(rng), p[1] + sd * normal(rng)]
}

/// One participant's habits, drawn once for the study.
#[derive(Debug, Clone, PartialEq)]
pub struct Participant {
    /// Counted from 0.
    pub index: usize,
    /// Their pace: a duration multiplier (above 1 is slower).
    pub speed: f64,
    /// How much their tracks jitter: a multiplier on the config's jitter.
    pub jitter: f64,
    /// Where their hand's tracked centre sits relative to a held object's.
    pub grip_px: [f64; 2],
    /// Where their hand rests.
    pub rest_px: [f64; 2],
    /// Their hand's hue relative to their face's, in degrees.
    pub skin_hue_offset_deg: f64,
    /// The skin histogram learned from their face patch, used all study long.
    pub learned_skin: Vec<f64>,
    /// Their usual way of saying what they do (0..3).
    pub phrasing: usize,
}

/// Draws participant `index`.
pub fn participant(config: &StudyConfig, index: usize, rng: &mut impl Rng) -> Participant {
    let speed = (config.participant_speed_sd * normal(rng)).exp();
    let jitter = (config.participant_jitter_sd * normal(rng)).exp();
    let grip_px = jittered(rng, config.grip_offset_px, config.grip_participant_sd_px);
    let rest_px = jittered(rng, config.hand_rest_px, config.hand_rest_sd_px);
    let skin_hue_offset_deg = config.skin_hue_sd_deg * normal(rng);
    let learned_skin = noisy(&objects::skin(0.0), config.learning_noise, rng);
    Participant {
        index,
        speed,
        jitter,
        grip_px,
        rest_px,
        skin_hue_offset_deg,
        learned_skin,
        phrasing: rng.random_range(0..3),
    }
}

/// A clip far outside the typical pace.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Extreme {
    /// Over in under a second.
    Fast,
    /// Dragged out to 20 s and more.
    Slow,
}

/// How one clip was performed and tracked: what went wrong, for analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct Conditions {
    /// The multiplier on every phase duration: the participant's pace times
    /// this clip's variation, or the extreme scale.
    pub duration_scale: f64,
    pub extreme: Option<Extreme>,
    /// The trackers' jitter per frame in this clip (px, sd per axis).
    pub jitter_px: f64,
    /// The object patch was learned wrong.
    pub tracker_error: bool,
    /// Reflections or a lighting change on the object.
    pub reflection: bool,
    /// When the hand was occluded, if it was (ms from the clip's start).
    pub hand_occlusion_ms: Option<(i64, i64)>,
}

/// What the trackers reported during one clip, per step, and the truth.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// The hand tracker's centre (3-frame average).
    pub hand: Vec<[f64; 2]>,
    /// The object tracker's centre (3-frame average).
    pub object: Vec<[f64; 2]>,
    /// The box's detected centre (it does not move during a clip).
    pub box_position: [f64; 2],
    /// The colour histogram inside the hand's window…
    pub hand_window: Vec<Vec<f64>>,
    /// … and inside the object's.
    pub object_window: Vec<Vec<f64>>,
    /// What they are compared with: the skin learned from the face…
    pub learned_skin: Vec<f64>,
    /// … and the object's patch learned when it was shown.
    pub learned_object: Vec<f64>,
    /// The true phase per step, as a terminal name.
    pub truth: Vec<&'static str>,
    pub conditions: Conditions,
}

/// `h` with log-normal noise of log sd `sd` on every bin, renormalised.
fn noisy(h: &[f64], sd: f64, rng: &mut impl Rng) -> Vec<f64> {
    normalised(h.iter().map(|x| x * (sd * normal(rng)).exp()).collect())
}

/// A minimum-jerk movement from `from` to `to` over `[start, start +
/// duration)`, bowing sideways by `bow` times its length at its middle.
#[derive(Debug, Clone, Copy)]
struct Move {
    from: P,
    to: P,
    start: f64,
    duration: f64,
    /// The sideways offset at the middle, as a vector.
    bow: P,
}

impl Move {
    fn new(from: P, to: P, start: f64, duration: f64, bow: f64) -> Move {
        let d = sub(to, from);
        let len = d[0].hypot(d[1]);
        let perp = if len > 0.0 {
            [-d[1] / len, d[0] / len]
        } else {
            [0.0, 0.0]
        };
        Move {
            from,
            to,
            start,
            duration: duration.max(1.0),
            bow: [perp[0] * bow * len, perp[1] * bow * len],
        }
    }

    /// The same, bowing upwards (smaller y) for a positive `bow`: a lift.
    fn lifted(from: P, to: P, start: f64, duration: f64, bow: f64) -> Move {
        let m = Move::new(from, to, start, duration, bow);
        if m.bow[1] > 0.0 {
            Move {
                bow: [-m.bow[0], -m.bow[1]],
                ..m
            }
        } else {
            m
        }
    }

    fn end(&self) -> f64 {
        self.start + self.duration
    }

    fn at(&self, t: f64) -> P {
        let tau = ((t - self.start) / self.duration).clamp(0.0, 1.0);
        let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
        let side = (std::f64::consts::PI * s).sin();
        [
            self.from[0] + s * (self.to[0] - self.from[0]) + side * self.bow[0],
            self.from[1] + s * (self.to[1] - self.from[1]) + side * self.bow[1],
        ]
    }
}

/// The true state at one moment.
struct Frame {
    hand: P,
    object: P,
    /// How much of the object shows above the rim (1 outside the box).
    visible: f64,
    held: bool,
    truth: &'static str,
}

/// The planned clip: the movements of every phase.
struct Plan {
    action: BoxAction,
    object_start: P,
    grip: P,
    approach: Move,
    grasp_end: f64,
    carry: Move,
    /// PLACE: lowering into the box.
    lower: Option<Move>,
    /// When the hand lets go (PLACE: after holding inside; otherwise the
    /// end of the carry).
    release: f64,
    withdraw: Move,
    /// DROP: when the fall starts, how long it takes, and where it ends.
    fall: Option<(f64, f64, P)>,
    rim_y: f64,
    object_size: f64,
    end: f64,
}

impl Plan {
    fn visible_in_box(&self, o: P) -> f64 {
        ((self.rim_y - o[1]) / self.object_size + 0.5).clamp(0.0, 1.0)
    }

    fn frame(&self, t: f64) -> Frame {
        let held = |object: P, truth| Frame {
            hand: add(object, self.grip),
            object,
            visible: 1.0,
            held: true,
            truth,
        };
        if t < self.approach.end() {
            return Frame {
                hand: self.approach.at(t),
                object: self.object_start,
                visible: 1.0,
                held: false,
                truth: "aobj",
            };
        }
        if t < self.grasp_end {
            return held(self.object_start, "contact");
        }
        if t < self.carry.end() {
            return held(self.carry.at(t), "abox");
        }
        match self.action {
            BoxAction::NextBox => Frame {
                hand: self.withdraw.at(t),
                object: self.carry.to,
                visible: 1.0,
                held: false,
                truth: "lobj",
            },
            BoxAction::Place => {
                let lower = self.lower.expect("PLACE lowers");
                let object = lower.at(t);
                let visible = self.visible_in_box(object);
                if t < self.release {
                    let truth = if visible >= 0.5 { "abox" } else { "ogone" };
                    Frame {
                        visible,
                        ..held(object, truth)
                    }
                } else {
                    Frame {
                        hand: self.withdraw.at(t),
                        object,
                        visible,
                        held: false,
                        truth: "lobj",
                    }
                }
            }
            BoxAction::Drop => {
                let (start, duration, to) = self.fall.expect("DROP falls");
                let from = self.carry.to;
                let tau = ((t - start) / duration).clamp(0.0, 1.0);
                let object = [
                    from[0] + tau * tau * (to[0] - from[0]),
                    from[1] + tau * tau * (to[1] - from[1]),
                ];
                let visible = self.visible_in_box(object);
                Frame {
                    hand: self.withdraw.at(t),
                    object,
                    visible,
                    held: false,
                    truth: if visible >= 0.5 { "lobj" } else { "ogone" },
                }
            }
        }
    }
}

/// How much of its offset a lost object window keeps from frame to frame
/// (its stationary sd is the drift's / √(1 − ρ²) ≈ 2.3 ×).
const LOST_DRIFT_RHO: f64 = 0.9;

/// Per-frame tracker jitter: an AR(1) process per axis.
struct Jitter {
    sd: f64,
    rho: f64,
    e: P,
}

impl Jitter {
    fn new(sd: f64, rho: f64, rng: &mut impl Rng) -> Jitter {
        Jitter {
            sd,
            rho,
            e: [sd * normal(rng), sd * normal(rng)],
        }
    }

    fn next(&mut self, rng: &mut impl Rng) -> P {
        let k = (1.0 - self.rho * self.rho).max(0.0).sqrt() * self.sd;
        for e in &mut self.e {
            *e = self.rho * *e + k * normal(rng);
        }
        self.e
    }
}

/// The clip's jitter per frame: the participant's, more when slow.
fn clip_jitter(config: &StudyConfig, participant_jitter: f64, scale: f64) -> f64 {
    config.jitter_px * participant_jitter * scale.max(1.0).powf(config.slow_jitter_exponent)
}

/// Simulates one clip of `who` doing `action` with `object`, the box
/// standing at `box_centre`.
pub fn simulate(
    config: &StudyConfig,
    who: &Participant,
    action: BoxAction,
    object: &BoxObject,
    box_centre: [f64; 2],
    rng: &mut impl Rng,
) -> Track {
    // The pace: the participant's, varied, or now and then extreme.
    let u: f64 = rng.random();
    let (duration_scale, extreme) = if u < config.fast_clip_rate {
        (uniform(rng, config.fast_scale), Some(Extreme::Fast))
    } else if u < config.fast_clip_rate + config.slow_clip_rate {
        (uniform(rng, config.slow_scale), Some(Extreme::Slow))
    } else {
        (who.speed * (config.clip_speed_sd * normal(rng)).exp(), None)
    };
    let mut phase = |base: f64| {
        (base * duration_scale * (config.phase_sd * normal(rng)).exp()).max(config.min_phase_ms)
    };
    let approach_ms = phase(config.approach_ms);
    let grasp_ms = phase(config.grasp_ms);
    let carry_ms = phase(config.carry_ms);
    let lower_ms = phase(config.lower_ms);
    let hold_ms = phase(config.hold_inside_ms);
    let mut withdraw_ms = phase(config.withdraw_ms);

    // The scene.
    let [box_w, box_h] = config.box_size_px;
    let rim_y = box_centre[1] - box_h / 2.0;
    let object_start = jittered(rng, config.object_start_px, config.object_start_sd_px);
    let grip = jittered(rng, who.grip_px, config.grip_clip_sd_px);
    let hand_return = jittered(rng, who.rest_px, config.hand_return_sd_px);
    let box_position = jittered(rng, box_centre, config.box_detection_sd_px);
    let above_box = [box_centre[0], rim_y - config.release_height_px];
    let side = if object_start[0] <= box_centre[0] {
        -1.0
    } else {
        1.0
    };
    let beside_box = [
        box_centre[0] + side * (box_w / 2.0 + config.nextbox_gap_px),
        box_centre[1] + box_h / 2.0 - config.object_size_px / 2.0,
    ];

    let approach = Move::new(
        who.rest_px,
        add(object_start, grip),
        0.0,
        approach_ms,
        config.path_bow_sd * normal(rng),
    );
    let grasp_end = approach.end() + grasp_ms;
    let target = if action == BoxAction::NextBox {
        beside_box
    } else {
        above_box
    };
    let carry = Move::lifted(
        object_start,
        target,
        grasp_end,
        carry_ms,
        config.carry_lift + config.path_bow_sd * normal(rng),
    );
    let (lower, release, fall) = match action {
        BoxAction::NextBox => (None, carry.end(), None),
        BoxAction::Place => {
            let lower = Move::new(above_box, box_centre, carry.end(), lower_ms, 0.0);
            (Some(lower), lower.end() + hold_ms, None)
        }
        BoxAction::Drop => {
            let slip = uniform(rng, (0.0, config.release_slip_ms));
            withdraw_ms = withdraw_ms.max(slip + config.fall_ms + config.min_phase_ms);
            (
                None,
                carry.end(),
                Some((carry.end() + slip, config.fall_ms.max(1.0), box_centre)),
            )
        }
    };
    let release_at = match lower {
        Some(l) => add(l.to, grip),
        None => add(target, grip),
    };
    let withdraw = Move::new(
        release_at,
        hand_return,
        release,
        withdraw_ms,
        config.path_bow_sd * normal(rng),
    );
    let plan = Plan {
        action,
        object_start,
        grip,
        approach,
        grasp_end,
        carry,
        lower,
        release,
        withdraw,
        fall,
        rim_y,
        object_size: config.object_size_px,
        end: withdraw.end() + uniform(rng, config.rest_after_ms) * duration_scale.min(1.0),
    };

    // What goes wrong in this clip.
    let jitter_px = clip_jitter(config, who.jitter, duration_scale);
    let tracker_error = rng.random::<f64>() < config.tracker_error_rate;
    let reflection = rng.random::<f64>() < config.reflection_rate;
    let hand_occlusion_ms = (rng.random::<f64>() < config.hand_occlusion_rate).then(|| {
        let length = uniform(rng, config.occlusion_ms);
        let start = uniform(rng, (0.0, (plan.end - length).max(0.0)));
        (start.round() as i64, (start + length).round() as i64)
    });
    let error_offset = if tracker_error {
        let angle = uniform(rng, (0.0, std::f64::consts::TAU));
        [
            config.tracker_error_offset_px * angle.cos(),
            config.tracker_error_offset_px * angle.sin(),
        ]
    } else {
        [0.0, 0.0]
    };

    // What the robot learned before the clip.
    let hand_skin = objects::skin(who.skin_hue_offset_deg);
    let table = objects::table();
    let learned_object = if tracker_error {
        let share = uniform(rng, config.wrong_patch_object_share);
        noisy(
            &mix(&[
                (share, &object.histogram),
                ((1.0 - share) * 0.6, &table),
                ((1.0 - share) * 0.4, &hand_skin),
            ]),
            config.learning_noise,
            rng,
        )
    } else {
        // Fig. 5: the fingers' colours in the patch are compensated.
        noisy(&object.histogram, config.learning_noise, rng)
    };

    // Tracking, frame by frame, averaged per step.
    let steps = ((plan.end / STEP_MS as f64).ceil() as usize).max(1);
    let frame_ms = STEP_MS as f64 / FRAMES_PER_STEP as f64;
    let mut hand_jitter = Jitter::new(jitter_px, config.jitter_correlation, rng);
    let mut object_jitter = Jitter::new(jitter_px, config.jitter_correlation, rng);
    let first = plan.frame(0.0);
    let (mut hand_seen, mut object_seen) = (first.hand, add(first.object, error_offset));
    let occluded = |t: f64| hand_occlusion_ms.is_some_and(|(a, b)| t >= a as f64 && t < b as f64);
    let box_inside = objects::box_inside();
    let highlight = objects::highlight();
    let mut glare = config.reflection_sd * normal(rng);
    let glare_k = (1.0 - config.reflection_correlation.powi(2))
        .max(0.0)
        .sqrt();
    let mut track = Track {
        hand: Vec::with_capacity(steps),
        object: Vec::with_capacity(steps),
        box_position,
        hand_window: Vec::with_capacity(steps),
        object_window: Vec::with_capacity(steps),
        learned_skin: who.learned_skin.clone(),
        learned_object,
        truth: Vec::with_capacity(steps),
        conditions: Conditions {
            duration_scale,
            extreme,
            jitter_px,
            tracker_error,
            reflection,
            hand_occlusion_ms,
        },
    };
    let (mut lost_at, mut lost_offset) = (object_seen, [0.0; 2]);
    for step in 0..steps {
        let (mut hand_sum, mut object_sum) = ([0.0; 2], [0.0; 2]);
        for f in 0..FRAMES_PER_STEP {
            let t = (step * FRAMES_PER_STEP + f) as f64 * frame_ms;
            let frame = plan.frame(t);
            if !occluded(t) {
                hand_seen = frame.hand;
            }
            if frame.visible >= 0.5 {
                object_seen = add(frame.object, error_offset);
                lost_at = object_seen;
            } else {
                // Searching near where it lost the object: an AR(1) offset.
                let drift = config.lost_object_drift_px;
                lost_offset = [
                    LOST_DRIFT_RHO * lost_offset[0] + drift * normal(rng),
                    LOST_DRIFT_RHO * lost_offset[1] + drift * normal(rng),
                ];
                object_seen = add(lost_at, lost_offset);
            }
            hand_sum = add(hand_sum, add(hand_seen, hand_jitter.next(rng)));
            object_sum = add(object_sum, add(object_seen, object_jitter.next(rng)));
        }
        let n = FRAMES_PER_STEP as f64;
        track.hand.push([hand_sum[0] / n, hand_sum[1] / n]);
        track.object.push([object_sum[0] / n, object_sum[1] / n]);

        // The windows' contents at the middle frame of the step.
        let t = (step * FRAMES_PER_STEP + FRAMES_PER_STEP / 2) as f64 * frame_ms;
        let frame = plan.frame(t);
        track.truth.push(frame.truth);
        glare =
            config.reflection_correlation * glare + glare_k * config.reflection_sd * normal(rng);
        let reflected = if reflection {
            (config.reflection_mean + glare).clamp(0.0, 0.8)
        } else {
            0.0
        };
        let background = config.object_window_background
            + if tracker_error {
                config.tracker_error_background
            } else {
                0.0
            };
        let fingers = if frame.held {
            config.held_skin_share
        } else {
            0.0
        };
        let rest = (1.0 - background - fingers - reflected).max(0.0);
        let object_window = mix(&[
            (background, &table),
            (fingers, &hand_skin),
            (reflected, &highlight),
            (rest * frame.visible, &object.histogram),
            (rest * (1.0 - frame.visible), &box_inside),
        ]);
        track
            .object_window
            .push(noisy(&object_window, config.histogram_noise, rng));
        let carried = if frame.held {
            config.held_object_share * frame.visible
        } else {
            0.0
        };
        let skin_share = (1.0 - config.hand_window_background - carried).max(0.0)
            * if occluded(t) {
                config.occluded_skin_share
            } else {
                1.0
            };
        let hand_window = mix(&[
            (skin_share, &hand_skin),
            (carried, &object.histogram),
            ((1.0 - skin_share - carried).max(0.0), &table),
        ]);
        track
            .hand_window
            .push(noisy(&hand_window, config.histogram_noise, rng));
    }
    track
}

/// A tracked training sample for the motion HMMs: per step, the distance
/// between a moving entity and a still one as it closes (`approaching`) or
/// opens, with a still stretch before and after as in a cut video. The
/// performer's pace and jitter are drawn as a participant's are (never
/// extreme).
pub fn motion_sample(config: &StudyConfig, approaching: bool, rng: &mut impl Rng) -> Vec<f64> {
    let scale = (config.participant_speed_sd * normal(rng)).exp()
        * (config.clip_speed_sd * normal(rng)).exp();
    let jitter = clip_jitter(
        config,
        (config.participant_jitter_sd * normal(rng)).exp(),
        scale,
    );
    let far = uniform(rng, config.training_distance_px);
    let near = config.grip_offset_px[0].hypot(config.grip_offset_px[1]);
    let angle = uniform(rng, (0.0, std::f64::consts::TAU));
    let still_thing = [160.0, 120.0];
    let at = |d: f64| {
        [
            still_thing[0] + d * angle.cos(),
            still_thing[1] + d * angle.sin(),
        ]
    };
    let (from, to) = if approaching {
        (at(far), at(near))
    } else {
        (at(near), at(far))
    };
    let before = uniform(rng, config.training_still_ms);
    let after = uniform(rng, config.training_still_ms);
    let duration = (config.approach_ms * scale * (config.phase_sd * normal(rng)).exp())
        .max(config.min_phase_ms);
    let movement = Move::new(from, to, before, duration, config.path_bow_sd * normal(rng));
    let steps = (((before + duration + after) / STEP_MS as f64).ceil() as usize).max(2);
    let frame_ms = STEP_MS as f64 / FRAMES_PER_STEP as f64;
    let mut mover_jitter = Jitter::new(jitter, config.jitter_correlation, rng);
    let mut still_jitter = Jitter::new(jitter, config.jitter_correlation, rng);
    (0..steps)
        .map(|step| {
            let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
            for f in 0..FRAMES_PER_STEP {
                let t = (step * FRAMES_PER_STEP + f) as f64 * frame_ms;
                a = add(a, add(movement.at(t), mover_jitter.next(rng)));
                b = add(b, add(still_thing, still_jitter.next(rng)));
            }
            distance(a, b) / FRAMES_PER_STEP as f64
        })
        .collect()
}

/// One simulated hand–object distance (one step, 3 frames averaged) while
/// a participant-like performer holds an object: a drawn grip plus both
/// trackers' jitter.
pub fn holding_distance(config: &StudyConfig, rng: &mut impl Rng) -> f64 {
    let habit = jittered(rng, config.grip_offset_px, config.grip_participant_sd_px);
    let grip = jittered(rng, habit, config.grip_clip_sd_px);
    let scale = (config.participant_speed_sd * normal(rng)).exp();
    let jitter = clip_jitter(
        config,
        (config.participant_jitter_sd * normal(rng)).exp(),
        scale,
    );
    let mut hand = Jitter::new(jitter, config.jitter_correlation, rng);
    let mut object = Jitter::new(jitter, config.jitter_correlation, rng);
    let mut sum = [0.0; 2];
    for _ in 0..FRAMES_PER_STEP {
        sum = add(sum, add(grip, sub(hand.next(rng), object.next(rng))));
    }
    sum[0].hypot(sum[1]) / FRAMES_PER_STEP as f64
}
