//! Event segmentation across demonstrations (§III-B): segments of
//! different sequences compared with the DTAK (eq. 4) and clustered by
//! kernel k-means on that similarity, so one label names the same motion
//! primitive in every demonstration.

use super::dtak::dtak;
use rand::Rng;

/// A stretch `start..end` of sequence `sequence`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SegmentRef {
    pub sequence: usize,
    pub start: usize,
    pub end: usize,
}

/// τ between every two segments (symmetric, 1 on the diagonal).
pub fn segment_gram(
    sequences: &[Vec<Vec<f64>>],
    segments: &[SegmentRef],
    sigma: f64,
) -> Vec<Vec<f64>> {
    let frames = |s: &SegmentRef| &sequences[s.sequence][s.start..s.end];
    let n = segments.len();
    let mut gram = vec![vec![0.0; n]; n];
    for i in 0..n {
        gram[i][i] = dtak(frames(&segments[i]), frames(&segments[i]), sigma);
        for j in i + 1..n {
            let t = dtak(frames(&segments[i]), frames(&segments[j]), sigma);
            gram[i][j] = t;
            gram[j][i] = t;
        }
    }
    gram
}

/// Squared distances in the kernel's feature space from every point to
/// the mean of each cluster (+∞ for an empty one).
fn distances(gram: &[Vec<f64>], labels: &[usize], k: usize) -> Vec<Vec<f64>> {
    let n = gram.len();
    let mut size = vec![0usize; k];
    for &l in labels {
        size[l] += 1;
    }
    let mut within = vec![0.0; k];
    for i in 0..n {
        for j in 0..n {
            if labels[i] == labels[j] {
                within[labels[i]] += gram[i][j];
            }
        }
    }
    (0..n)
        .map(|i| {
            let mut cross = vec![0.0; k];
            for j in 0..n {
                cross[labels[j]] += gram[i][j];
            }
            (0..k)
                .map(|c| {
                    if size[c] == 0 {
                        return f64::INFINITY;
                    }
                    let m = size[c] as f64;
                    gram[i][i] - 2.0 * cross[c] / m + within[c] / (m * m)
                })
                .collect()
        })
        .collect()
}

/// The kernel k-means energy: Σ_i distance² to its own cluster's mean.
pub fn energy(gram: &[Vec<f64>], labels: &[usize], k: usize) -> f64 {
    distances(gram, labels, k)
        .iter()
        .zip(labels)
        .map(|(d, &l)| d[l])
        .sum()
}

/// Kernel k-means over a Gram matrix: seeds by k-means++ in feature space
/// (from `rng`), then Lloyd steps until no label changes (at most
/// `iterations`). Labels are 0..k (fewer when there are fewer points).
pub fn kernel_kmeans(
    gram: &[Vec<f64>],
    k: usize,
    iterations: usize,
    rng: &mut impl Rng,
) -> Vec<usize> {
    let n = gram.len();
    if n == 0 {
        return Vec::new();
    }
    let k = k.clamp(1, n);
    let pair = |i: usize, j: usize| (gram[i][i] + gram[j][j] - 2.0 * gram[i][j]).max(0.0);
    let mut seeds = vec![rng.random_range(0..n)];
    while seeds.len() < k {
        let weights: Vec<f64> = (0..n)
            .map(|i| {
                seeds
                    .iter()
                    .map(|&s| pair(i, s))
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        let total: f64 = weights.iter().sum();
        let next = if total <= 0.0 {
            (0..n).find(|i| !seeds.contains(i)).unwrap_or(0)
        } else {
            let mut u = rng.random::<f64>() * total;
            let mut pick = n - 1;
            for (i, w) in weights.iter().enumerate() {
                if u < *w {
                    pick = i;
                    break;
                }
                u -= w;
            }
            pick
        };
        seeds.push(next);
    }
    let mut labels: Vec<usize> = (0..n)
        .map(|i| {
            (0..k)
                .min_by(|&a, &b| pair(i, seeds[a]).total_cmp(&pair(i, seeds[b])))
                .unwrap_or(0)
        })
        .collect();
    for _ in 0..iterations {
        let d = distances(gram, &labels, k);
        let next: Vec<usize> = d
            .iter()
            .zip(&labels)
            .map(|(row, &current)| {
                // Stay put on ties, so the energy cannot rise.
                let best = (0..k)
                    .min_by(|&a, &b| row[a].total_cmp(&row[b]))
                    .unwrap_or(current);
                if row[best] < row[current] {
                    best
                } else {
                    current
                }
            })
            .collect();
        if next == labels {
            break;
        }
        labels = next;
    }
    labels
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// Two demonstrations of the same three primitives at different paces.
    fn data() -> (Vec<Vec<Vec<f64>>>, Vec<SegmentRef>, Vec<usize>) {
        let prim = |level: f64, len: usize| -> Vec<Vec<f64>> {
            (0..len)
                .map(|t| vec![level + 0.02 * (t % 3) as f64, 1.0 - level])
                .collect()
        };
        let a: Vec<Vec<f64>> = [prim(0.0, 5), prim(1.0, 8), prim(2.0, 4)].concat();
        let b: Vec<Vec<f64>> = [prim(0.0, 9), prim(1.0, 4), prim(2.0, 7), prim(1.0, 5)].concat();
        let segments = vec![
            SegmentRef {
                sequence: 0,
                start: 0,
                end: 5,
            },
            SegmentRef {
                sequence: 0,
                start: 5,
                end: 13,
            },
            SegmentRef {
                sequence: 0,
                start: 13,
                end: 17,
            },
            SegmentRef {
                sequence: 1,
                start: 0,
                end: 9,
            },
            SegmentRef {
                sequence: 1,
                start: 9,
                end: 13,
            },
            SegmentRef {
                sequence: 1,
                start: 13,
                end: 20,
            },
            SegmentRef {
                sequence: 1,
                start: 20,
                end: 25,
            },
        ];
        (vec![a, b], segments, vec![0, 1, 2, 0, 1, 2, 1])
    }

    #[test]
    fn one_label_names_one_primitive_in_every_demonstration() {
        let (sequences, segments, truth) = data();
        let gram = segment_gram(&sequences, &segments, 0.5);
        for (i, row) in gram.iter().enumerate() {
            assert!((row[i] - 1.0).abs() < 1e-12);
            for (j, value) in row.iter().enumerate() {
                assert_eq!(*value, gram[j][i]);
            }
        }
        for seed in 0..10 {
            let labels = kernel_kmeans(&gram, 3, 50, &mut ChaCha8Rng::seed_from_u64(seed));
            // The same partition as the truth, whatever the label names.
            for i in 0..truth.len() {
                for j in 0..truth.len() {
                    assert_eq!(
                        labels[i] == labels[j],
                        truth[i] == truth[j],
                        "seed {seed}: {labels:?}"
                    );
                }
            }
            let again = kernel_kmeans(&gram, 3, 50, &mut ChaCha8Rng::seed_from_u64(seed));
            assert_eq!(labels, again, "deterministic per seed");
        }
    }

    #[test]
    fn lloyd_steps_do_not_raise_the_energy() {
        let (sequences, segments, _) = data();
        let gram = segment_gram(&sequences, &segments, 2.0);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let start = kernel_kmeans(&gram, 2, 0, &mut rng);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let end = kernel_kmeans(&gram, 2, 50, &mut rng);
        assert!(energy(&gram, &end, 2) <= energy(&gram, &start, 2) + 1e-12);
    }
}
