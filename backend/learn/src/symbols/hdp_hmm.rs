//! Skills from change points (§III-A3): a sticky HDP-HMM (Fox et al. 2011)
//! whose states emit first-order autoregressive Gaussians, fitted to the
//! demonstrations' actions by blocked Gibbs sampling in the weak-limit
//! approximation, then each demonstration labelled by Viterbi.
//!
//! The model, with L states (the weak limit):
//!
//! ```text
//! β ~ Dir(γ/L, …, γ/L)          π_j ~ Dir(αβ + κ e_j)         z_t ~ π_{z_{t−1}}
//! y_t = A_k x_t + e_t, e_t ~ N(0, Σ_k), x_t = [y_{t−1}; 1]     (A_k, Σ_k) ~ MNIW(M₀, K₀, ν₀, S₀)
//! ```
//!
//! One sweep samples every sequence's states given the parameters
//! (backward messages, then forward sampling), the auxiliary table counts
//! m and the sticky override w, then β, the rows of π and each state's
//! (A_k, Σ_k) from its conjugate posterior. The RNG is passed in.
//!
//! Ours where the paper and the authors' code differ (design note §1): the
//! paper's model is sticky and sampled, which we do (the code ran bnpy's
//! variational fit with κ = 0); and the regressor carries an intercept, so
//! a state can hold a constant velocity (the code's AR had none and ran on
//! cumulative sums of the commands instead).

use rand::Rng;
use rand_distr::{Binomial, Distribution, Gamma, StandardNormal};
use std::f64::consts::PI;

use super::linalg::{Mat, forward_solve, inverse_from_cholesky, log_det_from_cholesky};
use crate::Interrupt;

/// The matrix-normal inverse-Wishart prior of every state's (A, Σ).
#[derive(Debug, Clone, PartialEq)]
pub struct ArPrior {
    /// M₀: d × (d + 1), the prior mean of A.
    pub mean: Mat,
    /// K₀: (d + 1) × (d + 1), the prior precision of A's columns.
    pub precision: Mat,
    /// ν₀ > d − 1.
    pub dof: f64,
    /// S₀: d × d.
    pub scale: Mat,
}

impl ArPrior {
    /// Ours, after Fox et al.'s choices: M₀ = 0; K₀ = I (so A's entries are of
    /// order 1, and so is the intercept); ν₀ = d + 2; S₀ = 0.75 times the
    /// covariance of the first differences, so that E[Σ] starts at the
    /// scale of the moment-to-moment noise.
    pub fn from_data(sequences: &[Vec<Vec<f64>>]) -> Self {
        let d = sequences
            .iter()
            .flat_map(|s| s.first())
            .map(Vec::len)
            .next()
            .unwrap_or(1);
        let diffs: Vec<Vec<f64>> = sequences
            .iter()
            .flat_map(|s| {
                s.windows(2)
                    .map(|w| (0..d).map(|i| w[1][i] - w[0][i]).collect())
            })
            .collect();
        let n = diffs.len().max(1) as f64;
        let mean: Vec<f64> = (0..d)
            .map(|i| diffs.iter().map(|x| x[i]).sum::<f64>() / n)
            .collect();
        let mut cov = Mat::zeros(d, d);
        for x in &diffs {
            let c: Vec<f64> = (0..d).map(|i| x[i] - mean[i]).collect();
            cov.add_outer(&c, &c, 1.0 / n);
        }
        // A floor keeps S₀ positive definite when a dimension never changes.
        for i in 0..d {
            cov[(i, i)] = cov[(i, i)].max(1e-6);
        }
        Self {
            mean: Mat::zeros(d, d + 1),
            precision: Mat::identity(d + 1),
            dof: d as f64 + 2.0,
            scale: cov.scaled(0.75),
        }
    }
}

#[derive(Debug, Clone)]
pub struct HdpHmmSettings {
    /// L, the weak-limit truncation.
    pub states: usize,
    /// γ: the top level's concentration (10, the authors' code).
    pub gamma: f64,
    /// α: the transitions' concentration.
    pub alpha: f64,
    /// κ: the extra weight on staying (sticky).
    pub kappa: f64,
    pub sweeps: usize,
    pub interrupt: Interrupt,
}

impl Default for HdpHmmSettings {
    /// Ours: L = 20 (the code's starting K); α = 1 and κ = 200, so that a
    /// priori a state stays with probability near κ / (α + κ) ≈ 0.995,
    /// about 4.5 s at 45 Hz; 150 sweeps.
    fn default() -> Self {
        Self {
            states: 20,
            gamma: 10.0,
            alpha: 1.0,
            kappa: 200.0,
            sweeps: 150,
            interrupt: Interrupt::never(),
        }
    }
}

/// One state's emission.
#[derive(Debug, Clone, PartialEq)]
pub struct Emission {
    /// d × (d + 1): y ≈ A [y₋; 1].
    pub a: Mat,
    pub sigma: Mat,
}

#[derive(Debug, Clone)]
pub struct HdpHmmFit {
    /// Viterbi's state for every row of every sequence.
    pub labels: Vec<Vec<usize>>,
    /// log p(y | θ, π) after each sweep.
    pub log_likelihood: Vec<f64>,
    pub emissions: Vec<Emission>,
    pub transitions: Mat,
    pub initial: Vec<f64>,
    /// Whether the interrupt stopped the sweeps early.
    pub stopped: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub enum HmmError {
    NoData,
    /// Rows of different lengths: (sequence, row).
    Ragged(usize, usize),
    NotFinite(usize, usize),
    Settings(&'static str),
}

impl std::fmt::Display for HmmError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoData => write!(f, "no sequence has two rows"),
            Self::Ragged(s, r) => write!(f, "sequence {s}, row {r}: a different number of values"),
            Self::NotFinite(s, r) => {
                write!(f, "sequence {s}, row {r}: a value that is not a number")
            }
            Self::Settings(what) => write!(f, "{what}"),
        }
    }
}

impl std::error::Error for HmmError {}

/// Per state: the Cholesky factor of Σ, and the constant of its log density.
struct Density {
    a: Mat,
    chol: Mat,
    constant: f64,
}

impl Density {
    fn new(e: &Emission) -> Self {
        let chol = cholesky_jittered(&e.sigma);
        let d = e.sigma.rows as f64;
        let constant = -0.5 * d * (2.0 * PI).ln() - 0.5 * log_det_from_cholesky(&chol);
        Self {
            a: e.a.clone(),
            chol,
            constant,
        }
    }

    fn log_pdf(&self, y: &[f64], x: &[f64]) -> f64 {
        let predicted = self.a.apply(x);
        let r: Vec<f64> = y.iter().zip(&predicted).map(|(a, b)| a - b).collect();
        let z = forward_solve(&self.chol, &r);
        self.constant - 0.5 * z.iter().map(|v| v * v).sum::<f64>()
    }
}

/// x_t = [y_{t−1}; 1] for t ≥ 1.
fn regressor(seq: &[Vec<f64>], t: usize) -> Vec<f64> {
    let mut x = seq[t - 1].clone();
    x.push(1.0);
    x
}

fn check(sequences: &[Vec<Vec<f64>>], settings: &HdpHmmSettings) -> Result<usize, HmmError> {
    if settings.states < 1 {
        return Err(HmmError::Settings("states must be at least 1"));
    }
    if !(settings.gamma > 0.0 && settings.alpha > 0.0 && settings.kappa >= 0.0) {
        return Err(HmmError::Settings(
            "gamma and alpha must be above 0, kappa at least 0",
        ));
    }
    let d = sequences
        .iter()
        .flat_map(|s| s.first())
        .map(Vec::len)
        .next()
        .ok_or(HmmError::NoData)?;
    for (si, s) in sequences.iter().enumerate() {
        for (ri, row) in s.iter().enumerate() {
            if row.len() != d {
                return Err(HmmError::Ragged(si, ri));
            }
            if row.iter().any(|v| !v.is_finite()) {
                return Err(HmmError::NotFinite(si, ri));
            }
        }
    }
    if d == 0 || sequences.iter().all(|s| s.len() < 2) {
        return Err(HmmError::NoData);
    }
    Ok(d)
}

fn gamma_draw(shape: f64, rng: &mut impl Rng) -> f64 {
    // Shapes here are above 0; tiny ones underflow to 0, which a Dirichlet tolerates.
    Gamma::new(shape.max(1e-300), 1.0).map_or(0.0, |g| g.sample(rng))
}

fn dirichlet(weights: &[f64], rng: &mut impl Rng) -> Vec<f64> {
    let draws: Vec<f64> = weights.iter().map(|&w| gamma_draw(w, rng)).collect();
    let total: f64 = draws.iter().sum();
    if total > 0.0 && total.is_finite() {
        draws.iter().map(|g| g / total).collect()
    } else {
        // All underflowed: the largest weight takes it all.
        let best = weights
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or(0, |(i, _)| i);
        (0..weights.len())
            .map(|i| if i == best { 1.0 } else { 0.0 })
            .collect()
    }
}

fn normal(rng: &mut impl Rng) -> f64 {
    StandardNormal.sample(rng)
}

/// The Cholesky factor of a matrix that should be positive definite but
/// may have lost it to rounding: with a small ridge added, grown until it
/// factors (relative to the diagonal's scale), so a near-singular scale
/// never becomes an arbitrary tiny one.
fn cholesky_jittered(m: &Mat) -> Mat {
    if let Some(l) = m.cholesky() {
        return l;
    }
    let n = m.rows;
    let scale = (0..n)
        .map(|i| m[(i, i)].abs())
        .fold(0.0, f64::max)
        .max(1e-12);
    let mut ridge = 1e-10 * scale;
    for _ in 0..20 {
        if let Some(l) = m.add(&Mat::identity(n).scaled(ridge)).cholesky() {
            return l;
        }
        ridge *= 10.0;
    }
    Mat::identity(n).scaled(scale.sqrt())
}

/// (A, Σ) from the MNIW with these parameters: Σ ~ IW(ν, S), then
/// A ~ MN(M, Σ, V) with V the inverse of `precision`.
fn sample_mniw(mean: &Mat, precision: &Mat, dof: f64, scale: &Mat, rng: &mut impl Rng) -> Emission {
    let d = scale.rows;
    // W ~ Wishart(ν, S⁻¹) by Bartlett's decomposition; Σ = W⁻¹.
    let s_inv = inverse_from_cholesky(&cholesky_jittered(scale));
    let l = cholesky_jittered(&s_inv);
    let mut bartlett = Mat::zeros(d, d);
    for i in 0..d {
        bartlett[(i, i)] = (2.0 * gamma_draw((dof - i as f64) / 2.0, rng)).sqrt();
        for j in 0..i {
            bartlett[(i, j)] = normal(rng);
        }
    }
    let la = l.mul(&bartlett);
    let w = la.mul(&la.transpose()).symmetrised();
    let sigma = inverse_from_cholesky(&cholesky_jittered(&w));
    let sigma_chol = cholesky_jittered(&sigma);
    let v = inverse_from_cholesky(&cholesky_jittered(precision));
    let v_chol = cholesky_jittered(&v);
    let mut z = Mat::zeros(d, mean.cols);
    z.data.iter_mut().for_each(|x| *x = normal(rng));
    let a = mean.add(&sigma_chol.mul(&z).mul(&v_chol.transpose()));
    Emission { a, sigma }
}

/// The posterior MNIW of one state given its rows' (x, y) sums, and a draw from it.
struct Stats {
    xx: Mat,
    yx: Mat,
    yy: Mat,
    n: f64,
}

impl Stats {
    fn new(d: usize) -> Self {
        Self {
            xx: Mat::zeros(d + 1, d + 1),
            yx: Mat::zeros(d, d + 1),
            yy: Mat::zeros(d, d),
            n: 0.0,
        }
    }

    fn add(&mut self, x: &[f64], y: &[f64]) {
        self.xx.add_outer(x, x, 1.0);
        self.yx.add_outer(y, x, 1.0);
        self.yy.add_outer(y, y, 1.0);
        self.n += 1.0;
    }

    fn sample(&self, prior: &ArPrior, rng: &mut impl Rng) -> Emission {
        let sxx = self.xx.add(&prior.precision);
        let syx = self.yx.add(&prior.mean.mul(&prior.precision));
        let syy = self.yy.add(
            &prior
                .mean
                .mul(&prior.precision)
                .mul(&prior.mean.transpose()),
        );
        let sxx_inv = inverse_from_cholesky(&cholesky_jittered(&sxx));
        let mean = syx.mul(&sxx_inv);
        let s = prior
            .scale
            .add(&syy.sub(&mean.mul(&syx.transpose())))
            .symmetrised();
        sample_mniw(&mean, &sxx, prior.dof + self.n, &s, rng)
    }
}

/// Rows a starting state is fitted to.
const EXAMPLE_ROWS: usize = 45;

/// The statistics of a random stretch of EXAMPLE_ROWS rows of a random sequence.
fn example_stats(sequences: &[Vec<Vec<f64>>], d: usize, rng: &mut impl Rng) -> Stats {
    let long: Vec<&Vec<Vec<f64>>> = sequences.iter().filter(|s| s.len() >= 2).collect();
    let mut stats = Stats::new(d);
    if long.is_empty() {
        return stats;
    }
    let seq = long[rng.random_range(0..long.len())];
    let rows = EXAMPLE_ROWS.min(seq.len() - 1);
    let start = 1 + rng.random_range(0..seq.len() - rows);
    for t in start..start + rows {
        stats.add(&regressor(seq, t), &seq[t]);
    }
    stats
}

/// Fits the model and labels every sequence (rows of d values each).
pub fn fit(
    sequences: &[Vec<Vec<f64>>],
    settings: &HdpHmmSettings,
    prior: &ArPrior,
    rng: &mut impl Rng,
) -> Result<HdpHmmFit, HmmError> {
    let d = check(sequences, settings)?;
    let l = settings.states;
    let (alpha, kappa) = (settings.alpha, settings.kappa);
    // From the prior: β, π, θ.
    let mut beta = dirichlet(&vec![settings.gamma / l as f64; l], rng);
    let mut pi = transition_draw(&beta, &Mat::zeros(l, l), alpha, kappa, rng);
    let mut initial = dirichlet(&beta.iter().map(|b| alpha * b).collect::<Vec<_>>(), rng);
    // Each state starts from a stretch of the data (bnpy's "randexamples"):
    // states drawn from the prior alone sit far from it and never take rows.
    let mut emissions: Vec<Emission> = (0..l)
        .map(|_| example_stats(sequences, d, rng).sample(prior, rng))
        .collect();
    let mut log_likelihood = Vec::new();
    let mut stopped = false;
    for _ in 0..settings.sweeps {
        if settings.interrupt.stop() {
            stopped = true;
            break;
        }
        let densities: Vec<Density> = emissions.iter().map(Density::new).collect();
        let mut counts = Mat::zeros(l, l);
        let mut first = vec![0.0; l];
        let mut stats: Vec<Stats> = (0..l).map(|_| Stats::new(d)).collect();
        let mut total = 0.0;
        for seq in sequences.iter().filter(|s| s.len() >= 2) {
            let evidence = evidence(seq, &densities);
            let (z, ll) = sample_states(&evidence, &pi, &initial, rng);
            total += ll;
            first[z[0]] += 1.0;
            for t in 1..z.len() {
                counts[(z[t - 1], z[t])] += 1.0;
            }
            for (i, &k) in z.iter().enumerate() {
                stats[k].add(&regressor(seq, i + 1), &seq[i + 1]);
            }
        }
        log_likelihood.push(total);
        beta = beta_draw(&beta, &counts, settings, rng);
        pi = transition_draw(&beta, &counts, alpha, kappa, rng);
        initial = dirichlet(
            &beta
                .iter()
                .zip(&first)
                .map(|(b, n)| alpha * b + n)
                .collect::<Vec<_>>(),
            rng,
        );
        emissions = stats.iter().map(|s| s.sample(prior, rng)).collect();
    }
    let densities: Vec<Density> = emissions.iter().map(Density::new).collect();
    let labels = sequences
        .iter()
        .map(|seq| {
            if seq.len() < 2 {
                return vec![0; seq.len()];
            }
            let mut z = viterbi(&evidence(seq, &densities), &pi, &initial);
            // Row 0 has no previous row: it takes row 1's state.
            z.insert(0, z[0]);
            z
        })
        .collect();
    Ok(HdpHmmFit {
        labels,
        log_likelihood,
        emissions,
        transitions: pi,
        initial,
        stopped,
    })
}

/// log p(y_t | z_t = k) for t ≥ 1, row t − 1 of the result.
fn evidence(seq: &[Vec<f64>], densities: &[Density]) -> Vec<Vec<f64>> {
    (1..seq.len())
        .map(|t| {
            let x = regressor(seq, t);
            densities.iter().map(|dn| dn.log_pdf(&seq[t], &x)).collect()
        })
        .collect()
}

/// Blocked sampling of z given the evidence: scaled backward messages, then
/// forward draws. Returns z and log p(y | θ, π).
fn sample_states(
    evidence: &[Vec<f64>],
    pi: &Mat,
    initial: &[f64],
    rng: &mut impl Rng,
) -> (Vec<usize>, f64) {
    let t_len = evidence.len();
    let l = initial.len();
    // Per row: the evidence scaled by its maximum, and that maximum.
    let scaled: Vec<(Vec<f64>, f64)> = evidence
        .iter()
        .map(|e| {
            let m = e.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (e.iter().map(|v| (v - m).exp()).collect(), m)
        })
        .collect();
    // messages[t][j] ∝ p(y_{t+1..} | z_t = j)
    let mut messages = vec![vec![1.0; l]; t_len];
    let mut log_norm = 0.0;
    for t in (0..t_len - 1).rev() {
        let next: Vec<f64> = (0..l)
            .map(|k| scaled[t + 1].0[k] * messages[t + 1][k])
            .collect();
        let mut m: Vec<f64> = (0..l)
            .map(|j| (0..l).map(|k| pi[(j, k)] * next[k]).sum())
            .collect();
        let s: f64 = m.iter().sum();
        m.iter_mut().for_each(|v| *v /= s);
        log_norm += s.ln() + scaled[t + 1].1;
        messages[t] = m;
    }
    let mut z = Vec::with_capacity(t_len);
    let weights: Vec<f64> = (0..l)
        .map(|k| initial[k] * scaled[0].0[k] * messages[0][k])
        .collect();
    let s0: f64 = weights.iter().sum();
    log_norm += s0.ln() + scaled[0].1;
    z.push(draw(&weights, rng));
    for t in 1..t_len {
        let prev = z[t - 1];
        let w: Vec<f64> = (0..l)
            .map(|k| pi[(prev, k)] * scaled[t].0[k] * messages[t][k])
            .collect();
        z.push(draw(&w, rng));
    }
    (z, log_norm)
}

fn draw(weights: &[f64], rng: &mut impl Rng) -> usize {
    let total: f64 = weights.iter().sum();
    if !(total > 0.0 && total.is_finite()) {
        return weights
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or(0, |(i, _)| i);
    }
    let mut u = rng.random::<f64>() * total;
    for (i, w) in weights.iter().enumerate() {
        u -= w;
        if u <= 0.0 {
            return i;
        }
    }
    weights.len() - 1
}

/// π_j ~ Dir(αβ + κ e_j + n_j).
fn transition_draw(beta: &[f64], counts: &Mat, alpha: f64, kappa: f64, rng: &mut impl Rng) -> Mat {
    let l = beta.len();
    let mut pi = Mat::zeros(l, l);
    for j in 0..l {
        let w: Vec<f64> = (0..l)
            .map(|k| alpha * beta[k] + if j == k { kappa } else { 0.0 } + counts[(j, k)])
            .collect();
        for (k, p) in dirichlet(&w, rng).into_iter().enumerate() {
            pi[(j, k)] = p;
        }
    }
    pi
}

/// β given the transition counts, through the auxiliary table counts m
/// and the sticky override w (Fox et al. 2011, Algorithm 3).
fn beta_draw(
    beta: &[f64],
    counts: &Mat,
    settings: &HdpHmmSettings,
    rng: &mut impl Rng,
) -> Vec<f64> {
    let l = beta.len();
    let (alpha, kappa) = (settings.alpha, settings.kappa);
    let rho = kappa / (alpha + kappa);
    let mut m_bar = vec![0.0; l];
    for j in 0..l {
        for k in 0..l {
            let n = counts[(j, k)] as usize;
            let weight = alpha * beta[k] + if j == k { kappa } else { 0.0 };
            let mut m = 0u64;
            for i in 0..n {
                if rng.random::<f64>() < weight / (i as f64 + weight) {
                    m += 1;
                }
            }
            if j == k && m > 0 {
                let p = rho / (rho + beta[j] * (1.0 - rho));
                let w = Binomial::new(m, p.clamp(0.0, 1.0)).map_or(0, |b| b.sample(rng));
                m -= w;
            }
            m_bar[k] += m as f64;
        }
    }
    dirichlet(
        &m_bar
            .iter()
            .map(|m| settings.gamma / l as f64 + m)
            .collect::<Vec<_>>(),
        rng,
    )
}

/// The most likely states given the evidence.
fn viterbi(evidence: &[Vec<f64>], pi: &Mat, initial: &[f64]) -> Vec<usize> {
    let l = initial.len();
    let log_pi: Vec<f64> = pi.data.iter().map(|p| p.max(1e-300).ln()).collect();
    let mut score: Vec<f64> = (0..l)
        .map(|k| initial[k].max(1e-300).ln() + evidence[0][k])
        .collect();
    let mut back: Vec<Vec<usize>> = Vec::with_capacity(evidence.len());
    back.push(vec![0; l]);
    for e in &evidence[1..] {
        let mut next = vec![f64::NEG_INFINITY; l];
        let mut from = vec![0; l];
        for k in 0..l {
            for j in 0..l {
                let s = score[j] + log_pi[j * l + k];
                if s > next[k] {
                    next[k] = s;
                    from[k] = j;
                }
            }
            next[k] += e[k];
        }
        score = next;
        back.push(from);
    }
    let mut k = score
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0, |(i, _)| i);
    let mut z = vec![0; evidence.len()];
    for t in (0..evidence.len()).rev() {
        z[t] = k;
        k = back[t][k];
    }
    z
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbols::segments::{change_point_matches, change_points, scores, segments};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// A switching AR(1) process in 2-d: three regimes of different means and
    /// dynamics, 60 to 200 rows each; the true change points with it.
    fn switching(rng: &mut ChaCha8Rng, segments: usize) -> (Vec<Vec<f64>>, Vec<usize>) {
        let regimes = [([0.45, 0.0], 0.5), ([0.0, 0.5], 0.3), ([0.0, -0.5], 0.8)];
        let mut rows: Vec<Vec<f64>> = vec![vec![0.0, 0.0]];
        let mut truth = Vec::new();
        let mut last = usize::MAX;
        for s in 0..segments {
            let mut r = rng.random_range(0..3);
            while r == last {
                r = rng.random_range(0..3);
            }
            last = r;
            if s > 0 {
                truth.push(rows.len());
            }
            let (mean, keep) = regimes[r];
            for _ in 0..rng.random_range(60..200) {
                let prev = rows.last().unwrap().clone();
                rows.push(
                    (0..2)
                        .map(|i| keep * prev[i] + (1.0 - keep) * mean[i] + 0.03 * normal(rng))
                        .collect(),
                );
            }
        }
        (rows, truth)
    }

    #[test]
    fn recovers_the_change_points_of_a_switching_ar_process() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let (sequences, truths): (Vec<_>, Vec<_>) = (0..8).map(|_| switching(&mut rng, 5)).unzip();
        let prior = ArPrior::from_data(&sequences);
        let settings = HdpHmmSettings {
            sweeps: 60,
            ..HdpHmmSettings::default()
        };
        let fit = fit(&sequences, &settings, &prior, &mut rng).unwrap();
        // Tolerance: 10 rows (0.22 s at 45 Hz); segments under 20 rows are dropped.
        let (mut matched, mut t, mut p) = (0, 0, 0);
        for (labels, truth) in fit.labels.iter().zip(&truths) {
            let (m, a, b) = change_point_matches(truth, &change_points(&segments(labels, 20)), 10);
            matched += m;
            t += a;
            p += b;
        }
        let (precision, recall, f1) = scores(matched, t, p);
        assert!(f1 >= 0.9, "precision {precision}, recall {recall}, F1 {f1}");
        // The likelihood rises from the prior's random start.
        assert!(fit.log_likelihood.last().unwrap() > fit.log_likelihood.first().unwrap());
        // About three states carry the rows.
        let mut used: Vec<usize> = fit
            .labels
            .iter()
            .flat_map(|l| segments(l, 20))
            .map(|s| s.label)
            .collect();
        used.sort_unstable();
        used.dedup();
        assert!((3..=5).contains(&used.len()), "{used:?}");
    }

    #[test]
    fn bad_input_is_refused() {
        let prior = ArPrior::from_data(&[vec![vec![0.0], vec![1.0]]]);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let s = HdpHmmSettings::default();
        assert_eq!(
            fit(&[], &s, &prior, &mut rng).unwrap_err(),
            HmmError::NoData
        );
        assert_eq!(
            fit(&[vec![vec![0.0], vec![1.0, 2.0]]], &s, &prior, &mut rng).unwrap_err(),
            HmmError::Ragged(0, 1)
        );
        assert_eq!(
            fit(&[vec![vec![0.0], vec![f64::NAN]]], &s, &prior, &mut rng).unwrap_err(),
            HmmError::NotFinite(0, 1)
        );
    }

    #[test]
    fn an_interrupt_stops_the_sweeps() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let (seq, _) = switching(&mut rng, 2);
        let prior = ArPrior::from_data(std::slice::from_ref(&seq));
        let s = HdpHmmSettings {
            interrupt: Interrupt::new(|| true),
            ..HdpHmmSettings::default()
        };
        let fit = fit(std::slice::from_ref(&seq), &s, &prior, &mut rng).unwrap();
        assert!(fit.stopped && fit.log_likelihood.is_empty());
        assert_eq!(fit.labels[0].len(), seq.len());
    }
}
