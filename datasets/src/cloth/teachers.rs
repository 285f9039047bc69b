//! The six teachers: who prefers which strategy, how they talk, how carefully
//! and how fast they fold.

use super::task::STRATEGIES;

/// How a teacher phrases an instruction (see [`super::language`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// "right sleeve", "now in half": few roles, verbs often dropped.
    Terse,
    /// "fold the right sleeve", "fold it in half".
    Plain,
    /// "okay, now fold the right sleeve over to the middle": most roles, fillers.
    Chatty,
}

/// One teacher's habits.
#[derive(Debug, Clone, PartialEq)]
pub struct Teacher {
    pub name: String,
    /// Relative preference for each of [`STRATEGIES`], by index.
    pub strategy_weights: Vec<f64>,
    pub style: Style,
    /// Probability that a sub-procedure of two or more steps (the two
    /// sleeves, the two sides, the two halves) is described as one utterance
    /// (a complex action) instead of step by step.
    pub complex_rate: f64,
    /// Probability that a step not covered by a complex utterance is left
    /// undescribed.
    pub skip_rate: f64,
    /// Multiplier on the fold-line imprecision and on the sensor noise of
    /// this teacher's demonstrations (1 = the config's magnitudes).
    pub noise: f64,
    /// Where this teacher habitually puts every fold line, relative to the
    /// canonical one: shifted along its normal (cm; positive folds less
    /// cloth over)…
    pub fold_habit_cm: f64,
    /// … and how this teacher folds a sleeve: 0° straight across onto the
    /// body, larger angles turn the line (mirrored for the left sleeve) so
    /// the sleeve goes down along the side. Both are multiplied by
    /// [`super::ClothConfig::fold_habit_scale`]. Habits make one status look
    /// different from teacher to teacher, as real folders' sleeves and
    /// halves differ: a status is which folds are done, not their outline.
    pub sleeve_fold_deg: f64,
    /// Mean duration of one fold, grip to release, in ms.
    pub step_ms: f64,
    /// Mean time from the grip to the start of speech, in ms (negative: the
    /// teacher speaks before reaching for the cloth).
    pub speech_lead_ms: f64,
    /// Milliseconds per spoken word.
    pub ms_per_word: f64,
}

fn weights(pairs: &[(usize, f64)]) -> Vec<f64> {
    let mut w = vec![0.0; STRATEGIES.len()];
    for &(i, x) in pairs {
        w[i] = x;
    }
    w
}

/// Each default teacher's fold habits, (line shift in cm, sleeve angle in
/// degrees), in the order of [`default_teachers`]: Ana folds as drawn; Ben
/// leaves more cloth and folds his sleeves down; Chen folds deep; and so on.
const FOLD_HABITS: [(f64, f64); 6] = [
    (0.0, 0.0),
    (2.5, 40.0),
    (-2.0, 0.0),
    (1.5, 30.0),
    (-3.0, 10.0),
    (3.0, 45.0),
];

/// The six default teachers. Every strategy is preferred by someone.
pub fn default_teachers() -> Vec<Teacher> {
    let t =
        |name: &str, w: &[(usize, f64)], style, complex_rate, skip_rate, noise, step_ms| Teacher {
            name: name.into(),
            strategy_weights: weights(w),
            style,
            complex_rate,
            skip_rate,
            noise,
            step_ms,
            fold_habit_cm: 0.0,
            sleeve_fold_deg: 0.0,
            speech_lead_ms: 150.0,
            ms_per_word: 300.0,
        };
    let mut teachers = vec![
        t(
            "Ana",
            &[(0, 3.0), (2, 1.0), (5, 1.0)],
            Style::Plain,
            0.3,
            0.10,
            0.8,
            2600.0,
        ),
        Teacher {
            speech_lead_ms: -250.0,
            ..t(
                "Ben",
                &[(1, 2.0), (7, 2.0), (8, 1.0)],
                Style::Chatty,
                0.5,
                0.05,
                1.0,
                3000.0,
            )
        },
        t(
            "Chen",
            &[(3, 3.0), (4, 2.0), (6, 1.0)],
            Style::Terse,
            0.2,
            0.20,
            1.1,
            2200.0,
        ),
        Teacher {
            ms_per_word: 260.0,
            ..t(
                "Dana",
                &[(5, 2.0), (6, 2.0), (0, 1.0)],
                Style::Plain,
                0.4,
                0.10,
                1.3,
                2800.0,
            )
        },
        t(
            "Emeka",
            &[(2, 2.0), (9, 2.0), (3, 1.0)],
            Style::Chatty,
            0.6,
            0.05,
            0.9,
            1900.0,
        ),
        Teacher {
            speech_lead_ms: 400.0,
            ..t(
                "Farah",
                &[(0, 1.0), (1, 1.0), (7, 1.0), (8, 1.0), (4, 1.0)],
                Style::Terse,
                0.25,
                0.25,
                1.2,
                2400.0,
            )
        },
    ];
    for (teacher, (cm, deg)) in teachers.iter_mut().zip(FOLD_HABITS) {
        teacher.fold_habit_cm = cm;
        teacher.sleeve_fold_deg = deg;
    }
    teachers
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn six_teachers_and_every_strategy_is_someones_preference() {
        let teachers = default_teachers();
        assert_eq!(teachers.len(), 6);
        for (i, s) in STRATEGIES.iter().enumerate() {
            let preferred = teachers.iter().any(|t| t.strategy_weights[i] > 0.0);
            assert!(preferred, "{}", s.name);
        }
        for t in &teachers {
            assert_eq!(t.strategy_weights.len(), STRATEGIES.len());
            assert!((0.0..1.0).contains(&t.complex_rate) && (0.0..1.0).contains(&t.skip_rate));
        }
    }
}
