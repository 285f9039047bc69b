//! Ward's agglomerative clustering of frames (the tactile-glove paper's
//! first step, §III-A, eq. 1: merge the two clusters whose union raises the
//! within-cluster sum of squares least, Δ(A, B) = n_A n_B / (n_A + n_B) ‖m_A − m_B‖²),
//! with kodama doing the merging in scipy's conventions, and the tree cut
//! into k clusters for the initial labels.
//!
//! The pairwise distances of all frames are held at once: n(n − 1)/2 numbers
//! (12.5 million, 100 MB, for 5,000 frames).

/// One merge, as scipy's `linkage` reports it: clusters `a` < `b` (frames
/// are 0..n, the cluster made by merge i is n + i), the Ward distance and
/// the size of the union.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Merge {
    pub a: usize,
    pub b: usize,
    pub distance: f64,
    pub size: usize,
}

/// Ward's merges of `points` (each a feature vector of the same length).
pub fn ward(points: &[Vec<f64>]) -> Vec<Merge> {
    let n = points.len();
    if n < 2 {
        return Vec::new();
    }
    let mut condensed = Vec::with_capacity(n * (n - 1) / 2);
    for i in 0..n {
        for j in i + 1..n {
            let d2: f64 = points[i]
                .iter()
                .zip(&points[j])
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            condensed.push(d2.sqrt());
        }
    }
    let dendrogram = kodama::linkage(&mut condensed, n, kodama::Method::Ward);
    dendrogram
        .steps()
        .iter()
        .map(|s| Merge {
            a: s.cluster1.min(s.cluster2),
            b: s.cluster1.max(s.cluster2),
            distance: s.dissimilarity,
            size: s.size,
        })
        .collect()
}

/// The clusters left after all but the last k − 1 merges, as a label per
/// point (0..k, numbered in the order the points first show them).
pub fn cut(merges: &[Merge], n: usize, k: usize) -> Vec<usize> {
    let k = k.clamp(1, n.max(1));
    // Union–find over the merges that are kept.
    let mut parent: Vec<usize> = (0..n + merges.len()).collect();
    fn root(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    for (i, m) in merges.iter().take(n.saturating_sub(k)).enumerate() {
        let made = n + i;
        let (ra, rb) = (root(&mut parent, m.a), root(&mut parent, m.b));
        parent[ra] = made;
        parent[rb] = made;
    }
    let mut names = std::collections::HashMap::new();
    (0..n)
        .map(|p| {
            let r = root(&mut parent, p);
            let next = names.len();
            *names.entry(r).or_insert(next)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three loose groups and a point between them.
    const POINTS: [[f64; 3]; 12] = [
        [0.0, 0.1, 0.2],
        [0.25, 0.0, 0.1],
        [0.1, 0.3, 0.0],
        [0.3, 0.2, 0.4],
        [2.0, 2.1, 1.9],
        [2.2, 1.8, 2.0],
        [1.9, 2.0, 2.3],
        [2.4, 2.2, 2.1],
        [4.0, 0.1, 1.0],
        [4.2, 0.3, 0.8],
        [3.9, 0.0, 1.2],
        [1.0, 1.0, 1.0],
    ];

    /// `scipy.cluster.hierarchy.linkage(POINTS, 'ward')`, scipy 1.17.1.
    const SCIPY: [(usize, usize, f64, usize); 11] = [
        (8, 10, 0.2449489742783178, 2),
        (0, 1, 0.2872281323269015, 2),
        (2, 13, 0.33788558221188814, 3),
        (4, 5, 0.3741657386773943, 2),
        (3, 14, 0.4382731264101569, 4),
        (6, 15, 0.46904157598234286, 3),
        (7, 17, 0.5338539126015656, 4),
        (9, 12, 0.5354126134736338, 3),
        (11, 16, 1.835006811976457, 5),
        (18, 19, 5.358815611859095, 7),
        (20, 21, 7.345861322637977, 12),
    ];

    #[test]
    fn merges_match_scipys() {
        let points: Vec<Vec<f64>> = POINTS.iter().map(|p| p.to_vec()).collect();
        let merges = ward(&points);
        assert_eq!(merges.len(), SCIPY.len());
        for (m, &(a, b, d, size)) in merges.iter().zip(&SCIPY) {
            assert_eq!((m.a, m.b, m.size), (a, b, size), "{m:?}");
            assert!((m.distance - d).abs() < 1e-9, "{} vs {d}", m.distance);
        }
        // scipy's fcluster(Z, 3, 'maxclust'): [1 1 1 1 2 2 2 2 3 3 3 1].
        assert_eq!(cut(&merges, 12, 3), [0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 0]);
        assert_eq!(cut(&merges, 12, 1), [0; 12]);
        assert_eq!(cut(&merges, 12, 12), (0..12).collect::<Vec<_>>());
    }
}
