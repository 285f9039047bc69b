//! Stochastic action grammars in the server: reading a teacher's grammar,
//! turning a stream of detector probabilities into the parser's input, and
//! describing a parse as JSON. The CLI (`taskstudio parse scfg`), the
//! recognition job and the API all go through here.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use taskstudio_learn::Samples;
use taskstudio_learn::grammar::{Scfg, ScfgOptions, parse_scfg};
use taskstudio_learn::parse::{
    ActionScore, EarleyGrammar, EarleyParse, RecognitionConfig, ScfgTree,
};
use utoipa::ToSchema;

/// The stream kind recognition reads.
pub const DETECTORS_STREAM: &str = "detectors";

/// Reads a grammar text; the error lists every problem, one per line.
pub fn read_grammar(text: &str, normalise: bool) -> Result<(Scfg, Vec<String>), String> {
    match parse_scfg(text, ScfgOptions { normalise }) {
        Ok((g, warnings)) => Ok((g, warnings.iter().map(ToString::to_string).collect())),
        Err(diagnostics) => Err(diagnostics
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("\n")),
    }
}

/// The rows of a detector stream in the grammar's terminal order. Every
/// terminal needs a column (named by the stream's schema); columns the
/// grammar does not use are ignored; values must lie in [0, 1].
pub fn weights(
    g: &EarleyGrammar,
    schema: &[String],
    samples: &Samples,
) -> Result<Vec<Vec<f64>>, String> {
    let mut columns = Vec::with_capacity(g.terminals().len());
    let mut missing = Vec::new();
    for t in g.terminals() {
        match schema.iter().position(|c| c == t) {
            Some(i) => columns.push(i),
            None => missing.push(t.as_str()),
        }
    }
    if !missing.is_empty() {
        return Err(format!(
            "the detections have no column for the grammar's terminal(s) {} (columns: {})",
            missing.join(", "),
            schema.join(", ")
        ));
    }
    let mut rows = Vec::with_capacity(samples.len());
    for (i, (t_ms, row)) in samples.iter().enumerate() {
        let mut out = Vec::with_capacity(columns.len());
        for (&c, name) in columns.iter().zip(g.terminals()) {
            let v = f64::from(row[c]);
            if !(0.0..=1.0).contains(&v) {
                return Err(format!(
                    "sample {} (t_ms {t_ms}), column {name}: {v} is not a probability in [0, 1]",
                    i + 1
                ));
            }
            out.push(v);
        }
        rows.push(out);
    }
    Ok(rows)
}

/// A parse as the CLI prints it and the studio stores it: natural logs,
/// `null` where there is no parse.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ScfgParse {
    /// The recognised action; null when the parse does not recognise one.
    #[schema(required)]
    pub action: Option<String>,
    pub recognised: bool,
    /// The most probable action even when it is not recognised; null: no parse at all.
    #[schema(required)]
    pub best_action: Option<String>,
    /// One terminal per time step (`SKIP` where the wildcard absorbed it).
    #[schema(required)]
    pub path: Option<Vec<String>>,
    #[schema(required)]
    pub viterbi_logprob: Option<f64>,
    #[schema(required)]
    pub inside_logprob: Option<f64>,
    #[schema(required)]
    pub tree: Option<ScfgTree>,
    #[schema(minimum = 0)]
    pub steps: usize,
    pub actions: Vec<ActionScore>,
    /// The recognition threshold it was judged by.
    pub min_logprob_per_step: f64,
}

/// Describes a parse; `action` is null when the parse does not recognise
/// one (`best_action` still names the most probable).
pub fn describe(parse: &EarleyParse, recognition: &RecognitionConfig) -> ScfgParse {
    let recognised = parse.recognised(recognition);
    ScfgParse {
        action: if recognised {
            parse.action.clone()
        } else {
            None
        },
        recognised,
        best_action: parse.action.clone(),
        path: parse.tree.as_ref().map(|_| parse.path()),
        viterbi_logprob: parse.viterbi_logprob,
        inside_logprob: parse.inside_logprob,
        tree: parse.tree.clone(),
        steps: parse.steps,
        actions: parse.actions.clone(),
        min_logprob_per_step: recognition.min_logprob_per_step,
    }
}

/// The prefix probabilities per action after each step, for the timeline:
/// `{"ACTION": [ln p, …]}` (JSON has no −∞: `null` where it is 0).
pub fn prefix_by_action(
    g: &EarleyGrammar,
    parse: &EarleyParse,
) -> BTreeMap<String, Vec<Option<f64>>> {
    let finite = |x: f64| (x > f64::NEG_INFINITY).then_some(x);
    let mut out = BTreeMap::new();
    if g.tracks_actions() {
        for (a, name) in g.actions().iter().enumerate() {
            let series: Vec<Option<f64>> = parse
                .prefix
                .iter()
                .map(|p| p.by_action.get(a).copied().and_then(finite))
                .collect();
            out.insert(name.clone(), series);
        }
    }
    out
}

/// `taskstudio parse scfg`.
#[derive(Debug, clap::Args)]
pub struct ParseScfg {
    /// The grammar file (taskstudio's SCFG text form; see docs/features.md).
    #[arg(long)]
    pub grammar: std::path::PathBuf,
    /// Detector probabilities as a stream CSV: `t_ms` then one column per
    /// terminal, one row per time step.
    #[arg(long, conflicts_with = "tokens", required_unless_present = "tokens")]
    pub input: Option<std::path::PathBuf>,
    /// A token string instead, separated by white space.
    #[arg(long)]
    pub tokens: Option<String>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Normalise each left-hand side's probabilities instead of refusing
    /// sums other than 1.
    #[arg(long)]
    pub normalise: bool,
    /// Below this mean ln probability per step the action is not recognised.
    #[arg(long, default_value_t = RecognitionConfig::default().min_logprob_per_step, allow_negative_numbers = true)]
    pub min_logprob_per_step: f64,
}

pub fn run_cli(args: &ParseScfg) -> anyhow::Result<()> {
    use anyhow::Context;
    use taskstudio_learn::parse::{parse_tokens, parse_weights};
    let text = std::fs::read_to_string(&args.grammar)
        .with_context(|| format!("cannot read {}", args.grammar.display()))?;
    let (g, warnings) = read_grammar(&text, args.normalise)
        .map_err(|e| anyhow::anyhow!("{}:\n{e}", args.grammar.display()))?;
    for w in warnings {
        eprintln!("{}: {w}", args.grammar.display());
    }
    let compiled = EarleyGrammar::new(&g, true).map_err(anyhow::Error::msg)?;
    let parse = match (&args.input, &args.tokens) {
        (Some(path), _) => {
            let bytes =
                std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
            let stream = taskstudio_datasets::streams::parse_csv(&bytes)
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
            let schema = stream.schema.unwrap_or_default();
            let rows = weights(&compiled, &schema, &stream.samples)
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
            parse_weights(&compiled, &rows)
        }
        (None, Some(tokens)) => {
            let tokens: Vec<&str> = tokens.split_whitespace().collect();
            parse_tokens(&compiled, &tokens)
        }
        (None, None) => anyhow::bail!("give --input FILE.csv or --tokens \"a b c\""),
    };
    let recognition = RecognitionConfig {
        min_logprob_per_step: args.min_logprob_per_step,
    };
    if args.json {
        // Through a Value, so the keys print sorted as they always have.
        println!("{}", serde_json::to_value(describe(&parse, &recognition))?);
        return Ok(());
    }
    match (&parse.tree, parse.recognised(&recognition)) {
        (None, _) => println!("no parse ({} steps)", parse.steps),
        (Some(tree), recognised) => {
            let action = parse.action.as_deref().unwrap_or("?");
            if recognised {
                println!("recognised as {action}");
            } else {
                println!("not recognised (the most probable action, {action}, is too improbable)");
            }
            println!("path: {}", parse.path().join(" "));
            println!(
                "viterbi logprob {:.4}, inside logprob {:.4}",
                parse.viterbi_logprob.unwrap_or(f64::NEG_INFINITY),
                parse.inside_logprob.unwrap_or(f64::NEG_INFINITY)
            );
            for a in &parse.actions {
                if let Some(p) = a.inside_logprob {
                    println!("  {}: inside logprob {p:.4}", a.action);
                }
            }
            println!("{}", tree.bracketed());
        }
    }
    Ok(())
}
