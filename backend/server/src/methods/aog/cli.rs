//! The learning commands of the CLI: `learn aog`, `model export`, `parse pcfg`,
//! `parse aog` and `parse scfg`.

use crate::methods::aog::learning::{LearnInput, learn_aog};
use anyhow::{Context, bail};
use clap::{Args, Subcommand, ValueEnum};
use std::path::PathBuf;
use taskstudio_learn::aog::{
    AndOrGraph, AogConfig, InductionConfig, SimilarityConfig, SimilarityKind,
};
use taskstudio_learn::grammar::Pcfg;
use taskstudio_learn::parse::viterbi::viterbi;
use taskstudio_learn::parse::{Lattice, ParseConfig};
use taskstudio_storage::Store;

#[derive(Debug, Subcommand)]
pub enum LearnCommand {
    /// Learn an And-Or graph from demonstrations with aligned verb frames.
    Aog(LearnAog),
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SimilarityArg {
    /// exp of the z-scored Euclidean distance
    Distance,
    /// a "same status?" classifier trained on --similarity-from
    Learned,
}

#[derive(Debug, Args)]
pub struct LearnAog {
    /// Learn from a bundle (directory or .tar) …
    #[arg(long, conflicts_with = "project", required_unless_present = "project")]
    pub bundle: Option<PathBuf>,
    /// … or from a project in the database (the model is stored there too).
    #[arg(long)]
    pub project: Option<String>,
    #[arg(long, value_enum, default_value = "distance")]
    pub similarity: SimilarityArg,
    /// A bundle with `status` labels to train the learned similarity on.
    #[arg(long)]
    pub similarity_from: Option<PathBuf>,
    /// λ of h(A): 0.5 tight, 0 loose.
    #[arg(long, default_value_t = InductionConfig::default().lambda)]
    pub lambda: f64,
    /// θ: stop adding And-nodes when the best h falls below it.
    #[arg(long, default_value_t = InductionConfig::default().threshold)]
    pub threshold: f64,
    #[arg(long, default_value_t = InductionConfig::default().min_support)]
    pub min_support: usize,
    #[arg(long, default_value_t = InductionConfig::default().beam_width)]
    pub beam: usize,
    /// A state joins its most similar earlier state's cluster above this similarity (−1..1).
    #[arg(long, default_value_t = AogConfig::default().cluster_threshold)]
    pub cluster_threshold: f64,
    /// σ of the distance similarity, in feature standard deviations.
    #[arg(long, default_value_t = SimilarityConfig::default().bandwidth)]
    pub bandwidth: f64,
    /// Write the model's JSON here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Subcommand)]
pub enum ModelCommand {
    /// Write a model as AoG JSON, a PCFG in NLTK's format, or Graphviz DOT.
    Export {
        /// A model stored in the database …
        #[arg(long, conflicts_with = "file", required_unless_present = "file")]
        model: Option<String>,
        /// … or a model JSON file (as `learn aog --out` writes).
        #[arg(long)]
        file: Option<PathBuf>,
        #[arg(long, value_enum, default_value = "json")]
        format: ExportFormat,
        /// Where to write it (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ExportFormat {
    Json,
    Pcfg,
    Dot,
}

#[derive(Debug, Subcommand)]
pub enum ParseCommand {
    /// Viterbi-parse a token string with a PCFG in NLTK's text format.
    Pcfg {
        #[arg(long)]
        grammar: PathBuf,
        /// The tokens, separated by white space.
        #[arg(long)]
        tokens: String,
        /// Print {"logprob": natural log or null, "tree": bracketed tree or null}.
        #[arg(long)]
        json: bool,
    },
    /// Parse detector probabilities (or a token string) with a stochastic
    /// action grammar (Earley–Stolcke) and print the action, the terminal
    /// path, the Viterbi and inside log probabilities and the tree.
    Scfg(crate::methods::scfg::grammar::ParseScfg),
    /// Parse a demonstration of a bundle with a learned AoG (§5.3) and print
    /// the tree (node ids, state and time spans, labels, confidence) and the
    /// primitive and complex label sequences as JSON.
    Aog {
        /// A model JSON file (as `learn aog --out` writes).
        #[arg(long)]
        model: PathBuf,
        #[arg(long)]
        bundle: PathBuf,
        /// The demonstration's id in the bundle (default: the first).
        #[arg(long)]
        demonstration: Option<String>,
        /// State hypotheses per observation.
        #[arg(long, default_value_t = ParseConfig::default().k)]
        k: usize,
    },
}

fn read_bundle(path: &std::path::Path) -> anyhow::Result<LearnInput> {
    let b = taskstudio_datasets::bundle::read(path)?;
    LearnInput::from_bundle(&b)
}

/// Runs `learn aog`; `store` is open when `--project` is given.
pub async fn learn(cmd: LearnCommand, store: Option<&Store>) -> anyhow::Result<()> {
    let LearnCommand::Aog(a) = cmd;
    let training = match (&a.bundle, &a.project, store) {
        (Some(b), _, _) => read_bundle(b)?,
        (None, Some(p), Some(store)) => LearnInput::from_project(store, p).await?,
        _ => bail!("give --bundle or --project"),
    };
    let similarity_set = a.similarity_from.as_deref().map(read_bundle).transpose()?;
    let similarity = SimilarityConfig {
        kind: match a.similarity {
            SimilarityArg::Distance => SimilarityKind::Distance,
            SimilarityArg::Learned => SimilarityKind::Learned,
        },
        bandwidth: a.bandwidth,
        ..SimilarityConfig::default()
    };
    let config = AogConfig {
        cluster_threshold: a.cluster_threshold,
        induction: InductionConfig {
            lambda: a.lambda,
            threshold: a.threshold,
            min_support: a.min_support,
            beam_width: a.beam,
            ..InductionConfig::default()
        },
    };
    let g = learn_aog(&training, similarity_set.as_ref(), &similarity, &config)?;
    let summary = g.describe();
    println!(
        "learned an AoG from {} demonstrations: {summary}",
        training.demonstrations.len()
    );
    let body = serde_json::to_value(&g)?;
    if let Some(out) = &a.out {
        std::fs::write(out, serde_json::to_vec_pretty(&body)?)
            .with_context(|| format!("cannot write {}", out.display()))?;
        println!("wrote {}", out.display());
    }
    if let (Some(project), Some(store)) = (&a.project, store) {
        let config = serde_json::json!({"similarity": similarity, "aog": config});
        let m = crate::methods::aog::learning::store_aog_model(
            store, "cli", project, &training, config, &g, None,
        )
        .await?;
        println!("stored model {} (aog v{})", m.id, m.version);
    } else if a.out.is_none() {
        bail!("nothing kept the model: give --out (or learn from --project)");
    }
    Ok(())
}

/// Runs `model export`.
pub async fn export_model(cmd: ModelCommand, store: Option<&Store>) -> anyhow::Result<()> {
    let ModelCommand::Export {
        model,
        file,
        format,
        out,
    } = cmd;
    let body: serde_json::Value = match (model, file, store) {
        (Some(id), _, Some(store)) => store.model(&id).await?.body,
        (None, Some(f), _) => serde_json::from_slice(
            &std::fs::read(&f).with_context(|| format!("cannot read {}", f.display()))?,
        )
        .with_context(|| format!("{} is not model JSON", f.display()))?,
        _ => bail!("give --model or --file"),
    };
    let g: AndOrGraph = serde_json::from_value(body).context("not an AoG model")?;
    let text = match format {
        ExportFormat::Json => serde_json::to_string_pretty(&g)? + "\n",
        ExportFormat::Pcfg => g.to_pcfg(),
        ExportFormat::Dot => g.to_dot(),
    };
    match out {
        Some(path) => std::fs::write(&path, text)
            .with_context(|| format!("cannot write {}", path.display()))?,
        None => print!("{text}"),
    }
    Ok(())
}

/// Runs `parse pcfg`.
pub fn parse(cmd: ParseCommand) -> anyhow::Result<()> {
    let (grammar, tokens, json) = match cmd {
        ParseCommand::Pcfg {
            grammar,
            tokens,
            json,
        } => (grammar, tokens, json),
        ParseCommand::Aog {
            model,
            bundle,
            demonstration,
            k,
        } => return parse_aog(&model, &bundle, demonstration.as_deref(), k),
        ParseCommand::Scfg(args) => return crate::methods::scfg::grammar::run_cli(&args),
    };
    let text = std::fs::read_to_string(&grammar)
        .with_context(|| format!("cannot read {}", grammar.display()))?;
    let g = Pcfg::parse(&text).with_context(|| format!("{}", grammar.display()))?;
    let tokens: Vec<&str> = tokens.split_whitespace().collect();
    let best = viterbi(&g, &tokens);
    if json {
        let v = serde_json::json!({
            "logprob": best.as_ref().map(|b| b.log_prob),
            "tree": best.as_ref().map(|b| b.tree.to_string()),
        });
        println!("{v}");
    } else {
        match best {
            Some(b) => println!("{}\nlogprob {}", b.tree, b.log_prob),
            None => println!("no parse"),
        }
    }
    Ok(())
}

fn parse_aog(
    model: &std::path::Path,
    bundle: &std::path::Path,
    demonstration: Option<&str>,
    k: usize,
) -> anyhow::Result<()> {
    let g: AndOrGraph = serde_json::from_slice(
        &std::fs::read(model).with_context(|| format!("cannot read {}", model.display()))?,
    )
    .with_context(|| format!("{} is not an AoG model", model.display()))?;
    let b = taskstudio_datasets::bundle::read(bundle)?;
    let demos = &b.manifest.demonstrations;
    let d = match demonstration {
        Some(id) => demos
            .iter()
            .position(|d| d.id == id)
            .with_context(|| format!("the bundle has no demonstration {id:?}"))?,
        None => 0,
    };
    let Some(demo) = demos.get(d) else {
        bail!("the bundle has no demonstrations")
    };
    let s = demo
        .streams
        .iter()
        .position(|s| s.name == "states")
        .with_context(|| format!("demonstration {:?} has no `states` stream", demo.name))?;
    let samples = &b.streams[d][s].samples;
    let states = crate::methods::aog::learning::rows(samples);
    let config = ParseConfig {
        k,
        ..ParseConfig::default()
    };
    let lattice = Lattice::from_states(&g.states, &states, k, config.temperature);
    let result = taskstudio_learn::parse::parse(&g, &lattice, &config);
    let report = crate::methods::aog::parse_body::describe_parse(&g, &result, &samples.t_ms);
    // Through a Value, so the keys print sorted as they always have.
    println!(
        "{}",
        serde_json::to_string_pretty(&serde_json::to_value(&report)?)?
    );
    Ok(())
}
