//! The paper's merge of one skill's symbols (§III-A5): two clusters whose
//! classifiers each accept more than 85 % of the other's training points
//! are one symbol. The authors merged by hand (design note §3); here the
//! pair that overlaps most is merged, its classifier refitted on the union,
//! and the test repeated until no pair passes.

use super::one_class_svm::{OneClassSvm, SvmError, SvmSettings};

/// The paper's threshold: each classifier accepts more than this share of
/// the other's points.
pub const MERGE_ACCEPTANCE: f64 = 0.85;

/// One symbol after merging: the clusters it came from (indices into the
/// input, ascending), its points, and its classifier.
#[derive(Debug, Clone)]
pub struct MergedSymbol {
    pub clusters: Vec<usize>,
    pub points: Vec<Vec<f64>>,
    pub classifier: OneClassSvm,
}

/// Merges a skill's clusters (each a list of points) while some pair
/// passes the test at `threshold`; the symbols come back in the order of
/// their first cluster.
pub fn merge_symbols(
    clusters: Vec<Vec<Vec<f64>>>,
    settings: &SvmSettings,
    threshold: f64,
) -> Result<Vec<MergedSymbol>, SvmError> {
    let mut symbols = clusters
        .into_iter()
        .enumerate()
        .map(|(i, points)| {
            Ok(MergedSymbol {
                clusters: vec![i],
                classifier: settings.fit(&points)?,
                points,
            })
        })
        .collect::<Result<Vec<_>, SvmError>>()?;
    loop {
        let mut best: Option<(usize, usize, f64)> = None;
        for a in 0..symbols.len() {
            for b in a + 1..symbols.len() {
                let overlap = symbols[a]
                    .classifier
                    .acceptance(&symbols[b].points)
                    .min(symbols[b].classifier.acceptance(&symbols[a].points));
                if overlap > threshold && best.is_none_or(|(_, _, o)| overlap > o) {
                    best = Some((a, b, overlap));
                }
            }
        }
        let Some((a, b, _)) = best else { break };
        let gone = symbols.remove(b);
        let kept = &mut symbols[a];
        kept.clusters.extend(gone.clusters);
        kept.clusters.sort_unstable();
        kept.points.extend(gone.points);
        kept.classifier = settings.fit(&kept.points)?;
    }
    Ok(symbols)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbols::one_class_svm::{Gamma, KernelKind};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn blob(rng: &mut ChaCha8Rng, n: usize, centre: [f64; 2], spread: f64) -> Vec<Vec<f64>> {
        crate::symbols::one_class_svm::tests::blob(rng, n, &centre, spread)
    }

    // A wide kernel for these blobs, so a classifier's region is smooth and two samples of a blob overlap well.
    const RBF: SvmSettings = SvmSettings {
        kernel: KernelKind::Rbf,
        nu: 0.05,
        gamma: Gamma::Value(0.1),
        coef0: 0.0,
    };

    #[test]
    fn overlapping_clusters_merge_and_a_distant_one_stays() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        // Two samples of one region, and one far off.
        let clusters = vec![
            blob(&mut rng, 200, [0.0, 0.0], 3.0),
            blob(&mut rng, 200, [10.0, 10.0], 3.0),
            blob(&mut rng, 200, [0.2, 0.1], 3.0),
        ];
        let merged = merge_symbols(clusters, &RBF, MERGE_ACCEPTANCE).unwrap();
        let groups: Vec<Vec<usize>> = merged.iter().map(|m| m.clusters.clone()).collect();
        assert_eq!(groups, vec![vec![0, 2], vec![1]]);
        assert_eq!(merged[0].points.len(), 400);
        // The refitted classifier accepts most of both.
        assert!(merged[0].classifier.acceptance(&merged[0].points) > 0.9);
    }

    #[test]
    fn one_sided_overlap_does_not_merge() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        // A small cluster inside a large one: the large classifier accepts the
        // small cluster, the small one rejects most of the large.
        let clusters = vec![
            blob(&mut rng, 200, [0.0, 0.0], 12.0),
            blob(&mut rng, 200, [0.0, 0.0], 1.0),
        ];
        let wide = RBF.fit(&clusters[0]).unwrap();
        let narrow = RBF.fit(&clusters[1]).unwrap();
        assert!(wide.acceptance(&clusters[1]) > MERGE_ACCEPTANCE);
        assert!(narrow.acceptance(&clusters[0]) < MERGE_ACCEPTANCE);
        let merged = merge_symbols(clusters, &RBF, MERGE_ACCEPTANCE).unwrap();
        assert_eq!(merged.len(), 2);
    }

    #[test]
    fn merging_repeats_until_no_pair_passes() {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        // Three samples of one region become one symbol in two merges.
        let clusters: Vec<_> = (0..3)
            .map(|_| blob(&mut rng, 200, [5.0, 5.0], 3.0))
            .collect();
        let merged = merge_symbols(clusters, &RBF, MERGE_ACCEPTANCE).unwrap();
        assert_eq!(merged.len(), 1);
        assert_eq!(merged[0].clusters, vec![0, 1, 2]);
        // Just above the best pair's overlap, nothing merges; just below, that pair does.
        let clusters: Vec<_> = (0..2)
            .map(|_| blob(&mut rng, 200, [5.0, 5.0], 3.0))
            .collect();
        let (a, b) = (
            RBF.fit(&clusters[0]).unwrap(),
            RBF.fit(&clusters[1]).unwrap(),
        );
        let overlap = a.acceptance(&clusters[1]).min(b.acceptance(&clusters[0]));
        assert!(overlap < 1.0);
        assert_eq!(
            merge_symbols(clusters.clone(), &RBF, overlap + 1e-9)
                .unwrap()
                .len(),
            2
        );
        assert_eq!(
            merge_symbols(clusters, &RBF, overlap - 1e-9).unwrap().len(),
            1
        );
    }
}
