//! Adam (Kingma & Ba) over an [`Lstm`]'s parameters, after clipping the
//! gradients' global L2 norm, as the authors' Chainer code trained (design
//! note §3: β1 0.95 there; the paper gives only α = 0.001).

use super::lstm::{Grads, Lstm};

/// Serialisable, so that a training job's checkpoint resumes where it stopped.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Adam {
    pub lr: f32,
    pub beta1: f32,
    pub beta2: f32,
    pub eps: f32,
    /// Gradients whose global L2 norm exceeds this are scaled down to it.
    pub clip_norm: Option<f32>,
    t: i32,
    m: Vec<Vec<f32>>,
    v: Vec<Vec<f32>>,
}

impl Adam {
    pub fn new(lr: f32) -> Adam {
        Adam {
            lr,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            clip_norm: Some(10.0),
            t: 0,
            m: Vec::new(),
            v: Vec::new(),
        }
    }

    /// Updates taken so far.
    pub fn steps(&self) -> i32 {
        self.t
    }

    /// The global L2 norm of the gradients.
    pub fn norm(grads: &Grads) -> f32 {
        grads
            .tensors()
            .iter()
            .flat_map(|t| t.iter())
            .map(|g| g * g)
            .sum::<f32>()
            .sqrt()
    }

    /// One update of `params` by `grads`; returns the gradients' norm before clipping.
    pub fn step(&mut self, params: &mut Lstm, grads: &Grads) -> f32 {
        let norm = Adam::norm(grads);
        let scale = match self.clip_norm {
            Some(c) if norm > c => c / norm,
            _ => 1.0,
        };
        if self.m.is_empty() {
            self.m = grads.tensors().iter().map(|t| vec![0.0; t.len()]).collect();
            self.v = self.m.clone();
        }
        self.t += 1;
        let (b1, b2) = (self.beta1, self.beta2);
        let correction = (1.0 - b2.powi(self.t)).sqrt() / (1.0 - b1.powi(self.t));
        let step = self.lr * correction;
        for (ti, (p, g)) in params
            .tensors_mut()
            .into_iter()
            .zip(grads.tensors())
            .enumerate()
        {
            let (m, v) = (&mut self.m[ti], &mut self.v[ti]);
            for k in 0..p.len() {
                let gk = g[k] * scale;
                m[k] = b1 * m[k] + (1.0 - b1) * gk;
                v[k] = b2 * v[k] + (1.0 - b2) * gk * gk;
                p[k] -= step * m[k] / (v[k].sqrt() + self.eps);
            }
        }
        norm
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rnn::lstm::{Cell, squared_error};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn training_lowers_the_loss_of_a_small_sequence_task() {
        // Echo the input of two steps ago: needs memory.
        let (steps, batch) = (12, 8);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut m = Lstm::new(Cell::Peephole, 1, 8, 1, &mut rng);
        let xs: Vec<f32> = (0..steps * batch)
            .map(|k| if (k * 7 + k / 5) % 3 == 0 { 0.8 } else { -0.8 })
            .collect();
        let mut target = vec![0.0; steps * batch];
        for t in 2..steps {
            for s in 0..batch {
                target[t * batch + s] = xs[(t - 2) * batch + s];
            }
        }
        let mut adam = Adam::new(0.01);
        let mut first = None;
        let mut last = 0.0;
        for _ in 0..300 {
            let tr = m.forward(&xs, steps, batch);
            let (loss, dy) = squared_error(&tr.y, &target, steps);
            first.get_or_insert(loss);
            last = loss;
            let g = m.backward(&tr, &dy);
            adam.step(&mut m, &g);
        }
        assert!(last < first.unwrap() * 0.2, "{first:?} → {last}");
        assert_eq!(adam.steps(), 300);
    }

    #[test]
    fn clipping_bounds_the_update() {
        let mut m = Lstm::zeros(Cell::Plain, 1, 1, 1);
        let mut g = Lstm::zeros(Cell::Plain, 1, 1, 1);
        g.b_out[0] = 1000.0;
        let mut adam = Adam::new(0.1);
        let norm = adam.step(&mut m, &g);
        assert_eq!(norm, 1000.0);
        // Adam's first step moves by about lr whatever the scale.
        assert!((m.b_out[0] + 0.1).abs() < 1e-3, "{}", m.b_out[0]);
    }
}
