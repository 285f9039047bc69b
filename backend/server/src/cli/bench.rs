//! `taskstudio bench aog | boxes | glove | openbottle | correct | flag | bell | symbols`: the
//! papers' tables, computed by the `taskstudio-bench` crate; and
//! `taskstudio bench speech`, the recogniser's speed and word accuracy
//! (`bench_speech`, here because the recogniser is the server's).

use clap::Subcommand;
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub(super) enum BenchCommand {
    /// The AoG paper's evaluation on simulated cloth folding (Figure 5, Table 1).
    Aog {
        /// Two folds and two training sizes instead of five and four.
        #[arg(long)]
        quick: bool,
        /// Also write the report as JSON here (and Figure 5 as SVG beside it).
        #[arg(long)]
        json: Option<PathBuf>,
        #[arg(long, default_value_t = 2016)]
        seed: u64,
        /// Multiply the simulator's vision noise (1 = the calibrated defaults).
        #[arg(long, default_value_t = 1.0)]
        noise_scale: f64,
        /// Beam width of the grammar induction (1 = greedy).
        #[arg(long, default_value_t = 1)]
        beam: usize,
        /// Softmax temperature of the state hypotheses (default: the parser's).
        #[arg(long)]
        temperature: Option<f64>,
    },
    /// The SCFG paper's box-handling study on the simulator: the confusion
    /// matrix beside Table IV, failures by length, and EM on half the participants.
    Boxes {
        /// Also write the report as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        #[arg(long, default_value_t = 2011)]
        seed: u64,
    },
    /// Table I of the tactile-glove paper on the glove simulator: accuracy
    /// per bottle for pose, force, pose + force, and with a T-AOG.
    Glove {
        /// Also write the report as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// The first study's seed; study i has seed + i.
        #[arg(long, default_value_t = 2018)]
        seed: u64,
        /// How many simulated studies to average over.
        #[arg(long, default_value_t = 5)]
        studies: usize,
    },
    /// T-AOG induction on the real OpenBottle corpus beside jAOG's grammar:
    /// log-likelihood, size, and 5-fold held-out coverage.
    Openbottle {
        /// Also write the report as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        #[arg(long, default_value_t = 2017)]
        seed: u64,
    },
    /// Dialogue-style correction with a simulated teacher: F and MED after
    /// 0, 5, 10 and 20 answers (least-confident-first vs random), and relearning.
    Correct {
        /// Fewer demonstrations: the same code paths in a fraction of the time.
        #[arg(long)]
        quick: bool,
        /// Also write the report as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        #[arg(long, default_value_t = 2016)]
        seed: u64,
    },
    /// The logic-words paper's flag task: Fig. 4 (situations appropriately
    /// learned per type and hidden size) and the arm chosen for OR.
    Flag {
        /// One size, 64 units (minutes). Without it the paper's five sizes,
        /// with the same reduced training (5,000 updates of 64 fresh
        /// sequences: about half an hour here; the paper's would take days).
        #[arg(long)]
        quick: bool,
        /// Hidden sizes (default: 64 with --quick, else the paper's 50, 70, 100, 150, 300).
        #[arg(long, value_delimiter = ',')]
        hidden: Vec<usize>,
        /// Updates per model (default 5,000).
        #[arg(long)]
        updates: Option<usize>,
        /// SD of the training joints' noise (default 0.02, §3.2; 0: Fig. 4's
        /// noise-free model).
        #[arg(long)]
        noise: Option<f64>,
        /// Fig. 10 instead: hold out this percentage of the situations
        /// (25: Table 1's cells; 50) and count the unseen ones learned.
        #[arg(long, value_parser = ["25", "50"])]
        removed: Option<String>,
        /// Also write the report as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        #[arg(long, default_value_t = 2017)]
        seed: u64,
    },
    /// The logic-words paper's bell task: Fig. 13 (situations appropriately
    /// learned per type and hidden size) and Table 2 (the choice made where
    /// several actions are correct). Our trajectories are synthesised.
    Bell {
        /// The reduced configuration (100 units, 3,000 updates; minutes).
        #[arg(long)]
        quick: bool,
        /// Hidden sizes (default: 100 with --quick, else the paper's 100, 300, 500, 700).
        #[arg(long, value_delimiter = ',')]
        hidden: Vec<usize>,
        /// Updates per model (default 3,000).
        #[arg(long)]
        updates: Option<usize>,
        /// SD of the noise on the training joints (default 0.02, the flag task's; the paper gives none for this one).
        #[arg(long)]
        noise: Option<f64>,
        /// Also write the report as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        #[arg(long, default_value_t = 2017)]
        seed: u64,
    },
    /// The learned-symbols paper on the corridor simulator: skills and
    /// symbols found, change-point F1, the random baselines, exact-match
    /// translation (cross-validated) and planning in the test maps.
    Symbols {
        /// 30 demonstrations and 60 Gibbs sweeps instead of 75 and 150.
        #[arg(long)]
        quick: bool,
        /// Also write the report as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write the scans and actions `scripts/bench_symbols_peers.py` compares on to this folder.
        #[arg(long)]
        peers: Option<PathBuf>,
        /// Translation updates per model (default: 10,000; 2,000 with --quick).
        #[arg(long)]
        updates: Option<usize>,
        /// Repeats of the 5-fold cross-validation (default: 5; 1 with --quick).
        #[arg(long)]
        repeats: Option<usize>,
        /// The translation model's hidden size (default: the paper's 256).
        #[arg(long)]
        hidden: Option<usize>,
        #[arg(long, default_value_t = 2020)]
        seed: u64,
    },
    /// Speech recognition's seconds per second of audio and word accuracy,
    /// on the sample's espeak-ng speech and on a long recording made from it.
    Speech {
        /// The Python with PocketSphinx (`make speech-venv`).
        #[arg(long, env = "TASKSTUDIO_SPEECH_PYTHON")]
        python: PathBuf,
        /// How long the long recording is, in minutes.
        #[arg(long, default_value_t = 30.0)]
        minutes: f64,
        /// Also write the report as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
    },
}

pub(super) async fn run(what: BenchCommand) -> anyhow::Result<()> {
    match what {
        BenchCommand::Aog {
            quick,
            json,
            seed,
            noise_scale,
            beam,
            temperature,
        } => {
            let mut options = if quick {
                taskstudio_bench::aog::BenchOptions::quick()
            } else {
                taskstudio_bench::aog::BenchOptions::full()
            };
            options.seed = seed;
            options.noise_scale = noise_scale;
            options.beam_width = beam;
            if let Some(t) = temperature {
                options.parse.temperature = t;
            }
            tokio::task::spawn_blocking(move || {
                taskstudio_bench::aog::run(&options, json.as_deref()).map(|_| ())
            })
            .await?
        }
        BenchCommand::Glove {
            json,
            seed,
            studies,
        } => {
            tokio::task::spawn_blocking(move || {
                taskstudio_bench::glove::run(seed, studies, json.as_deref()).map(|_| ())
            })
            .await?
        }
        BenchCommand::Openbottle { json, seed } => {
            tokio::task::spawn_blocking(move || {
                taskstudio_bench::openbottle::run(seed, json.as_deref()).map(|_| ())
            })
            .await?
        }
        BenchCommand::Boxes { json, seed } => {
            tokio::task::spawn_blocking(move || {
                taskstudio_bench::boxes::run(seed, json.as_deref()).map(|_| ())
            })
            .await?
        }
        BenchCommand::Correct { quick, json, seed } => {
            let mut options = if quick {
                taskstudio_bench::correct::CorrectOptions::quick()
            } else {
                taskstudio_bench::correct::CorrectOptions::full()
            };
            options.seed = seed;
            tokio::task::spawn_blocking(move || {
                taskstudio_bench::correct::run(&options, json.as_deref()).map(|_| ())
            })
            .await?
        }
        BenchCommand::Flag {
            quick,
            hidden,
            updates,
            noise,
            removed,
            json,
            seed,
        } => {
            let mut options = taskstudio_bench::flag::FlagOptions::quick();
            if !quick {
                options.hidden_sizes = vec![50, 70, 100, 150, 300];
            }
            if !hidden.is_empty() {
                options.hidden_sizes = hidden;
            }
            if let Some(u) = updates {
                options.updates = u;
            }
            if let Some(sd) = noise {
                options.noise_sd = sd;
            }
            options.seed = seed;
            use taskstudio_datasets::logic_words::split::Removed;
            let removed = removed.map(|r| {
                if r == "50" {
                    Removed::Half
                } else {
                    Removed::Quarter
                }
            });
            tokio::task::spawn_blocking(move || match removed {
                Some(r) => {
                    taskstudio_bench::flag::generalisation(&options, r, json.as_deref()).map(|_| ())
                }
                None => taskstudio_bench::flag::run(&options, json.as_deref()).map(|_| ()),
            })
            .await?
        }
        BenchCommand::Symbols {
            quick,
            json,
            peers,
            seed,
            updates,
            repeats,
            hidden,
        } => {
            let mut options = if quick {
                taskstudio_bench::symbols::SymbolsOptions::quick()
            } else {
                taskstudio_bench::symbols::SymbolsOptions::full()
            };
            options.seed = seed;
            options.peers = peers;
            let g = &mut options.grounding;
            g.train.updates = updates.unwrap_or(g.train.updates);
            g.repeats = repeats.unwrap_or(g.repeats).max(1);
            g.train.hidden = hidden.unwrap_or(g.train.hidden).max(1);
            tokio::task::spawn_blocking(move || {
                taskstudio_bench::symbols::run(&options, json.as_deref()).map(|_| ())
            })
            .await?
        }
        BenchCommand::Bell {
            quick,
            hidden,
            updates,
            noise,
            json,
            seed,
        } => {
            let mut options = taskstudio_bench::bell::BellOptions::quick();
            if !quick {
                options.hidden_sizes = vec![100, 300, 500, 700];
            }
            if !hidden.is_empty() {
                options.hidden_sizes = hidden;
            }
            if let Some(u) = updates {
                options.updates = u;
            }
            if let Some(sd) = noise {
                options.noise_sd = sd;
            }
            options.seed = seed;
            tokio::task::spawn_blocking(move || {
                taskstudio_bench::bell::run(&options, json.as_deref()).map(|_| ())
            })
            .await?
        }
        BenchCommand::Speech {
            python,
            minutes,
            json,
        } => super::bench_speech::run(python, minutes, json.as_deref()).await,
    }
}
