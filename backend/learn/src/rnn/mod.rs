//! Recurrent policies of the logic-words paper (Yamada et al., Front.
//! Neurorobot. 2017, §2): one LSTM layer, with peephole connections as the
//! paper says (Gers & Schmidhuber) or the plain cell the authors' code ran,
//! and a tanh output layer that predicts the next joint angles from words,
//! vision and the current joints.
//!
//! - [`lstm`]: the parameters, the forward pass over a batch of sequences
//!   (with what backpropagation through time needs kept), and the backward
//!   pass (full BPTT);
//! - [`format`]: the model file, one JSON format for the studio's model
//!   body and `taskstudio rnn export`;
//! - [`adam`]: Adam with global-norm gradient clipping;
//! - [`pca`]: the first two principal components of memory-cell states;
//! - [`train`]: batches of whole sequences, a teacher-forced update, and
//!   closed-loop generation (predictions fed back as the joint input).
//!
//! The gate order everywhere is i, f, g, o:
//!
//! ```text
//! i = σ(W_ii x + W_hi h₋ + p_i ⊙ c₋ + b_i)     f = σ(W_if x + W_hf h₋ + p_f ⊙ c₋ + b_f)
//! g = tanh(W_ig x + W_hg h₋ + b_g)            c = f ⊙ c₋ + i ⊙ g
//! o = σ(W_io x + W_ho h₋ + p_o ⊙ c + b_o)     h = o ⊙ tanh(c)        y = tanh(W_out h + b_out)
//! ```
//!
//! (plain cell: p = 0). Arithmetic is `f32`; the matrix products go through
//! `ndarray` (matrixmultiply's SGEMM), the activations through `wide`'s SIMD
//! `exp` and `tanh`.

mod activations;
pub mod adam;
pub mod format;
mod gemm;
pub mod lstm;
pub mod pca;
pub mod train;

pub use adam::Adam;
pub use format::ModelFile;
pub use lstm::{Cell, Grads, Lstm, Trace};
pub use train::{Batch, Sequence, closed_loop, train_step};
