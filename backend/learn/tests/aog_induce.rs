//! Grammar induction on hand-worked data: h(A) as §5.2.2 defines it, Or-nodes
//! for alternatives, Θ summing to one, labels, determinism.

use taskstudio_learn::VerbFrame;
use taskstudio_learn::aog::induce::initial_candidates;
use taskstudio_learn::aog::*;

fn frame(text: &str) -> VerbFrame {
    VerbFrame::parse(text).unwrap()
}

fn seq(states: &[usize], utterances: &[(&str, usize, usize)]) -> TrainingSequence {
    TrainingSequence {
        states: states.to_vec(),
        utterances: utterances
            .iter()
            .map(|&(f, i, j)| AlignedFrame {
                frame: frame(f),
                span: (i, j),
            })
            .collect(),
    }
}

#[test]
fn h_of_the_first_candidates_matches_the_definitions() {
    // Rows 0→1→2, 0→1→2, 0→1→3; "fold the sleeves" spans 0..2 of the first.
    let data = [
        seq(&[0, 1, 2], &[("FOLD [PART: sleeves]", 0, 2)]),
        seq(&[0, 1, 2], &[]),
        seq(&[0, 1, 3], &[]),
    ];
    // Terminals in order of first appearance: T0 = 0→1, T1 = 1→2, T2 = 1→3.
    let tight = initial_candidates(&data, 0.5);
    let c = tight.iter().find(|c| (c.left, c.right) == (0, 1)).unwrap();
    // n(X,Y) = 2, n(X) = 3, n'(Y) = 2: P_R = 2/3, P_L = 1; one of two pairs is labelled.
    assert_eq!(c.count, 2);
    assert!((c.p_state - (2.0 / 3.0 + 1.0) / 2.0).abs() < 1e-12);
    assert!((c.p_label - 0.5).abs() < 1e-12);
    assert!((c.h - (0.5 * 5.0 / 6.0 + 0.5 * 0.5)).abs() < 1e-12);
    let d = tight.iter().find(|c| (c.left, c.right) == (0, 2)).unwrap();
    assert_eq!(d.count, 1);
    assert!((d.h - 0.5 * (1.0 / 3.0 + 1.0) / 2.0).abs() < 1e-12);
    // Loose ignores the labels: h = P_state.
    let loose = initial_candidates(&data, 0.0);
    assert!((loose[0].h - 5.0 / 6.0).abs() < 1e-12);
    assert_eq!(tight[0].left, 0, "the best candidate comes first");
}

fn two_strategies() -> Vec<TrainingSequence> {
    // Right sleeve first (0→1→3) or left first (0→2→3), then in half (3→4).
    let mut data = Vec::new();
    for i in 0..6 {
        let middle = if i % 3 == 0 { 2 } else { 1 };
        let first = if middle == 1 {
            "FOLD [PART: right sleeve]"
        } else {
            "FOLD [PART: left sleeve]"
        };
        data.push(seq(
            &[0, middle, 3, 4],
            &[
                (first, 0, 1),
                ("FOLD [PART: sleeves]", 0, 2),
                ("FOLD [MANNER: in half]", 2, 3),
            ],
        ));
    }
    data
}

#[test]
fn alternatives_become_an_or_node_with_ml_probabilities() {
    let (nodes, root) = induce(&two_strategies(), &InductionConfig::tight());
    let or = nodes
        .iter()
        .find(|n| {
            matches!(n.kind, NodeKind::Or { .. })
                && n.id != root
                && n.start == Some(0)
                && n.end == Some(3)
        })
        .expect("an Or-node for the two ways of folding the sleeves");
    let NodeKind::Or { branches } = &or.kind else {
        unreachable!()
    };
    let mut probs: Vec<f64> = branches.iter().map(|b| b.probability).collect();
    probs.sort_by(f64::total_cmp);
    assert_eq!(probs.len(), 2);
    assert!(
        (probs[0] - 2.0 / 6.0).abs() < 1e-12 && (probs[1] - 4.0 / 6.0).abs() < 1e-12,
        "{probs:?}"
    );
    assert_eq!(
        or.name().map(|f| f.to_string()).as_deref(),
        Some("FOLD [PART: sleeves]")
    );
    assert_eq!(or.support, 6);
    for n in &nodes {
        if let NodeKind::Or { branches } = &n.kind {
            let total: f64 = branches.iter().map(|b| b.probability).sum();
            assert!((total - 1.0).abs() < 1e-12, "node {} sums to {total}", n.id);
        }
    }
    // The terminals carry the primitive labels.
    let right = nodes
        .iter()
        .find(|n| n.is_terminal() && n.start == Some(0) && n.end == Some(1))
        .unwrap();
    assert_eq!(
        right.name().unwrap().to_string(),
        "FOLD [PART: right sleeve]"
    );
    assert_eq!(right.labels[0].count, 4);
}

#[test]
fn tight_integration_prefers_labelled_patterns() {
    // 0→1→2→3 everywhere; utterances describe 1..3, never 0..2. Counts alone tie
    // (0→1→2) with (1→2→3); the labels break the tie in the tight setting.
    let data: Vec<_> = (0..4)
        .map(|_| seq(&[0, 1, 2, 3], &[("FOLD [PART: sleeves]", 1, 3)]))
        .collect();
    let (tight, _) = induce(&data, &InductionConfig::tight());
    let first_and = tight
        .iter()
        .find(|n| matches!(n.kind, NodeKind::And { .. }))
        .unwrap();
    assert_eq!((first_and.start, first_and.end), (Some(1), Some(3)));
    assert!(first_and.name().is_some());
    let (loose, _) = induce(&data, &InductionConfig::loose());
    let first_and = loose
        .iter()
        .find(|n| matches!(n.kind, NodeKind::And { .. }))
        .unwrap();
    assert_eq!(
        (first_and.start, first_and.end),
        (Some(0), Some(2)),
        "ties go to the smaller ids"
    );
}

#[test]
fn learning_is_deterministic_and_beam_search_runs() {
    let data = two_strategies();
    for width in [1, 3] {
        let config = InductionConfig {
            beam_width: width,
            ..InductionConfig::tight()
        };
        let a = induce(&data, &config);
        let b = induce(&data, &config);
        assert_eq!(a, b);
        let (nodes, root) = a;
        let NodeKind::Or { branches } = &nodes[root].kind else {
            panic!("the root is an Or-node")
        };
        assert_eq!(branches.iter().map(|b| b.count).sum::<usize>(), 6);
    }
}

/// An interrupt stops induction from inside its loop: asked to stop before
/// the first step, it returns the grammar of no steps (what a cap of zero
/// And-nodes gives), still well-formed, where uninterrupted learning goes on.
#[test]
fn an_interrupt_stops_induction_between_steps() {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let data = two_strategies();
    let (full, _) = induce(&data, &InductionConfig::tight());
    let asked = Arc::new(AtomicUsize::new(0));
    let counter = asked.clone();
    let config = InductionConfig {
        interrupt: taskstudio_learn::Interrupt::new(move || {
            counter.fetch_add(1, Ordering::Relaxed);
            true
        }),
        ..InductionConfig::tight()
    };
    let (stopped, root) = induce(&data, &config);
    let capped = InductionConfig {
        max_and_nodes: 0,
        ..InductionConfig::tight()
    };
    let (none, _) = induce(&data, &capped);
    assert_ne!(full, none, "the test needs at least one step");
    assert_eq!(stopped, none, "stopped before the first step");
    assert_eq!(asked.load(Ordering::Relaxed), 1);
    let NodeKind::Or { branches } = &stopped[root].kind else {
        panic!("the root is an Or-node")
    };
    assert_eq!(branches.iter().map(|b| b.count).sum::<usize>(), 6);
}

#[test]
fn fit_clusters_then_induces_and_exports() {
    // States on a line, three demonstrations of 0→1→2 with small noise.
    let demos: Vec<Demonstration> = (0..3)
        .map(|d| Demonstration {
            states: (0..3)
                .map(|s| vec![s as f32 * 10.0 + d as f32 * 0.1, 1.0])
                .collect(),
            utterances: vec![AlignedFrame {
                frame: frame("FOLD [PART: shirt]"),
                span: (0, 2),
            }],
        })
        .collect();
    let all: Vec<&[f32]> = demos
        .iter()
        .flat_map(|d| d.states.iter().map(Vec::as_slice))
        .collect();
    let sim = Similarity::fit_distance(&all, 0.3);
    let g = fit(&demos, &sim, &AogConfig::default());
    assert_eq!(g.states.len(), 3);
    let json = serde_json::to_string(&g).unwrap();
    let back: AndOrGraph = serde_json::from_str(&json).unwrap();
    assert_eq!(back, g);
    let pcfg = g.to_pcfg();
    assert!(pcfg.starts_with(&format!("O{} -> ", g.root)), "{pcfg}");
    assert!(pcfg.contains("-> '0>1' [1.0]"), "{pcfg}");
    assert!(g.to_dot().contains("FOLD [PART: shirt]"));
}
