//! `make bench`: the tactile-glove pipeline's DTAK and ACA
//! (`learn::taog::dtak`, `learn::taog::aca`) beside `aca_numpy.py`, a NumPy
//! implementation of the same recurrences (in the virtualenv `make bench`
//! creates; `NUMPY_PYTHON` names its interpreter), on the same generated
//! inputs in the same run:
//!
//! 1. τ(X, Y) of two sequences (frame kernel and table);
//! 2. ACA's segmentation DP with the clusters fixed (`segment`, eq. 3; the
//!    frame kernel is given, as `segment` takes it);
//! 3. the whole coordinate descent (`aca`) from the same initial labels
//!    (Ward's clusters cut to k = 5), kernel included.
//!
//! Inputs are piecewise sequences around k = 5 cluster centres with
//! Gaussian noise, in the glove's feature dimensions (26 forces, 48 pose
//! angles, 78 force vectors). Each side's time is its best of the same
//! number of runs. Prints a markdown table and asserts nothing; it says
//! whether the results agree (τ and energies to 1e-9 relative, the
//! segmentations identical). With `--json PATH`, or `CARGO_TARGET_DIR` set
//! (as `make bench` does), it also writes the rows to `PATH`, by default
//! `$CARGO_TARGET_DIR/bench/taog_speed.json`.

mod common;

use common::Rng;
use serde_json::{Value, json};
use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Instant;
use taskstudio_learn::taog::aca::{AcaConfig, Segment, aca, kernel_matrix, runs, segment};
use taskstudio_learn::taog::dtak::dtak;
use taskstudio_learn::taog::ward::{cut, ward};

const K: usize = 5;
const N_MAX: usize = 200;
const SIGMA: f64 = 1.0;
const ITERATIONS: usize = 20;

/// A sequence of frames, each a feature vector.
type Frames = Vec<Vec<f64>>;

fn gaussian(rng: &mut Rng) -> f64 {
    let u1 = 1.0 - rng.unit();
    let u2 = rng.unit();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// k centres in `dims` dimensions, uniform in a cube sized so that two
/// centres are about 2 apart (κ ≈ e⁻² between clusters with σ = 1).
fn centres(rng: &mut Rng, dims: usize) -> Vec<Vec<f64>> {
    let a = (6.0 / dims as f64).sqrt();
    (0..K)
        .map(|_| (0..dims).map(|_| a * (2.0 * rng.unit() - 1.0)).collect())
        .collect()
}

/// `len` frames in pieces of 10–40, each around a centre other than the
/// previous piece's, noise 0.8/√dims per dimension (κ ≈ e^−0.64 within a
/// cluster).
fn piecewise(rng: &mut Rng, centres: &[Vec<f64>], len: usize) -> Vec<Vec<f64>> {
    let dims = centres[0].len();
    let noise = 0.8 / (dims as f64).sqrt();
    let mut out = Vec::with_capacity(len);
    let mut label = rng.below(K);
    while out.len() < len {
        let piece = 10 + rng.below(31);
        for _ in 0..piece.min(len - out.len()) {
            out.push(
                centres[label]
                    .iter()
                    .map(|c| c + noise * gaussian(rng))
                    .collect(),
            );
        }
        label = (label + 1 + rng.below(K - 1)) % K;
    }
    out
}

/// The best wall time of `reps` runs, and the last run's result.
fn best_of<T>(reps: usize, mut run: impl FnMut() -> T) -> (T, f64) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..reps.max(1) {
        let start = Instant::now();
        let result = std::hint::black_box(run());
        best = best.min(start.elapsed().as_secs_f64());
        out = Some(result);
    }
    (out.expect("at least one run"), best)
}

/// Runs `aca_numpy.py` on the job; its results, or why it could not run.
fn numpy(job: &Value) -> Result<Value, String> {
    let python = std::env::var("NUMPY_PYTHON").unwrap_or_else(|_| "python3".into());
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/aca_numpy.py");
    let mut child = Command::new(&python)
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("{python}: {e}"))?;
    if let Some(mut stdin) = child.stdin.take() {
        // A failed write shows as the script's exit status below.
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

/// |a − b| relative to the larger of the two (0 when both are 0).
fn relative(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

fn triples(segments: &[Segment]) -> Vec<(usize, usize, usize)> {
    segments.iter().map(|s| (s.start, s.end, s.label)).collect()
}

fn their_triples(v: &Value) -> Vec<(usize, usize, usize)> {
    v.as_array()
        .map(|a| {
            a.iter()
                .map(|s| {
                    let at = |i: usize| s[i].as_u64().unwrap_or(u64::MAX) as usize;
                    (at(0), at(1), at(2))
                })
                .collect()
        })
        .unwrap_or_default()
}

/// "yes (rel. Δ …)" when every difference is within 1e-9 and the
/// segmentations (if any) are identical.
fn verdict(differences: &[f64], same_segments: bool) -> String {
    let worst = differences.iter().copied().fold(0.0, f64::max);
    let delta = if worst == 0.0 {
        "0".to_string()
    } else {
        format!("{worst:.1e}")
    };
    match (same_segments, worst <= 1e-9) {
        (true, true) => format!("yes (rel. Δ {delta})"),
        (false, _) => format!("NO: segmentations differ (rel. Δ {delta})"),
        (true, false) => format!("NO (rel. Δ {delta})"),
    }
}

fn segments(n: usize) -> String {
    format!("{n} segment{}", if n == 1 { "" } else { "s" })
}

struct Row {
    case: &'static str,
    size: String,
    ours_s: f64,
    /// NumPy's seconds and whether the results agree.
    theirs: Option<(f64, String)>,
}

fn json_path() -> Option<PathBuf> {
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--json" {
            return args.next().map(PathBuf::from);
        }
    }
    std::env::var_os("CARGO_TARGET_DIR").map(|d| PathBuf::from(d).join("bench/taog_speed.json"))
}

fn main() {
    let mut rng = Rng(0x7a06_2018);
    // (frames, dims, runs) per case.
    let dtak_sizes = [(50, 26, 20), (100, 48, 10), (200, 78, 5)];
    let aca_sizes = [(100, 26, 3), (200, 48, 2), (400, 78, 1)];

    let dtak_cases: Vec<(Frames, Frames, usize)> = dtak_sizes
        .iter()
        .map(|&(len, dims, reps)| {
            let c = centres(&mut rng, dims);
            (
                piecewise(&mut rng, &c, len),
                piecewise(&mut rng, &c, len),
                reps,
            )
        })
        .collect();
    // Each sequence with Ward's initial labels and the segments they make.
    let aca_cases: Vec<(Frames, Vec<usize>, Vec<Segment>, usize)> = aca_sizes
        .iter()
        .map(|&(len, dims, reps)| {
            let c = centres(&mut rng, dims);
            let x = piecewise(&mut rng, &c, len);
            let initial = cut(&ward(&x), x.len(), K);
            let members = runs(&initial, N_MAX)
                .into_iter()
                .map(|s| Segment {
                    label: s.label.min(K - 1),
                    ..s
                })
                .collect();
            (x, initial, members, reps)
        })
        .collect();
    let config = AcaConfig {
        k: K,
        n_max: N_MAX,
        sigma: SIGMA,
        iterations: ITERATIONS,
        ..AcaConfig::default()
    };

    let ours_dtak: Vec<(f64, f64)> = dtak_cases
        .iter()
        .map(|(x, y, reps)| best_of(*reps, || dtak(x, y, SIGMA)))
        .collect();
    let ours_segment: Vec<_> = aca_cases
        .iter()
        .map(|(x, _, members, reps)| {
            let kernel = kernel_matrix(x, SIGMA);
            best_of(*reps, || segment(&kernel, members, K, N_MAX))
        })
        .collect();
    let ours_aca: Vec<_> = aca_cases
        .iter()
        .map(|(x, initial, _, reps)| best_of(*reps, || aca(x, initial, &config)))
        .collect();

    let job = json!({
        "dtak": dtak_cases.iter().map(|(x, y, reps)| json!({
            "x": x, "y": y, "sigma": SIGMA, "reps": reps,
        })).collect::<Vec<_>>(),
        "segment": aca_cases.iter().map(|(x, _, members, reps)| json!({
            "x": x, "sigma": SIGMA, "k": K, "n_max": N_MAX, "reps": reps,
            "members": members.iter().map(|s| [s.start, s.end, s.label]).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "aca": aca_cases.iter().map(|(x, initial, _, reps)| json!({
            "x": x, "initial": initial, "sigma": SIGMA, "k": K, "n_max": N_MAX,
            "iterations": ITERATIONS, "reps": reps,
        })).collect::<Vec<_>>(),
    });
    let theirs = numpy(&job);
    let part = |name: &str, i: usize| theirs.as_ref().ok().map(|v| &v[name][i]);

    let mut rows = Vec::new();
    for (i, ((x, y, _), (tau, secs))) in dtak_cases.iter().zip(&ours_dtak).enumerate() {
        rows.push(Row {
            case: "DTAK τ(X, Y)",
            size: format!("{} × {} frames, {} dims", x.len(), y.len(), x[0].len()),
            ours_s: *secs,
            theirs: part("dtak", i).map(|t| {
                let their_tau = t["tau"].as_f64().unwrap_or(f64::NAN);
                let d = relative(*tau, their_tau);
                (
                    t["seconds"].as_f64().unwrap_or(f64::NAN),
                    verdict(&[if d.is_nan() { f64::INFINITY } else { d }], true),
                )
            }),
        });
    }
    for (i, ((x, _, members, _), ((found, energy), secs))) in
        aca_cases.iter().zip(&ours_segment).enumerate()
    {
        rows.push(Row {
            case: "ACA segmentation DP, clusters fixed",
            size: format!(
                "{} frames, {} dims, {} member segments → {}",
                x.len(),
                x[0].len(),
                members.len(),
                segments(found.len())
            ),
            ours_s: *secs,
            theirs: part("segment", i).map(|t| {
                let their_energy = t["energy"].as_f64().unwrap_or(f64::NAN);
                let d = relative(*energy, their_energy);
                (
                    t["seconds"].as_f64().unwrap_or(f64::NAN),
                    verdict(
                        &[if d.is_nan() { f64::INFINITY } else { d }],
                        triples(found) == their_triples(&t["segments"]),
                    ),
                )
            }),
        });
    }
    for (i, ((x, _, _, _), ((found, energies), secs))) in
        aca_cases.iter().zip(&ours_aca).enumerate()
    {
        rows.push(Row {
            case: "ACA coordinate descent (kernel included)",
            size: format!(
                "{} frames, {} dims, {} rounds → {}",
                x.len(),
                x[0].len(),
                energies.len(),
                segments(found.len())
            ),
            ours_s: *secs,
            theirs: part("aca", i).map(|t| {
                let their: Vec<f64> = t["energies"]
                    .as_array()
                    .map(|a| a.iter().map(|e| e.as_f64().unwrap_or(f64::NAN)).collect())
                    .unwrap_or_default();
                let mut d: Vec<f64> = energies
                    .iter()
                    .zip(&their)
                    .map(|(a, b)| relative(*a, *b))
                    .map(|d| if d.is_nan() { f64::INFINITY } else { d })
                    .collect();
                if their.len() != energies.len() {
                    d.push(f64::INFINITY);
                }
                (
                    t["seconds"].as_f64().unwrap_or(f64::NAN),
                    verdict(&d, triples(found) == their_triples(&t["segments"])),
                )
            }),
        });
    }

    let version = theirs
        .as_ref()
        .ok()
        .and_then(|v| v["numpy"].as_str().map(String::from));
    println!("\n## ACA and DTAK speed: taskstudio vs NumPy, same inputs (release build)\n");
    match (&theirs, &version) {
        (Ok(_), Some(v)) => println!(
            "k = {K}, n_max = {N_MAX}, σ = {SIGMA}; NumPy {v} (`aca_numpy.py`); best of the same number of runs each.\n"
        ),
        (Ok(_), None) => println!("k = {K}, n_max = {N_MAX}, σ = {SIGMA}.\n"),
        (Err(why), _) => println!(
            "(NumPy not available — {why}; run `make bench`, which installs it in its virtualenv; taskstudio only)\n"
        ),
    }
    println!("| case | size | taskstudio ms | NumPy ms | speed-up | same result |");
    println!("|---|---|---|---|---|---|");
    for r in &rows {
        let ours = 1000.0 * r.ours_s;
        match &r.theirs {
            Some((s, same)) => {
                let theirs_ms = 1000.0 * s;
                println!(
                    "| {} | {} | {ours:.2} | {theirs_ms:.2} | {:.1}× | {same} |",
                    r.case,
                    r.size,
                    theirs_ms / ours.max(1e-9)
                );
            }
            None => println!("| {} | {} | {ours:.2} | | | |", r.case, r.size),
        }
    }

    if let Some(path) = json_path() {
        let out = json!({
            "k": K,
            "n_max": N_MAX,
            "sigma": SIGMA,
            "numpy": version,
            "numpy_error": theirs.as_ref().err(),
            "rows": rows.iter().map(|r| json!({
                "case": r.case,
                "size": r.size,
                "taskstudio_ms": 1000.0 * r.ours_s,
                "numpy_ms": r.theirs.as_ref().map(|t| 1000.0 * t.0),
                "same_result": r.theirs.as_ref().map(|t| t.1.clone()),
            })).collect::<Vec<_>>(),
        });
        if let Some(dir) = path.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        match std::fs::write(&path, format!("{out:#}\n")) {
            Ok(()) => println!("\nwrote {}", path.display()),
            Err(e) => eprintln!("could not write {}: {e}", path.display()),
        }
    }
}
