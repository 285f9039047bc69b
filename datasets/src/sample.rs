//! The sample project loaded on first start: two short T-shirt-folding
//! demonstrations with a rendered video, a key-state stream, utterances with
//! verb frames, their alignments and ground-truth labels.
//!
//! The video is drawn here (a shirt outline that loses a sleeve, then folds in
//! half, with a hand moving to each part) and encoded with `ffmpeg`; the state
//! vectors are measured from the drawn outline, not typed in. The cloth-folding
//! simulator of the AoG work replaces this with a faithful one.

use crate::bundle::{
    AlignmentEntry, BundleWriter, DemonstrationEntry, FORMAT, LabelEntry, Manifest, MediaEntry,
    ProjectEntry, StreamEntry, UtteranceEntry, VERSION,
};
use crate::streams::write_csv;
use crate::video::encode_webm;
use std::path::Path;
use taskstudio_learn::{Samples, VerbFrame};

pub const PROJECT_NAME: &str = "Sample: T-shirt folding";
const W: u32 = 320;
const H: u32 = 240;
const FPS: u32 = 25;

/// How folded the shirt is.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Fold {
    left_sleeve: bool,
    right_sleeve: bool,
    /// 0 flat, 1 bottom folded up, 2 then folded left onto right.
    halves: u8,
}

/// One step of a demonstration: the fold it reaches, the part the hand goes to.
struct Step {
    to: Fold,
    hand_target: (f32, f32),
    label: &'static str,
}

struct Script {
    id: &'static str,
    name: &'static str,
    teacher: &'static str,
    steps: Vec<Step>,
    /// (text, verb frame, first state, last state): what the teacher said.
    speech: Vec<(&'static str, &'static str, usize, usize)>,
    complex: Vec<(&'static str, usize, usize)>,
}

const STEP_MS: i64 = 2500;

type Canvas = Vec<u8>;

fn fill_polygon(c: &mut Canvas, pts: &[(f32, f32)], rgb: [u8; 3]) {
    let (min_y, max_y) = pts
        .iter()
        .fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    for y in (min_y.max(0.0) as u32)..=(max_y.min(H as f32 - 1.0) as u32) {
        let yc = y as f32 + 0.5;
        let mut xs: Vec<f32> = Vec::new();
        for i in 0..pts.len() {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            if (a.1 <= yc) != (b.1 <= yc) {
                xs.push(a.0 + (yc - a.1) / (b.1 - a.1) * (b.0 - a.0));
            }
        }
        xs.sort_by(f32::total_cmp);
        for pair in xs.chunks_exact(2) {
            for x in (pair[0].max(0.0).round() as u32)..(pair[1].min(W as f32).round() as u32) {
                let i = ((y * W + x) * 3) as usize;
                c[i..i + 3].copy_from_slice(&rgb);
            }
        }
    }
}

const BACKGROUND: [u8; 3] = [28, 32, 40];
const CLOTH: [u8; 3] = [90, 150, 220];
const FOLDED: [u8; 3] = [60, 110, 180];

fn rect(x0: f32, y0: f32, x1: f32, y1: f32) -> Vec<(f32, f32)> {
    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
}

/// Draws the shirt in a fold state.
fn draw_shirt(f: Fold) -> Canvas {
    let mut c = vec![0u8; (W * H * 3) as usize];
    for px in c.chunks_exact_mut(3) {
        px.copy_from_slice(&BACKGROUND);
    }
    let (x0, x1, y0, y1) = (110.0, 210.0, 70.0, 200.0);
    let y_mid = (y0 + y1) / 2.0;
    let x_mid = (x0 + x1) / 2.0;
    match f.halves {
        0 => fill_polygon(&mut c, &rect(x0, y0, x1, y1), CLOTH),
        1 => {
            fill_polygon(&mut c, &rect(x0, y0, x1, y_mid), CLOTH);
            fill_polygon(&mut c, &rect(x0 + 4.0, y0 + 20.0, x1 - 4.0, y_mid), FOLDED);
        }
        _ => {
            fill_polygon(&mut c, &rect(x_mid, y0, x1, y_mid), CLOTH);
            fill_polygon(
                &mut c,
                &rect(x_mid + 4.0, y0 + 20.0, x1 - 4.0, y_mid - 4.0),
                FOLDED,
            );
        }
    }
    if f.halves == 0 {
        // A sleeve hangs outward; folded, it lies mirrored on the torso.
        let left = [
            (x0, y0),
            (x0 - 40.0, y0 + 40.0),
            (x0 - 25.0, y0 + 55.0),
            (x0, y0 + 30.0),
        ];
        let right: Vec<(f32, f32)> = left.iter().map(|&(x, y)| (x0 + x1 - x, y)).collect();
        let mirror = |pts: &[(f32, f32)], axis: f32| -> Vec<(f32, f32)> {
            pts.iter().map(|&(x, y)| (2.0 * axis - x, y)).collect()
        };
        if f.left_sleeve {
            fill_polygon(&mut c, &mirror(&left, x0), FOLDED);
        } else {
            fill_polygon(&mut c, &left, CLOTH);
        }
        if f.right_sleeve {
            fill_polygon(&mut c, &mirror(&right, x1), FOLDED);
        } else {
            fill_polygon(&mut c, &right, CLOTH);
        }
    }
    c
}

/// The key-state vector the camera would see: bounding box width and height
/// and the cloth's area, in pixels, measured from the drawing.
fn measure(c: &Canvas) -> [f32; 3] {
    let (mut min_x, mut max_x, mut min_y, mut max_y, mut area) = (W, 0, H, 0, 0u32);
    for y in 0..H {
        for x in 0..W {
            let i = ((y * W + x) * 3) as usize;
            if c[i..i + 3] != BACKGROUND {
                area += 1;
                (min_x, max_x, min_y, max_y) =
                    (min_x.min(x), max_x.max(x), min_y.min(y), max_y.max(y));
            }
        }
    }
    if area == 0 {
        return [0.0; 3];
    }
    [
        (max_x - min_x + 1) as f32,
        (max_y - min_y + 1) as f32,
        area as f32,
    ]
}

fn draw_hand(c: &mut Canvas, (hx, hy): (f32, f32)) {
    let r = 9.0f32;
    for y in (hy - r).max(0.0) as u32..((hy + r).min(H as f32 - 1.0) as u32) {
        for x in (hx - r).max(0.0) as u32..((hx + r).min(W as f32 - 1.0) as u32) {
            if (x as f32 - hx).powi(2) + (y as f32 - hy).powi(2) <= r * r {
                let i = ((y * W + x) * 3) as usize;
                c[i..i + 3].copy_from_slice(&[235, 190, 160]);
            }
        }
    }
}

fn scripts() -> Vec<Script> {
    let flat = Fold {
        left_sleeve: false,
        right_sleeve: false,
        halves: 0,
    };
    let right = Fold {
        right_sleeve: true,
        ..flat
    };
    let left = Fold {
        left_sleeve: true,
        ..flat
    };
    let both = Fold {
        left_sleeve: true,
        right_sleeve: true,
        halves: 0,
    };
    let half = Fold { halves: 1, ..both };
    let quarter = Fold { halves: 2, ..both };
    let step = |to, hand_target, label| Step {
        to,
        hand_target,
        label,
    };
    vec![
        Script {
            id: "demo-ana",
            name: "Sleeves one by one, then in half twice",
            teacher: "Ana",
            steps: vec![
                step(flat, (160.0, 220.0), ""),
                step(right, (235.0, 100.0), "fold right sleeve"),
                step(both, (85.0, 100.0), "fold left sleeve"),
                step(half, (160.0, 195.0), "fold in half"),
                step(quarter, (120.0, 100.0), "fold in half again"),
            ],
            speech: vec![
                (
                    "fold the right sleeve to the middle",
                    "FOLD [PART: right sleeve] [POSITION: middle]",
                    0,
                    1,
                ),
                (
                    "now the left sleeve",
                    "FOLD [PART: left sleeve] [POSITION: middle]",
                    1,
                    2,
                ),
                (
                    "fold it in half",
                    "FOLD [PART: bottom] [MANNER: in half]",
                    2,
                    3,
                ),
                ("and in half again", "FOLD [MANNER: in half]", 3, 4),
            ],
            complex: vec![("fold the sleeves", 0, 2), ("fold in quarters", 2, 4)],
        },
        Script {
            id: "demo-ben",
            name: "Left sleeve first, described in two sentences",
            teacher: "Ben",
            steps: vec![
                step(flat, (160.0, 220.0), ""),
                step(left, (85.0, 100.0), "fold left sleeve"),
                step(both, (235.0, 100.0), "fold right sleeve"),
                step(half, (160.0, 195.0), "fold in half"),
                step(quarter, (120.0, 100.0), "fold in half again"),
            ],
            speech: vec![
                (
                    "fold both sleeves in",
                    "FOLD [PART: sleeves] [POSITION: middle]",
                    0,
                    2,
                ),
                (
                    "then fold the t-shirt in half twice",
                    "FOLD [PART: t-shirt] [MANNER: in half twice]",
                    2,
                    4,
                ),
            ],
            complex: vec![("fold the sleeves", 0, 2), ("fold in quarters", 2, 4)],
        },
    ]
}

/// State `k` is reached at `k * STEP_MS`; the hand works in between.
fn frames(script: &Script) -> impl Iterator<Item = Vec<u8>> + '_ {
    let drawn: Vec<Canvas> = script.steps.iter().map(|s| draw_shirt(s.to)).collect();
    let rest = (160.0, 225.0);
    let duration_ms = (script.steps.len() as i64 - 1) * STEP_MS + 1000;
    let n = (duration_ms * FPS as i64 / 1000) as usize;
    (0..n).map(move |i| {
        let t = i as i64 * 1000 / FPS as i64;
        let k = ((t / STEP_MS) as usize).min(drawn.len() - 1);
        let mut c = drawn[k].clone();
        if k + 1 < script.steps.len() {
            // Out to the part and back, a sine-shaped reach.
            let phase = (t - k as i64 * STEP_MS) as f32 / STEP_MS as f32;
            let reach = (phase * std::f32::consts::PI).sin();
            let target = script.steps[k + 1].hand_target;
            draw_hand(
                &mut c,
                (
                    rest.0 + (target.0 - rest.0) * reach,
                    rest.1 + (target.1 - rest.1) * reach,
                ),
            );
        }
        c
    })
}

/// Writes the sample project as a bundle in `dir` (which must not exist or be
/// empty). With no `ffmpeg` the demonstrations have no video.
pub fn write_bundle(dir: &Path, ffmpeg: Option<&Path>) -> std::io::Result<Manifest> {
    let writer = BundleWriter::create(dir)?;
    let mut demonstrations = Vec::new();
    for script in scripts() {
        let mut states = Samples::new(3);
        for (k, step) in script.steps.iter().enumerate() {
            states.push(k as i64 * STEP_MS, &measure(&draw_shirt(step.to)));
        }
        let schema = ["bbox_width_px", "bbox_height_px", "area_px"].map(String::from);
        let stream_path = format!("streams/{}/states.csv", script.id);
        writer.write_file(&stream_path, write_csv(Some(&schema), &states).as_bytes())?;
        let video = match ffmpeg {
            Some(ffmpeg) => {
                let path = format!("media/{}.webm", script.id);
                let tmp = dir.join(&path);
                std::fs::create_dir_all(dir.join("media"))?;
                encode_webm(ffmpeg, W, H, FPS, frames(&script), &tmp)?;
                Some(MediaEntry {
                    path,
                    media_type: "video/webm".into(),
                    sha256: None,
                })
            }
            None => None,
        };
        let mut utterances = Vec::new();
        let mut alignments = Vec::new();
        for (i, (text, frame, first, last)) in script.speech.iter().enumerate() {
            // Speech starts shortly after the hand moves and ends before the state is reached.
            let start_ms = *first as i64 * STEP_MS + 300;
            let end_ms = start_ms + 700 * (*last - *first) as i64 + 600;
            let id = format!("{}-u{i}", script.id);
            utterances.push(UtteranceEntry {
                id: id.clone(),
                start_ms,
                end_ms,
                text: text.to_string(),
                speaker: script.teacher.to_string(),
                source: "typed".into(),
                verb_frame: VerbFrame::parse(frame).ok(),
            });
            alignments.push(AlignmentEntry {
                id: format!("{id}-a"),
                utterance_id: id,
                stream: "states".into(),
                start_index: *first as i64,
                end_index: *last as i64,
                source: "ground_truth".into(),
            });
        }
        let mut labels = Vec::new();
        for (k, step) in script.steps.iter().enumerate().skip(1) {
            labels.push(LabelEntry {
                id: format!("{}-p{k}", script.id),
                tier: "primitive".into(),
                unit: "ms".into(),
                start: (k as i64 - 1) * STEP_MS,
                end: k as i64 * STEP_MS,
                value: step.label.into(),
                source: "ground_truth".into(),
            });
        }
        for (i, (value, first, last)) in script.complex.iter().enumerate() {
            labels.push(LabelEntry {
                id: format!("{}-c{i}", script.id),
                tier: "complex".into(),
                unit: "state".into(),
                start: *first as i64,
                end: *last as i64,
                value: value.to_string(),
                source: "ground_truth".into(),
            });
        }
        demonstrations.push(DemonstrationEntry {
            id: script.id.into(),
            name: script.name.into(),
            teacher: script.teacher.into(),
            notes: "Rendered by the sample generator.".into(),
            video,
            audio: None,
            streams: vec![StreamEntry {
                name: "states".into(),
                kind: "states".into(),
                path: stream_path,
            }],
            utterances,
            alignments,
            labels,
        });
    }
    let manifest = Manifest {
        format: FORMAT.into(),
        version: VERSION,
        project: ProjectEntry {
            id: None,
            name: PROJECT_NAME.into(),
            description:
                "Two demonstrations of folding a T-shirt, with speech aligned to the key states."
                    .into(),
        },
        demonstrations,
    };
    writer.finish(&manifest)?;
    Ok(manifest)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sample_bundle_reads_back_and_states_differ() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("sample");
        write_bundle(&root, None).unwrap();
        let b = crate::bundle::read(&root).unwrap();
        assert_eq!(b.manifest.demonstrations.len(), 2);
        let states = &b.streams[0][0].samples;
        assert_eq!(states.len(), 5);
        // Each fold shrinks the cloth's visible area.
        let areas: Vec<f32> = (0..states.len()).map(|i| states.row(i)[2]).collect();
        assert!(areas.windows(2).all(|w| w[1] < w[0]), "{areas:?}");
    }

    #[test]
    fn frames_have_the_right_size() {
        let s = &scripts()[0];
        let mut f = frames(s);
        assert_eq!(f.next().unwrap().len(), (W * H * 3) as usize);
    }
}
