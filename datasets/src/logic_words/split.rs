//! The flag task's generalisation splits (§3.6, Table 1): situations held
//! out of training, to see whether the network handles them anyway.
//!
//! Table 1 lays the 576 situations out as 24 rows (posture × flags) by 16
//! cells: {L: the left flag's colour alone, R: the right's, A: AND, O: OR}
//! × {UT, UF, DT, DF} (verb and truth value); an A or O cell holds both word
//! orders. Each row leaves one cell of each group of four empty: those are
//! the 25 % removed, transcribed below from the design note's reading of
//! the table. Which of the kept cells also go in the 50 % split is lost in
//! our copy of the paper (design note, open question 7); ours removes, in
//! each group, one more kept cell chosen by rotating with the row, so that
//! every word, posture and flag pair stays represented.

use super::Colour;
use super::flag::{Flags, Objective, Posture, Situation, Verb, situations};

/// Table 1's empty cells: `posture flags cell cell cell cell`, one line per row
/// (posture: left then right arm; flags: left then right colour).
const REMOVED_25: &str = "\
DD R-G L-DT R-UF A-UF O-UF
DD G-R L-UF R-UT A-DF O-UT
DD G-B L-DF R-DF A-UT O-DT
DD B-G L-DT R-DT A-DF O-UF
DD B-R L-UT R-DT A-DT O-DF
DD R-B L-DF R-UF A-DT O-UT
DU R-G L-UT R-DF A-UF O-DF
DU G-R L-DT R-UT A-DT O-UF
DU G-B L-DT R-UF A-UF O-DT
DU B-G L-DF R-DT A-DF O-DT
DU B-R L-UT R-UT A-UT O-UT
DU R-B L-UF R-DT A-UT O-DT
UD R-G L-DF R-DF A-UT O-DF
UD G-R L-UF R-UF A-DF O-UT
UD G-B L-UF R-DT A-DT O-UF
UD B-G L-DT R-UT A-DT O-UT
UD B-R L-UT R-DF A-UF O-DF
UD R-B L-DF R-UT A-UF O-DT
UU R-G L-DF R-UF A-DF O-UF
UU G-R L-UT R-DF A-DT O-UT
UU G-B L-UF R-DT A-UT O-UF
UU B-G L-UT R-DF A-UT O-DF
UU B-R L-UF R-UT A-DF O-UT
UU R-B L-DT R-UF A-UF O-DT";

/// The four verb-and-truth columns of a group, in Table 1's order.
const COLUMNS: [&str; 4] = ["UT", "UF", "DT", "DF"];

/// A situation's place in Table 1: its row key, group (L, R, A, O) and column.
fn cell(s: &Situation) -> (String, char, &'static str) {
    let p = |x: Posture| x.initial();
    let row = format!(
        "{}{} {}-{}",
        p(s.posture[0]),
        p(s.posture[1]),
        s.flags.left.initial(),
        s.flags.right.initial()
    );
    let group = match s.instruction.objective {
        Objective::One(c) if c == s.flags.left => 'L',
        Objective::One(_) => 'R',
        Objective::And(..) => 'A',
        Objective::Or(..) => 'O',
    };
    let column = match (s.instruction.verb, s.instruction.truth) {
        (Verb::Up, true) => "UT",
        (Verb::Up, false) => "UF",
        (Verb::Down, true) => "DT",
        (Verb::Down, false) => "DF",
    };
    (row, group, column)
}

/// The share of situations held out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Removed {
    /// Table 1's empty cells.
    Quarter,
    /// Those and one more cell per group (ours, see the module's first lines).
    Half,
}

impl Removed {
    pub fn percent(self) -> usize {
        match self {
            Removed::Quarter => 25,
            Removed::Half => 50,
        }
    }
}

/// Whether Table 1 leaves `s` out of training at `removed`.
pub fn held_out(s: &Situation, removed: Removed) -> bool {
    let (row, group, column) = cell(s);
    let Some((index, line)) = REMOVED_25
        .lines()
        .enumerate()
        .find(|(_, l)| l.starts_with(&row))
    else {
        return false;
    };
    let empty = line
        .split_whitespace()
        .skip(2)
        .find(|c| c.starts_with(group))
        .map(|c| &c[2..])
        .unwrap_or_default();
    if column == empty {
        return true;
    }
    if removed == Removed::Quarter {
        return false;
    }
    // Half: of the group's three kept columns, the one the row's rotation picks.
    let kept: Vec<&str> = COLUMNS.iter().copied().filter(|c| *c != empty).collect();
    let g = "LRAO".find(group).unwrap_or(0);
    kept[(index + g) % kept.len()] == column
}

/// The situations trained on and those held out, at `removed`.
pub fn split(removed: Removed) -> (Vec<Situation>, Vec<Situation>) {
    situations()
        .into_iter()
        .partition(|s| !held_out(s, removed))
}

/// `R-G` style flags for a pair of colours (for messages).
pub fn flags_name(f: Flags) -> String {
    let i = |c: Colour| c.initial();
    format!("{}-{}", i(f.left), i(f.right))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn a_quarter_and_a_half_are_held_out_with_every_word_posture_and_flag_pair_kept() {
        for (removed, out) in [(Removed::Quarter, 144), (Removed::Half, 288)] {
            let (train, test) = split(removed);
            assert_eq!(test.len(), out, "{removed:?}");
            assert_eq!(train.len() + test.len(), 576);
            let words: BTreeSet<&str> = train.iter().flat_map(|s| s.instruction.words()).collect();
            assert_eq!(words.len(), 9, "{removed:?}: {words:?}");
            let rows: BTreeSet<String> = train.iter().map(|s| cell(s).0).collect();
            assert_eq!(rows.len(), 24);
            // Every (row, group) keeps some of its cells.
            let groups: BTreeSet<(String, char)> =
                train.iter().map(|s| (cell(s).0, cell(s).1)).collect();
            assert_eq!(groups.len(), 24 * 4);
        }
        // The quarter's cells are all in the half.
        let half: BTreeSet<_> = split(Removed::Half).1.into_iter().collect();
        assert!(split(Removed::Quarter).1.iter().all(|s| half.contains(s)));
    }

    #[test]
    fn table_1s_cells_read_as_the_paper_lays_them_out() {
        // Row DD, R-G: "red down true" (L-DT) is held out, "red up true" is not.
        let s = situations();
        let find = |words: &str, flags: &str, posture: &str| {
            *s.iter()
                .find(|x| {
                    x.instruction.words().join(" ") == words
                        && flags_name(x.flags) == flags
                        && cell(x).0.starts_with(posture)
                })
                .unwrap()
        };
        assert!(held_out(
            &find("red down true", "R-G", "DD"),
            Removed::Quarter
        ));
        assert!(!held_out(
            &find("red up true", "R-G", "DD"),
            Removed::Quarter
        ));
        // An AND cell holds both word orders: A-UF of DD R-G.
        assert!(held_out(
            &find("red and green up false", "R-G", "DD"),
            Removed::Quarter
        ));
        assert!(held_out(
            &find("green and red up false", "R-G", "DD"),
            Removed::Quarter
        ));
    }
}
