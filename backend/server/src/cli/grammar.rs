//! `taskstudio grammar …`: grammars as files, with no server.
//!
//! - `grammar score`: the corpus log-likelihood of any grammar (jAOG's
//!   format, NLTK's PCFG text, taskstudio's SCFG text, or its JSON), how
//!   many sequences parse, and the grammar's size as an And-Or graph.
//! - `grammar check`: every problem of an SCFG text with line and column,
//!   or the grammar as the studio prints it.

use anyhow::{Context, bail};
use clap::{Subcommand, ValueEnum};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use taskstudio_learn::grammar::{Pcfg, Scfg, ScfgOptions, check_scfg};
use taskstudio_learn::parse::score_corpus;
use taskstudio_learn::taog::jaog::{JaogCorpus, JaogGrammar};

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum GrammarFormat {
    /// Tu et al.'s learner (jAOG): `grammar.txt` of the OpenBottle data.
    Jaog,
    /// NLTK's PCFG text (`S -> A 'b' [1.0]`).
    Pcfg,
    /// taskstudio's SCFG text (Table I's form).
    Scfg,
    /// taskstudio's grammar JSON: `{"start", "rules"}`, or a model or its body holding one.
    Json,
}

#[derive(Debug, Subcommand)]
pub enum GrammarCommand {
    /// Score a grammar on a corpus: prints loglik (natural log, summed over
    /// the sequences that parse), parsed, total, and_nodes, or_nodes, rhs_symbols.
    Score {
        #[arg(long)]
        grammar: PathBuf,
        #[arg(long, value_enum)]
        format: GrammarFormat,
        /// A jAOG corpus (`sentences.txt`), or one sequence per line.
        #[arg(long)]
        corpus: PathBuf,
        /// Names for the corpus's ids: lines `name,id` with 1-based ids (the
        /// OpenBottle `annotation_mapping_iros2017.txt`).
        #[arg(long)]
        names: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// Check an SCFG text: its problems with line and column, or the grammar printed.
    Check {
        file: PathBuf,
        /// Normalise probabilities that do not sum to 1 (with a warning).
        #[arg(long)]
        normalise: bool,
    },
}

fn read(path: &Path) -> anyhow::Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))
}

/// A grammar file in `format` as an SCFG.
pub fn load_grammar(path: &Path, format: GrammarFormat) -> anyhow::Result<Scfg> {
    let text = read(path)?;
    let at = || path.display().to_string();
    Ok(match format {
        GrammarFormat::Jaog => JaogGrammar::parse(&text)
            .with_context(at)?
            .to_scfg(&|p| p.to_string()),
        GrammarFormat::Pcfg => Scfg::from_pcfg(&Pcfg::parse(&text).with_context(at)?),
        GrammarFormat::Scfg => {
            crate::methods::scfg::grammar::read_grammar(&text, false)
                .map_err(|e| anyhow::anyhow!("{}:\n{e}", at()))?
                .0
        }
        GrammarFormat::Json => {
            let v: serde_json::Value = serde_json::from_str(&text).with_context(at)?;
            let candidates = [
                v.clone(),
                v["grammar"].clone(),
                v["body"]["grammar"].clone(),
            ];
            candidates
                .into_iter()
                .find_map(|c| serde_json::from_value::<Scfg>(c).ok())
                .with_context(|| {
                    format!(
                        "{}: no grammar ({{\"start\", \"rules\"}}) in this JSON",
                        at()
                    )
                })?
        }
    })
}

/// The corpus's sequences, with ids renamed by `names` when given.
pub fn load_corpus(path: &Path, names: Option<&Path>) -> anyhow::Result<Vec<Vec<String>>> {
    let text = read(path)?;
    let at = |e: CorpusError| match (e.in_names, names) {
        (true, Some(n)) => anyhow::anyhow!("{}:{}", n.display(), e.message),
        _ => anyhow::anyhow!("{}:{}", path.display(), e.message),
    };
    let by_id = match names {
        Some(n) => Some(parse_names(&read(n)?).map_err(at)?),
        None => None,
    };
    corpus_from_text(&text, by_id.as_ref()).map_err(at)
}

/// Why a corpus could not be read: where (`line: message`), and whether in the names.
#[derive(Debug)]
pub struct CorpusError {
    pub message: String,
    pub in_names: bool,
}

/// Names for a corpus's ids from lines `name,id` with 1-based ids (the
/// OpenBottle `annotation_mapping_iros2017.txt`), keyed by the 0-based id
/// the corpus uses.
pub fn parse_names(text: &str) -> Result<HashMap<String, String>, CorpusError> {
    let mut by_id = HashMap::new();
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let bad = |what: String| CorpusError {
            message: format!("{}: {what}", n + 1),
            in_names: true,
        };
        let (name, id) = line
            .rsplit_once(',')
            .ok_or_else(|| bad("expected `name,id`".into()))?;
        let id: usize = id
            .trim()
            .parse()
            .ok()
            .filter(|&i| i > 0)
            .ok_or_else(|| bad(format!("{id:?} is not an id (1, 2, …)")))?;
        by_id.insert((id - 1).to_string(), name.trim().to_string());
    }
    Ok(by_id)
}

/// A jAOG corpus (`sentences.txt`) or one sequence per line, with ids
/// renamed by `names` ([`parse_names`]) when given.
pub fn corpus_from_text(
    text: &str,
    names: Option<&HashMap<String, String>>,
) -> Result<Vec<Vec<String>>, CorpusError> {
    let in_corpus = |message: String| CorpusError {
        message,
        in_names: false,
    };
    let first = text.lines().next().unwrap_or_default().trim();
    let sequences: Vec<Vec<String>> = if first.parse::<usize>().is_ok() {
        JaogCorpus::parse(text)
            .map_err(|e| in_corpus(format!("{}: {}", e.line, e.message)))?
            .sequences()
    } else {
        text.lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| l.split_whitespace().map(str::to_string).collect())
            .collect()
    };
    let Some(by_id) = names else {
        return Ok(sequences);
    };
    sequences
        .into_iter()
        .map(|s| {
            s.into_iter()
                .map(|t| {
                    by_id
                        .get(&t)
                        .cloned()
                        .ok_or_else(|| in_corpus(format!(" no name for corpus id {t}")))
                })
                .collect()
        })
        .collect()
}

pub fn run(cmd: GrammarCommand) -> anyhow::Result<()> {
    match cmd {
        GrammarCommand::Score {
            grammar,
            format,
            corpus,
            names,
            json,
        } => {
            let g = load_grammar(&grammar, format)?;
            let sequences = load_corpus(&corpus, names.as_deref())?;
            let score = score_corpus(&g, &sequences).map_err(anyhow::Error::msg)?;
            if score.parsed == 0 && names.is_none() {
                let numeric = |t: &str| t.chars().all(|c| c.is_ascii_digit());
                let terminals = g.terminals();
                let corpus_numeric = sequences.iter().flatten().all(|t| numeric(t));
                if corpus_numeric && !terminals.iter().all(|t| numeric(t)) {
                    bail!(
                        "no sequence parses: the corpus has ids and the grammar names its terminals ({}…); give --names with the id mapping",
                        terminals
                            .iter()
                            .take(3)
                            .copied()
                            .collect::<Vec<_>>()
                            .join(", ")
                    );
                }
            }
            if json {
                println!("{}", serde_json::to_string(&score)?);
            } else {
                println!(
                    "log-likelihood {:.4} over {} of {} sequences; {} And-nodes, {} Or-nodes, {} right-hand-side symbols",
                    score.loglik,
                    score.parsed,
                    score.total,
                    score.and_nodes,
                    score.or_nodes,
                    score.rhs_symbols
                );
            }
        }
        GrammarCommand::Check { file, normalise } => {
            let text = read(&file)?;
            let report = check_scfg(&text, ScfgOptions { normalise });
            for d in &report.diagnostics {
                eprintln!("{}: {d}", file.display());
            }
            match report.grammar {
                Some(g) => print!("{}", g.to_text()),
                None => bail!("{} has errors", file.display()),
            }
        }
    }
    Ok(())
}
