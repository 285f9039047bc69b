//! Tests of the box study: its design, determinism, the detectors'
//! behaviour on the phases they are meant to detect, the ground truth, the
//! grammar file and the bundle.

use super::tracks::motion_sample;
use super::*;
use std::collections::HashSet;
use std::sync::OnceLock;

const SEED: u64 = 2011;

/// The default study, simulated once for all tests.
fn study() -> &'static Study {
    static STUDY: OnceLock<Study> = OnceLock::new();
    STUDY.get_or_init(|| simulate_study(&StudyConfig::default(), SEED))
}

fn small() -> StudyConfig {
    StudyConfig {
        participants: 2,
        sets_per_participant: 2,
        ..StudyConfig::default()
    }
}

/// The mean of detector `k` over the steps `keep` selects.
fn mean_of(k: usize, keep: impl Fn(&Clip, &str) -> bool) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for clip in &study().clips {
        for (d, truth) in clip.detectors.iter().zip(&clip.truth) {
            if keep(clip, truth) {
                sum += d[k];
                n += 1;
            }
        }
    }
    assert!(n > 0, "no steps selected");
    sum / n as f64
}

fn column(name: &str) -> usize {
    TERMINALS.iter().position(|t| *t == name).unwrap()
}

#[test]
fn the_same_seed_gives_the_same_study_and_another_seed_another() {
    let a = simulate_study(&small(), 7);
    assert_eq!(a, simulate_study(&small(), 7));
    let b = simulate_study(&small(), 8);
    assert_ne!(a.clips, b.clips);
    assert_ne!(a.detectors, b.detectors);
    // Every set has its own streams: participant 1's first two sets are
    // the same in a smaller study, and the first clips are a prefix.
    let c = simulate_study(&small(), SEED);
    assert_eq!(c.clips[..6], study().clips[..6]);
    let full = study();
    let first = first_clips(
        &StudyConfig::default(),
        &full.detectors,
        &full.participants,
        SEED,
        4,
    );
    assert_eq!(first[..], full.clips[..4]);
}

#[test]
fn the_study_has_ten_sets_of_the_three_actions_per_participant() {
    let clips = &study().clips;
    assert_eq!(clips.len(), 300);
    for action in BoxAction::ALL {
        assert_eq!(clips.iter().filter(|c| c.action == action).count(), 100);
    }
    let ids: HashSet<&str> = clips.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(ids.len(), 300);
    assert_eq!(
        clips[0].id.len(),
        "p01-s01-".len() + clips[0].action.name().len()
    );
    let mut orders = HashSet::new();
    for set in clips.chunks(3) {
        let (p, s) = (set[0].participant, set[0].set);
        assert!(set.iter().all(|c| c.participant == p && c.set == s));
        let actions: HashSet<BoxAction> = set.iter().map(|c| c.action).collect();
        assert_eq!(actions.len(), 3, "{}", set[0].id);
        let objects: HashSet<&str> = set.iter().map(|c| c.object.name.as_str()).collect();
        assert_eq!(objects.len(), 3, "three different objects in {}", set[0].id);
        assert!(
            set[0]
                .id
                .starts_with(&format!("p{:02}-s{:02}-", p + 1, s + 1))
        );
        orders.insert(set.iter().map(|c| c.action.name()).collect::<Vec<_>>());
    }
    assert!(
        orders.len() >= 4,
        "the order is shuffled per set: {orders:?}"
    );
    // Every object is used, and the fragile doll is dropped less than placed.
    let uses = |name: &str, action| {
        clips
            .iter()
            .filter(|c| c.object.name == name && c.action == action)
            .count()
    };
    for object in catalogue() {
        assert!(clips.iter().any(|c| c.object.name == object.name));
    }
    assert!(
        uses("white ceramic doll", BoxAction::Drop) < uses("white ceramic doll", BoxAction::Place)
    );
}

#[test]
fn every_clip_is_consistent_and_every_detector_lies_in_zero_one() {
    for clip in &study().clips {
        let n = clip.truth.len();
        assert!(n >= 4, "{}", clip.id);
        assert_eq!(clip.t_ms.len(), n);
        assert_eq!(clip.detectors.len(), n);
        assert_eq!(clip.hand.len(), n);
        assert_eq!(clip.object_track.len(), n);
        assert!(
            clip.t_ms
                .iter()
                .enumerate()
                .all(|(i, t)| *t == i as i64 * STEP_MS)
        );
        for row in &clip.detectors {
            assert!(
                row.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)),
                "{} {row:?}",
                clip.id
            );
            // Approaching and leaving compete with a third, still hypothesis.
            assert!(row[0] + row[1] <= 1.0 + 1e-9 && row[2] + row[3] <= 1.0 + 1e-9);
        }
        assert!(
            clip.hand
                .iter()
                .chain(&clip.object_track)
                .all(|p| (-50.0..370.0).contains(&p[0]) && (-50.0..290.0).contains(&p[1])),
            "{} leaves the image",
            clip.id
        );
        let sum: f64 = clip.learned_histogram.iter().sum();
        assert!((sum - 1.0).abs() < 1e-9 && clip.learned_histogram.len() == objects::HUE_BINS);
        assert!(
            clip.utterance.contains(&clip.object.spoken()),
            "{}",
            clip.utterance
        );
    }
}

#[test]
fn the_truth_runs_through_each_actions_phases_in_order() {
    for clip in &study().clips {
        let mut runs: Vec<&str> = clip.truth.clone();
        runs.dedup();
        assert_eq!(runs, clip.action.phases(), "{}", clip.id);
    }
    for action in BoxAction::ALL {
        assert!(action.phases().iter().all(|p| TERMINALS.contains(p)));
    }
}

#[test]
fn the_motion_hmms_tell_approaching_from_leaving() {
    let config = StudyConfig::default();
    let d = &study().detectors;
    for history in [&d.approach_training, &d.away_training] {
        assert!(history.len() >= 2);
        assert!(
            history.windows(2).all(|w| w[1] >= w[0] - 1e-9),
            "{history:?}"
        );
    }
    let mut rng = rng_for(99, 0);
    for approaching in [true, false] {
        let (mut a, mut m, mut n) = (0.0, 0.0, 0.0);
        for _ in 0..30 {
            let sample = motion_sample(&config, approaching, &mut rng);
            for (pa, pm) in d.relation(&sample) {
                a += pa;
                m += pm;
                n += 1.0;
            }
        }
        let (a, m) = (a / n, m / n);
        if approaching {
            assert!(a > m + 0.2, "approaching: P(approach) {a} vs P(away) {m}");
        } else {
            assert!(m > a + 0.2, "leaving: P(approach) {a} vs P(away) {m}");
        }
    }
    // In the clips: the hand approaches the object in its aobj phase, the
    // object approaches the box while carried, the hand leaves at the end.
    let (aobj, lobj, abox, lbox) = (
        column("aobj"),
        column("lobj"),
        column("abox"),
        column("lbox"),
    );
    assert!(mean_of(aobj, |_, t| t == "aobj") > mean_of(lobj, |_, t| t == "aobj") + 0.3);
    assert!(mean_of(abox, |_, t| t == "abox") > mean_of(lbox, |_, t| t == "abox") + 0.3);
    let leaving = |c: &Clip, t: &str| c.action == BoxAction::NextBox && t == "lobj";
    assert!(mean_of(lobj, leaving) > mean_of(aobj, leaving) + 0.3);
    // A still window is mostly the still hypothesis.
    let (pa, pm) = d.motion(&[detectors::STILL; 6]);
    assert!(pa + pm < 0.5, "{pa} {pm}");
}

#[test]
fn the_object_looks_gone_once_it_is_in_the_box() {
    let ogone = column("ogone");
    let inside = mean_of(ogone, |c, t| c.action != BoxAction::NextBox && t == "ogone");
    let nextbox = mean_of(ogone, |c, _| c.action == BoxAction::NextBox);
    let visible = mean_of(ogone, |_, t| t == "aobj");
    println!("ogone: in the box {inside:.3}, NEXTBOX {nextbox:.3}, before the grasp {visible:.3}");
    assert!(inside > 0.65, "{inside}");
    assert!(
        nextbox < 0.35 && inside > nextbox + 0.35,
        "{nextbox} vs {inside}"
    );
    assert!(visible < 0.3, "{visible}");
    // The hand stays visible, a little less so while it holds something.
    let hgone = column("hgone");
    assert!(mean_of(hgone, |_, t| t == "aobj") < 0.4);
    assert!(mean_of(hgone, |_, t| t == "contact") > mean_of(hgone, |_, t| t == "aobj"));
}

#[test]
fn contact_is_high_while_holding_and_low_while_approaching() {
    let d = &study().detectors;
    assert!((d.contact(d.contact_mu_px) - 1.0).abs() < 1e-12);
    assert!(
        d.contact_mu_px > 10.0 && d.contact_mu_px < 25.0,
        "{}",
        d.contact_mu_px
    );
    assert!(d.contact_sigma_px > 0.5 && d.contact_sigma_px < 10.0);
    let contact = column("contact");
    let holding = mean_of(contact, |_, t| t == "contact");
    let approaching = mean_of(contact, |_, t| t == "aobj");
    assert!(
        holding > 0.5 && approaching < 0.25,
        "{holding} vs {approaching}"
    );
    assert!(mean_of(contact, |_, t| t == "abox") > 0.5);
}

#[test]
fn performers_and_trackers_err_at_the_configured_rates() {
    let clips = &study().clips;
    let errors: Vec<&Clip> = clips
        .iter()
        .filter(|c| c.conditions.tracker_error)
        .collect();
    assert!(
        (3..=25).contains(&errors.len()),
        "{} wrong patches",
        errors.len()
    );
    for clip in clips {
        let off = hellinger(&clip.learned_histogram, &clip.object.histogram);
        if clip.conditions.tracker_error {
            assert!(off > 0.3, "{}: {off}", clip.id);
        } else {
            assert!(off < 0.15, "{}: {off}", clip.id);
        }
    }
    let mut steps: Vec<usize> = clips.iter().map(|c| c.truth.len()).collect();
    steps.sort();
    let typical = &steps[steps.len() / 10..steps.len() * 9 / 10];
    println!(
        "steps: median {}, middle 80 % {}..{}",
        steps[steps.len() / 2],
        typical[0],
        typical[typical.len() - 1]
    );
    // Typical actions take 2–6 s; a few are over in about a second or drag past 20 s.
    assert!((25..=50).contains(&steps[steps.len() / 2]));
    assert!(typical[0] >= 15 && typical[typical.len() - 1] <= 80);
    let extreme = |e| {
        clips
            .iter()
            .filter(move |c| c.conditions.extreme == Some(e))
    };
    assert!(extreme(Extreme::Fast).count() >= 2 && extreme(Extreme::Slow).count() >= 2);
    // About a second, with the short rest before the observer stops.
    assert!(extreme(Extreme::Fast).all(|c| c.truth.len() <= 13));
    assert!(extreme(Extreme::Slow).all(|c| c.truth.len() >= 180));
    assert!(
        clips
            .iter()
            .filter(|c| c.conditions.extreme.is_some())
            .count()
            <= 40
    );
    // Slow demonstrations jitter more.
    let jitter = |e| {
        let j: Vec<f64> = extreme(e).map(|c| c.conditions.jitter_px).collect();
        j.iter().sum::<f64>() / j.len() as f64
    };
    assert!(jitter(Extreme::Slow) > 1.5 * jitter(Extreme::Fast));
    assert!(
        clips
            .iter()
            .any(|c| c.conditions.hand_occlusion_ms.is_some())
    );
    assert!(clips.iter().any(|c| c.conditions.reflection));
}

#[test]
fn colour_names_read_the_histograms() {
    for object in catalogue() {
        assert_eq!(
            colour_name(&object.histogram),
            object.colour,
            "{}",
            object.name
        );
        let sum: f64 = object.histogram.iter().sum();
        assert!((sum - 1.0).abs() < 1e-9 && object.histogram.len() == 32);
    }
    assert_eq!(catalogue().iter().filter(|o| o.fragile).count(), 1);
    assert_eq!(colour_name(&objects::highlight()), "white");
    assert_eq!(colour_name(&objects::surface(290.0, 8.0, 0.9)), "purple");
    assert_eq!(colour_name(&objects::surface(350.0, 8.0, 0.9)), "red");
    // The learned histogram names the colour unless the patch was wrong.
    for clip in study().clips.iter().filter(|c| !c.conditions.tracker_error) {
        assert_eq!(
            colour_name(&clip.learned_histogram),
            clip.object.colour,
            "{}",
            clip.id
        );
    }
    let h = catalogue()[0].histogram.clone();
    assert!(hellinger(&h, &h) < 1e-6);
    let (mut a, mut b) = (vec![0.0; 32], vec![0.0; 32]);
    a[0] = 1.0;
    b[16] = 1.0;
    assert!((hellinger(&a, &b) - 1.0).abs() < 1e-12);
}

#[test]
fn the_grammar_file_defines_the_three_actions() {
    use taskstudio_learn::grammar::{ScfgOptions, ScfgSymbol, parse_scfg};
    let (grammar, warnings) = parse_scfg(GRAMMAR, ScfgOptions::default()).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(grammar.start, "BEGIN");
    assert_eq!(grammar.actions(), ["DROP", "PLACE", "NEXTBOX"]);
    assert!(grammar.terminals().iter().all(|t| TERMINALS.contains(t)));
    let rules = |lhs: &str| -> Vec<(Vec<String>, f64)> {
        grammar
            .rules
            .iter()
            .filter(|r| r.lhs == lhs)
            .map(|r| {
                (
                    r.rhs.iter().map(|s| s.name().to_string()).collect(),
                    r.probability,
                )
            })
            .collect()
    };
    for action in BoxAction::ALL {
        let expansion = rules(action.name());
        assert_eq!(expansion.len(), 1);
        let (rhs, p) = &expansion[0];
        let phases: Vec<String> = rhs.iter().map(|s| s.to_lowercase()).collect();
        assert_eq!(phases, action.phases(), "{}", action.name());
        assert_eq!(*p, 1.0);
    }
    assert!(
        rules("BEGIN")
            .iter()
            .all(|(_, p)| (p - 1.0 / 3.0).abs() < 1e-12)
    );
    // Table I: each phase repeats (0.5), ends (0.4) or skips a step (0.1).
    for phase in ["AOBJ", "ABOX", "CONTACT", "LOBJ", "OGONE"] {
        let t = phase.to_lowercase();
        assert_eq!(
            rules(phase),
            vec![
                (vec![phase.to_string(), t.clone()], 0.5),
                (vec![t.clone()], 0.4),
                (vec!["SKIP".to_string(), t], 0.1),
            ]
        );
    }
    let skip = grammar.rules.iter().flat_map(|r| &r.rhs);
    assert_eq!(skip.filter(|s| **s == ScfgSymbol::Skip).count(), 5);
}

#[test]
fn the_bundle_reads_back_with_detectors_speech_and_labels() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("boxes");
    let ffmpeg = crate::video::find_ffmpeg();
    let written = write_bundle(&root, 5, SEED, ffmpeg.as_deref()).unwrap();
    assert!(
        written
            .demonstrations
            .iter()
            .all(|d| d.video.is_some() == ffmpeg.is_some())
    );
    assert_eq!(written.project.name, PROJECT_NAME);
    let bundle = crate::bundle::read(&root).unwrap();
    assert_eq!(bundle.manifest, written);
    assert_eq!(bundle.manifest.demonstrations.len(), 5);
    for (d, (demo, clip)) in bundle
        .manifest
        .demonstrations
        .iter()
        .zip(&study().clips)
        .enumerate()
    {
        assert_eq!(demo.id, clip.id);
        assert_eq!(demo.name, clip.id);
        let stream = &bundle.streams[d][0];
        assert_eq!(demo.streams[0].name, "detectors");
        assert_eq!(stream.samples.dim, 7);
        assert_eq!(stream.schema.as_deref().unwrap(), TERMINALS);
        assert_eq!(stream.samples.len(), clip.truth.len());
        assert_eq!(stream.samples.row(3)[4], clip.detectors[3][4] as f32);
        let colour = &bundle.streams[d][1];
        assert_eq!(demo.streams[1].name, super::export::OBJECT_COLOUR_STREAM);
        assert_eq!(colour.samples.len(), 1);
        let learned: Vec<f64> = colour
            .samples
            .row(0)
            .iter()
            .map(|&v| f64::from(v))
            .collect();
        assert_eq!(colour_name(&learned), colour_name(&clip.learned_histogram));
        let end = clip.truth.len() as i64 * STEP_MS;
        assert_eq!(demo.utterances.len(), 1);
        assert_eq!(
            (demo.utterances[0].start_ms, demo.utterances[0].end_ms),
            (0, end)
        );
        assert_eq!(demo.utterances[0].text, clip.utterance);
        assert_eq!(
            demo.utterances[0].verb_frame.as_ref().unwrap().verb,
            clip.action.name()
        );
        let tier = |name: &str| -> Vec<&crate::bundle::LabelEntry> {
            demo.labels.iter().filter(|l| l.tier == name).collect()
        };
        let action = tier("action");
        assert_eq!(action.len(), 1);
        assert_eq!((action[0].start, action[0].end), (0, end));
        assert_eq!(action[0].value, clip.action.name());
        let events = tier("event");
        let values: Vec<&str> = events.iter().map(|l| l.value.as_str()).collect();
        assert_eq!(values, clip.action.phases());
        assert_eq!(events[0].start, 0);
        assert_eq!(events.last().unwrap().end, end);
        assert!(events.windows(2).all(|w| w[0].end == w[1].start));
        assert!(demo.labels.iter().all(|l| l.unit == "ms"));
    }
}

#[test]
fn frames_show_the_object_until_it_is_in_the_box() {
    let config = StudyConfig::default();
    let clip = study()
        .clips
        .iter()
        .find(|c| c.action == BoxAction::Drop)
        .unwrap();
    let frames: Vec<Vec<u8>> = super::render::frames(clip, &config).collect();
    assert_eq!(frames.len(), clip.truth.len());
    let size = (super::render::WIDTH * super::render::HEIGHT * 3) as usize;
    assert!(frames.iter().all(|f| f.len() == size));
    // The object's colour at its tracked centre: there at the start, gone at the end.
    let at = |f: &Vec<u8>, p: [f64; 2]| {
        let i = ((p[1] as usize) * super::render::WIDTH as usize + p[0] as usize) * 3;
        [f[i], f[i + 1], f[i + 2]]
    };
    let first = at(&frames[0], clip.object_track[0]);
    let last_step = clip.truth.len() - 1;
    let last = at(&frames[last_step], clip.object_track[last_step]);
    assert_ne!(first, last, "{}", clip.id);
}
