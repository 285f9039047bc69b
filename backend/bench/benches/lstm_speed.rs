//! `make bench`: one training step of the logic-words LSTM (`learn::rnn`:
//! forward, full BPTT, global-norm clipping, Adam) beside PyTorch
//! (`lstm_torch.py`, in the virtualenv `make bench` creates; `TORCH_PYTHON`
//! names its interpreter) on the same cell, weights, batch and sequences, at
//! the paper's hidden sizes (flag: 50, 100, 300; bell: 100, 300, 500, 700).
//!
//! Each side's loss before the first update must agree (to 1e-4 relative,
//! f32 summed in different orders); the time is each side's best of the
//! same number of steps after a first one. PyTorch runs the cell as a loop
//! over time steps of its ops (the peephole cell has no fused kernel), at
//! one thread as ours and at every thread; for the plain cell also as
//! `torch.nn.LSTM`. Batch 64 and 100 steps everywhere (the paper's full
//! batches of 2,048 and 512 sequences of about 230 steps are days of
//! compute here). Prints a markdown table; with `--json PATH` or
//! `CARGO_TARGET_DIR` set it writes the rows to `PATH`
//! (`$CARGO_TARGET_DIR/bench/lstm_speed.json` by default).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};
use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Instant;
use taskstudio_learn::rnn::{Adam, Batch, Cell, Lstm, ModelFile, train_step};

const BATCH: usize = 64;
const STEPS: usize = 100;
const REPEATS: usize = 3;

fn uniform(rng: &mut ChaCha8Rng, n: usize, scale: f32) -> Vec<f32> {
    use rand::Rng;
    (0..n)
        .map(|_| scale * (2.0 * rng.random::<f32>() - 1.0))
        .collect()
}

/// Runs `lstm_torch.py` on the job; its results, or why it could not run.
fn torch(job: &Value) -> Result<Value, String> {
    let python = std::env::var("TORCH_PYTHON").unwrap_or_else(|_| "python3".into());
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/lstm_torch.py");
    let mut child = Command::new(&python)
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("{python}: {e}"))?;
    if let Some(mut stdin) = child.stdin.take() {
        let _ = stdin.write_all(job.to_string().as_bytes());
    }
    let out = child.wait_with_output().map_err(|e| e.to_string())?;
    if !out.status.success() {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let last = stderr.lines().last().unwrap_or("no message").to_string();
        return Err(format!("{python} {}: {last}", out.status));
    }
    serde_json::from_slice(&out.stdout).map_err(|e| e.to_string())
}

fn json_path() -> Option<PathBuf> {
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--json" {
            return args.next().map(PathBuf::from);
        }
    }
    std::env::var_os("CARGO_TARGET_DIR").map(|d| PathBuf::from(d).join("bench/lstm_speed.json"))
}

fn main() {
    // (task, input size, outputs, hidden, cell)
    let mut cases = Vec::new();
    for h in [50, 100, 300] {
        cases.push(("flag", 14, 2, h, Cell::Peephole));
    }
    cases.push(("flag", 14, 2, 100, Cell::Plain));
    for h in [100, 300, 500, 700] {
        cases.push(("bell", 26, 10, h, Cell::Peephole));
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!(
        "\n## One LSTM training step (forward, BPTT, clipping, Adam), batch {BATCH} × {STEPS} steps: taskstudio vs PyTorch on the CPU\n"
    );
    println!(
        "| task | cell | hidden | ours s/step | torch loop, 1 thread | torch loop, {threads} threads | torch nn.LSTM, 1 thread | loss at step 1 agrees |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    let mut rng = ChaCha8Rng::seed_from_u64(0x157a);
    for (task, i_n, o_n, h, cell) in cases {
        let mut model = Lstm::new(cell, i_n, h, o_n, &mut rng);
        let batch = Batch {
            steps: STEPS,
            batch: BATCH,
            inputs: uniform(&mut rng, STEPS * BATCH * i_n, 0.8),
            targets: uniform(&mut rng, STEPS * BATCH * o_n, 0.8),
        };
        let job = json!({
            "model": ModelFile::from(&model),
            "steps": STEPS, "batch": BATCH, "inputs": batch.inputs, "targets": batch.targets,
            "lr": 1e-3, "beta1": 0.9, "repeats": REPEATS, "threads": threads,
        });
        let mut adam = Adam::new(1e-3);
        let ours_loss = train_step(&mut model, &mut adam, &batch);
        let mut best = f64::INFINITY;
        for _ in 0..REPEATS {
            let t = Instant::now();
            train_step(&mut model, &mut adam, &batch);
            best = best.min(t.elapsed().as_secs_f64());
        }
        let theirs = torch(&job);
        let cell_name = format!("{cell:?}").to_lowercase();
        let secs = |v: &Value, k: &str| {
            v[k]["seconds_per_step"]
                .as_f64()
                .map_or("–".to_string(), |s| format!("{s:.3}"))
        };
        let (loop1, loop_all, fused, agrees) = match &theirs {
            Ok(v) => {
                let their_loss = v["loop_1_thread"]["loss_step1"]
                    .as_f64()
                    .unwrap_or(f64::NAN);
                let rel = (ours_loss - their_loss).abs() / ours_loss.abs().max(their_loss.abs());
                let verdict = if rel <= 1e-4 {
                    format!("yes (rel. Δ {rel:.1e})")
                } else {
                    format!("NO: {ours_loss:.6} vs {their_loss:.6}")
                };
                (
                    secs(v, "loop_1_thread"),
                    secs(v, "loop_all_threads"),
                    secs(v, "fused_1_thread"),
                    verdict,
                )
            }
            Err(e) => (
                "–".into(),
                "–".into(),
                "–".into(),
                format!("PyTorch did not run: {e}"),
            ),
        };
        println!(
            "| {task} | {cell_name} | {h} | {best:.3} | {loop1} | {loop_all} | {fused} | {agrees} |"
        );
        rows.push(json!({
            "task": task, "cell": cell_name, "hidden": h, "ours_seconds": best,
            "ours_loss_step1": ours_loss, "torch": theirs.unwrap_or_else(|e| json!({"error": e})),
        }));
    }
    if let Some(path) = json_path() {
        if let Some(dir) = path.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        let _ = std::fs::write(
            &path,
            serde_json::to_string_pretty(&rows).unwrap_or_default(),
        );
        println!("\nwrote {}", path.display());
    }
}
