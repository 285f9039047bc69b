//! An instruction typed by a teacher (the studio's robot page), as the
//! network hears it: the words checked against the task's vocabulary
//! (§3.2, §4.2), then the rows of a closed-loop run — a short wait, one
//! word per step with the posture held (as the tasks' sequences lay them
//! out), and free steps for the arms to move. Also the batches of fresh
//! training sequences that the studio's training job and the bench share.

use super::bell::{self, Bells};
use super::flag::{self, Flags, STEP_SIZE, SequenceConfig, Situation};
use super::{Colour, Task};
use taskstudio_learn::rnn::{Batch, Sequence};

/// A word the network was never taught, with the words it knows.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown word {word:?}; the {} task's words are: {}", task.key(), task.words().join(", "))]
pub struct UnknownWord {
    pub word: String,
    pub task: Task,
}

/// The instruction's words, lower-cased and split on white space and commas.
pub fn parse_words(text: &str, task: Task) -> Result<Vec<&'static str>, UnknownWord> {
    text.split(|c: char| c.is_whitespace() || c == ',')
        .filter(|w| !w.is_empty())
        .map(|w| {
            let lower = w.to_lowercase();
            task.words()
                .iter()
                .copied()
                .find(|known| *known == lower)
                .ok_or(UnknownWord {
                    word: w.to_string(),
                    task,
                })
        })
        .collect()
}

/// The colour a word names, if it names one.
pub fn colour_of(word: &str) -> Option<Colour> {
    Colour::ALL.into_iter().find(|c| c.word() == word)
}

/// Steps before the first word (the sequences wait 3–5, §3.2).
pub const WAIT_STEPS: usize = 3;

/// The rows of a run: `WAIT_STEPS` without words, one row per word, then
/// `after` rows without words. The joints are `start` (the network's own
/// predictions replace them from the second step on). Returns the rows and
/// the row of the last word.
pub fn instruction_rows(
    flags: Flags,
    words: &[&str],
    start: [f64; 2],
    after: usize,
) -> (Vec<[f64; STEP_SIZE]>, usize) {
    let row = |word: Option<&str>| {
        let mut r = [0.0; STEP_SIZE];
        r[0] = start[0];
        r[1] = start[1];
        r[2..5].copy_from_slice(&flags.vision());
        if let Some(w) = word
            && let Some(k) = flag::WORDS.iter().position(|known| *known == w)
        {
            r[5 + k] = 0.8;
        }
        r
    };
    let mut rows: Vec<[f64; STEP_SIZE]> = (0..WAIT_STEPS).map(|_| row(None)).collect();
    rows.extend(words.iter().map(|w| row(Some(w))));
    let last_word = rows.len() - 1;
    rows.extend((0..after).map(|_| row(None)));
    (rows, last_word)
}

/// The rows of a bell-task run, as [`instruction_rows`] lays out the flag
/// task's, the arms at home (the sequences start each action from there,
/// §4.2) and the bells seen throughout.
pub fn bell_instruction_rows(
    bells: Bells,
    words: &[&str],
    after: usize,
) -> (Vec<[f64; bell::STEP_SIZE]>, usize) {
    let home = [0.0; 2 * bell::ARM_JOINTS];
    let row = |word: Option<&str>| bell::row(&home, bells, word);
    let mut rows: Vec<[f64; bell::STEP_SIZE]> = (0..WAIT_STEPS).map(|_| row(None)).collect();
    rows.extend(words.iter().map(|w| row(Some(w))));
    let last_word = rows.len() - 1;
    rows.extend((0..after).map(|_| row(None)));
    (rows, last_word)
}

/// `n` fresh bell sequences drawn from `allowed`, as one batch.
pub fn bell_training_batch(
    rng: &mut impl rand::Rng,
    config: &bell::SequenceConfig,
    allowed: &[bell::Situation],
    n: usize,
) -> Batch {
    let sequences: Vec<Sequence> = (0..n)
        .map(|_| {
            let (inputs, targets) = bell::sequence(rng, config, allowed).inputs_and_targets();
            Sequence { inputs, targets }
        })
        .collect();
    Batch::new(&sequences, bell::STEP_SIZE, 2 * bell::ARM_JOINTS)
}

/// `n` fresh training sequences drawn from `allowed`, as one batch (inputs
/// and next-step targets, §2.1).
pub fn training_batch(
    rng: &mut impl rand::Rng,
    config: &SequenceConfig,
    allowed: &[Situation],
    n: usize,
) -> Batch {
    let sequences: Vec<Sequence> = (0..n)
        .map(|_| {
            let (inputs, targets) = flag::sequence(rng, config, allowed).inputs_and_targets();
            Sequence { inputs, targets }
        })
        .collect();
    Batch::new(&sequences, STEP_SIZE, 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_checked_against_the_vocabulary() {
        assert_eq!(
            parse_words(" Red and blue, UP true ", Task::Flag).unwrap(),
            ["red", "and", "blue", "up", "true"]
        );
        let e = parse_words("red sideways true", Task::Flag).unwrap_err();
        assert_eq!(e.word, "sideways");
        assert!(e.to_string().contains("\"sideways\""), "{e}");
        assert!(e.to_string().contains("red, green, blue"), "{e}");
        // Each task hears its own words.
        assert_eq!(
            parse_words("hit not green Slowly", Task::Bell).unwrap(),
            ["hit", "not", "green", "slowly"]
        );
        let e = parse_words("red up true", Task::Bell).unwrap_err();
        assert_eq!(e.word, "up");
        assert!(
            e.to_string().contains("bell task's words are: hit, point"),
            "{e}"
        );
        assert_eq!(colour_of("green"), Some(Colour::Green));
        assert_eq!(colour_of("up"), None);
    }

    #[test]
    fn a_run_waits_hears_one_word_a_step_then_runs_free() {
        let flags = Flags {
            left: Colour::Red,
            right: Colour::Blue,
        };
        let (rows, last) = instruction_rows(flags, &["red", "up", "true"], [0.8, -0.8], 10);
        assert_eq!(rows.len(), WAIT_STEPS + 3 + 10);
        assert_eq!(last, WAIT_STEPS + 2);
        // "up" is the fourth word of the vocabulary: column 5 + 3.
        assert_eq!(rows[WAIT_STEPS + 1][8], 0.8);
        assert!(rows[0][5..].iter().all(|&v| v == 0.0));
        assert!(
            rows.iter()
                .all(|r| r[0] == 0.8 && r[1] == -0.8 && r[2] == 0.8 && r[4] == -0.8)
        );
    }

    #[test]
    fn a_bell_run_lays_its_words_out_as_the_bell_sequences_do() {
        let bells = Bells([Colour::Green, Colour::Red, Colour::Blue]);
        let words = ["hit", "not", "red", "quickly"];
        let (rows, last) = bell_instruction_rows(bells, &words, 20);
        assert_eq!(rows.len(), WAIT_STEPS + 4 + 20);
        assert_eq!(last, WAIT_STEPS + 3);
        for (k, w) in words.iter().enumerate() {
            let column = 16 + bell::WORDS.iter().position(|x| x == w).unwrap();
            assert_eq!(rows[WAIT_STEPS + k][column], 0.8, "{w}");
            assert_eq!(
                rows[WAIT_STEPS + k][16..]
                    .iter()
                    .filter(|&&v| v != 0.0)
                    .count(),
                1
            );
        }
        assert!(rows.iter().all(|r| r[..10].iter().all(|&v| v == 0.0)));
        assert!(rows.iter().all(|r| r[10..16] == bells.vision()));
        assert!(rows[last + 1][16..].iter().all(|&v| v == 0.0));
    }
}
