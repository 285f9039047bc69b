//! The documented stand-in used to calibrate the simulator's noise against
//! the paper's observation (about 30 clusters from 18 statuses over 36
//! training demonstrations). Not the learner: it only fixes how hard the
//! simulated vision is, with a plain distance instead of a learned
//! similarity. See the module doc of [`super`] for the numbers.

use super::{ClothDataset, ClothDemonstration};

/// Per-feature mean and standard deviation, for z-scoring.
#[derive(Debug, Clone, PartialEq)]
pub struct Standardizer {
    pub mean: Vec<f64>,
    pub sd: Vec<f64>,
}

impl Standardizer {
    /// Fitted on every state of `set`.
    pub fn fit(set: &[ClothDemonstration]) -> Standardizer {
        let dim = set.first().map_or(0, |d| d.states.dim);
        let rows: Vec<&[f32]> = set
            .iter()
            .flat_map(|d| (0..d.states.len()).map(move |i| d.states.row(i)))
            .collect();
        let n = rows.len().max(1) as f64;
        let mean: Vec<f64> = (0..dim)
            .map(|j| rows.iter().map(|r| r[j] as f64).sum::<f64>() / n)
            .collect();
        let sd = (0..dim)
            .map(|j| {
                let v = rows
                    .iter()
                    .map(|r| (r[j] as f64 - mean[j]).powi(2))
                    .sum::<f64>()
                    / n;
                v.sqrt().max(1e-9)
            })
            .collect();
        Standardizer { mean, sd }
    }

    pub fn apply(&self, row: &[f32]) -> Vec<f64> {
        row.iter()
            .enumerate()
            .map(|(j, &x)| (x as f64 - self.mean[j]) / self.sd[j])
            .collect()
    }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The `quantile` (0..1) of the distances between all pairs of states of
/// `set` that share a true status (spurious states share none).
pub fn same_status_threshold(set: &[ClothDemonstration], z: &Standardizer, quantile: f64) -> f64 {
    let states: Vec<(usize, Vec<f64>)> = set
        .iter()
        .flat_map(|d| {
            (0..d.states.len()).map(move |i| (d.true_status[i], z.apply(d.states.row(i))))
        })
        .collect();
    let mut ds = Vec::new();
    for (i, a) in states.iter().enumerate() {
        for b in &states[i + 1..] {
            if a.0 == b.0 && a.0 != super::SPURIOUS {
                ds.push(distance(&a.1, &b.1));
            }
        }
    }
    if ds.is_empty() {
        return 0.0;
    }
    ds.sort_by(f64::total_cmp);
    let k = ((ds.len() - 1) as f64 * quantile).round() as usize;
    ds[k]
}

/// Greedy clustering in the manner of Ng & Cardie (2002): each state, in
/// order, joins the cluster of its nearest earlier state when that distance
/// is below `tau`, else starts a new cluster. Returns the cluster per state.
pub fn greedy_cluster(states: &[Vec<f64>], tau: f64) -> Vec<usize> {
    let mut cluster = Vec::with_capacity(states.len());
    let mut next = 0;
    for (i, s) in states.iter().enumerate() {
        let nearest = (0..i)
            .map(|j| (distance(s, &states[j]), j))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match nearest {
            Some((d, j)) if d < tau => cluster.push(cluster[j]),
            _ => {
                cluster.push(next);
                next += 1;
            }
        }
    }
    cluster
}

/// The number of clusters over the training demonstrations of each of
/// `folds` folds (fold f tests the f-th consecutive block of the main set).
pub fn fold_cluster_counts(data: &ClothDataset, folds: usize) -> Vec<usize> {
    let z = Standardizer::fit(&data.similarity_set);
    let tau = same_status_threshold(&data.similarity_set, &z, 0.9);
    let n = data.demonstrations.len();
    (0..folds)
        .map(|f| {
            let (lo, hi) = (f * n / folds, (f + 1) * n / folds);
            let states: Vec<Vec<f64>> = data
                .demonstrations
                .iter()
                .enumerate()
                .filter(|(i, _)| *i < lo || *i >= hi)
                .flat_map(|(_, d)| (0..d.states.len()).map(move |i| d.states.row(i)))
                .map(|r| z.apply(r))
                .collect();
            let c = greedy_cluster(&states, tau);
            c.iter().max().map_or(0, |m| m + 1)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greedy_clustering_separates_far_groups_and_joins_near_ones() {
        let s = vec![
            vec![0.0, 0.0],
            vec![10.0, 0.0],
            vec![0.1, 0.0],
            vec![10.0, 0.2],
            vec![5.0, 5.0],
        ];
        assert_eq!(greedy_cluster(&s, 1.0), vec![0, 1, 0, 1, 2]);
    }
}
