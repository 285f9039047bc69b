//! What the parsing benches share: a tiny deterministic generator for
//! sampling strings, and NLTK's `ViterbiParser` run on the same grammar and
//! strings (`nltk_viterbi.py`, in the virtualenv `make bench` creates).
#![allow(dead_code)] // each bench uses a different part

use std::io::Write;
use std::process::{Command, Stdio};

/// xorshift64: enough randomness to sample strings, the same on every machine.
pub struct Rng(pub u64);

impl Rng {
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn below(&mut self, n: usize) -> usize {
        ((self.unit() * n as f64) as usize).min(n - 1)
    }
}

/// One string as NLTK parsed it.
pub struct NltkResult {
    /// ln of the best parse's probability (`None`: no parse, or it gave up).
    pub logprob: Option<f64>,
    pub seconds: f64,
    /// NLTK 3.10 gave up after its 5 s limit.
    pub timeout: bool,
}

/// NLTK's Viterbi parse of every sentence under `grammar` (NLTK's PCFG
/// text); `None` when NLTK cannot be run (no `make bench` virtualenv).
pub fn nltk(grammar: &str, sentences: &[Vec<String>]) -> Option<Vec<NltkResult>> {
    let python = std::env::var("NLTK_PYTHON").unwrap_or_else(|_| "python3".into());
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/nltk_viterbi.py");
    let mut child = Command::new(python)
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .ok()?;
    let job = serde_json::json!({"grammar": grammar, "sentences": sentences});
    child
        .stdin
        .take()?
        .write_all(job.to_string().as_bytes())
        .ok()?;
    let out = child.wait_with_output().ok()?;
    if !out.status.success() {
        return None;
    }
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).ok()?;
    Some(
        v["results"]
            .as_array()?
            .iter()
            .map(|r| NltkResult {
                logprob: r["logprob"].as_f64(),
                seconds: r["seconds"].as_f64().unwrap_or(0.0),
                timeout: r["timeout"].as_bool().unwrap_or(false),
            })
            .collect(),
    )
}

/// Whether two best-parse log probabilities agree (both absent, or equal to 1e-9 relative).
pub fn same_logprob(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(x), Some(y)) => (x - y).abs() <= 1e-9 * x.abs().max(1.0),
        (None, None) => true,
        _ => false,
    }
}
