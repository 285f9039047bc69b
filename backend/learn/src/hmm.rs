//! Discrete hidden Markov models: the scaled forward algorithm and
//! Baum–Welch re-estimation over several observation sequences.
//!
//! The SCFG paper (§III-C) learns two general HMMs, "approaching" and
//! "moving away from", on the sign of the change of a distance ({-, +, 0});
//! the box-study detectors (`taskstudio_datasets::boxes`) train them with
//! [`DiscreteHmm::baum_welch`] and score windows of signs with
//! [`DiscreteHmm::log_likelihood`].
//!
//! Both run on scaled forward (and backward) variables, Rabiner's (1989,
//! §V.A) scheme: at every step the forward vector is divided by its sum
//! `c_t`, so it stays a distribution however long the sequence, and
//! `ln P(O) = Σ_t ln c_t`. Long sequences therefore never underflow.
//!
//! Probabilities are never floored. Baum–Welch keeps a zero parameter at
//! zero, so a sequence the starting point cannot produce stays impossible:
//! such sequences (and empty ones) are left out of the re-estimation and
//! of the reported sums, and a caller that wants every sequence counted
//! draws a starting point with no zeros. Where a state is never visited in
//! the data, its rows keep their old values (any value maximises the
//! expected log-likelihood there), which keeps the iteration monotone.
//!
//! Pure: the starting parameters come in as arguments (the caller draws
//! them from its seeded RNG); nothing here is random.

use serde::{Deserialize, Serialize};

/// How far a probability row may sum from 1 and still be accepted.
pub const ROW_TOLERANCE: f64 = 1e-6;

/// A discrete HMM with `N` states and `M` symbols.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiscreteHmm {
    /// `π_i`: the probability of starting in state `i` (length `N`).
    pub initial: Vec<f64>,
    /// `a_ij`: the probability of moving from state `i` to `j` (`N × N`).
    pub transition: Vec<Vec<f64>>,
    /// `b_i(k)`: the probability that state `i` emits symbol `k` (`N × M`).
    pub emission: Vec<Vec<f64>>,
}

/// Checks that `row` is a probability distribution, naming it in the error.
fn check_row(name: &str, row: &[f64]) -> Result<(), String> {
    for (k, &p) in row.iter().enumerate() {
        if !p.is_finite() {
            return Err(format!("{name}[{k}] is {p}, not a finite number"));
        }
        if p < 0.0 {
            return Err(format!("{name}[{k}] is {p}, below 0"));
        }
    }
    let sum: f64 = row.iter().sum();
    if (sum - 1.0).abs() > ROW_TOLERANCE {
        return Err(format!("{name} sums to {sum}, not 1"));
    }
    Ok(())
}

/// The expected counts of one E-step, summed over sequences.
struct Counts {
    initial: Vec<f64>,
    transition: Vec<Vec<f64>>,
    emission: Vec<Vec<f64>>,
    /// Sequences that took part (possible and non-empty).
    sequences: usize,
    log_likelihood: f64,
}

impl DiscreteHmm {
    /// A model from its parameters: `initial` has one entry per state,
    /// `transition` is states × states, `emission` is states × symbols
    /// (at least one of each); every row must be a distribution (finite,
    /// non-negative, summing to 1 within [`ROW_TOLERANCE`]).
    pub fn new(
        initial: Vec<f64>,
        transition: Vec<Vec<f64>>,
        emission: Vec<Vec<f64>>,
    ) -> Result<Self, String> {
        let n = initial.len();
        if n == 0 {
            return Err("an HMM needs at least one state: initial is empty".into());
        }
        check_row("initial", &initial)?;
        if transition.len() != n {
            return Err(format!(
                "transition has {} rows, but initial names {n} states",
                transition.len()
            ));
        }
        for (i, row) in transition.iter().enumerate() {
            if row.len() != n {
                return Err(format!(
                    "transition[{i}] has {} entries, expected {n} (one per state)",
                    row.len()
                ));
            }
            check_row(&format!("transition[{i}]"), row)?;
        }
        if emission.len() != n {
            return Err(format!(
                "emission has {} rows, but initial names {n} states",
                emission.len()
            ));
        }
        let m = emission[0].len();
        if m == 0 {
            return Err("emission[0] is empty: an HMM needs at least one symbol".into());
        }
        for (i, row) in emission.iter().enumerate() {
            if row.len() != m {
                return Err(format!(
                    "emission[{i}] has {} entries, but emission[0] has {m}",
                    row.len()
                ));
            }
            check_row(&format!("emission[{i}]"), row)?;
        }
        Ok(DiscreteHmm {
            initial,
            transition,
            emission,
        })
    }

    /// The number of hidden states `N`.
    pub fn states(&self) -> usize {
        self.initial.len()
    }

    /// The number of symbols `M`.
    pub fn symbols(&self) -> usize {
        self.emission.first().map_or(0, Vec::len)
    }

    /// `b_i(o)`, 0 for a symbol the model does not have.
    fn emit(&self, i: usize, o: usize) -> f64 {
        self.emission[i].get(o).copied().unwrap_or(0.0)
    }

    /// The scaled forward pass: `α̂_t` (each a distribution over states) and
    /// the scale factors `c_t`, or `None` when the sequence is impossible.
    fn forward(&self, observations: &[usize]) -> Option<(Vec<Vec<f64>>, Vec<f64>)> {
        let n = self.states();
        let mut alphas = Vec::with_capacity(observations.len());
        let mut scales = Vec::with_capacity(observations.len());
        let mut alpha: Vec<f64> = (0..n)
            .map(|i| self.initial[i] * self.emit(i, observations[0]))
            .collect();
        for t in 0..observations.len() {
            if t > 0 {
                let prev: &Vec<f64> = &alphas[t - 1];
                alpha = (0..n)
                    .map(|j| {
                        let into: f64 = (0..n).map(|i| prev[i] * self.transition[i][j]).sum();
                        into * self.emit(j, observations[t])
                    })
                    .collect();
            }
            let c: f64 = alpha.iter().sum();
            if c <= 0.0 || !c.is_finite() {
                return None;
            }
            alpha.iter_mut().for_each(|a| *a /= c);
            scales.push(c);
            alphas.push(std::mem::take(&mut alpha));
        }
        Some((alphas, scales))
    }

    /// `ln P(observations | model)` by the scaled forward algorithm (natural
    /// log). An empty sequence gives 0; a sequence the model cannot produce
    /// (including a symbol it does not have) gives `-∞`.
    pub fn log_likelihood(&self, observations: &[usize]) -> f64 {
        if observations.is_empty() {
            return 0.0;
        }
        match self.forward(observations) {
            Some((_, scales)) => scales.iter().map(|c| c.ln()).sum(),
            None => f64::NEG_INFINITY,
        }
    }

    /// `b_j(o) β̂(j) / c` for every state `j`: what lies ahead of a step
    /// whose successor emits `o` (shared by the backward pass and ξ).
    fn ahead(&self, o: usize, beta_next: &[f64], scale_next: f64) -> Vec<f64> {
        beta_next
            .iter()
            .enumerate()
            .map(|(j, b)| self.emit(j, o) * b / scale_next)
            .collect()
    }

    /// The E-step: expected initial, transition and emission counts under
    /// the current parameters, with the log-likelihood they were computed at.
    fn expected_counts(&self, sequences: &[Vec<usize>]) -> Counts {
        let (n, m) = (self.states(), self.symbols());
        let mut counts = Counts {
            initial: vec![0.0; n],
            transition: vec![vec![0.0; n]; n],
            emission: vec![vec![0.0; m]; n],
            sequences: 0,
            log_likelihood: 0.0,
        };
        for obs in sequences.iter().filter(|o| !o.is_empty()) {
            let Some((alphas, scales)) = self.forward(obs) else {
                continue; // impossible under the starting point; stays so
            };
            let len = obs.len();
            // Scaled backward variables with the forward scales: β̂_T = 1,
            // β̂_t(i) = Σ_j a_ij b_j(o_{t+1}) β̂_{t+1}(j) / c_{t+1}.
            let mut betas = vec![vec![1.0; n]; len];
            for t in (0..len - 1).rev() {
                let ahead = self.ahead(obs[t + 1], &betas[t + 1], scales[t + 1]);
                for (beta, row) in betas[t].iter_mut().zip(&self.transition) {
                    *beta = row.iter().zip(&ahead).map(|(a, w)| a * w).sum();
                }
            }
            for t in 0..len {
                // γ_t(i) = α̂_t(i) β̂_t(i) (already normalised by the scaling).
                for i in 0..n {
                    let gamma = alphas[t][i] * betas[t][i];
                    if t == 0 {
                        counts.initial[i] += gamma;
                    }
                    counts.emission[i][obs[t]] += gamma;
                }
                if t + 1 < len {
                    // ξ_t(i, j) = α̂_t(i) a_ij b_j(o_{t+1}) β̂_{t+1}(j) / c_{t+1}.
                    let ahead = self.ahead(obs[t + 1], &betas[t + 1], scales[t + 1]);
                    for ((sums, row), alpha) in counts
                        .transition
                        .iter_mut()
                        .zip(&self.transition)
                        .zip(&alphas[t])
                    {
                        for ((sum, a), w) in sums.iter_mut().zip(row).zip(&ahead) {
                            *sum += alpha * a * w;
                        }
                    }
                }
            }
            counts.sequences += 1;
            counts.log_likelihood += scales.iter().map(|c| c.ln()).sum::<f64>();
        }
        counts
    }

    /// The M-step: the parameters that maximise the expected log-likelihood
    /// of `counts`. Rows with no expected count keep their values.
    fn maximise(&mut self, counts: &Counts) {
        if counts.sequences == 0 {
            return;
        }
        let normalise = |row: &mut Vec<f64>, num: &[f64]| {
            let total: f64 = num.iter().sum();
            if total > 0.0 {
                *row = num.iter().map(|x| x / total).collect();
            }
        };
        normalise(&mut self.initial, &counts.initial);
        for (row, num) in self.transition.iter_mut().zip(&counts.transition) {
            normalise(row, num);
        }
        for (row, num) in self.emission.iter_mut().zip(&counts.emission) {
            normalise(row, num);
        }
    }

    /// Baum–Welch from `self` as the starting point over several sequences.
    ///
    /// Returns the log-likelihood (natural log, summed over the sequences
    /// the starting point can produce) before each iteration and after the
    /// last: `iterations` re-estimations give `iterations + 1` values. It
    /// stops early, after the iteration whose gain is below `tolerance`
    /// (that iteration's result is kept and its value is the last one). The
    /// values never decrease (EM), up to rounding.
    pub fn baum_welch(
        &mut self,
        sequences: &[Vec<usize>],
        iterations: usize,
        tolerance: f64,
    ) -> Vec<f64> {
        let mut history = Vec::with_capacity(iterations + 1);
        loop {
            let counts = self.expected_counts(sequences);
            let gain = history.last().map(|prev| counts.log_likelihood - prev);
            history.push(counts.log_likelihood);
            let converged = gain.is_some_and(|g| g < tolerance);
            if converged || history.len() > iterations || counts.sequences == 0 {
                break;
            }
            self.maximise(&counts);
        }
        history
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (learn has no rand dependency).
    struct SplitMix(u64);

    impl SplitMix {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64
        }

        fn row(&mut self, len: usize) -> Vec<f64> {
            let raw: Vec<f64> = (0..len).map(|_| 0.05 + self.next()).collect();
            let sum: f64 = raw.iter().sum();
            raw.into_iter().map(|x| x / sum).collect()
        }

        fn hmm(&mut self, n: usize, m: usize) -> DiscreteHmm {
            DiscreteHmm::new(
                self.row(n),
                (0..n).map(|_| self.row(n)).collect(),
                (0..n).map(|_| self.row(m)).collect(),
            )
            .unwrap()
        }

        fn pick(&mut self, p: &[f64]) -> usize {
            let u = self.next();
            let mut acc = 0.0;
            for (k, &x) in p.iter().enumerate() {
                acc += x;
                if u < acc {
                    return k;
                }
            }
            p.len() - 1
        }

        fn sample(&mut self, hmm: &DiscreteHmm, len: usize) -> Vec<usize> {
            let mut state = self.pick(&hmm.initial);
            let mut out = Vec::with_capacity(len);
            for _ in 0..len {
                out.push(self.pick(&hmm.emission[state]));
                state = self.pick(&hmm.transition[state]);
            }
            out
        }
    }

    fn two_state() -> DiscreteHmm {
        DiscreteHmm::new(
            vec![0.6, 0.4],
            vec![vec![0.7, 0.3], vec![0.2, 0.8]],
            vec![vec![0.5, 0.4, 0.1], vec![0.1, 0.3, 0.6]],
        )
        .unwrap()
    }

    #[test]
    fn forward_equals_the_sum_over_all_state_paths() {
        let hmm = two_state();
        let obs = [2, 0, 1, 2];
        let mut total = 0.0;
        for path in 0..16usize {
            let s: Vec<usize> = (0..4).map(|t| (path >> t) & 1).collect();
            let mut p = hmm.initial[s[0]] * hmm.emission[s[0]][obs[0]];
            for t in 1..4 {
                p *= hmm.transition[s[t - 1]][s[t]] * hmm.emission[s[t]][obs[t]];
            }
            total += p;
        }
        let ll = hmm.log_likelihood(&obs);
        assert!((ll - total.ln()).abs() < 1e-12, "{ll} vs {}", total.ln());
        assert_eq!(hmm.log_likelihood(&[]), 0.0);
    }

    #[test]
    fn long_sequences_do_not_underflow() {
        // 0.5^20000 is far below f64's range; the scaled sum is exact.
        let coin = DiscreteHmm::new(vec![1.0], vec![vec![1.0]], vec![vec![0.5, 0.5]]).unwrap();
        let obs: Vec<usize> = (0..20_000).map(|t| t % 2).collect();
        let ll = coin.log_likelihood(&obs);
        assert!((ll - 20_000.0 * 0.5f64.ln()).abs() < 1e-6, "{ll}");
        let mut rng = SplitMix(3);
        let long = rng.sample(&two_state(), 5000);
        assert!(two_state().log_likelihood(&long).is_finite());
    }

    #[test]
    fn impossible_sequences_have_no_likelihood() {
        let hmm = DiscreteHmm::new(
            vec![1.0, 0.0],
            vec![vec![1.0, 0.0], vec![0.0, 1.0]],
            vec![vec![1.0, 0.0], vec![0.0, 1.0]],
        )
        .unwrap();
        assert_eq!(hmm.log_likelihood(&[0, 0]), 0.0);
        assert_eq!(hmm.log_likelihood(&[0, 1]), f64::NEG_INFINITY);
        assert_eq!(hmm.log_likelihood(&[0, 7]), f64::NEG_INFINITY);
    }

    #[test]
    fn baum_welch_never_lowers_the_likelihood() {
        let mut rng = SplitMix(2024);
        for trial in 0..5 {
            let truth = rng.hmm(3, 4);
            let data: Vec<Vec<usize>> = (0..6)
                .map(|k| rng.sample(&truth, 20 + 7 * k + trial))
                .collect();
            let mut model = rng.hmm(3, 4);
            let history = model.baum_welch(&data, 60, 0.0);
            assert!(history.len() >= 2 && history.len() <= 61, "{history:?}");
            for w in history.windows(2) {
                assert!(w[1] >= w[0] - 1e-9, "trial {trial}: {history:?}");
            }
            assert!(history.last().unwrap() > &(history[0] + 1e-3));
            // The result is a valid model, and the last value is its likelihood.
            let again = DiscreteHmm::new(
                model.initial.clone(),
                model.transition.clone(),
                model.emission.clone(),
            )
            .unwrap();
            let sum: f64 = data.iter().map(|o| again.log_likelihood(o)).sum();
            assert!((sum - history.last().unwrap()).abs() < 1e-6 * sum.abs().max(1.0));
        }
    }

    #[test]
    fn baum_welch_stops_at_the_limit_or_the_tolerance() {
        let mut rng = SplitMix(9);
        let data: Vec<Vec<usize>> = (0..3).map(|_| rng.sample(&two_state(), 30)).collect();
        let start = rng.hmm(2, 3);
        let mut model = start.clone();
        assert_eq!(model.baum_welch(&data, 0, 0.0).len(), 1);
        assert_eq!(model, start, "no iteration, no change");
        assert_eq!(model.baum_welch(&data, 4, -1.0).len(), 5);
        let mut model = start.clone();
        assert_eq!(model.baum_welch(&data, 100, f64::INFINITY).len(), 2);
        // Empty and impossible sequences are left out.
        let mut model = DiscreteHmm::new(
            vec![0.5, 0.5],
            vec![vec![0.9, 0.1], vec![0.1, 0.9]],
            vec![vec![0.5, 0.5, 0.0], vec![0.5, 0.5, 0.0]],
        )
        .unwrap();
        let h = model.baum_welch(&[vec![], vec![0, 1, 0], vec![0, 2]], 3, 0.0);
        assert!(h.iter().all(|x| x.is_finite()), "{h:?}");
        assert!((h[0] - 3.0 * 0.5f64.ln()).abs() < 1e-12);
        assert_eq!(model.emission[0][2], 0.0, "a zero stays zero");
    }

    #[test]
    fn bad_shapes_and_values_are_refused() {
        let ok_t = || vec![vec![0.5, 0.5], vec![0.5, 0.5]];
        let ok_e = || vec![vec![1.0], vec![1.0]];
        let cases: Vec<(DiscreteHmmParts, &str)> = vec![
            ((vec![], vec![], vec![]), "at least one state"),
            ((vec![0.5, 0.5], vec![vec![1.0, 0.0]], ok_e()), "1 rows"),
            (
                (vec![0.5, 0.5], vec![vec![1.0], vec![1.0]], ok_e()),
                "transition[0] has 1 entries",
            ),
            (
                (vec![0.5, 0.5], ok_t(), vec![vec![1.0]]),
                "emission has 1 rows",
            ),
            (
                (vec![0.5, 0.5], ok_t(), vec![vec![1.0], vec![0.5, 0.5]]),
                "emission[1] has 2 entries",
            ),
            (
                (vec![0.5, 0.5], ok_t(), vec![vec![], vec![]]),
                "at least one symbol",
            ),
            ((vec![0.5, 0.6], ok_t(), ok_e()), "initial sums to"),
            ((vec![f64::NAN, 0.5], ok_t(), ok_e()), "initial[0] is NaN"),
            (
                (
                    vec![0.5, 0.5],
                    vec![vec![1.5, -0.5], vec![0.5, 0.5]],
                    ok_e(),
                ),
                "transition[0][1] is -0.5",
            ),
        ];
        for ((i, t, e), needle) in cases {
            let err = DiscreteHmm::new(i, t, e).unwrap_err();
            assert!(err.contains(needle), "{needle:?} not in {err:?}");
        }
    }

    type DiscreteHmmParts = (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>);
}
