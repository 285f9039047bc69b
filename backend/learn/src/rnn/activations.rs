//! The gates' activations over whole rows, eight lanes at a time with
//! `wide`'s SIMD `exp` and `tanh` (the scalar library calls took about a
//! sixth of a training step). A row's tail is padded to a full vector, so
//! every element goes through the same arithmetic.

use wide::f32x8;

/// Applies `f` to `v` in place, eight values at a time.
fn each_lane(v: &mut [f32], f: impl Fn(f32x8) -> f32x8) {
    let mut chunks = v.chunks_exact_mut(8);
    for chunk in &mut chunks {
        let lanes: [f32; 8] = chunk.try_into().expect("a chunk of eight");
        chunk.copy_from_slice(&f(f32x8::from_array(lanes)).to_array());
    }
    let tail = chunks.into_remainder();
    if !tail.is_empty() {
        let mut lanes = [0.0f32; 8];
        lanes[..tail.len()].copy_from_slice(tail);
        let out = f(f32x8::from_array(lanes)).to_array();
        tail.copy_from_slice(&out[..tail.len()]);
    }
}

/// σ(v) = 1 / (1 + e^−v), in place.
pub(crate) fn sigmoid(v: &mut [f32]) {
    each_lane(v, |x| f32x8::ONE / (f32x8::ONE + (-x).exp()));
}

/// tanh(v), in place.
pub(crate) fn tanh(v: &mut [f32]) {
    each_lane(v, f32x8::tanh);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn they_agree_with_the_scalar_functions_over_the_range_the_gates_see() {
        // 1,001 values from −30 to 30: whole vectors and a tail of one.
        let xs: Vec<f32> = (0..=1000).map(|i| -30.0 + 0.06 * i as f32).collect();
        let (mut s, mut t) = (xs.clone(), xs.clone());
        sigmoid(&mut s);
        tanh(&mut t);
        for ((x, s), t) in xs.iter().zip(&s).zip(&t) {
            let (sx, tx) = (1.0 / (1.0 + (-x).exp()), x.tanh());
            assert!((s - sx).abs() <= 1e-6 * sx, "σ({x}) = {s}, not {sx}");
            assert!((t - tx).abs() <= 3e-7, "tanh({x}) = {t}, not {tx}");
        }
        // Far out, no NaN: σ saturates to 0 and 1.
        let mut far = [-1e4f32, 1e4, -100.0, 100.0];
        sigmoid(&mut far);
        assert_eq!(far, [0.0, 1.0, 0.0, 1.0]);
    }
}
