//! Simulating one demonstration: a teacher picks a strategy, folds (with
//! imprecise fold lines), the camera sees key states (with a viewpoint,
//! placement jitter, contour and sensor noise, missed and spurious
//! detections), and the teacher talks while folding.

use super::features::{self, DIM};
use super::language::{align, duration_ms, say_group, say_step};
use super::shape::{Cloth, FoldLine, Pose, map_multi};
use super::task::{STRATEGIES, Status, Step};
use super::teachers::Teacher;
use super::{ClothConfig, ClothDemonstration, ClothUtterance, GroundTruthAction};
use geo::{Coord, LineString, MultiPolygon, Polygon};
use rand::Rng;
use taskstudio_learn::Samples;

pub(crate) use crate::random::normal;

/// What physically happened, for rendering the video: the cloth at each
/// moment it changed (in the camera frame), and the hand's movements.
#[derive(Debug, Clone)]
pub struct Recording {
    /// `(time, cloth, pose)`: from `time` on the cloth lies like this.
    pub shapes: Vec<(i64, Cloth, Pose)>,
    /// `(grip time, release time, grip point, release point)`, camera frame.
    pub hand: Vec<(i64, i64, Coord<f64>, Coord<f64>)>,
    pub end_ms: i64,
}

/// One observed key state before it is measured.
struct Observed {
    t_ms: i64,
    cloth: Cloth,
    pose: Pose,
    /// `None` for a spurious half-done fold.
    status: Option<Status>,
    /// Progress along the true steps: true state `k` is at `k`, a spurious
    /// state during step `k` at `k - 0.5`.
    pos: f64,
    /// Where the hand is (camera frame) when the state is detected.
    hand: Option<Coord<f64>>,
}

fn pick(weights: &[f64], rng: &mut impl Rng) -> usize {
    let total: f64 = weights.iter().sum();
    let mut x = rng.random::<f64>() * total;
    for (i, w) in weights.iter().enumerate() {
        if x < *w {
            return i;
        }
        x -= w;
    }
    weights.len() - 1
}

/// Simulates demonstration `id` by `teacher`, following `strategy` (an
/// index into [`STRATEGIES`]) or else one the teacher prefers.
pub fn simulate_one(
    config: &ClothConfig,
    id: String,
    teacher: &Teacher,
    strategy: Option<usize>,
    rng: &mut impl Rng,
) -> (ClothDemonstration, Recording) {
    let chosen = pick(&teacher.strategy_weights, rng);
    let strategy = &STRATEGIES[strategy.unwrap_or(chosen)];
    let noise = teacher.noise;
    let view = Pose {
        scale: 1.0 + config.viewpoint_scale_sd * normal(rng),
        rotation_deg: config.viewpoint_rotation_sd_deg * normal(rng),
        offset: (
            config.viewpoint_offset_sd_cm * normal(rng),
            config.viewpoint_offset_sd_cm * normal(rng),
        ),
    };
    // The folds, as they happen.
    let n = strategy.steps.len();
    let mut cloth = Cloth::flat();
    let mut status = Status::FLAT;
    let mut pose = placement(config, &view, rng);
    let mut release = rng.random_range(400.0..900.0);
    let mut observed = vec![Observed {
        t_ms: release as i64,
        cloth: cloth.clone(),
        pose,
        status: Some(status),
        pos: 0.0,
        hand: None,
    }];
    let mut recording = Recording {
        shapes: vec![(0, cloth.clone(), pose)],
        hand: Vec::new(),
        end_ms: 0,
    };
    let mut grips = Vec::new(); // (grip, release) time of each step
    for (k, &step) in strategy.steps.iter().enumerate() {
        let grip = release + rng.random_range(400.0..900.0);
        let dur = teacher.step_ms * rng.random_range(0.75..1.25);
        release = grip + dur;
        let lines: Vec<FoldLine> = step
            .lines()
            .into_iter()
            .map(|l| {
                let habit = config.fold_habit_scale;
                // Mirrored: the left sleeve's normal points the other way.
                let sleeve_turn = if step.is_sleeve() {
                    teacher.sleeve_fold_deg * l.n.x.signum()
                } else {
                    0.0
                };
                l.jittered(
                    habit * teacher.fold_habit_cm
                        + config.fold_offset_jitter_cm * noise * normal(rng),
                    habit * sleeve_turn + config.fold_angle_jitter_deg * noise * normal(rng),
                )
            })
            .collect();
        let fold =
            |c: &Cloth, progress: f64| lines.iter().fold(c.clone(), |c, l| c.fold(l, progress));
        let next_status = step.apply(status);
        let grip_at = cloth
            .grip_point(&lines[0])
            .unwrap_or(Coord { x: 0.0, y: 36.0 });
        let release_at = lines[0].apply(grip_at, 1.0);
        if rng.random_bool(config.spurious_state_rate) {
            let (lo, hi) = config.spurious_progress;
            let progress = rng.random_range(lo..hi);
            let t = grip + dur * rng.random_range(0.35..0.65);
            let half = fold(&cloth, progress);
            observed.push(Observed {
                t_ms: t as i64,
                cloth: half.clone(),
                pose,
                status: None,
                pos: k as f64 + 0.5,
                hand: Some(pose.apply((grip_at + release_at) / 2.0)),
            });
            recording.shapes.push((t as i64, half, pose));
        }
        recording.hand.push((
            grip as i64,
            release as i64,
            pose.apply(grip_at),
            pose.apply(release_at),
        ));
        cloth = fold(&cloth, 1.0);
        status = next_status;
        pose = placement(config, &view, rng);
        recording.shapes.push((release as i64, cloth.clone(), pose));
        grips.push((grip as i64, release as i64));
        let last = k + 1 == n;
        if last || !rng.random_bool(config.missed_detection_rate) {
            observed.push(Observed {
                t_ms: release as i64,
                cloth: cloth.clone(),
                pose,
                status: Some(status),
                pos: (k + 1) as f64,
                hand: Some(recording.hand[k].3),
            });
        }
    }
    recording.end_ms = release as i64 + 1200;

    // What the camera measured.
    let (d0, d1) = config.detection_delay_ms;
    let mut states = Samples::new(DIM);
    let mut true_status = Vec::new();
    let mut times = Vec::new();
    for o in &observed {
        let t = o.t_ms + rng.random_range(d0..=d1);
        let seen = map_multi(&o.cloth.outline(), |c| o.pose.apply(c));
        let seen = match o.hand {
            Some(hand) if rng.random_bool(config.occlusion_rate) => {
                occlude(&seen, hand, config.occlusion_width_cm)
            }
            _ => seen,
        };
        let seen = jitter_vertices(&seen, config.contour_noise_cm * noise, rng);
        let mut f = features::measure(&seen, config.inscribed_grid);
        let rel = config.sensor_noise_rel * noise;
        for i in [0, 1, 3, 4, 5, 6] {
            f[i] *= 1.0 + rel * normal(rng);
        }
        f[2] += config.sensor_noise_angle_deg * noise * normal(rng);
        f[7] += config.sensor_noise_solidity * noise * normal(rng);
        f[8] += config.sensor_noise_offset_cm * noise * normal(rng);
        f[9] += config.sensor_noise_offset_cm * noise * normal(rng);
        let row: Vec<f32> = f.iter().map(|&x| x as f32).collect();
        states.push(t, &row);
        times.push(t);
        true_status.push(o.status.map_or(super::SPURIOUS, Status::id));
    }

    // Ground truth: spans over the observed sequence, from the last real
    // (not spurious) observed state at or before the action to the first at
    // or after it; spurious states fall inside.
    let span_of = |from: usize, to: usize| -> (usize, usize) {
        let i = observed
            .iter()
            .rposition(|o| o.status.is_some() && o.pos <= from as f64)
            .expect("the first state is observed");
        let j = observed
            .iter()
            .position(|o| o.status.is_some() && o.pos >= to as f64)
            .expect("the last state is observed");
        (i, j)
    };
    let primitive_actions: Vec<GroundTruthAction> = strategy
        .steps
        .iter()
        .enumerate()
        .map(|(k, s)| GroundTruthAction {
            frame: s.frame(),
            span: span_of(k, k + 1),
        })
        .collect();
    let complex_actions: Vec<GroundTruthAction> = strategy
        .groups
        .iter()
        .map(|&(a, b, g)| GroundTruthAction {
            frame: g.frame(),
            span: span_of(a, b + 1),
        })
        .collect();

    // Speech.
    let mut utterances = Vec::new();
    let mut said = vec![false; n];
    let jitter = config.speech_jitter_ms;
    let speak = |text: String, frame, a: f64, b: f64, utterances: &mut Vec<ClothUtterance>| {
        // Speech that leads the first grip can start before the recording.
        let start_ms = (a as i64).max(0);
        let end_ms = (b as i64).max(start_ms);
        utterances.push(ClothUtterance {
            start_ms,
            end_ms,
            span: align(&times, start_ms, end_ms, config.alignment_min_overlap),
            text,
            frame,
        });
    };
    for &(a, b, g) in strategy.groups {
        if rng.random_bool(teacher.complex_rate) {
            let (text, frame) = say_group(g, teacher.style, rng);
            let start = grips[a].0 as f64 + teacher.speech_lead_ms + jitter * normal(rng);
            let spoken = start + duration_ms(&text, teacher.ms_per_word) as f64;
            let end = spoken.max(grips[b].1 as f64 - rng.random_range(200.0..800.0));
            speak(text, frame, start, end, &mut utterances);
            said[a..=b].iter_mut().for_each(|s| *s = true);
        }
    }
    for (k, &step) in strategy.steps.iter().enumerate() {
        if said[k] || rng.random_bool(teacher.skip_rate) {
            continue;
        }
        let after_half = k > 0 && strategy.steps[..k].contains(&Step::BottomUp);
        let (text, frame) = say_step(step, after_half, teacher.style, rng);
        let start = grips[k].0 as f64 + teacher.speech_lead_ms + jitter * normal(rng);
        let end = start + duration_ms(&text, teacher.ms_per_word) as f64;
        speak(text, frame, start, end, &mut utterances);
    }
    utterances.sort_by_key(|u| u.start_ms);

    let demo = ClothDemonstration {
        id,
        teacher: teacher.name.clone(),
        strategy: strategy.name.into(),
        states,
        feature_names: features::NAMES.iter().map(|s| s.to_string()).collect(),
        true_status,
        utterances,
        primitive_actions,
        complex_actions,
    };
    (demo, recording)
}

/// The pose of the cloth on the table as the camera sees it: the
/// demonstration's viewpoint after a small shift of the cloth itself.
fn placement(config: &ClothConfig, view: &Pose, rng: &mut impl Rng) -> Pose {
    Pose {
        scale: 1.0,
        rotation_deg: config.placement_rotation_sd_deg * normal(rng),
        offset: (
            config.placement_offset_sd_cm * normal(rng),
            config.placement_offset_sd_cm * normal(rng),
        ),
    }
    .then(view)
}

/// The teacher's arm still over the cloth when the state is detected: a
/// strip `width` cm wide from the hand towards the teacher (down the image)
/// is missing from the segmented outline.
fn occlude(outline: &MultiPolygon<f64>, hand: Coord<f64>, width: f64) -> MultiPolygon<f64> {
    use geo::BooleanOps;
    let h = width / 2.0;
    let arm = Polygon::new(
        LineString::from(vec![
            (hand.x - h, hand.y + h),
            (hand.x + h, hand.y + h),
            (hand.x + h * 1.3, -60.0),
            (hand.x - h * 1.3, -60.0),
            (hand.x - h, hand.y + h),
        ]),
        vec![],
    );
    let bitten = outline.difference(&arm);
    if bitten.0.is_empty() {
        outline.clone()
    } else {
        bitten
    }
}

/// Segmentation noise: every outline vertex moves by `sd` cm (normal, per axis).
fn jitter_vertices(m: &MultiPolygon<f64>, sd: f64, rng: &mut impl Rng) -> MultiPolygon<f64> {
    let mut ring = |l: &LineString<f64>| {
        let mut pts: Vec<Coord<f64>> =
            l.0.iter()
                .map(|c| Coord {
                    x: c.x + sd * normal(rng),
                    y: c.y + sd * normal(rng),
                })
                .collect();
        if let Some(&first) = pts.first()
            && let Some(last) = pts.last_mut()
        {
            *last = first;
        }
        LineString::from(pts)
    };
    MultiPolygon(
        m.0.iter()
            .map(|p| {
                let ext = ring(p.exterior());
                let holes = p.interiors().iter().map(&mut ring).collect();
                Polygon::new(ext, holes)
            })
            .collect(),
    )
}
