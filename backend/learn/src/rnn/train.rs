//! Training and running a model on whole sequences: a batch of sequences
//! cut to the shortest (as the authors' code did, design note §1) and laid
//! out time-major; teacher-forced training with Adam (the code's way, §3:
//! the recorded joints are the input at every step); and closed-loop
//! generation, where the model's prediction is the next step's joint input
//! (the paper's evaluation, §2.2).

use super::adam::Adam;
use super::lstm::{Lstm, squared_error};

/// One sequence: `steps` rows of inputs and the targets of each step.
#[derive(Debug, Clone, PartialEq)]
pub struct Sequence {
    /// steps × input_size.
    pub inputs: Vec<f32>,
    /// steps × output_size.
    pub targets: Vec<f32>,
}

/// A batch: sequences cut to the shortest, interleaved time-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    pub steps: usize,
    pub batch: usize,
    pub inputs: Vec<f32>,
    pub targets: Vec<f32>,
}

impl Batch {
    pub fn new(sequences: &[Sequence], input_size: usize, output_size: usize) -> Batch {
        let steps = sequences
            .iter()
            .map(|s| s.inputs.len() / input_size.max(1))
            .min()
            .unwrap_or(0);
        let batch = sequences.len();
        let mut inputs = Vec::with_capacity(steps * batch * input_size);
        let mut targets = Vec::with_capacity(steps * batch * output_size);
        for t in 0..steps {
            for s in sequences {
                inputs.extend_from_slice(&s.inputs[t * input_size..(t + 1) * input_size]);
                targets.extend_from_slice(&s.targets[t * output_size..(t + 1) * output_size]);
            }
        }
        Batch {
            steps,
            batch,
            inputs,
            targets,
        }
    }
}

/// One teacher-forced update on `batch`; returns the loss before it.
pub fn train_step(model: &mut Lstm, adam: &mut Adam, batch: &Batch) -> f64 {
    let trace = model.forward(&batch.inputs, batch.steps, batch.batch);
    let (loss, dy) = squared_error(&trace.y, &batch.targets, batch.steps);
    let grads = model.backward(&trace, &dy);
    adam.step(model, &grads);
    loss
}

/// Runs `model` over one sequence's inputs with the joint columns
/// `joints` (one per output, in order) replaced, from the second step on,
/// by the model's previous prediction. Returns the predictions (steps ×
/// output_size) and the memory cells after each step (steps × hidden).
pub fn closed_loop(model: &Lstm, inputs: &[f32], joints: &[usize]) -> (Vec<f32>, Vec<f32>) {
    let (i_n, o_n) = (model.input_size, model.output_size);
    assert_eq!(joints.len(), o_n, "one joint column per output");
    let steps = inputs.len() / i_n.max(1);
    let (mut h, mut c) = (vec![0.0; model.hidden_size], vec![0.0; model.hidden_size]);
    let mut out = Vec::with_capacity(steps * o_n);
    let mut cells = Vec::with_capacity(steps * model.hidden_size);
    let mut previous: Option<Vec<f32>> = None;
    for t in 0..steps {
        let mut x = inputs[t * i_n..(t + 1) * i_n].to_vec();
        if let Some(p) = &previous {
            for (k, &col) in joints.iter().enumerate() {
                x[col] = p[k];
            }
        }
        let y = model.step(1, &x, &mut h, &mut c);
        cells.extend_from_slice(&c);
        out.extend_from_slice(&y);
        previous = Some(y);
    }
    (out, cells)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rnn::lstm::Cell;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_batch_is_cut_to_the_shortest_and_laid_out_time_major() {
        let a = Sequence {
            inputs: vec![1.0, 2.0, 3.0],
            targets: vec![10.0, 20.0, 30.0],
        };
        let b = Sequence {
            inputs: vec![4.0, 5.0],
            targets: vec![40.0, 50.0],
        };
        let batch = Batch::new(&[a, b], 1, 1);
        assert_eq!((batch.steps, batch.batch), (2, 2));
        assert_eq!(batch.inputs, [1.0, 4.0, 2.0, 5.0]);
        assert_eq!(batch.targets, [10.0, 40.0, 20.0, 50.0]);
    }

    #[test]
    fn closed_loop_feeds_the_prediction_back_as_the_joint_input() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let m = Lstm::new(Cell::Peephole, 3, 4, 1, &mut rng);
        let inputs = vec![0.5, 0.8, 0.0, 9.0, 0.0, 0.8, 9.0, 0.0, 0.0];
        let (y, cells) = closed_loop(&m, &inputs, &[0]);
        assert_eq!((y.len(), cells.len()), (3, 12));
        // By hand: step 0 reads the given joint, later steps the prediction (never the 9s).
        let (mut h, mut c) = (vec![0.0; 4], vec![0.0; 4]);
        let y0 = m.step(1, &inputs[0..3], &mut h, &mut c);
        let y1 = m.step(1, &[y0[0], 0.0, 0.8], &mut h, &mut c);
        assert_eq!([y[0], y[1]], [y0[0], y1[0]]);
    }
}
