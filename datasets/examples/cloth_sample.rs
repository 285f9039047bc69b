//! Writes the simulated cloth-folding sample as a bundle directory, with
//! video when `ffmpeg` is found, and says how long it took.
//!
//! `cargo run -p taskstudio-datasets --example cloth_sample -- OUT_DIR [DEMOS] [SEED]`

use taskstudio_datasets::{cloth, sample, video};

fn main() -> std::io::Result<()> {
    let mut args = std::env::args().skip(1);
    let out = args
        .next()
        .expect("usage: cloth_sample OUT_DIR [DEMOS] [SEED]");
    let demos = args
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(sample::DEMONSTRATIONS);
    let seed = args
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(sample::SEED);
    let ffmpeg = video::find_ffmpeg();
    let t = std::time::Instant::now();
    let m = cloth::write_bundle(std::path::Path::new(&out), ffmpeg.as_deref(), demos, seed)?;
    println!(
        "{} demonstrations written to {out} in {:.2?} (video: {})",
        m.demonstrations.len(),
        t.elapsed(),
        ffmpeg.is_some()
    );
    Ok(())
}
