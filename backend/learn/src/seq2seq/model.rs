//! The translation network (§III-B): a GRU encoder over word embeddings
//! and a GRU decoder with Bahdanau (additive) attention, trained on the
//! negative log-likelihood of the target symbols.
//!
//! ```text
//! encoder   h_j = GRU(E_src[x_j], h_{j−1}),  h_0 = 0
//! attention u_j = tanh(W_a s + b_a + U_a h_j),  e_j = v_a · u_j,  α = softmax(e),  c = Σ α_j h_j
//! decoder   s_t = GRU([E_tgt[y_{t−1}]; c_t], s_{t−1}),  s_0 = h_last,  y_{−1} = SOS
//! output    log p(y_t) = log_softmax(W_o [s_t; c_t] + b_o)
//! GRU       r = σ(W_ir x + b_ir + W_hr h + b_hr),  z = σ(… z …),
//!           n = tanh(W_in x + b_in + r ⊙ (W_hn h + b_hn)),  h' = (1 − z) ⊙ n + z ⊙ h
//! ```
//!
//! The GRU is PyTorch's, so a PyTorch model of the same sizes is the
//! same function. The paper's sizes: embeddings 50, hidden 256. Every
//! parameter lives in one flat vector (Adam and the finite-difference check
//! walk it); `Slot`s name its parts. Arithmetic is f64.

use rand::Rng;

/// A named matrix inside the flat parameter vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slot {
    pub offset: usize,
    pub rows: usize,
    pub cols: usize,
}

impl Slot {
    pub fn len(&self) -> usize {
        self.rows * self.cols
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn of<'a>(&self, p: &'a [f64]) -> &'a [f64] {
        &p[self.offset..self.offset + self.len()]
    }

    fn of_mut<'a>(&self, p: &'a mut [f64]) -> &'a mut [f64] {
        &mut p[self.offset..self.offset + self.len()]
    }
}

/// One GRU's weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GruSlots {
    pub w_i: Slot,
    pub w_h: Slot,
    pub b_i: Slot,
    pub b_h: Slot,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Sizes {
    pub source_vocab: usize,
    pub target_vocab: usize,
    pub embedding: usize,
    pub hidden: usize,
}

/// Where each parameter is.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    pub sizes: Sizes,
    pub source_embedding: Slot,
    pub encoder: GruSlots,
    pub target_embedding: Slot,
    pub w_a: Slot,
    pub b_a: Slot,
    pub u_a: Slot,
    pub v_a: Slot,
    pub decoder: GruSlots,
    pub w_o: Slot,
    pub b_o: Slot,
    pub total: usize,
}

impl Layout {
    pub fn new(sizes: Sizes) -> Self {
        let mut offset = 0;
        let mut slot = |rows: usize, cols: usize| {
            let s = Slot { offset, rows, cols };
            offset += rows * cols;
            s
        };
        let (e, h) = (sizes.embedding, sizes.hidden);
        let source_embedding = slot(sizes.source_vocab, e);
        let encoder = GruSlots {
            w_i: slot(3 * h, e),
            w_h: slot(3 * h, h),
            b_i: slot(3 * h, 1),
            b_h: slot(3 * h, 1),
        };
        let target_embedding = slot(sizes.target_vocab, e);
        let w_a = slot(h, h);
        let b_a = slot(h, 1);
        let u_a = slot(h, h);
        let v_a = slot(h, 1);
        let decoder = GruSlots {
            w_i: slot(3 * h, e + h),
            w_h: slot(3 * h, h),
            b_i: slot(3 * h, 1),
            b_h: slot(3 * h, 1),
        };
        let w_o = slot(sizes.target_vocab, 2 * h);
        let b_o = slot(sizes.target_vocab, 1);
        Self {
            sizes,
            source_embedding,
            encoder,
            target_embedding,
            w_a,
            b_a,
            u_a,
            v_a,
            decoder,
            w_o,
            b_o,
            total: offset,
        }
    }

    /// PyTorch's defaults: each layer's weights and biases uniform in
    /// ±1/√(its input width) (the hidden size but for the output layer's
    /// 2 × hidden), embeddings standard normal.
    pub fn init(&self, rng: &mut impl Rng) -> Vec<f64> {
        let k = 1.0 / (self.sizes.hidden as f64).sqrt();
        let mut p: Vec<f64> = (0..self.total).map(|_| rng.random_range(-k..k)).collect();
        // The output layer reads [s; c], 2 × hidden wide: nn.Linear's bound is 1/√(fan in).
        let k_out = 1.0 / (2.0 * self.sizes.hidden as f64).sqrt();
        for s in [self.w_o, self.b_o] {
            for v in s.of_mut(&mut p) {
                *v = rng.random_range(-k_out..k_out);
            }
        }
        for s in [self.source_embedding, self.target_embedding] {
            for v in s.of_mut(&mut p) {
                *v = rand_distr::Distribution::sample(&rand_distr::StandardNormal, rng);
            }
        }
        p
    }
}

/// y += W x for a row-major `rows` × `cols` W.
fn mat_vec_add(w: &[f64], cols: usize, x: &[f64], y: &mut [f64]) {
    for (row, out) in w.chunks_exact(cols).zip(y.iter_mut()) {
        *out += row.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
    }
}

/// x_grad += Wᵀ dy, and W_grad += dy xᵀ.
fn mat_vec_back(
    w: &[f64],
    cols: usize,
    x: &[f64],
    dy: &[f64],
    w_grad: &mut [f64],
    x_grad: &mut [f64],
) {
    for ((row, grow), &d) in w
        .chunks_exact(cols)
        .zip(w_grad.chunks_exact_mut(cols))
        .zip(dy)
    {
        if d == 0.0 {
            continue;
        }
        for j in 0..cols {
            x_grad[j] += row[j] * d;
            grow[j] += d * x[j];
        }
    }
}

fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

/// What one GRU step keeps for its backward pass.
#[derive(Debug, Clone)]
struct GruStep {
    x: Vec<f64>,
    h: Vec<f64>,
    r: Vec<f64>,
    z: Vec<f64>,
    n: Vec<f64>,
    /// W_hn h + b_hn.
    hn: Vec<f64>,
    out: Vec<f64>,
}

fn gru_forward(p: &[f64], g: &GruSlots, x: &[f64], h: &[f64]) -> GruStep {
    let hidden = h.len();
    let mut gi = g.b_i.of(p).to_vec();
    mat_vec_add(g.w_i.of(p), g.w_i.cols, x, &mut gi);
    let mut gh = g.b_h.of(p).to_vec();
    mat_vec_add(g.w_h.of(p), g.w_h.cols, h, &mut gh);
    let r: Vec<f64> = (0..hidden).map(|i| sigmoid(gi[i] + gh[i])).collect();
    let z: Vec<f64> = (0..hidden)
        .map(|i| sigmoid(gi[hidden + i] + gh[hidden + i]))
        .collect();
    let hn: Vec<f64> = gh[2 * hidden..].to_vec();
    let n: Vec<f64> = (0..hidden)
        .map(|i| (gi[2 * hidden + i] + r[i] * hn[i]).tanh())
        .collect();
    let out = (0..hidden)
        .map(|i| (1.0 - z[i]) * n[i] + z[i] * h[i])
        .collect();
    GruStep {
        x: x.to_vec(),
        h: h.to_vec(),
        r,
        z,
        n,
        hn,
        out,
    }
}

/// Given d out, adds the weights' gradients and returns (d x, d h).
fn gru_backward(
    p: &[f64],
    g: &GruSlots,
    step: &GruStep,
    d_out: &[f64],
    grad: &mut [f64],
) -> (Vec<f64>, Vec<f64>) {
    let hidden = d_out.len();
    let mut d_gi = vec![0.0; 3 * hidden];
    let mut d_gh = vec![0.0; 3 * hidden];
    let mut d_h: Vec<f64> = (0..hidden).map(|i| d_out[i] * step.z[i]).collect();
    for i in 0..hidden {
        let dn = d_out[i] * (1.0 - step.z[i]);
        let dz = d_out[i] * (step.h[i] - step.n[i]);
        let da_n = dn * (1.0 - step.n[i] * step.n[i]);
        let dr = da_n * step.hn[i];
        let da_r = dr * step.r[i] * (1.0 - step.r[i]);
        let da_z = dz * step.z[i] * (1.0 - step.z[i]);
        d_gi[i] = da_r;
        d_gi[hidden + i] = da_z;
        d_gi[2 * hidden + i] = da_n;
        d_gh[i] = da_r;
        d_gh[hidden + i] = da_z;
        d_gh[2 * hidden + i] = da_n * step.r[i];
    }
    let mut d_x = vec![0.0; step.x.len()];
    mat_vec_back(
        g.w_i.of(p),
        g.w_i.cols,
        &step.x,
        &d_gi,
        g.w_i.of_mut(grad),
        &mut d_x,
    );
    add(g.b_i.of_mut(grad), &d_gi);
    mat_vec_back(
        g.w_h.of(p),
        g.w_h.cols,
        &step.h,
        &d_gh,
        g.w_h.of_mut(grad),
        &mut d_h,
    );
    add(g.b_h.of_mut(grad), &d_gh);
    (d_x, d_h)
}

fn add(a: &mut [f64], b: &[f64]) {
    a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
}

/// One decoder step's attention, kept for backward.
#[derive(Debug, Clone)]
struct AttentionStep {
    query_state: Vec<f64>,
    /// tanh(W_a s + b_a + U_a h_j), per source position.
    u: Vec<Vec<f64>>,
    weights: Vec<f64>,
    context: Vec<f64>,
}

fn attend(
    p: &[f64],
    l: &Layout,
    s: &[f64],
    encoded: &[Vec<f64>],
    keys: &[Vec<f64>],
) -> AttentionStep {
    let mut q = l.b_a.of(p).to_vec();
    mat_vec_add(l.w_a.of(p), l.w_a.cols, s, &mut q);
    let v = l.v_a.of(p);
    let u: Vec<Vec<f64>> = keys
        .iter()
        .map(|k| k.iter().zip(&q).map(|(a, b)| (a + b).tanh()).collect())
        .collect();
    let scores: Vec<f64> = u
        .iter()
        .map(|uj| uj.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect();
    let weights = softmax(&scores);
    let mut context = vec![0.0; s.len()];
    for (a, h) in weights.iter().zip(encoded) {
        for (c, x) in context.iter_mut().zip(h) {
            *c += a * x;
        }
    }
    AttentionStep {
        query_state: s.to_vec(),
        u,
        weights,
        context,
    }
}

pub fn softmax(x: &[f64]) -> Vec<f64> {
    let m = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let e: Vec<f64> = x.iter().map(|v| (v - m).exp()).collect();
    let s: f64 = e.iter().sum();
    e.iter().map(|v| v / s).collect()
}

/// One decoder step's record.
#[derive(Debug, Clone)]
struct DecoderStep {
    previous: usize,
    attention: AttentionStep,
    gru: GruStep,
    probabilities: Vec<f64>,
    target: usize,
}

/// A forward pass over one pair, with what backward needs.
#[derive(Debug, Clone)]
pub struct Pass {
    source: Vec<usize>,
    encoder: Vec<GruStep>,
    encoded: Vec<Vec<f64>>,
    steps: Vec<DecoderStep>,
    pub loss: f64,
}

impl Pass {
    /// Each decoder step's attention weights over the source positions.
    pub fn attention(&self) -> Vec<Vec<f64>> {
        self.steps
            .iter()
            .map(|s| s.attention.weights.clone())
            .collect()
    }
}

fn encode(p: &[f64], l: &Layout, source: &[usize]) -> (Vec<GruStep>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let e = l.sizes.embedding;
    let mut h = vec![0.0; l.sizes.hidden];
    let mut steps = Vec::with_capacity(source.len());
    let emb = l.source_embedding.of(p);
    for &w in source {
        let step = gru_forward(p, &l.encoder, &emb[w * e..(w + 1) * e], &h);
        h = step.out.clone();
        steps.push(step);
    }
    let encoded: Vec<Vec<f64>> = steps.iter().map(|s| s.out.clone()).collect();
    let keys = encoded
        .iter()
        .map(|hj| {
            let mut k = vec![0.0; l.sizes.hidden];
            mat_vec_add(l.u_a.of(p), l.u_a.cols, hj, &mut k);
            k
        })
        .collect();
    (steps, encoded, keys)
}

fn decoder_step(
    p: &[f64],
    l: &Layout,
    previous: usize,
    s: &[f64],
    encoded: &[Vec<f64>],
    keys: &[Vec<f64>],
) -> (AttentionStep, GruStep, Vec<f64>) {
    let e = l.sizes.embedding;
    let attention = attend(p, l, s, encoded, keys);
    let mut x = l.target_embedding.of(p)[previous * e..(previous + 1) * e].to_vec();
    x.extend_from_slice(&attention.context);
    let gru = gru_forward(p, &l.decoder, &x, s);
    let mut joined = gru.out.clone();
    joined.extend_from_slice(&attention.context);
    let mut logits = l.b_o.of(p).to_vec();
    mat_vec_add(l.w_o.of(p), l.w_o.cols, &joined, &mut logits);
    (attention, gru, softmax(&logits))
}

/// The forward pass on `source` → `target` (target ends with EOS). At each
/// step the previous token fed in is the true one when `forced(t)` says so,
/// else the model's own most likely one.
pub fn forward(
    p: &[f64],
    l: &Layout,
    source: &[usize],
    target: &[usize],
    forced: &mut dyn FnMut(usize) -> bool,
) -> Pass {
    let (encoder, encoded, keys) = encode(p, l, source);
    let mut s = encoded
        .last()
        .cloned()
        .unwrap_or_else(|| vec![0.0; l.sizes.hidden]);
    let mut previous = super::vocab::SOS;
    let mut steps = Vec::with_capacity(target.len());
    let mut loss = 0.0;
    for (t, &y) in target.iter().enumerate() {
        let (attention, gru, probabilities) = decoder_step(p, l, previous, &s, &encoded, &keys);
        loss -= probabilities[y].max(1e-300).ln();
        s = gru.out.clone();
        let guess = argmax(&probabilities);
        steps.push(DecoderStep {
            previous,
            attention,
            gru,
            probabilities,
            target: y,
        });
        previous = if forced(t) { y } else { guess };
    }
    Pass {
        source: source.to_vec(),
        encoder,
        encoded,
        steps,
        loss,
    }
}

pub fn argmax(x: &[f64]) -> usize {
    x.iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0, |(i, _)| i)
}

/// The gradient of `pass.loss`, added into `grad`.
pub fn backward(p: &[f64], l: &Layout, pass: &Pass, grad: &mut [f64]) {
    let (e, h) = (l.sizes.embedding, l.sizes.hidden);
    let mut d_encoded = vec![vec![0.0; h]; pass.encoded.len()];
    let mut d_s = vec![0.0; h];
    for step in pass.steps.iter().rev() {
        // Output layer.
        let mut d_logits = step.probabilities.clone();
        d_logits[step.target] -= 1.0;
        let mut joined = step.gru.out.clone();
        joined.extend_from_slice(&step.attention.context);
        let mut d_joined = vec![0.0; 2 * h];
        mat_vec_back(
            l.w_o.of(p),
            l.w_o.cols,
            &joined,
            &d_logits,
            l.w_o.of_mut(grad),
            &mut d_joined,
        );
        add(l.b_o.of_mut(grad), &d_logits);
        add(&mut d_s, &d_joined[..h]);
        let mut d_context = d_joined[h..].to_vec();
        // Decoder GRU.
        let (d_x, d_prev_s) = gru_backward(p, &l.decoder, &step.gru, &d_s, grad);
        let row = step.previous * e;
        add(
            &mut l.target_embedding.of_mut(grad)[row..row + e],
            &d_x[..e],
        );
        add(&mut d_context, &d_x[e..]);
        d_s = d_prev_s;
        // Attention.
        let a = &step.attention;
        let d_weights: Vec<f64> = pass
            .encoded
            .iter()
            .map(|hj| hj.iter().zip(&d_context).map(|(x, y)| x * y).sum())
            .collect();
        for (dh, &w) in d_encoded.iter_mut().zip(&a.weights) {
            for (x, c) in dh.iter_mut().zip(&d_context) {
                *x += w * c;
            }
        }
        let mean: f64 = a.weights.iter().zip(&d_weights).map(|(w, d)| w * d).sum();
        let d_scores: Vec<f64> = a
            .weights
            .iter()
            .zip(&d_weights)
            .map(|(w, d)| w * (d - mean))
            .collect();
        let v = l.v_a.of(p).to_vec();
        let mut d_q = vec![0.0; h];
        for (j, uj) in a.u.iter().enumerate() {
            let dv = l.v_a.of_mut(grad);
            for (g, u) in dv.iter_mut().zip(uj) {
                *g += d_scores[j] * u;
            }
            let d_pre: Vec<f64> = (0..h)
                .map(|i| d_scores[j] * v[i] * (1.0 - uj[i] * uj[i]))
                .collect();
            add(&mut d_q, &d_pre);
            // The key U_a h_j.
            let mut d_h = vec![0.0; h];
            mat_vec_back(
                l.u_a.of(p),
                l.u_a.cols,
                &pass.encoded[j],
                &d_pre,
                l.u_a.of_mut(grad),
                &mut d_h,
            );
            add(&mut d_encoded[j], &d_h);
        }
        add(l.b_a.of_mut(grad), &d_q);
        let mut d_query = vec![0.0; h];
        mat_vec_back(
            l.w_a.of(p),
            l.w_a.cols,
            &a.query_state,
            &d_q,
            l.w_a.of_mut(grad),
            &mut d_query,
        );
        add(&mut d_s, &d_query);
    }
    // The decoder starts from the last encoder state.
    if let Some(last) = d_encoded.last_mut() {
        add(last, &d_s);
    }
    let mut d_h = vec![0.0; h];
    for (j, step) in pass.encoder.iter().enumerate().rev() {
        add(&mut d_h, &d_encoded[j]);
        let (d_x, d_prev) = gru_backward(p, &l.encoder, step, &d_h, grad);
        let row = pass.source[j] * e;
        add(&mut l.source_embedding.of_mut(grad)[row..row + e], &d_x);
        d_h = d_prev;
    }
}

/// Greedy decoding from SOS until EOS or `max_len` tokens (EOS left out).
pub fn decode(
    p: &[f64],
    l: &Layout,
    source: &[usize],
    max_len: usize,
) -> (Vec<usize>, Vec<Vec<f64>>) {
    let (_, encoded, keys) = encode(p, l, source);
    let mut s = encoded
        .last()
        .cloned()
        .unwrap_or_else(|| vec![0.0; l.sizes.hidden]);
    let mut previous = super::vocab::SOS;
    let (mut out, mut attention) = (Vec::new(), Vec::new());
    for _ in 0..max_len {
        let (a, gru, probabilities) = decoder_step(p, l, previous, &s, &encoded, &keys);
        attention.push(a.weights);
        s = gru.out;
        previous = argmax(&probabilities);
        if previous == super::vocab::EOS {
            break;
        }
        out.push(previous);
    }
    (out, attention)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn tiny() -> Layout {
        Layout::new(Sizes {
            source_vocab: 6,
            target_vocab: 5,
            embedding: 3,
            hidden: 4,
        })
    }

    #[test]
    fn attention_weights_sum_to_one() {
        let l = tiny();
        let p = l.init(&mut rand_chacha::ChaCha8Rng::seed_from_u64(1));
        let pass = forward(&p, &l, &[3, 4, 5, 1], &[3, 4, 1], &mut |_| true);
        for w in pass.attention() {
            assert_eq!(w.len(), 4);
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            assert!(w.iter().all(|&x| x > 0.0));
        }
        assert!(pass.loss > 0.0);
    }

    #[test]
    fn gradients_match_finite_differences() {
        let l = tiny();
        let p = l.init(&mut rand_chacha::ChaCha8Rng::seed_from_u64(2));
        let (source, target) = (vec![3, 5, 4, 2, 1], vec![4, 3, 3, 1]);
        // Teacher forcing on steps 0 and 2 only: the others feed the model's own guess.
        let schedule = |t: usize| t.is_multiple_of(2);
        let pass = forward(&p, &l, &source, &target, &mut |t| schedule(t));
        let mut grad = vec![0.0; l.total];
        backward(&p, &l, &pass, &mut grad);
        let fed: Vec<usize> = pass.steps.iter().map(|s| s.previous).collect();
        let h = 1e-6;
        let mut worst: f64 = 0.0;
        for i in 0..l.total {
            let mut losses = [0.0; 2];
            for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
                let mut q = p.clone();
                q[i] += sign * h;
                let moved = forward(&q, &l, &source, &target, &mut |t| schedule(t));
                // So small a step changes no guess: the same tokens are fed in.
                assert_eq!(
                    moved.steps.iter().map(|s| s.previous).collect::<Vec<_>>(),
                    fed
                );
                losses[k] = moved.loss;
            }
            let numeric = (losses[0] - losses[1]) / (2.0 * h);
            let scale = numeric.abs().max(grad[i].abs()).max(1e-4);
            worst = worst.max((numeric - grad[i]).abs() / scale);
        }
        assert!(worst < 1e-5, "worst relative error {worst}");
        // Every part of the network gets a gradient.
        for slot in [
            l.source_embedding,
            l.encoder.w_h,
            l.u_a,
            l.v_a,
            l.w_a,
            l.decoder.w_i,
            l.w_o,
        ] {
            assert!(
                grad[slot.offset..slot.offset + slot.len()]
                    .iter()
                    .any(|g| *g != 0.0),
                "{slot:?}"
            );
        }
    }

    #[test]
    fn decoding_stops_at_the_end_token() {
        let l = tiny();
        let mut p = l.init(&mut rand_chacha::ChaCha8Rng::seed_from_u64(3));
        // A large bias on EOS makes it the first guess.
        p[l.b_o.offset + super::super::vocab::EOS] = 50.0;
        let (out, attention) = decode(&p, &l, &[3, 1], 5);
        assert!(out.is_empty());
        assert_eq!(attention.len(), 1);
    }
}
