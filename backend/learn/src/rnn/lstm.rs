//! The LSTM layer and its tanh output layer: parameters, the forward pass
//! over a batch of sequences (time-major: step t of sequence s at row
//! t·B + s), one step at a time for closed-loop generation, and the
//! backward pass through the whole sequence.

use super::activations;
use super::gemm::{gemm, gemm_at_b};
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Which cell: with peephole connections (the paper, §2.2) or without (the
/// authors' code, Chainer's `L.LSTM`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "lowercase")]
pub enum Cell {
    Peephole,
    Plain,
}

/// The parameters, row-major; the four gates' rows in the order i, f, g, o.
#[derive(Debug, Clone, PartialEq)]
pub struct Lstm {
    pub cell: Cell,
    pub input_size: usize,
    pub hidden_size: usize,
    pub output_size: usize,
    /// 4H × I.
    pub w_ih: Vec<f32>,
    /// 4H × H.
    pub w_hh: Vec<f32>,
    /// 4H.
    pub b: Vec<f32>,
    /// H each; zero (and unused) for the plain cell.
    pub p_i: Vec<f32>,
    pub p_f: Vec<f32>,
    pub p_o: Vec<f32>,
    /// O × H.
    pub w_out: Vec<f32>,
    /// O.
    pub b_out: Vec<f32>,
}

/// Where one step writes: the state after it, the gates and tanh(c).
struct StepOut<'a> {
    h: &'a mut [f32],
    c: &'a mut [f32],
    gates: &'a mut [f32],
    tanh_c: &'a mut [f32],
}

/// Gradients, shaped like the parameters.
pub type Grads = Lstm;

/// What the forward pass keeps for the backward pass.
#[derive(Debug, Clone)]
pub struct Trace {
    pub steps: usize,
    pub batch: usize,
    /// T × B × I.
    xs: Vec<f32>,
    /// (T + 1) × B × H: the states before each step, then after the last.
    h: Vec<f32>,
    c: Vec<f32>,
    /// T × B × 4H: the activated gates i, f, g, o.
    gates: Vec<f32>,
    /// T × B × H.
    tanh_c: Vec<f32>,
    /// T × B × O: the outputs.
    pub y: Vec<f32>,
}

impl Trace {
    /// The memory cells after step `t` (B × H), for the paper's PCA plots.
    pub fn cells_after(&self, t: usize, hidden: usize) -> &[f32] {
        let n = self.batch * hidden;
        &self.c[(t + 1) * n..(t + 2) * n]
    }
}

/// A sample of N(0, sd²) (Box–Muller).
fn normal(rng: &mut impl Rng, sd: f64) -> f32 {
    let u1: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
    let u2: f64 = rng.random();
    ((-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos() * sd) as f32
}

impl Lstm {
    /// All parameters zero.
    pub fn zeros(cell: Cell, input_size: usize, hidden_size: usize, output_size: usize) -> Lstm {
        let (i, h, o) = (input_size, hidden_size, output_size);
        Lstm {
            cell,
            input_size,
            hidden_size,
            output_size,
            w_ih: vec![0.0; 4 * h * i],
            w_hh: vec![0.0; 4 * h * h],
            b: vec![0.0; 4 * h],
            p_i: vec![0.0; h],
            p_f: vec![0.0; h],
            p_o: vec![0.0; h],
            w_out: vec![0.0; o * h],
            b_out: vec![0.0; o],
        }
    }

    /// Initialised as the authors' Chainer code did (design note §3): input
    /// weights N(0, 1/I), recurrent and output weights N(0, 1/H), biases and
    /// peepholes zero (the forget bias included).
    pub fn new(
        cell: Cell,
        input_size: usize,
        hidden_size: usize,
        output_size: usize,
        rng: &mut impl Rng,
    ) -> Lstm {
        let mut m = Lstm::zeros(cell, input_size, hidden_size, output_size);
        let (si, sh) = (
            (1.0 / input_size.max(1) as f64).sqrt(),
            (1.0 / hidden_size.max(1) as f64).sqrt(),
        );
        m.w_ih.iter_mut().for_each(|w| *w = normal(rng, si));
        m.w_hh.iter_mut().for_each(|w| *w = normal(rng, sh));
        m.w_out.iter_mut().for_each(|w| *w = normal(rng, sh));
        m
    }

    /// Every parameter vector, in a fixed order (for the optimiser).
    pub fn tensors_mut(&mut self) -> [&mut Vec<f32>; 8] {
        [
            &mut self.w_ih,
            &mut self.w_hh,
            &mut self.b,
            &mut self.p_i,
            &mut self.p_f,
            &mut self.p_o,
            &mut self.w_out,
            &mut self.b_out,
        ]
    }

    pub fn tensors(&self) -> [&Vec<f32>; 8] {
        [
            &self.w_ih,
            &self.w_hh,
            &self.b,
            &self.p_i,
            &self.p_f,
            &self.p_o,
            &self.w_out,
            &self.b_out,
        ]
    }

    fn peephole(&self) -> bool {
        self.cell == Cell::Peephole
    }

    /// One step for a batch: reads x (B × I) and the state before it (h, c:
    /// B × H each), writes the state after it with the gates (B × 4H: i, f,
    /// g, o) and tanh(c), and returns the outputs (B × O).
    fn step_into(
        &self,
        batch: usize,
        x: &[f32],
        (h_prev, c_prev): (&[f32], &[f32]),
        out: StepOut<'_>,
    ) -> Vec<f32> {
        let StepOut {
            h,
            c,
            gates,
            tanh_c,
        } = out;
        let (i_n, h_n, o_n) = (self.input_size, self.hidden_size, self.output_size);
        for row in gates.chunks_mut(4 * h_n) {
            row.copy_from_slice(&self.b);
        }
        gemm(batch, i_n, 4 * h_n, x, &self.w_ih, true, 1.0, gates);
        gemm(batch, h_n, 4 * h_n, h_prev, &self.w_hh, true, 1.0, gates);
        let peep = self.peephole();
        for s in 0..batch {
            let z = &mut gates[s * 4 * h_n..(s + 1) * 4 * h_n];
            let cp = &c_prev[s * h_n..(s + 1) * h_n];
            let cs = &mut c[s * h_n..(s + 1) * h_n];
            let (hs, ts) = (
                &mut h[s * h_n..(s + 1) * h_n],
                &mut tanh_c[s * h_n..(s + 1) * h_n],
            );
            let (zi, rest) = z.split_at_mut(h_n);
            let (zf, rest) = rest.split_at_mut(h_n);
            let (zg, zo) = rest.split_at_mut(h_n);
            if peep {
                for k in 0..h_n {
                    zi[k] += self.p_i[k] * cp[k];
                    zf[k] += self.p_f[k] * cp[k];
                }
            }
            activations::sigmoid(zi);
            activations::sigmoid(zf);
            activations::tanh(zg);
            for k in 0..h_n {
                cs[k] = zf[k] * cp[k] + zi[k] * zg[k];
            }
            if peep {
                for k in 0..h_n {
                    zo[k] += self.p_o[k] * cs[k];
                }
            }
            activations::sigmoid(zo);
            ts.copy_from_slice(cs);
            activations::tanh(ts);
            for k in 0..h_n {
                hs[k] = zo[k] * ts[k];
            }
        }
        let mut y = Vec::with_capacity(batch * o_n);
        for _ in 0..batch {
            y.extend_from_slice(&self.b_out);
        }
        gemm(batch, h_n, o_n, h, &self.w_out, true, 1.0, &mut y);
        activations::tanh(&mut y);
        y
    }

    /// One step without keeping anything: the state (B × H each) is updated
    /// in place and the outputs (B × O) returned. For closed-loop generation.
    pub fn step(&self, batch: usize, x: &[f32], h: &mut Vec<f32>, c: &mut Vec<f32>) -> Vec<f32> {
        let n = batch * self.hidden_size;
        let (mut h2, mut c2, mut t2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut gates = vec![0.0; 4 * n];
        let out = StepOut {
            h: &mut h2,
            c: &mut c2,
            gates: &mut gates,
            tanh_c: &mut t2,
        };
        let y = self.step_into(batch, x, (h, c), out);
        *h = h2;
        *c = c2;
        y
    }

    /// The forward pass over `steps` × `batch` inputs (time-major), from the
    /// zero state, keeping what the backward pass needs.
    pub fn forward(&self, xs: &[f32], steps: usize, batch: usize) -> Trace {
        let (i_n, h_n, o_n) = (self.input_size, self.hidden_size, self.output_size);
        assert_eq!(
            xs.len(),
            steps * batch * i_n,
            "inputs are steps × batch × input_size"
        );
        let n = batch * h_n;
        let mut tr = Trace {
            steps,
            batch,
            xs: xs.to_vec(),
            h: vec![0.0; (steps + 1) * n],
            c: vec![0.0; (steps + 1) * n],
            gates: vec![0.0; steps * 4 * n],
            tanh_c: vec![0.0; steps * n],
            y: Vec::with_capacity(steps * batch * o_n),
        };
        for t in 0..steps {
            let x = &xs[t * batch * i_n..(t + 1) * batch * i_n];
            let (h_before, h_after) = tr.h.split_at_mut((t + 1) * n);
            let (c_before, c_after) = tr.c.split_at_mut((t + 1) * n);
            let out = StepOut {
                h: &mut h_after[..n],
                c: &mut c_after[..n],
                gates: &mut tr.gates[t * 4 * n..(t + 1) * 4 * n],
                tanh_c: &mut tr.tanh_c[t * n..(t + 1) * n],
            };
            let y = self.step_into(batch, x, (&h_before[t * n..], &c_before[t * n..]), out);
            tr.y.extend_from_slice(&y);
        }
        tr
    }

    /// The gradients of a loss whose gradient with respect to the outputs is
    /// `dy` (T × B × O), through every step back to the first.
    pub fn backward(&self, tr: &Trace, dy: &[f32]) -> Grads {
        let (i_n, h_n, o_n) = (self.input_size, self.hidden_size, self.output_size);
        let (steps, batch) = (tr.steps, tr.batch);
        assert_eq!(dy.len(), steps * batch * o_n);
        let n = batch * h_n;
        let mut g = Lstm::zeros(self.cell, i_n, h_n, o_n);
        let peep = self.peephole();
        let mut dh_next = vec![0.0f32; n];
        let mut dc_next = vec![0.0f32; n];
        let mut dz = vec![0.0f32; 4 * n];
        let mut dpre_y = vec![0.0f32; batch * o_n];
        for t in (0..steps).rev() {
            let h_prev = &tr.h[t * n..(t + 1) * n];
            let h_now = &tr.h[(t + 1) * n..(t + 2) * n];
            let c_prev = &tr.c[t * n..(t + 1) * n];
            let c_now = &tr.c[(t + 1) * n..(t + 2) * n];
            let gates = &tr.gates[t * 4 * n..(t + 1) * 4 * n];
            let tanh_c = &tr.tanh_c[t * n..(t + 1) * n];
            let y = &tr.y[t * batch * o_n..(t + 1) * batch * o_n];
            // The output layer.
            for (k, d) in dpre_y.iter_mut().enumerate() {
                *d = dy[t * batch * o_n + k] * (1.0 - y[k] * y[k]);
            }
            gemm_at_b(o_n, batch, h_n, &dpre_y, h_now, &mut g.w_out);
            for row in dpre_y.chunks(o_n) {
                g.b_out.iter_mut().zip(row).for_each(|(b, d)| *b += d);
            }
            // dh = dpre_y · W_out + what flows back from step t + 1.
            let mut dh = dh_next.clone();
            gemm(batch, o_n, h_n, &dpre_y, &self.w_out, false, 1.0, &mut dh);
            for s in 0..batch {
                let z = &gates[s * 4 * h_n..(s + 1) * 4 * h_n];
                let d = &mut dz[s * 4 * h_n..(s + 1) * 4 * h_n];
                for k in 0..h_n {
                    let j = s * h_n + k;
                    let (i, f, gg, o) = (z[k], z[h_n + k], z[2 * h_n + k], z[3 * h_n + k]);
                    let (pi, pf, po) = if peep {
                        (self.p_i[k], self.p_f[k], self.p_o[k])
                    } else {
                        (0.0, 0.0, 0.0)
                    };
                    let dpre_o = dh[j] * tanh_c[j] * o * (1.0 - o);
                    // c reaches the loss through h, through o's peephole, and through step t + 1.
                    let dc = dh[j] * o * (1.0 - tanh_c[j] * tanh_c[j]) + dc_next[j] + dpre_o * po;
                    let dpre_i = dc * gg * i * (1.0 - i);
                    let dpre_f = dc * c_prev[j] * f * (1.0 - f);
                    let dpre_g = dc * i * (1.0 - gg * gg);
                    d[k] = dpre_i;
                    d[h_n + k] = dpre_f;
                    d[2 * h_n + k] = dpre_g;
                    d[3 * h_n + k] = dpre_o;
                    dc_next[j] = dc * f + dpre_i * pi + dpre_f * pf;
                    if peep {
                        g.p_i[k] += dpre_i * c_prev[j];
                        g.p_f[k] += dpre_f * c_prev[j];
                        g.p_o[k] += dpre_o * c_now[j];
                    }
                }
            }
            let x = &tr.xs[t * batch * i_n..(t + 1) * batch * i_n];
            gemm_at_b(4 * h_n, batch, i_n, &dz, x, &mut g.w_ih);
            gemm_at_b(4 * h_n, batch, h_n, &dz, h_prev, &mut g.w_hh);
            for row in dz.chunks(4 * h_n) {
                g.b.iter_mut().zip(row).for_each(|(b, d)| *b += d);
            }
            gemm(
                batch,
                4 * h_n,
                h_n,
                &dz,
                &self.w_hh,
                false,
                0.0,
                &mut dh_next,
            );
        }
        g
    }
}

/// The paper's loss as the authors' code computes it (design note §3): at
/// each step the mean over the batch and the outputs of the squared error,
/// summed over the steps. Returns the loss and its gradient for `backward`.
pub fn squared_error(y: &[f32], target: &[f32], steps: usize) -> (f64, Vec<f32>) {
    assert_eq!(y.len(), target.len());
    let per_step = (y.len() / steps.max(1)).max(1) as f32;
    let mut loss = 0.0f64;
    let dy = y
        .iter()
        .zip(target)
        .map(|(a, b)| {
            let e = a - b;
            loss += f64::from(e * e / per_step);
            2.0 * e / per_step
        })
        .collect();
    (loss, dy)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn sig(x: f64) -> f64 {
        1.0 / (1.0 + (-x).exp())
    }

    /// The cell written out for one unit, one input and one output, in f64.
    fn reference(m: &Lstm, xs: &[f64]) -> Vec<f64> {
        let w = |v: &Vec<f32>, k: usize| f64::from(v[k]);
        let (mut h, mut c) = (0.0f64, 0.0f64);
        let peep = m.cell == Cell::Peephole;
        let p = |v: &Vec<f32>| if peep { f64::from(v[0]) } else { 0.0 };
        xs.iter()
            .map(|&x| {
                let z = |g: usize| w(&m.w_ih, g) * x + w(&m.w_hh, g) * h + w(&m.b, g);
                let i = sig(z(0) + p(&m.p_i) * c);
                let f = sig(z(1) + p(&m.p_f) * c);
                let g = z(2).tanh();
                c = f * c + i * g;
                let o = sig(z(3) + p(&m.p_o) * c);
                h = o * c.tanh();
                (w(&m.w_out, 0) * h + w(&m.b_out, 0)).tanh()
            })
            .collect()
    }

    fn fixed(cell: Cell) -> Lstm {
        Lstm {
            cell,
            input_size: 1,
            hidden_size: 1,
            output_size: 1,
            w_ih: vec![0.5, -0.3, 0.8, 0.2],
            w_hh: vec![0.1, 0.4, -0.6, 0.3],
            b: vec![0.05, 0.6, -0.1, 0.0],
            p_i: vec![0.3],
            p_f: vec![-0.2],
            p_o: vec![0.7],
            w_out: vec![1.3],
            b_out: vec![-0.2],
        }
    }

    #[test]
    fn the_forward_pass_equals_the_cell_written_out() {
        let xs = [0.8, 0.0, -0.8, 0.8, 0.3];
        for cell in [Cell::Peephole, Cell::Plain] {
            let m = fixed(cell);
            let want = reference(&m, &xs);
            let x32: Vec<f32> = xs.iter().map(|&x| x as f32).collect();
            let got = m.forward(&x32, xs.len(), 1).y;
            for (a, b) in got.iter().zip(&want) {
                assert!(
                    (f64::from(*a) - b).abs() < 1e-6,
                    "{cell:?}: {got:?} vs {want:?}"
                );
            }
            // One step at a time gives the same.
            let (mut h, mut c) = (vec![0.0], vec![0.0]);
            for (t, &x) in x32.iter().enumerate() {
                let y = m.step(1, &[x], &mut h, &mut c);
                assert!((y[0] - got[t]).abs() < 1e-7);
            }
        }
        // The peepholes matter: the two cells differ on the same weights.
        let a = fixed(Cell::Peephole).forward(&[0.8, 0.8], 2, 1).y;
        let b = fixed(Cell::Plain).forward(&[0.8, 0.8], 2, 1).y;
        assert!((a[1] - b[1]).abs() > 1e-3);
    }

    /// The loss of `m` on fixed inputs and targets, in f64 for the differences.
    fn loss_of(m: &Lstm, xs: &[f32], target: &[f32], steps: usize, batch: usize) -> f64 {
        let y = m.forward(xs, steps, batch).y;
        squared_error(&y, target, steps).0
    }

    #[test]
    fn gradients_agree_with_finite_differences_for_both_cells() {
        let (steps, batch, i_n, h_n, o_n) = (6, 3, 4, 5, 2);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let xs: Vec<f32> = (0..steps * batch * i_n)
            .map(|_| rng.random_range(-1.0..1.0))
            .collect();
        let target: Vec<f32> = (0..steps * batch * o_n)
            .map(|_| rng.random_range(-0.8..0.8))
            .collect();
        for cell in [Cell::Peephole, Cell::Plain] {
            let mut m = Lstm::new(cell, i_n, h_n, o_n, &mut rng);
            // Non-zero biases and peepholes, so every path carries gradient.
            for t in [&mut m.b, &mut m.p_i, &mut m.p_f, &mut m.p_o, &mut m.b_out] {
                t.iter_mut().for_each(|v| *v = rng.random_range(-0.5..0.5));
            }
            if cell == Cell::Plain {
                for t in [&mut m.p_i, &mut m.p_f, &mut m.p_o] {
                    t.iter_mut().for_each(|v| *v = 0.0);
                }
            }
            let tr = m.forward(&xs, steps, batch);
            let (_, dy) = squared_error(&tr.y, &target, steps);
            let g = m.backward(&tr, &dy);
            let eps = 1e-2f32;
            let mut checked = 0;
            for (ti, grads) in g.tensors().iter().enumerate() {
                let peephole = (3..6).contains(&ti);
                for k in 0..grads.len() {
                    let mut plus = m.clone();
                    plus.tensors_mut()[ti][k] += eps;
                    let mut minus = m.clone();
                    minus.tensors_mut()[ti][k] -= eps;
                    let numeric = (loss_of(&plus, &xs, &target, steps, batch)
                        - loss_of(&minus, &xs, &target, steps, batch))
                        / (2.0 * f64::from(eps));
                    let analytic = f64::from(grads[k]);
                    if cell == Cell::Plain && peephole {
                        // The plain cell has no peepholes: no gradient, whatever they hold.
                        assert_eq!(analytic, 0.0);
                        continue;
                    }
                    let tol = 2e-3 + 2e-2 * numeric.abs().max(analytic.abs());
                    assert!(
                        (numeric - analytic).abs() < tol,
                        "{cell:?} tensor {ti} [{k}]: numeric {numeric}, analytic {analytic}"
                    );
                    checked += 1;
                }
            }
            assert!(checked > 200, "{checked}");
        }
    }

    #[test]
    fn the_loss_is_summed_over_steps_and_averaged_within_one() {
        let (loss, dy) = squared_error(&[0.5, -0.5, 0.0, 1.0], &[0.0, 0.0, 0.0, 0.0], 2);
        // Step 1: (0.25 + 0.25) / 2; step 2: (0 + 1) / 2.
        assert!((loss - 0.75).abs() < 1e-9);
        assert_eq!(dy, [0.5, -0.5, 0.0, 1.0]);
    }
}
