//! DBSCAN (Ester et al. 1996) with scikit-learn's semantics, the paper's
//! clustering of skill-termination scans (§III-A4): a point is a core point
//! when at least `min_samples` points, itself included, lie within Euclidean
//! distance `eps` of it (≤, not <); clusters grow from cores in index order,
//! each one fully before the next, so a border point reachable from two
//! clusters joins the one whose lowest-index core comes first; the rest are
//! noise (−1).
//!
//! Ours rather than linfa-clustering's: linfa's neighbourhood is `< eps` with
//! its linear index and `≤ eps` with its k-d tree, and it brings a second
//! `rand`; the scans are a few hundred points of 270 ranges, where a k-d tree
//! visits nearly every point anyway, so the whole distance matrix is the
//! simple and fast way.

use std::fmt;

/// Why a clustering was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum DbscanError {
    /// `eps` must be a finite number above 0.
    Eps(f64),
    /// `min_samples` must be at least 1.
    MinSamples,
    /// Points of different lengths: the first that differs from point 0.
    Ragged {
        index: usize,
        len: usize,
        expected: usize,
    },
    /// A coordinate that is not finite.
    NotFinite { index: usize, column: usize },
}

impl fmt::Display for DbscanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Eps(e) => write!(f, "--eps must be a finite number above 0, not {e}"),
            Self::MinSamples => write!(f, "--min-samples must be at least 1"),
            Self::Ragged {
                index,
                len,
                expected,
            } => {
                write!(
                    f,
                    "point {index} has {len} values where the first has {expected}"
                )
            }
            Self::NotFinite { index, column } => write!(
                f,
                "point {index} has a value that is not a number in column {column}"
            ),
        }
    }
}

impl std::error::Error for DbscanError {}

/// The points' labels: a cluster number from 0 in order of creation, or −1
/// for noise.
pub fn dbscan(points: &[Vec<f64>], eps: f64, min_samples: usize) -> Result<Vec<i64>, DbscanError> {
    if !(eps.is_finite() && eps > 0.0) {
        return Err(DbscanError::Eps(eps));
    }
    if min_samples == 0 {
        return Err(DbscanError::MinSamples);
    }
    check_points(points)?;
    let neighbours = neighbourhoods(points, eps);
    let core: Vec<bool> = neighbours.iter().map(|n| n.len() >= min_samples).collect();
    let mut labels = vec![-1i64; points.len()];
    let mut next = 0i64;
    let mut stack = Vec::new();
    for start in 0..points.len() {
        if labels[start] != -1 || !core[start] {
            continue;
        }
        labels[start] = next;
        stack.push(start);
        while let Some(p) = stack.pop() {
            // Only a core point's neighbours join through it.
            if !core[p] {
                continue;
            }
            for &q in &neighbours[p] {
                if labels[q] == -1 {
                    labels[q] = next;
                    stack.push(q);
                }
            }
        }
        next += 1;
    }
    Ok(labels)
}

/// Every point's same length and finite values, or the first that is not.
pub fn check_points(points: &[Vec<f64>]) -> Result<(), DbscanError> {
    let expected = points.first().map_or(0, Vec::len);
    for (index, p) in points.iter().enumerate() {
        if p.len() != expected {
            return Err(DbscanError::Ragged {
                index,
                len: p.len(),
                expected,
            });
        }
        if let Some(column) = p.iter().position(|v| !v.is_finite()) {
            return Err(DbscanError::NotFinite { index, column });
        }
    }
    Ok(())
}

/// For each point, the indices (itself included, ascending) within `eps`.
fn neighbourhoods(points: &[Vec<f64>], eps: f64) -> Vec<Vec<usize>> {
    let mut near: Vec<Vec<usize>> = vec![Vec::new(); points.len()];
    for i in 0..points.len() {
        near[i].push(i);
        for j in i + 1..points.len() {
            // The distance itself, not its square: ε² overflows for huge ε.
            if squared_distance(&points[i], &points[j]).sqrt() <= eps {
                near[i].push(j);
                near[j].push(i);
            }
        }
    }
    for n in &mut near {
        n.sort_unstable();
    }
    near
}

pub(crate) fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// DBSCAN from its definition, another way round: the cores'
    /// connected components (union–find), numbered by their lowest core; a
    /// border point takes the lowest-numbered component among its core
    /// neighbours.
    fn reference(points: &[Vec<f64>], eps: f64, min_samples: usize) -> Vec<i64> {
        let n = points.len();
        let near = |i: usize, j: usize| squared_distance(&points[i], &points[j]).sqrt() <= eps;
        let core: Vec<bool> = (0..n)
            .map(|i| (0..n).filter(|&j| near(i, j)).count() >= min_samples)
            .collect();
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(parent: &mut [usize], mut x: usize) -> usize {
            while parent[x] != x {
                x = parent[x];
            }
            x
        }
        for i in 0..n {
            for j in 0..n {
                if core[i] && core[j] && near(i, j) {
                    let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                    parent[a.max(b)] = a.min(b);
                }
            }
        }
        // Components numbered in order of their lowest core.
        let mut number = vec![-1i64; n];
        let mut next = 0;
        let mut labels = vec![-1i64; n];
        for i in (0..n).filter(|&i| core[i]) {
            let root = find(&mut parent, i);
            if number[root] == -1 {
                number[root] = next;
                next += 1;
            }
            labels[i] = number[root];
        }
        for i in (0..n).filter(|&i| !core[i]) {
            labels[i] = (0..n)
                .filter(|&j| core[j] && near(i, j))
                .map(|j| labels[j])
                .min()
                .unwrap_or(-1);
        }
        labels
    }

    #[test]
    fn equals_the_definition_on_random_small_sets() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for trial in 0..300 {
            let n = rng.random_range(1..40);
            let dim = rng.random_range(1..4);
            // Integer coordinates make distances exactly eps happen.
            let points: Vec<Vec<f64>> = (0..n)
                .map(|_| {
                    (0..dim)
                        .map(|_| f64::from(rng.random_range(0..8)))
                        .collect()
                })
                .collect();
            let eps = f64::from(rng.random_range(1..4));
            let min_samples = rng.random_range(1..6);
            assert_eq!(
                dbscan(&points, eps, min_samples).unwrap(),
                reference(&points, eps, min_samples),
                "trial {trial}: eps {eps}, min {min_samples}, {points:?}"
            );
        }
    }

    #[test]
    fn min_samples_counts_the_point_itself_and_eps_is_inclusive() {
        let points = vec![vec![0.0], vec![1.0], vec![5.0]];
        // 0 and 1 are exactly eps apart: each has two points in reach, itself included.
        assert_eq!(dbscan(&points, 1.0, 2).unwrap(), vec![0, 0, -1]);
        assert_eq!(dbscan(&points, 1.0, 3).unwrap(), vec![-1, -1, -1]);
        // With one sample a lone point is its own cluster.
        assert_eq!(dbscan(&points, 1.0, 1).unwrap(), vec![0, 0, 1]);
    }

    #[test]
    fn a_border_point_joins_the_first_cluster_that_reaches_it() {
        // Two dense groups, and between them a point in reach of a core of each but no core itself.
        let a = [0.0, 0.3, 0.6, 1.0];
        let b = [3.0, 3.4, 3.7, 4.0];
        let line = |xs: &[f64]| xs.iter().map(|&x| vec![x]).collect::<Vec<_>>();
        let forward: Vec<f64> = a.iter().chain(&[2.0]).chain(&b).copied().collect();
        assert_eq!(
            dbscan(&line(&forward), 1.0, 4).unwrap(),
            vec![0, 0, 0, 0, 0, 1, 1, 1, 1]
        );
        let backward: Vec<f64> = b.iter().chain(&[2.0]).chain(&a).copied().collect();
        assert_eq!(
            dbscan(&line(&backward), 1.0, 4).unwrap(),
            vec![0, 0, 0, 0, 0, 1, 1, 1, 1]
        );
    }

    #[test]
    fn bad_input_is_named() {
        assert_eq!(dbscan(&[vec![0.0]], 0.0, 2), Err(DbscanError::Eps(0.0)));
        assert!(matches!(
            dbscan(&[vec![0.0]], f64::NAN, 2),
            Err(DbscanError::Eps(_))
        ));
        assert_eq!(dbscan(&[vec![0.0]], 1.0, 0), Err(DbscanError::MinSamples));
        assert_eq!(
            dbscan(&[vec![0.0, 1.0], vec![2.0]], 1.0, 2),
            Err(DbscanError::Ragged {
                index: 1,
                len: 1,
                expected: 2
            })
        );
        assert_eq!(
            dbscan(&[vec![0.0, f64::NAN]], 1.0, 2),
            Err(DbscanError::NotFinite {
                index: 0,
                column: 1
            })
        );
        assert_eq!(
            DbscanError::Eps(-1.0).to_string(),
            "--eps must be a finite number above 0, not -1"
        );
        assert_eq!(dbscan(&[], 1.0, 2).unwrap(), Vec::<i64>::new());
    }
}
