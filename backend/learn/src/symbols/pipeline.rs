//! The paper's training pipeline up to the symbols (§III-A, Fig. 2): the
//! demonstrations' actions segmented into skills, the scans at each
//! segment's end clustered per skill, a classifier per cluster, overlapping
//! ones merged, and each demonstration written as its symbol sequence.
//!
//! Following the authors' code (design note §1–2): rows where the robot
//! stands still (v = ω = 0) are left out before segmenting; every scan in
//! the last `window` rows of a segment is a point of its own; symbol ids
//! are 1000 × skill + cluster (so the paper's Fig. 1 reads "0 2000").
//! Ours: DBSCAN's noise points make no symbol, and a segment takes the
//! symbol most of its scans fall in (none when all are noise).

use rand::Rng;

use super::dbscan::{DbscanError, dbscan};
use super::hdp_hmm::{ArPrior, HdpHmmFit, HdpHmmSettings, HmmError, fit};
use super::merge::{MERGE_ACCEPTANCE, merge_symbols};
use super::one_class_svm::{OneClassSvm, SvmError, SvmSettings};
use super::segments::{Span, segments};

/// One demonstration as the pipeline reads it.
#[derive(Debug, Clone)]
pub struct Trajectory {
    /// (v, ω) per row.
    pub actions: Vec<[f64; 2]>,
    /// (row, the scan's front ranges) for the rows that have a scan.
    pub scans: Vec<(usize, Vec<f64>)>,
}

#[derive(Debug, Clone)]
pub struct PipelineSettings {
    pub hmm: HdpHmmSettings,
    /// Rows a second (45 for the Movo's commands).
    pub rate_hz: f64,
    /// Skills shorter than this are dropped (0.5 s, §IV-B).
    pub min_seconds: f64,
    /// Rows before a segment's end whose scans are its terminal states (10, the code's).
    pub window: usize,
    /// DBSCAN's radius and minimum support (the paper's Movo values: 88 and 5, §IV-B).
    pub eps: f64,
    pub min_samples: usize,
    pub svm: SvmSettings,
    pub merge_at: f64,
}

impl Default for PipelineSettings {
    fn default() -> Self {
        Self {
            hmm: HdpHmmSettings::default(),
            rate_hz: 45.0,
            min_seconds: 0.5,
            window: 10,
            eps: 88.0,
            min_samples: 5,
            svm: SvmSettings::default(),
            merge_at: MERGE_ACCEPTANCE,
        }
    }
}

/// One learned symbol.
#[derive(Debug, Clone)]
pub struct Symbol {
    pub id: u32,
    pub skill: usize,
    /// The scans it was learned from.
    pub points: Vec<Vec<f64>>,
    pub classifier: OneClassSvm,
    /// The DBSCAN clusters it merges (their numbers within the skill).
    pub clusters: Vec<usize>,
}

impl Symbol {
    /// The per-beam median of its scans (the paper's Fig. 1b–c and 4a, 4c).
    pub fn median(&self) -> Vec<f64> {
        let d = self.points.first().map_or(0, Vec::len);
        (0..d)
            .map(|i| {
                let mut column: Vec<f64> = self.points.iter().map(|p| p[i]).collect();
                column.sort_by(f64::total_cmp);
                let n = column.len();
                if n % 2 == 1 {
                    column[n / 2]
                } else {
                    0.5 * (column[n / 2 - 1] + column[n / 2])
                }
            })
            .collect()
    }
}

/// A segment of one demonstration, in its own rows.
#[derive(Debug, Clone, PartialEq)]
pub struct SkillSegment {
    pub start: usize,
    pub end: usize,
    pub skill: usize,
    pub symbol: Option<u32>,
}

#[derive(Debug, Clone)]
pub struct Learned {
    pub fit: HdpHmmFit,
    /// Skills that label at least one segment, ascending.
    pub skills: Vec<usize>,
    pub symbols: Vec<Symbol>,
    pub segments: Vec<Vec<SkillSegment>>,
    /// Each demonstration's symbols in order.
    pub sequences: Vec<Vec<u32>>,
}

#[derive(Debug)]
pub enum PipelineError {
    Hmm(HmmError),
    Dbscan(DbscanError),
    Svm(SvmError),
}

impl std::fmt::Display for PipelineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Hmm(e) => write!(f, "segmenting: {e}"),
            Self::Dbscan(e) => write!(f, "clustering: {e}"),
            Self::Svm(e) => write!(f, "classifying: {e}"),
        }
    }
}

impl std::error::Error for PipelineError {}

/// The rows where the robot moves, by their index in the demonstration.
fn moving_rows(t: &Trajectory) -> Vec<usize> {
    (0..t.actions.len())
        .filter(|&i| t.actions[i] != [0.0, 0.0])
        .collect()
}

pub fn learn(
    trajectories: &[Trajectory],
    settings: &PipelineSettings,
    rng: &mut impl Rng,
) -> Result<Learned, PipelineError> {
    let kept: Vec<Vec<usize>> = trajectories.iter().map(moving_rows).collect();
    let sequences: Vec<Vec<Vec<f64>>> = trajectories
        .iter()
        .zip(&kept)
        .map(|(t, rows)| rows.iter().map(|&i| t.actions[i].to_vec()).collect())
        .collect();
    let prior = ArPrior::from_data(&sequences);
    let fit = fit(&sequences, &settings.hmm, &prior, rng).map_err(PipelineError::Hmm)?;
    let min_rows = (settings.min_seconds * settings.rate_hz).round() as usize;
    // Segments in the demonstrations' own rows.
    let spans: Vec<Vec<Span>> = fit
        .labels
        .iter()
        .zip(&kept)
        .map(|(labels, rows)| {
            // A demonstration that hardly moved has no skill to show (the model saw no row of it).
            if rows.len() < 2 {
                return Vec::new();
            }
            segments(labels, min_rows)
                .into_iter()
                .map(|s| Span {
                    start: rows[s.start],
                    end: rows[s.end - 1] + 1,
                    label: s.label,
                })
                .collect()
        })
        .collect();
    let mut skills: Vec<usize> = spans.iter().flatten().map(|s| s.label).collect();
    skills.sort_unstable();
    skills.dedup();
    let mut symbols = Vec::new();
    // For every (demonstration, segment), the symbol of each of its scans.
    let mut votes: Vec<Vec<Vec<u32>>> = spans.iter().map(|s| vec![Vec::new(); s.len()]).collect();
    for &skill in &skills {
        let mut points = Vec::new();
        let mut owners = Vec::new();
        for (d, (t, ss)) in trajectories.iter().zip(&spans).enumerate() {
            for (k, s) in ss.iter().enumerate().filter(|(_, s)| s.label == skill) {
                for p in terminal_scans(t, s.end, settings.window) {
                    points.push(p.clone());
                    owners.push((d, k));
                }
            }
        }
        if points.is_empty() {
            continue;
        }
        let labels =
            dbscan(&points, settings.eps, settings.min_samples).map_err(PipelineError::Dbscan)?;
        let clusters = labels.iter().copied().max().map_or(0, |m| (m + 1) as usize);
        let members: Vec<Vec<usize>> = (0..clusters)
            .map(|c| {
                (0..points.len())
                    .filter(|&i| labels[i] == c as i64)
                    .collect()
            })
            .collect();
        let merged = merge_symbols(
            members
                .iter()
                .map(|m| m.iter().map(|&i| points[i].clone()).collect())
                .collect(),
            &settings.svm,
            settings.merge_at,
        )
        .map_err(PipelineError::Svm)?;
        for (n, m) in merged.into_iter().enumerate() {
            let id = 1000 * skill as u32 + n as u32;
            for &c in &m.clusters {
                for &i in &members[c] {
                    let (d, k) = owners[i];
                    votes[d][k].push(id);
                }
            }
            symbols.push(Symbol {
                id,
                skill,
                points: m.points,
                classifier: m.classifier,
                clusters: m.clusters,
            });
        }
    }
    let segments: Vec<Vec<SkillSegment>> = spans
        .iter()
        .zip(&votes)
        .map(|(ss, vs)| {
            ss.iter()
                .zip(vs)
                .map(|(s, v)| SkillSegment {
                    start: s.start,
                    end: s.end,
                    skill: s.label,
                    symbol: majority(v),
                })
                .collect()
        })
        .collect();
    let sequences = segments
        .iter()
        .map(|ss| ss.iter().filter_map(|s| s.symbol).collect())
        .collect();
    Ok(Learned {
        fit,
        skills,
        symbols,
        segments,
        sequences,
    })
}

/// A segment's terminal states: the scans in its last `window` rows before
/// `end`, leaving out empty ones (every beam 0).
pub fn terminal_scans(
    t: &Trajectory,
    end: usize,
    window: usize,
) -> impl Iterator<Item = &Vec<f64>> {
    let from = end.saturating_sub(window);
    t.scans
        .iter()
        .filter(move |(row, scan)| (from..end).contains(row) && scan.iter().any(|v| *v != 0.0))
        .map(|(_, scan)| scan)
}

/// The most frequent id (the smallest among ties), or None.
fn majority(ids: &[u32]) -> Option<u32> {
    let mut sorted = ids.to_vec();
    sorted.sort_unstable();
    let mut best: Option<(usize, u32)> = None;
    for run in sorted.chunk_by(|a, b| a == b) {
        if best.is_none_or(|(n, _)| run.len() > n) {
            best = Some((run.len(), run[0]));
        }
    }
    best.map(|(_, id)| id)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn majority_takes_the_most_frequent_and_the_smallest_on_ties() {
        assert_eq!(majority(&[2000, 1, 2000, 1, 0]), Some(1));
        assert_eq!(majority(&[5, 5, 3]), Some(5));
        assert_eq!(majority(&[]), None);
    }
}
