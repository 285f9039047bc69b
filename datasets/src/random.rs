//! The simulators' draws beyond `rand`'s uniform ones.

use rand::Rng;

/// A standard normal draw (Box–Muller), so the only dependency is `rand`.
pub(crate) fn normal(rng: &mut impl Rng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(1e-12);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}
