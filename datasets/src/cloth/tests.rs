//! Tests of the simulator as a whole: geometry along every strategy, the
//! dataset's invariants, determinism, and the calibration.

use super::shape::Cloth;
use super::task::{STRATEGIES, statuses};
use super::*;
use geo::Area;
use std::sync::OnceLock;

/// The default dataset with the documented seed, simulated once for all tests.
fn dataset() -> &'static ClothDataset {
    static DATA: OnceLock<ClothDataset> = OnceLock::new();
    DATA.get_or_init(|| simulate(&ClothConfig::default(), 2016))
}

fn all_demos() -> impl Iterator<Item = &'static ClothDemonstration> {
    let d = dataset();
    d.demonstrations.iter().chain(&d.similarity_set)
}

#[test]
fn the_visible_area_never_grows_along_any_strategy() {
    for s in STRATEGIES {
        // Also with imprecise fold lines.
        for (offset, angle) in [(0.0, 0.0), (1.5, 4.0), (-1.5, -4.0)] {
            let mut cloth = Cloth::flat();
            let mut area = cloth.outline().unsigned_area();
            for step in s.steps {
                for line in step.lines() {
                    cloth = cloth.fold(&line.jittered(offset, angle), 1.0);
                }
                let a = cloth.outline().unsigned_area();
                assert!(a <= area + 0.05, "{}: {step:?} grew {area} -> {a}", s.name);
                area = a;
            }
            // Folding leaves a good deal less than the flat shirt.
            assert!(
                area < 0.6 * Cloth::flat().outline().unsigned_area(),
                "{}",
                s.name
            );
        }
    }
}

#[test]
fn every_strategy_reaches_its_final_status_and_they_share_ends() {
    let all = statuses();
    for s in STRATEGIES {
        let path = s.path();
        assert_eq!(path[0], Status::FLAT);
        assert_eq!(path.len(), s.steps.len() + 1);
        // Each step changes the status, and the last status is one of the
        // folded-up ends (nothing left flat but in half or in thirds).
        assert!(path.windows(2).all(|w| w[0] != w[1]), "{}", s.name);
        let end = *path.last().unwrap();
        assert!(end.has(task::Part::BottomUp), "{}: {}", s.name, end.name());
        assert!(all.contains(&end));
    }
    // Several strategies end in the same status: alternatives (Or-nodes).
    let mut ends: Vec<Status> = STRATEGIES
        .iter()
        .map(|s| *s.path().last().unwrap())
        .collect();
    ends.sort();
    ends.dedup();
    assert!(ends.len() < STRATEGIES.len() && ends.len() >= 2, "{ends:?}");
    assert!(STRATEGIES.len() >= 4);
}

#[test]
fn at_least_eighteen_statuses_are_reachable_and_all_occur() {
    assert!(status_count() >= 18, "{}", status_count());
    let mut seen: Vec<usize> = all_demos()
        .flat_map(|d| d.true_status.iter().copied())
        .filter(|&s| s != SPURIOUS)
        .collect();
    seen.sort();
    seen.dedup();
    assert_eq!(seen.len(), status_count());
    // Ids are stable: the flat shirt is 0, and `id()` inverts `statuses()`.
    assert_eq!(Status::FLAT.id(), 0);
    for (i, s) in statuses().iter().enumerate() {
        assert_eq!(s.id(), i);
    }
}

#[test]
fn the_sizes_match_the_paper_and_features_are_finite() {
    let d = dataset();
    assert_eq!(d.demonstrations.len(), 45);
    assert_eq!(d.similarity_set.len(), 22);
    let mut teachers: Vec<&str> = d
        .demonstrations
        .iter()
        .map(|d| d.teacher.as_str())
        .collect();
    teachers.sort();
    teachers.dedup();
    assert_eq!(teachers.len(), 6);
    for demo in all_demos() {
        assert_eq!(demo.states.dim, features::DIM);
        assert_eq!(demo.feature_names.len(), features::DIM);
        assert_eq!(demo.true_status.len(), demo.states.len());
        assert!(demo.states.len() >= 2);
        assert!(
            demo.states.values.iter().all(|v| v.is_finite()),
            "{}",
            demo.id
        );
        assert!(
            demo.states.t_ms.windows(2).all(|w| w[0] < w[1]),
            "{}",
            demo.id
        );
        for i in 0..demo.states.len() {
            let r = demo.states.row(i);
            assert!(
                r[5] > 100.0 && r[0] > 0.0 && r[1] > 0.0,
                "{} {r:?}",
                demo.id
            );
            assert!(r[7] > 0.3 && r[7] < 1.1, "{} {r:?}", demo.id);
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_dataset_and_another_seed_another() {
    let config = ClothConfig {
        demonstrations: 6,
        similarity_demonstrations: 2,
        ..ClothConfig::default()
    };
    let a = simulate(&config, 7);
    assert_eq!(a, simulate(&config, 7));
    assert_ne!(a, simulate(&config, 8));
    // Each demonstration has its own stream: a smaller set is a prefix.
    let full = dataset();
    let small = simulate(
        &ClothConfig {
            demonstrations: 3,
            similarity_demonstrations: 0,
            ..ClothConfig::default()
        },
        2016,
    );
    assert_eq!(small.demonstrations[..], full.demonstrations[..3]);
}

#[test]
fn utterance_spans_are_in_bounds_and_increasing() {
    let mut complex = 0;
    let mut total = 0;
    for demo in all_demos() {
        let n = demo.states.len();
        for u in &demo.utterances {
            let (i, j) = u.span;
            assert!(i < j && j < n, "{} {:?} of {n}", demo.id, u.span);
            assert!(u.start_ms < u.end_ms);
            assert_eq!(u.frame.verb, "FOLD");
            assert!(!u.text.is_empty());
            total += 1;
            complex += usize::from(j - i >= 2);
        }
        assert!(
            demo.utterances
                .windows(2)
                .all(|w| w[0].start_ms <= w[1].start_ms)
        );
    }
    // Some utterances describe several changes at once, most describe one.
    assert!(complex > 0 && complex < total / 2, "{complex} of {total}");
}

#[test]
fn ground_truth_spans_follow_the_observed_sequence() {
    let (mut missed, mut spurious) = (0, 0);
    for demo in all_demos() {
        let n = demo.states.len();
        let p = &demo.primitive_actions;
        let strategy = STRATEGIES.iter().find(|s| s.name == demo.strategy).unwrap();
        assert_eq!(p.len(), strategy.steps.len());
        // The first step starts at the first state, the last ends at the last.
        assert_eq!(p[0].span.0, 0);
        assert_eq!(p.last().unwrap().span.1, n - 1);
        for a in p {
            assert!(
                a.span.0 < a.span.1 && a.span.1 < n,
                "{} {:?}",
                demo.id,
                a.span
            );
        }
        for w in p.windows(2) {
            // Consecutive steps meet at a state, or share a span when the
            // state between them was missed.
            assert!(
                w[0].span.1 == w[1].span.0 || w[0].span == w[1].span,
                "{}",
                demo.id
            );
            missed += usize::from(w[0].span == w[1].span);
        }
        // Every observed state is covered, and a state strictly inside a
        // step's span is a spurious one.
        for (k, a) in p.iter().enumerate() {
            for i in a.span.0 + 1..a.span.1 {
                assert_eq!(demo.true_status[i], SPURIOUS, "{} step {k}", demo.id);
                spurious += 1;
            }
            // The status at the end of a step is the one the step leads to.
            let end = demo.true_status[a.span.1];
            let truth = strategy.path()[k + 1].id();
            let next_shares = p.get(k + 1).is_some_and(|b| b.span == a.span);
            if !next_shares {
                assert_eq!(end, truth, "{} step {k}", demo.id);
            }
        }
        assert_eq!(demo.true_status[0], Status::FLAT.id());
        assert_eq!(demo.complex_actions.len(), strategy.groups.len());
        for (c, &(a, b, _)) in demo.complex_actions.iter().zip(strategy.groups) {
            assert_eq!(c.span, (p[a].span.0, p[b].span.1), "{}", demo.id);
        }
    }
    assert!(
        missed > 0 && spurious > 0,
        "{missed} missed, {spurious} spurious"
    );
}

#[test]
fn teachers_leave_some_steps_undescribed() {
    let mut covered = 0;
    let mut steps = 0;
    for demo in &dataset().demonstrations {
        steps += demo.primitive_actions.len();
        covered += demo
            .primitive_actions
            .iter()
            .filter(|a| {
                demo.utterances
                    .iter()
                    .any(|u| u.span.0 <= a.span.0 && a.span.1 <= u.span.1)
            })
            .count();
    }
    assert!(
        covered < steps && covered > steps / 2,
        "{covered} of {steps}"
    );
}

#[test]
fn calibration_lands_in_the_papers_range() {
    let counts = calibration::fold_cluster_counts(dataset(), 5);
    let mean = counts.iter().sum::<usize>() as f64 / counts.len() as f64;
    println!("clusters per fold {counts:?}, mean {mean}");
    assert!((25.0..=45.0).contains(&mean), "{counts:?}");
}

#[test]
fn noise_scale_multiplies_only_the_noise() {
    let base = ClothConfig::default();
    assert_eq!(ClothConfig::with_noise_scale(1.0), base);
    let doubled = ClothConfig::with_noise_scale(2.0);
    assert_eq!(doubled.sensor_noise_rel, 2.0 * base.sensor_noise_rel);
    assert_eq!(
        doubled.viewpoint_rotation_sd_deg,
        2.0 * base.viewpoint_rotation_sd_deg
    );
    assert_eq!(
        doubled.missed_detection_rate, base.missed_detection_rate,
        "error rates stay"
    );
    assert_eq!(doubled.demonstrations, base.demonstrations);
}

#[test]
fn fold_habits_shape_the_main_set_only() {
    let small = |habit: f64| ClothConfig {
        demonstrations: 6,
        similarity_demonstrations: 6,
        fold_habit_scale: habit,
        ..ClothConfig::default()
    };
    let habitual = simulate(&small(1.5), 7);
    let as_drawn = simulate(&small(0.0), 7);
    assert_eq!(
        habitual.similarity_set, as_drawn.similarity_set,
        "the similarity set is folded as drawn by default"
    );
    // Ana's habits are zero, the others' are not: only their demonstrations change.
    assert_eq!(habitual.demonstrations[0], as_drawn.demonstrations[0]);
    for i in 1..6 {
        assert_ne!(
            habitual.demonstrations[i].states, as_drawn.demonstrations[i].states,
            "{}",
            habitual.demonstrations[i].teacher
        );
    }
}
