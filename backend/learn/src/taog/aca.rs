//! Aligned Cluster Analysis (Zhou, De la Torre & Hodgins), as the
//! tactile-glove paper uses it (§III-A, eqs. 2–3): kernel k-means over the
//! segments of one sequence under the DTAK, solved by coordinate descent.
//! With the clusters fixed — each an implicit centre spanned by its member
//! segments — the best segmentation comes from dynamic programming over
//! segment ends with a maximum segment length n_max:
//!
//! J(v) = min_{v − n_max < i ≤ v} [ J(i − 1) + min_c dist²(X_[i, v], z_c) ],
//! dist²(S, z_c) = τ(S, S) − (2/m_c) Σ_{j∈c} τ(S, R_j) + (1/m_c²) Σ_{j,l∈c} τ(R_j, R_l),
//!
//! and τ(S, S) = 1. For a fixed start i the DTAK of X_[i, v] against a
//! member R_j grows one row per frame added, so all ends cost one table.

use super::dtak::{dtak_with, frame_kernel};
use crate::Interrupt;

/// A stretch `start..end` (frames, end exclusive) with a cluster label.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Segment {
    pub start: usize,
    pub end: usize,
    pub label: usize,
}

/// Settings of [`aca`].
#[derive(Debug, Clone, PartialEq)]
pub struct AcaConfig {
    /// Clusters (default 5, the paper's k).
    pub k: usize,
    /// The longest segment, in frames (default 200, the paper's n_max).
    pub n_max: usize,
    /// The DTAK's frame-kernel bandwidth (default 1; scale the features to it).
    pub sigma: f64,
    /// Coordinate-descent rounds at most (default 20).
    pub iterations: usize,
    /// Checked before every round; stopping keeps the segmentation so far.
    pub interrupt: Interrupt,
}

impl Default for AcaConfig {
    fn default() -> Self {
        AcaConfig {
            k: 5,
            n_max: 200,
            sigma: 1.0,
            iterations: 20,
            interrupt: Interrupt::never(),
        }
    }
}

/// The frame kernel between every two frames of `x` (what [`segment`]
/// takes; public for the benches that time `segment` on its own).
pub fn kernel_matrix(x: &[Vec<f64>], sigma: f64) -> Vec<Vec<f64>> {
    (0..x.len())
        .map(|i| {
            (0..x.len())
                .map(|j| frame_kernel(&x[i], &x[j], sigma))
                .collect()
        })
        .collect()
}

/// The clusters' constant terms (1/m_c²) Σ τ(R_j, R_l) and sizes m_c.
fn centres(kernel: &[Vec<f64>], members: &[Segment], k: usize) -> (Vec<f64>, Vec<usize>) {
    let mut sizes = vec![0; k];
    let mut within = vec![0.0; k];
    for a in members {
        sizes[a.label] += 1;
        for b in members.iter().filter(|b| b.label == a.label) {
            within[a.label] += dtak_with(a.end - a.start, b.end - b.start, |i, j| {
                kernel[a.start + i][b.start + j]
            });
        }
    }
    let constant = within
        .iter()
        .zip(&sizes)
        .map(|(w, &m)| if m > 0 { w / (m * m) as f64 } else { 0.0 })
        .collect();
    (constant, sizes)
}

/// dist²(X_[i, v], z_c) for every end v in `i + 1 ..= i + n_max` (as
/// `out[v - i - 1][c]`), empty clusters at +∞.
fn distances_from(
    kernel: &[Vec<f64>],
    members: &[Segment],
    constant: &[f64],
    sizes: &[usize],
    i: usize,
    n_max: usize,
) -> Vec<Vec<f64>> {
    let n = kernel.len();
    let ends = n_max.min(n - i);
    let k = sizes.len();
    let mut sums = vec![vec![0.0; k]; ends];
    for r in members {
        let m = r.end - r.start;
        // u over R's frames for the segment grown one frame at a time.
        let mut row = vec![f64::NEG_INFINITY; m];
        for (len, sum) in sums.iter_mut().enumerate() {
            let f = i + len;
            let mut next = vec![f64::NEG_INFINITY; m];
            for j in 0..m {
                let kij = kernel[f][r.start + j];
                next[j] = if len == 0 && j == 0 {
                    2.0 * kij
                } else {
                    let up = if len > 0 {
                        row[j] + kij
                    } else {
                        f64::NEG_INFINITY
                    };
                    let diagonal = if len > 0 && j > 0 {
                        row[j - 1] + 2.0 * kij
                    } else {
                        f64::NEG_INFINITY
                    };
                    let left = if j > 0 {
                        next[j - 1] + kij
                    } else {
                        f64::NEG_INFINITY
                    };
                    up.max(diagonal).max(left)
                };
            }
            row = next;
            sum[r.label] += row[m - 1] / (len + 1 + m) as f64;
        }
    }
    sums.into_iter()
        .map(|s| {
            (0..k)
                .map(|c| {
                    if sizes[c] == 0 {
                        f64::INFINITY
                    } else {
                        1.0 - 2.0 * s[c] / sizes[c] as f64 + constant[c]
                    }
                })
                .collect()
        })
        .collect()
}

/// Eq. 3: the segmentation of the sequence (given by its frame kernel)
/// with the least total distance to the clusters that `members` span,
/// each segment labelled with its nearest cluster; and that energy.
pub fn segment(
    kernel: &[Vec<f64>],
    members: &[Segment],
    k: usize,
    n_max: usize,
) -> (Vec<Segment>, f64) {
    let n = kernel.len();
    if n == 0 {
        return (Vec::new(), 0.0);
    }
    let (constant, sizes) = centres(kernel, members, k);
    // best[v] = J over frames 0..v; from[v] = (start, label) of the last segment.
    let mut best = vec![f64::INFINITY; n + 1];
    let mut from = vec![(0usize, 0usize); n + 1];
    best[0] = 0.0;
    for i in 0..n {
        if best[i] == f64::INFINITY {
            continue;
        }
        let d = distances_from(kernel, members, &constant, &sizes, i, n_max.max(1));
        for (len, row) in d.iter().enumerate() {
            let (label, cost) = row
                .iter()
                .copied()
                .enumerate()
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("at least one cluster");
            let v = i + len + 1;
            if best[i] + cost < best[v] {
                best[v] = best[i] + cost;
                from[v] = (i, label);
            }
        }
    }
    let mut out = Vec::new();
    let mut v = n;
    while v > 0 {
        let (start, label) = from[v];
        out.push(Segment {
            start,
            end: v,
            label,
        });
        v = start;
    }
    out.reverse();
    (out, best[n])
}

/// Runs of equal labels as segments, cut at `n_max` frames.
pub fn runs(labels: &[usize], n_max: usize) -> Vec<Segment> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=labels.len() {
        if i == labels.len() || labels[i] != labels[start] || i - start == n_max.max(1) {
            out.push(Segment {
                start,
                end: i,
                label: labels[start],
            });
            start = i;
        }
    }
    out
}

/// ACA from a per-frame labelling (e.g. Ward's clusters): alternate the
/// DP segmentation against the current clusters and relabelling, until the
/// energy stops falling. Returns the segments and the energy after each round.
pub fn aca(x: &[Vec<f64>], initial: &[usize], config: &AcaConfig) -> (Vec<Segment>, Vec<f64>) {
    let kernel = kernel_matrix(x, config.sigma);
    let k = config.k.max(1);
    let mut current: Vec<Segment> = runs(initial, config.n_max)
        .into_iter()
        .map(|s| Segment {
            label: s.label.min(k - 1),
            ..s
        })
        .collect();
    let mut energies = Vec::new();
    for round in 0..config.iterations.max(1) {
        if round > 0 && config.interrupt.stop() {
            break;
        }
        let (next, energy) = segment(&kernel, &current, k, config.n_max);
        let stalled = energies.last().is_some_and(|&e: &f64| energy >= e - 1e-12);
        energies.push(energy);
        if stalled {
            break;
        }
        current = next;
    }
    (current, energies)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every way to cut `n` frames into segments of at most `n_max`.
    fn segmentations(n: usize, n_max: usize) -> Vec<Vec<(usize, usize)>> {
        if n == 0 {
            return vec![Vec::new()];
        }
        let mut out = Vec::new();
        for len in 1..=n_max.min(n) {
            for mut rest in segmentations(n - len, n_max) {
                for s in &mut rest {
                    s.0 += len;
                    s.1 += len;
                }
                let mut all = vec![(0, len)];
                all.extend(rest);
                out.push(all);
            }
        }
        out
    }

    fn distance(kernel: &[Vec<f64>], members: &[Segment], k: usize, s: (usize, usize)) -> f64 {
        let tau = |a: (usize, usize), b: (usize, usize)| {
            dtak_with(a.1 - a.0, b.1 - b.0, |i, j| kernel[a.0 + i][b.0 + j])
        };
        (0..k)
            .map(|c| {
                let in_c: Vec<&Segment> = members.iter().filter(|m| m.label == c).collect();
                if in_c.is_empty() {
                    return f64::INFINITY;
                }
                let m = in_c.len() as f64;
                let cross: f64 = in_c.iter().map(|r| tau(s, (r.start, r.end))).sum();
                let within: f64 = in_c
                    .iter()
                    .flat_map(|a| {
                        in_c.iter()
                            .map(move |b| ((a.start, a.end), (b.start, b.end)))
                    })
                    .map(|(a, b)| tau(a, b))
                    .sum();
                tau(s, s) - 2.0 * cross / m + within / (m * m)
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn the_dp_finds_the_optimum_of_eq_2() {
        let x: Vec<Vec<f64>> = [0.0, 0.1, 0.0, 1.0, 1.1, 0.9, 0.2, 0.0]
            .iter()
            .map(|&v| vec![v, 1.0 - v])
            .collect();
        let kernel = kernel_matrix(&x, 0.5);
        for (members, n_max) in [
            (runs(&[0, 0, 0, 1, 1, 1, 0, 0], 8), 3),
            (runs(&[0, 1, 1, 1, 2, 2, 0, 0], 8), 4),
            (runs(&[1, 1, 0, 0, 0, 0, 1, 1], 2), 2),
        ] {
            let k = members.iter().map(|s| s.label).max().unwrap() + 1;
            let (found, energy) = segment(&kernel, &members, k, n_max);
            let brute = segmentations(x.len(), n_max)
                .into_iter()
                .map(|cut| {
                    cut.iter()
                        .map(|&s| distance(&kernel, &members, k, s))
                        .sum::<f64>()
                })
                .fold(f64::INFINITY, f64::min);
            assert!((energy - brute).abs() < 1e-9, "{energy} vs {brute}");
            let again: f64 = found
                .iter()
                .map(|s| distance(&kernel, &members, k, (s.start, s.end)))
                .sum();
            assert!((again - energy).abs() < 1e-9);
            assert!(found.iter().all(|s| s.end - s.start <= n_max));
            assert_eq!(found.last().unwrap().end, x.len());
        }
    }

    #[test]
    fn coordinate_descent_never_raises_the_energy() {
        let x: Vec<Vec<f64>> = (0..40)
            .map(|t| {
                let phase = (t / 10) % 2;
                vec![phase as f64 + 0.05 * ((t * 7 % 5) as f64), 0.3]
            })
            .collect();
        let noisy: Vec<usize> = (0..40)
            .map(|t| if t % 7 == 0 { 1 } else { (t / 10) % 2 })
            .collect();
        let config = AcaConfig {
            k: 2,
            n_max: 12,
            sigma: 0.5,
            iterations: 10,
            ..AcaConfig::default()
        };
        let (segments, energies) = aca(&x, &noisy, &config);
        assert!(
            energies.windows(2).all(|w| w[1] <= w[0] + 1e-9),
            "{energies:?}"
        );
        // The noise frames are absorbed: segments follow the two phases.
        assert!(segments.len() <= 8, "{segments:?}");
    }
}
