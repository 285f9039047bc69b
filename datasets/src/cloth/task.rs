//! The task itself: the folds a teacher can make, the statuses they lead to
//! and the strategies (orders of folds) the teachers follow.
//!
//! A [`Status`] is the symbolic state "which folds have been made", a set of
//! [`Part`] bits. Sleeve folds commute with the bottom-up fold (they touch
//! disjoint cloth), and the lengthwise fold carries the left sleeve onto the
//! right one, so different orders meet in the same status: that is where the
//! And-Or graph gets its Or-nodes. The strategies share sub-procedures
//! (the two sleeves, the two sides, the two halves) in different orders and
//! contexts.

use super::shape::FoldLine;
use taskstudio_learn::VerbFrame;

/// One thing that has been folded; a status is a set of these.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Part {
    RightSleeve = 1,
    LeftSleeve = 2,
    RightThird = 4,
    LeftThird = 8,
    BottomUp = 16,
    Lengthwise = 32,
}

/// One step a teacher makes (a primitive action).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Step {
    RightSleeve,
    LeftSleeve,
    /// Both sleeves in one movement (both hands).
    BothSleeves,
    RightThird,
    LeftThird,
    /// The bottom up onto the top: in half.
    BottomUp,
    /// The left half onto the right: in half lengthwise (or "again").
    Lengthwise,
}

impl Step {
    /// The fold lines of this step in the shirt frame (the two sleeves at
    /// once fold along two lines), before a teacher's imprecision; each
    /// line's point is the middle of the fold, which imprecision turns about.
    pub fn lines(self) -> Vec<FoldLine> {
        let right_sleeve = FoldLine::new((24.0, 58.0), (1.0, 0.0));
        let left_sleeve = FoldLine::new((-24.0, 58.0), (-1.0, 0.0));
        match self {
            Step::RightSleeve => vec![right_sleeve],
            Step::LeftSleeve => vec![left_sleeve],
            Step::BothSleeves => vec![right_sleeve, left_sleeve],
            Step::RightThird => vec![FoldLine::new((8.5, 36.0), (1.0, 0.0))],
            Step::LeftThird => vec![FoldLine::new((-8.5, 36.0), (-1.0, 0.0))],
            Step::BottomUp => vec![FoldLine::new((0.0, 36.0), (0.0, -1.0))],
            Step::Lengthwise => vec![FoldLine::new((0.0, 36.0), (-1.0, 0.0))],
        }
    }

    /// Whether this step folds a sleeve (or both).
    pub fn is_sleeve(self) -> bool {
        matches!(
            self,
            Step::RightSleeve | Step::LeftSleeve | Step::BothSleeves
        )
    }

    /// The status after this step from `from`.
    pub fn apply(self, from: Status) -> Status {
        let bits = match self {
            Step::RightSleeve => Part::RightSleeve as u8,
            Step::LeftSleeve => Part::LeftSleeve as u8,
            Step::BothSleeves => Part::RightSleeve as u8 | Part::LeftSleeve as u8,
            Step::RightThird => Part::RightThird as u8,
            Step::LeftThird => Part::LeftThird as u8,
            Step::BottomUp => Part::BottomUp as u8,
            Step::Lengthwise => Part::Lengthwise as u8,
        };
        Status(from.0 | bits)
    }

    /// The canonical verb frame of this primitive action (what an annotator
    /// writes; teachers say shorter things).
    pub fn frame(self) -> VerbFrame {
        let text = match self {
            Step::RightSleeve => "FOLD [PART: right sleeve] [POSITION: middle]",
            Step::LeftSleeve => "FOLD [PART: left sleeve] [POSITION: middle]",
            Step::BothSleeves => "FOLD [PART: sleeves] [POSITION: middle] [MANNER: together]",
            Step::RightThird => "FOLD [PART: right side] [POSITION: middle] [MANNER: in thirds]",
            Step::LeftThird => "FOLD [PART: left side] [POSITION: middle] [MANNER: in thirds]",
            Step::BottomUp => "FOLD [PART: bottom] [POSITION: top] [MANNER: in half]",
            Step::Lengthwise => "FOLD [PART: left half] [POSITION: right] [MANNER: in half]",
        };
        VerbFrame::parse(text).expect("the canonical frames parse")
    }
}

/// The symbolic state of the shirt: which parts have been folded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Status(pub u8);

impl Status {
    pub const FLAT: Status = Status(0);

    pub fn has(self, p: Part) -> bool {
        self.0 & p as u8 != 0
    }

    /// The stable id of this status: its place in [`statuses`]. Panics for a
    /// status no strategy reaches.
    pub fn id(self) -> usize {
        statuses()
            .iter()
            .position(|&s| s == self)
            .expect("a reachable status")
    }

    /// A readable name, e.g. "sleeves folded, in half".
    pub fn name(self) -> String {
        if self == Status::FLAT {
            return "flat".into();
        }
        let mut parts = Vec::new();
        match (self.has(Part::RightSleeve), self.has(Part::LeftSleeve)) {
            (true, true) => parts.push("sleeves folded"),
            (true, false) => parts.push("right sleeve folded"),
            (false, true) => parts.push("left sleeve folded"),
            _ => {}
        }
        match (self.has(Part::RightThird), self.has(Part::LeftThird)) {
            (true, true) => parts.push("sides in thirds"),
            (true, false) => parts.push("right side in"),
            (false, true) => parts.push("left side in"),
            _ => {}
        }
        match (self.has(Part::BottomUp), self.has(Part::Lengthwise)) {
            (true, true) => parts.push("in quarters"),
            (true, false) => parts.push("in half"),
            (false, true) => parts.push("in half lengthwise"),
            _ => {}
        }
        parts.join(", ")
    }
}

/// A sub-procedure of a strategy that people describe as one thing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// "fold the two sleeves"
    Sleeves,
    /// "fold the sides in"
    Sides,
    /// "fold it in half twice"
    Halves,
}

impl Group {
    /// The annotated frame of the complex action.
    pub fn frame(self) -> VerbFrame {
        let text = match self {
            Group::Sleeves => "FOLD [PART: sleeves] [POSITION: middle]",
            Group::Sides => "FOLD [PART: sides] [POSITION: middle] [MANNER: in thirds]",
            Group::Halves => "FOLD [PART: t-shirt] [MANNER: in half twice]",
        };
        VerbFrame::parse(text).expect("the canonical frames parse")
    }
}

/// An order of folds, with the sub-procedures (complex actions) in it as
/// `(first step, last step, group)`, step indices inclusive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strategy {
    pub name: &'static str,
    pub steps: &'static [Step],
    pub groups: &'static [(usize, usize, Group)],
}

impl Strategy {
    /// The statuses along the strategy, from flat to the final one.
    pub fn path(&self) -> Vec<Status> {
        let mut s = Status::FLAT;
        let mut out = vec![s];
        for step in self.steps {
            s = step.apply(s);
            out.push(s);
        }
        out
    }
}

use Group::{Halves, Sides, Sleeves};
use Step::*;

/// The strategies the teachers follow.
pub const STRATEGIES: [Strategy; 10] = [
    Strategy {
        name: "sleeves (right first), in half twice",
        steps: &[RightSleeve, LeftSleeve, BottomUp, Lengthwise],
        groups: &[(0, 1, Sleeves), (2, 3, Halves)],
    },
    Strategy {
        name: "sleeves (left first), in half twice",
        steps: &[LeftSleeve, RightSleeve, BottomUp, Lengthwise],
        groups: &[(0, 1, Sleeves), (2, 3, Halves)],
    },
    Strategy {
        name: "both sleeves at once, in half twice",
        steps: &[BothSleeves, BottomUp, Lengthwise],
        groups: &[(1, 2, Halves)],
    },
    Strategy {
        name: "sides in thirds (right first), in half",
        steps: &[RightThird, LeftThird, BottomUp],
        groups: &[(0, 1, Sides)],
    },
    Strategy {
        name: "sides in thirds (left first), in half",
        steps: &[LeftThird, RightThird, BottomUp],
        groups: &[(0, 1, Sides)],
    },
    Strategy {
        name: "sleeves, then sides in thirds, in half",
        steps: &[RightSleeve, LeftSleeve, RightThird, LeftThird, BottomUp],
        groups: &[(0, 1, Sleeves), (2, 3, Sides)],
    },
    Strategy {
        name: "sleeves (left first), sides (left first), in half",
        steps: &[LeftSleeve, RightSleeve, LeftThird, RightThird, BottomUp],
        groups: &[(0, 1, Sleeves), (2, 3, Sides)],
    },
    Strategy {
        name: "in half first, then the sleeves, in half again",
        steps: &[BottomUp, RightSleeve, LeftSleeve, Lengthwise],
        groups: &[(1, 2, Sleeves)],
    },
    Strategy {
        name: "in half first, then the sleeves (left first), in half again",
        steps: &[BottomUp, LeftSleeve, RightSleeve, Lengthwise],
        groups: &[(1, 2, Sleeves)],
    },
    Strategy {
        name: "in half lengthwise, the sleeves together, in half",
        steps: &[Lengthwise, BothSleeves, BottomUp],
        groups: &[],
    },
];

/// Every reachable status, in order of first appearance along [`STRATEGIES`];
/// a status's id is its index here.
pub fn statuses() -> Vec<Status> {
    let mut out: Vec<Status> = Vec::new();
    for s in STRATEGIES.iter().flat_map(|s| s.path()) {
        if !out.contains(&s) {
            out.push(s);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_least_eighteen_statuses_with_distinct_names() {
        let all = statuses();
        assert!(all.len() >= 18, "{}", all.len());
        let mut names: Vec<String> = all.iter().map(|s| s.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), all.len(), "{names:?}");
    }

    #[test]
    fn strategies_share_statuses_so_or_nodes_arise() {
        // The same (from, to) pair reached by different middles.
        let ends: Vec<Status> = STRATEGIES
            .iter()
            .map(|s| *s.path().last().unwrap())
            .collect();
        assert_eq!(ends[0], ends[2]);
        assert_eq!(ends[0], ends[7]);
        assert_eq!(ends[0], ends[9]);
        assert_eq!(STRATEGIES[0].path()[3], STRATEGIES[7].path()[3]);
    }
}
