//! From per-row skill labels to skill segments, and change points scored
//! against a truth. The paper drops latent skills shorter than half a
//! second, which are course corrections (§IV-B); as in the authors' code
//! (design note §1), a dropped stretch joins the segment after it (the last
//! one joins the one before).

/// Rows [start, end) of one skill.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Span {
    pub start: usize,
    pub end: usize,
    pub label: usize,
}

impl Span {
    pub fn len(&self) -> usize {
        self.end - self.start
    }

    pub fn is_empty(&self) -> bool {
        self.end == self.start
    }
}

/// The runs of equal labels.
pub fn runs(labels: &[usize]) -> Vec<Span> {
    let mut out: Vec<Span> = Vec::new();
    for (i, &label) in labels.iter().enumerate() {
        match out.last_mut() {
            Some(last) if last.label == label => last.end = i + 1,
            _ => out.push(Span {
                start: i,
                end: i + 1,
                label,
            }),
        }
    }
    out
}

/// The runs after every run shorter than `min_rows` has joined its
/// neighbour: the following one, or for the short runs at the end, the
/// last long run before them. No segment but a lone one is shorter.
pub fn segments(labels: &[usize], min_rows: usize) -> Vec<Span> {
    let mut spans = runs(labels);
    // The short runs after the last long one join it (there is no segment after them);
    // with no long run at all, everything joins the last run.
    let last_long = spans
        .iter()
        .rposition(|s| s.len() >= min_rows)
        .unwrap_or(spans.len().saturating_sub(1));
    if let Some(label) = spans.get(last_long).map(|s| s.label) {
        for s in &mut spans[last_long..] {
            s.label = label;
        }
    }
    // Right to left, so a short run takes the label its follower ends up with.
    for i in (0..last_long).rev() {
        if spans[i].len() < min_rows {
            spans[i].label = spans[i + 1].label;
        }
    }
    let mut merged: Vec<Span> = Vec::new();
    for s in spans {
        match merged.last_mut() {
            Some(last) if last.label == s.label => last.end = s.end,
            _ => merged.push(s),
        }
    }
    merged
}

/// Where segments meet: each segment's start but the first.
pub fn change_points(spans: &[Span]) -> Vec<usize> {
    spans.iter().skip(1).map(|s| s.start).collect()
}

/// Precision, recall and F1 of `predicted` change points against `truth`:
/// each true point matches at most one predicted point within `tolerance`
/// rows, nearest first. With no points on either side, all three are 1.
pub fn change_point_scores(
    truth: &[usize],
    predicted: &[usize],
    tolerance: usize,
) -> (f64, f64, f64) {
    let (matched, t, p) = change_point_matches(truth, predicted, tolerance);
    scores(matched, t, p)
}

/// The matches, and the numbers of true and predicted points, to pool over sequences.
pub fn change_point_matches(
    truth: &[usize],
    predicted: &[usize],
    tolerance: usize,
) -> (usize, usize, usize) {
    let mut pairs: Vec<(usize, usize, usize)> = Vec::new();
    for (i, &a) in truth.iter().enumerate() {
        for (j, &b) in predicted.iter().enumerate() {
            let gap = a.abs_diff(b);
            if gap <= tolerance {
                pairs.push((gap, i, j));
            }
        }
    }
    pairs.sort_unstable();
    let (mut used_t, mut used_p) = (vec![false; truth.len()], vec![false; predicted.len()]);
    let mut matched = 0;
    for (_, i, j) in pairs {
        if !used_t[i] && !used_p[j] {
            used_t[i] = true;
            used_p[j] = true;
            matched += 1;
        }
    }
    (matched, truth.len(), predicted.len())
}

/// Precision, recall and F1 from pooled counts.
pub fn scores(matched: usize, truth: usize, predicted: usize) -> (f64, f64, f64) {
    let precision = if predicted == 0 {
        if truth == 0 { 1.0 } else { 0.0 }
    } else {
        matched as f64 / predicted as f64
    };
    let recall = if truth == 0 {
        1.0
    } else {
        matched as f64 / truth as f64
    };
    let f1 = if precision + recall == 0.0 {
        0.0
    } else {
        2.0 * precision * recall / (precision + recall)
    };
    (precision, recall, f1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_runs_join_the_following_segment() {
        // 0×10, 1×2, 2×3, 0×10, 1×2: with at least 5 rows, the 1s and 2 join the 0 after them,
        // and the last short run joins the one before.
        let labels: Vec<usize> =
            [vec![0; 10], vec![1; 2], vec![2; 3], vec![0; 10], vec![1; 2]].concat();
        assert_eq!(
            segments(&labels, 5),
            vec![Span {
                start: 0,
                end: 27,
                label: 0
            }]
        );
        let labels: Vec<usize> = [vec![0; 10], vec![1; 2], vec![2; 8]].concat();
        assert_eq!(
            segments(&labels, 5),
            vec![
                Span {
                    start: 0,
                    end: 10,
                    label: 0
                },
                Span {
                    start: 10,
                    end: 20,
                    label: 2
                }
            ]
        );
        assert_eq!(change_points(&segments(&labels, 5)), vec![10]);
        assert_eq!(segments(&[], 5), vec![]);
        // Two short runs at the end both join the long run before them.
        let labels: Vec<usize> = [vec![0; 30], vec![1; 5], vec![2; 5]].concat();
        assert_eq!(
            segments(&labels, 23),
            vec![Span {
                start: 0,
                end: 40,
                label: 0
            }]
        );
        // Nothing long: one segment, the last run's label.
        assert_eq!(
            segments(&[3, 3, 4, 5], 23),
            vec![Span {
                start: 0,
                end: 4,
                label: 5
            }]
        );
        // Every segment of random labels but a lone one is at least min_rows long.
        let mut x: u64 = 7;
        for _ in 0..200 {
            let labels: Vec<usize> = (0..120)
                .map(|_| {
                    x = x
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    // Runs: keep the label most of the time.
                    (x >> 60) as usize % 3
                })
                .collect();
            let spans = segments(&labels, 10);
            assert_eq!(spans.iter().map(Span::len).sum::<usize>(), 120);
            if spans.len() > 1 {
                assert!(spans.iter().all(|s| s.len() >= 10), "{spans:?}");
            }
        }
    }

    #[test]
    fn change_points_match_one_to_one_within_the_tolerance() {
        assert_eq!(
            change_point_matches(&[100, 200], &[103, 104, 260], 5),
            (1, 2, 3)
        );
        let (p, r, f) = change_point_scores(&[100, 200], &[98, 205], 5);
        assert_eq!((p, r, f), (1.0, 1.0, 1.0));
        let (p, r, _) = change_point_scores(&[100], &[], 5);
        assert_eq!((p, r), (0.0, 0.0));
        assert_eq!(change_point_scores(&[], &[], 5), (1.0, 1.0, 1.0));
    }
}
