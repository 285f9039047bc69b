//! `taskstudio cluster dbscan` and `taskstudio classify one-class-svm`:
//! the paper's clustering and symbol classifiers on points in CSV files
//! (one point per row, no header), with scikit-learn's semantics so a
//! script can put the two side by side.

use clap::{Subcommand, ValueEnum};
use serde_json::json;
use std::path::PathBuf;
use taskstudio_learn::symbols::{Gamma, KernelKind, SvmSettings, dbscan};

use crate::cli::numbers::read_rows;

#[derive(Debug, Subcommand)]
pub enum ClusterCommand {
    /// DBSCAN: a label per row, −1 for noise. `--min-samples` counts the
    /// point itself and a neighbour is within `--eps` (≤), as in scikit-learn.
    Dbscan {
        /// The neighbourhood's radius (Euclidean), above 0.
        #[arg(long, allow_negative_numbers = true)]
        eps: f64,
        /// Points within reach, the point included, that make a core point.
        #[arg(long)]
        min_samples: usize,
        /// The points: a CSV file, one point per row, no header.
        #[arg(long)]
        input: PathBuf,
        /// Print `{"labels": [...]}` instead of one label per line.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum KernelArg {
    /// exp(−γ‖x − y‖²).
    Rbf,
    /// tanh(γ xᵀy + c₀), the paper's.
    Sigmoid,
}

#[derive(Debug, Subcommand)]
pub enum ClassifyCommand {
    /// Train a one-class SVM on one CSV's rows and decide another's: inlier
    /// when the decision Σαᵢ K(xᵢ, x) − ρ is above 0 (libsvm's sign).
    OneClassSvm {
        #[arg(long, value_enum)]
        kernel: KernelArg,
        /// The bound on the share of training outliers, in (0, 1].
        #[arg(long, allow_negative_numbers = true)]
        nu: f64,
        /// The kernel's γ: a number above 0, or `scale` for 1 / (d · Var) of
        /// the training values (scikit-learn's `gamma="scale"`).
        #[arg(long, allow_negative_numbers = true)]
        gamma: String,
        /// The sigmoid kernel's c₀.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        coef0: f64,
        #[arg(long)]
        train: PathBuf,
        #[arg(long)]
        test: PathBuf,
        /// Print `{"inlier": [...], "decision": [...]}` instead of CSV rows
        /// (`point,inlier,decision`, points numbered from 1 as read).
        #[arg(long)]
        json: bool,
    },
}

pub fn cluster(what: ClusterCommand) -> anyhow::Result<()> {
    let ClusterCommand::Dbscan {
        eps,
        min_samples,
        input,
        json,
    } = what;
    let points = read_rows(&input, None)?;
    let labels = dbscan(&points, eps, min_samples)?;
    if json {
        println!("{}", json!({ "labels": labels }));
    } else {
        let clusters = labels.iter().max().map_or(0, |m| m + 1);
        let noise = labels.iter().filter(|&&l| l < 0).count();
        eprintln!(
            "{} points: {clusters} clusters, {noise} noise",
            labels.len()
        );
        for l in labels {
            println!("{l}");
        }
    }
    Ok(())
}

fn gamma(text: &str) -> anyhow::Result<Gamma> {
    if text == "scale" {
        return Ok(Gamma::Scale);
    }
    let value: f64 = text.parse().map_err(|_| {
        anyhow::anyhow!("--gamma must be a number above 0 or `scale`, not {text:?}")
    })?;
    Ok(Gamma::Value(value))
}

pub fn classify(what: ClassifyCommand) -> anyhow::Result<()> {
    let ClassifyCommand::OneClassSvm {
        kernel,
        nu,
        gamma: gamma_text,
        coef0,
        train,
        test,
        json,
    } = what;
    let settings = SvmSettings {
        kernel: match kernel {
            KernelArg::Rbf => KernelKind::Rbf,
            KernelArg::Sigmoid => KernelKind::Sigmoid,
        },
        nu,
        gamma: gamma(&gamma_text)?,
        coef0,
    };
    // The flags first, so their errors come before any file's.
    settings.check()?;
    let training = read_rows(&train, None)?;
    let model = settings
        .fit(&training)
        .map_err(|e| anyhow::anyhow!("{}: {e}", train.display()))?;
    let width = training.first().map(Vec::len);
    let points = read_rows(&test, width)?;
    let decision = model
        .decisions(&points)
        .map_err(|e| anyhow::anyhow!("{}: {e}", test.display()))?;
    let inlier: Vec<bool> = decision.iter().map(|d| *d > 0.0).collect();
    if json {
        println!("{}", json!({ "inlier": inlier, "decision": decision }));
    } else {
        // Points are numbered as read, blank lines skipped.
        println!("point,inlier,decision");
        for (i, (a, d)) in inlier.iter().zip(&decision).enumerate() {
            println!("{},{a},{d}", i + 1);
        }
    }
    Ok(())
}
