//! One-class SVMs (Schölkopf et al. 2001), the paper's symbol classifiers
//! (§III-A5), solved as libsvm solves them so that a model trained here and
//! one trained by scikit-learn on the same points agree.
//!
//! The dual: minimise ½ αᵀQα with 0 ≤ αᵢ ≤ 1 and Σαᵢ = νl, Qᵢⱼ = K(xᵢ, xⱼ).
//! Like libsvm: the first ⌊νl⌋ multipliers start at 1 and the next at the
//! remainder; sequential minimal optimisation picks the pair by libsvm's
//! second-order working-set rule and stops when the maximal violation is
//! under `tolerance` (1e-3); ρ is the mean gradient over the free
//! multipliers (the middle of the bounds when none is free). The decision
//! is f(x) = Σ αᵢ K(xᵢ, x) − ρ, and x is an inlier when f(x) > 0: libsvm's
//! sign, which scikit-learn's `decision_function` keeps. libsvm's shrinking
//! only saves time and is left out.

use std::fmt;

use super::dbscan::{DbscanError, check_points, squared_distance};

/// Kernels: the paper's sigmoid, and the Gaussian as the option.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kernel {
    /// exp(−γ‖x − y‖²).
    Rbf { gamma: f64 },
    /// tanh(γ xᵀy + c₀).
    Sigmoid { gamma: f64, coef0: f64 },
}

impl Kernel {
    pub fn eval(&self, x: &[f64], y: &[f64]) -> f64 {
        match *self {
            Self::Rbf { gamma } => (-gamma * squared_distance(x, y)).exp(),
            Self::Sigmoid { gamma, coef0 } => (gamma * dot(x, y) + coef0).tanh(),
        }
    }
}

/// γ as scikit-learn's `gamma="scale"` sets it, which is Schölkopf's
/// suggestion the paper follows: 1 / (d · Var), the population variance of
/// every value of the training matrix (1 when that variance is 0).
pub fn scale_gamma(points: &[Vec<f64>]) -> f64 {
    let d = points.first().map_or(0, Vec::len);
    let n = (points.len() * d) as f64;
    if n == 0.0 {
        return 1.0;
    }
    let mean = points.iter().flatten().sum::<f64>() / n;
    let var = points
        .iter()
        .flatten()
        .map(|v| (v - mean) * (v - mean))
        .sum::<f64>()
        / n;
    if var > 0.0 {
        1.0 / (d as f64 * var)
    } else {
        1.0
    }
}

/// The most training points a model takes: the kernel matrix is kept whole
/// (8 bytes a pair: 128 MiB at this size).
pub const MAX_TRAINING_POINTS: usize = 4096;

#[derive(Debug, Clone, PartialEq)]
pub enum SvmError {
    /// ν must be in (0, 1].
    Nu(f64),
    /// γ must be a finite number above 0.
    Gamma(f64),
    /// c₀ must be finite.
    Coef0(f64),
    NoPoints,
    TooManyPoints(usize),
    Points(DbscanError),
    /// `scale` gave no usable γ (the values' variance overflowed).
    ScaleGamma,
    /// A kernel value is not a number (the values are too large for it).
    Kernel,
    /// No multiplier ended strictly between its bounds and the bounds leave
    /// ρ open (ν too close to 1 for these points).
    Degenerate,
    /// A test point's decision is not a number.
    Decision(usize),
    /// A test point's length differs from the training points'.
    Dimension {
        index: usize,
        len: usize,
        expected: usize,
    },
}

impl fmt::Display for SvmError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Nu(nu) => write!(f, "--nu must be above 0 and at most 1, not {nu}"),
            Self::Gamma(g) => write!(f, "--gamma must be a finite number above 0, not {g}"),
            Self::Coef0(c) => write!(f, "--coef0 must be a finite number, not {c}"),
            Self::NoPoints => write!(f, "there are no training points"),
            Self::TooManyPoints(n) => {
                write!(f, "{n} training points: at most {MAX_TRAINING_POINTS}")
            }
            Self::Points(e) => e.fmt(f),
            Self::ScaleGamma => write!(
                f,
                "--gamma scale: the values' variance is too large to give a γ; scale the points or give --gamma"
            ),
            Self::Kernel => write!(
                f,
                "a kernel value is not a number: the values are too large for this kernel and γ"
            ),
            Self::Degenerate => write!(
                f,
                "every training point is a bounded support vector, which leaves ρ undetermined: use a smaller --nu"
            ),
            Self::Decision(i) => write!(
                f,
                "test point {i}: the decision is not a number (its values are too large)"
            ),
            Self::Dimension {
                index,
                len,
                expected,
            } => {
                write!(
                    f,
                    "test point {index} has {len} values where the training points have {expected}"
                )
            }
        }
    }
}

impl std::error::Error for SvmError {}

/// A trained one-class SVM: its support vectors with their multipliers.
#[derive(Debug, Clone, PartialEq)]
pub struct OneClassSvm {
    pub kernel: Kernel,
    pub support: Vec<Vec<f64>>,
    pub alpha: Vec<f64>,
    pub rho: f64,
    /// SMO steps taken.
    pub iterations: usize,
}

/// libsvm's stopping tolerance, scikit-learn's default `tol`.
pub const TOLERANCE: f64 = 1e-3;
const TAU: f64 = 1e-12;

impl OneClassSvm {
    pub fn fit(points: &[Vec<f64>], kernel: Kernel, nu: f64) -> Result<Self, SvmError> {
        if !(nu > 0.0 && nu <= 1.0) {
            return Err(SvmError::Nu(nu));
        }
        let (Kernel::Rbf { gamma } | Kernel::Sigmoid { gamma, .. }) = kernel;
        if !(gamma.is_finite() && gamma > 0.0) {
            return Err(SvmError::Gamma(gamma));
        }
        if let Kernel::Sigmoid { coef0, .. } = kernel
            && !coef0.is_finite()
        {
            return Err(SvmError::Coef0(coef0));
        }
        if points.is_empty() {
            return Err(SvmError::NoPoints);
        }
        if points.len() > MAX_TRAINING_POINTS {
            return Err(SvmError::TooManyPoints(points.len()));
        }
        check_points(points).map_err(SvmError::Points)?;
        let l = points.len();
        let q: Vec<Vec<f64>> = (0..l)
            .map(|i| {
                (0..l)
                    .map(|j| kernel.eval(&points[i], &points[j]))
                    .collect()
            })
            .collect();
        if q.iter().flatten().any(|v| !v.is_finite()) {
            return Err(SvmError::Kernel);
        }
        let (alpha, gradient, iterations) = solve(&q, nu);
        let rho = rho(&alpha, &gradient);
        if !rho.is_finite() {
            return Err(SvmError::Degenerate);
        }
        let keep: Vec<usize> = (0..l).filter(|&i| alpha[i] > 0.0).collect();
        Ok(Self {
            kernel,
            support: keep.iter().map(|&i| points[i].clone()).collect(),
            alpha: keep.iter().map(|&i| alpha[i]).collect(),
            rho,
            iterations,
        })
    }

    /// f(x) = Σ αᵢ K(xᵢ, x) − ρ: above 0 inside.
    pub fn decision(&self, x: &[f64]) -> f64 {
        self.support
            .iter()
            .zip(&self.alpha)
            .map(|(s, a)| a * self.kernel.eval(s, x))
            .sum::<f64>()
            - self.rho
    }

    pub fn accepts(&self, x: &[f64]) -> bool {
        self.decision(x) > 0.0
    }

    /// The decisions on `points`, after checking they are as long as the
    /// support vectors and finite.
    pub fn decisions(&self, points: &[Vec<f64>]) -> Result<Vec<f64>, SvmError> {
        let expected = self.support.first().map_or(0, Vec::len);
        for (index, p) in points.iter().enumerate() {
            if p.len() != expected {
                return Err(SvmError::Dimension {
                    index,
                    len: p.len(),
                    expected,
                });
            }
            if let Some(column) = p.iter().position(|v| !v.is_finite()) {
                return Err(SvmError::Points(DbscanError::NotFinite { index, column }));
            }
        }
        points
            .iter()
            .enumerate()
            .map(|(i, p)| {
                Some(self.decision(p))
                    .filter(|d| d.is_finite())
                    .ok_or(SvmError::Decision(i))
            })
            .collect()
    }

    /// The share of `points` inside.
    pub fn acceptance(&self, points: &[Vec<f64>]) -> f64 {
        if points.is_empty() {
            return 0.0;
        }
        points.iter().filter(|p| self.accepts(p)).count() as f64 / points.len() as f64
    }
}

fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// SMO on the one-class dual (all labels +1, upper bound 1): the
/// multipliers, the final gradient Qα, and the steps taken.
fn solve(q: &[Vec<f64>], nu: f64) -> (Vec<f64>, Vec<f64>, usize) {
    let l = q.len();
    let total = nu * l as f64;
    let whole = total as usize;
    let mut alpha = vec![0.0; l];
    for a in alpha.iter_mut().take(whole) {
        *a = 1.0;
    }
    if whole < l {
        alpha[whole] = total - whole as f64;
    }
    let mut gradient: Vec<f64> = (0..l)
        .map(|i| (0..l).map(|j| q[i][j] * alpha[j]).sum())
        .collect();
    let max_iterations = (100 * l).max(10_000_000);
    let mut iterations = 0;
    while iterations < max_iterations {
        let Some((i, j)) = working_set(q, &alpha, &gradient) else {
            break;
        };
        iterations += 1;
        let (old_i, old_j) = (alpha[i], alpha[j]);
        let mut quad = q[i][i] + q[j][j] - 2.0 * q[i][j];
        if quad <= 0.0 {
            quad = TAU;
        }
        let delta = (gradient[i] - gradient[j]) / quad;
        let sum = old_i + old_j;
        let (mut ai, mut aj) = (old_i - delta, old_j + delta);
        // Back into the box, keeping αᵢ + αⱼ.
        if sum > 1.0 {
            if ai > 1.0 {
                ai = 1.0;
                aj = sum - 1.0;
            }
        } else if aj < 0.0 {
            aj = 0.0;
            ai = sum;
        }
        if sum > 1.0 {
            if aj > 1.0 {
                aj = 1.0;
                ai = sum - 1.0;
            }
        } else if ai < 0.0 {
            ai = 0.0;
            aj = sum;
        }
        alpha[i] = ai;
        alpha[j] = aj;
        let (di, dj) = (ai - old_i, aj - old_j);
        for (k, g) in gradient.iter_mut().enumerate() {
            *g += q[i][k] * di + q[j][k] * dj;
        }
    }
    (alpha, gradient, iterations)
}

/// libsvm's second-order working-set selection (Fan, Chen and Lin 2005)
/// for labels all +1: i is the most violating multiplier that can grow,
/// j the one that can shrink with the largest decrease of the objective;
/// none once the violation is under the tolerance.
fn working_set(q: &[Vec<f64>], alpha: &[f64], gradient: &[f64]) -> Option<(usize, usize)> {
    let mut g_max = f64::NEG_INFINITY;
    let mut i = None;
    for t in 0..alpha.len() {
        if alpha[t] < 1.0 && -gradient[t] >= g_max {
            g_max = -gradient[t];
            i = Some(t);
        }
    }
    let i = i?;
    let mut g_max2 = f64::NEG_INFINITY;
    let mut best = f64::INFINITY;
    let mut j = None;
    for t in 0..alpha.len() {
        if alpha[t] > 0.0 {
            if gradient[t] >= g_max2 {
                g_max2 = gradient[t];
            }
            let diff = g_max + gradient[t];
            if diff > 0.0 {
                let mut quad = q[i][i] + q[t][t] - 2.0 * q[i][t];
                if quad <= 0.0 {
                    quad = TAU;
                }
                let decrease = -diff * diff / quad;
                if decrease <= best {
                    best = decrease;
                    j = Some(t);
                }
            }
        }
    }
    if g_max + g_max2 < TOLERANCE {
        None
    } else {
        j.map(|j| (i, j))
    }
}

/// ρ as libsvm computes it for labels all +1.
fn rho(alpha: &[f64], gradient: &[f64]) -> f64 {
    let (mut upper, mut lower) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut free, mut sum) = (0usize, 0.0);
    for (a, g) in alpha.iter().zip(gradient) {
        if *a >= 1.0 {
            lower = lower.max(*g);
        } else if *a <= 0.0 {
            upper = upper.min(*g);
        } else {
            free += 1;
            sum += g;
        }
    }
    if free > 0 {
        sum / free as f64
    } else {
        (upper + lower) / 2.0
    }
}

/// Which kernel a symbol classifier uses, and how its γ is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KernelKind {
    Rbf,
    Sigmoid,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gamma {
    /// [`scale_gamma`] of each classifier's own training points.
    Scale,
    Value(f64),
}

/// How to train a symbol's classifier. The defaults are the authors' code's
/// (design note §3): sigmoid kernel, ν = 0.1, γ = "scale", c₀ = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SvmSettings {
    pub kernel: KernelKind,
    pub nu: f64,
    pub gamma: Gamma,
    pub coef0: f64,
}

impl Default for SvmSettings {
    fn default() -> Self {
        Self {
            kernel: KernelKind::Sigmoid,
            nu: 0.1,
            gamma: Gamma::Scale,
            coef0: 0.0,
        }
    }
}

impl SvmSettings {
    pub fn kernel_for(&self, points: &[Vec<f64>]) -> Kernel {
        let gamma = match self.gamma {
            Gamma::Scale => scale_gamma(points),
            Gamma::Value(g) => g,
        };
        match self.kernel {
            KernelKind::Rbf => Kernel::Rbf { gamma },
            KernelKind::Sigmoid => Kernel::Sigmoid {
                gamma,
                coef0: self.coef0,
            },
        }
    }

    /// The settings' own errors, before any point is read.
    pub fn check(&self) -> Result<(), SvmError> {
        if !(self.nu > 0.0 && self.nu <= 1.0) {
            return Err(SvmError::Nu(self.nu));
        }
        if let Gamma::Value(g) = self.gamma
            && !(g.is_finite() && g > 0.0)
        {
            return Err(SvmError::Gamma(g));
        }
        if !self.coef0.is_finite() {
            return Err(SvmError::Coef0(self.coef0));
        }
        Ok(())
    }

    pub fn fit(&self, points: &[Vec<f64>]) -> Result<OneClassSvm, SvmError> {
        self.check()?;
        let kernel = self.kernel_for(points);
        let (Kernel::Rbf { gamma } | Kernel::Sigmoid { gamma, .. }) = kernel;
        if self.gamma == Gamma::Scale && !(gamma.is_finite() && gamma > 0.0) {
            return Err(SvmError::ScaleGamma);
        }
        OneClassSvm::fit(points, kernel, self.nu)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Points uniform in a square of side `spread` around `centre` (the merge tests' too).
    pub(crate) fn blob(
        rng: &mut ChaCha8Rng,
        n: usize,
        centre: &[f64],
        spread: f64,
    ) -> Vec<Vec<f64>> {
        (0..n)
            .map(|_| {
                centre
                    .iter()
                    .map(|c| c + spread * (rng.random::<f64>() - 0.5))
                    .collect()
            })
            .collect()
    }

    /// The dual's optimality (KKT) conditions at libsvm's tolerance: with
    /// ρ, a multiplier at 0 has gradient ≥ ρ, at 1 ≤ ρ, and in between = ρ.
    fn assert_optimal(points: &[Vec<f64>], kernel: Kernel, nu: f64) {
        let model = OneClassSvm::fit(points, kernel, nu).unwrap();
        let total: f64 = model.alpha.iter().sum();
        assert!(
            (total - nu * points.len() as f64).abs() < 1e-9,
            "Σα = {total}"
        );
        assert!(model.alpha.iter().all(|a| (0.0..=1.0).contains(a)));
        for p in points {
            // Σ αⱼ K(xⱼ, x) is the gradient; the decision is it minus ρ.
            let f = model.decision(p);
            let a: f64 = model
                .support
                .iter()
                .zip(&model.alpha)
                .filter(|(s, _)| *s == p)
                .map(|(_, a)| *a)
                .sum();
            if a <= 0.0 {
                assert!(f >= -TOLERANCE, "a point outside the support with f = {f}");
            } else if a >= 1.0 {
                assert!(f <= TOLERANCE, "a bounded support vector with f = {f}");
            } else {
                assert!(f.abs() <= TOLERANCE, "a free support vector with f = {f}");
            }
        }
    }

    #[test]
    fn the_solution_meets_the_optimality_conditions() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for (n, nu) in [(30, 0.1), (50, 0.5), (80, 0.05), (17, 0.9)] {
            let points = blob(&mut rng, n, &[1.0, 2.0, 3.0], 2.0);
            assert_optimal(&points, Kernel::Rbf { gamma: 0.5 }, nu);
            assert_optimal(
                &points,
                Kernel::Sigmoid {
                    gamma: scale_gamma(&points),
                    coef0: 0.0,
                },
                nu,
            );
        }
    }

    #[test]
    fn about_nu_of_the_training_points_fall_outside() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let points = blob(&mut rng, 400, &[0.0, 0.0], 4.0);
        let model = SvmSettings {
            kernel: KernelKind::Rbf,
            nu: 0.2,
            gamma: Gamma::Value(0.3),
            coef0: 0.0,
        }
        .fit(&points)
        .unwrap();
        let outside = 1.0 - model.acceptance(&points);
        // ν bounds the share of outliers from above and of support vectors from below.
        assert!(outside <= 0.2 + 0.02, "outside {outside}");
        assert!(model.alpha.len() as f64 >= 0.2 * 400.0);
        // Far away is outside; the centre is inside.
        assert!(!model.accepts(&[20.0, 20.0]));
        assert!(model.accepts(&[0.0, 0.0]));
    }

    #[test]
    fn two_points_split_the_multipliers_evenly() {
        // ν = ½ of two points: α starts at (1, 0); one SMO step makes it (½, ½),
        // and ρ is then the free multipliers' gradient, ½ (K₀₀ + K₀₁).
        let points = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
        let kernel = Kernel::Sigmoid {
            gamma: 0.5,
            coef0: 0.1,
        };
        let model = OneClassSvm::fit(&points, kernel, 0.5).unwrap();
        assert_eq!(model.iterations, 1);
        assert!(
            model.alpha.iter().all(|a| (a - 0.5).abs() < 1e-12),
            "{:?}",
            model.alpha
        );
        let rho = 0.5 * (0.6f64.tanh() + 0.1f64.tanh());
        assert!((model.rho - rho).abs() < 1e-12);
        // tanh(0.5 · 1 + 0.1) from each support vector, halved and summed.
        assert!((model.decision(&[1.0, 1.0]) - (0.6f64.tanh() - rho)).abs() < 1e-12);
        assert!(model.accepts(&[1.0, 1.0]));
    }

    #[test]
    fn scale_gamma_is_one_over_dimension_times_variance() {
        let points = vec![vec![0.0, 2.0], vec![4.0, 2.0]];
        // Values 0, 2, 4, 2: mean 2, variance 2.
        assert!((scale_gamma(&points) - 1.0 / 4.0).abs() < 1e-12);
        assert_eq!(scale_gamma(&[vec![3.0, 3.0]]), 1.0);
    }

    #[test]
    fn bad_settings_and_points_are_named() {
        let p = vec![vec![0.0, 1.0]];
        assert_eq!(
            OneClassSvm::fit(&p, Kernel::Rbf { gamma: 1.0 }, 0.0),
            Err(SvmError::Nu(0.0))
        );
        assert_eq!(
            OneClassSvm::fit(&p, Kernel::Rbf { gamma: -1.0 }, 0.5),
            Err(SvmError::Gamma(-1.0))
        );
        assert!(matches!(
            OneClassSvm::fit(
                &p,
                Kernel::Sigmoid {
                    gamma: 1.0,
                    coef0: f64::NAN
                },
                0.5
            ),
            Err(SvmError::Coef0(_))
        ));
        assert_eq!(
            OneClassSvm::fit(&[], Kernel::Rbf { gamma: 1.0 }, 0.5),
            Err(SvmError::NoPoints)
        );
        let model = OneClassSvm::fit(&p, Kernel::Rbf { gamma: 1.0 }, 0.5).unwrap();
        assert_eq!(
            model.decisions(&[vec![1.0]]),
            Err(SvmError::Dimension {
                index: 0,
                len: 1,
                expected: 2
            })
        );
        assert_eq!(
            SvmError::Nu(2.0).to_string(),
            "--nu must be above 0 and at most 1, not 2"
        );
        // ν = 1 leaves every multiplier at its bound and ρ open, as in libsvm (scikit-learn refuses that fit too).
        let two = vec![vec![0.0, 1.0], vec![1.0, 0.0]];
        assert_eq!(
            OneClassSvm::fit(&two, Kernel::Rbf { gamma: 1.0 }, 1.0),
            Err(SvmError::Degenerate)
        );
        // Values too large for the kernel (∞ − ∞ in a product), or for γ from their variance.
        let huge = vec![vec![1e200, 1e200], vec![1e200, -1e200]];
        assert_eq!(
            OneClassSvm::fit(
                &huge,
                Kernel::Sigmoid {
                    gamma: 1.0,
                    coef0: 0.0
                },
                0.5
            ),
            Err(SvmError::Kernel)
        );
        let scale = SvmSettings {
            kernel: KernelKind::Rbf,
            nu: 0.5,
            gamma: Gamma::Scale,
            coef0: 0.0,
        };
        assert_eq!(
            scale
                .fit(&[vec![1e160, 0.0], vec![-1e160, 1.0]])
                .unwrap_err(),
            SvmError::ScaleGamma
        );
        let sigmoid = OneClassSvm::fit(
            &[vec![2.0, 2.0]],
            Kernel::Sigmoid {
                gamma: 0.5,
                coef0: 0.0,
            },
            0.5,
        )
        .unwrap();
        assert_eq!(
            sigmoid.decisions(&[vec![0.0, 0.0], vec![1e308, -1e308]]),
            Err(SvmError::Decision(1))
        );
    }
}
