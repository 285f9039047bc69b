//! `taskstudio bench aog`: the paper's evaluation (§6) on the simulated
//! cloth-folding data — 5-fold cross-validation, 36 training and 9 test
//! demonstrations per fold — printed as tables and written as JSON and SVG.
//!
//! Per fold: fit the "same status?" similarity on the separate 22-demo set,
//! cluster the 36 training demonstrations, learn a tight (λ = 0.5) and a loose
//! (λ = 0) AoG, and parse each test demonstration at k ∈ {1, 5, 10, 15, 20}.
//! Primitive actions: normalised MED of the terminals' labels (tight). Complex
//! actions: P/R/F of labelled non-terminals (loose, tight). Baselines: the
//! memory-based ones of §6.1–6.2 over nearest-cluster states. Figure 5 repeats
//! the primitive evaluation with the first 5, 10, 20 and 36 training demos.

use serde_json::{Value, json};
use std::path::Path;
use std::time::Instant;
use taskstudio_datasets::cloth::{ClothConfig, ClothDemonstration, simulate};
use taskstudio_learn::VerbFrame;
use taskstudio_learn::aog::evaluate::{
    Labelled, MemoryBaseline, Prf, complex_labels, normalised_med, primitive_labels,
};
use taskstudio_learn::aog::{self, AlignedFrame, AndOrGraph, AogConfig, InductionConfig};
use taskstudio_learn::parse::{Lattice, ParseConfig, parse};

pub const KS: [usize; 5] = [1, 5, 10, 15, 20];

/// How much of the evaluation to run.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    pub folds: usize,
    pub training_sizes: Vec<usize>,
    pub seed: u64,
    pub parse: ParseConfig,
    pub cluster_threshold: f64,
    /// Multiplies the simulator's vision noise (1 = its calibrated defaults).
    pub noise_scale: f64,
    /// Partial grammars kept by the induction's beam search (1 = greedy).
    pub beam_width: usize,
}

impl BenchOptions {
    pub fn full() -> Self {
        BenchOptions {
            folds: 5,
            training_sizes: vec![5, 10, 20, 36],
            seed: 2016,
            parse: ParseConfig::default(),
            cluster_threshold: AogConfig::default().cluster_threshold,
            noise_scale: 1.0,
            beam_width: InductionConfig::default().beam_width,
        }
    }

    /// Two folds and two training sizes: the same code paths in a fraction of the time.
    pub fn quick() -> Self {
        BenchOptions {
            folds: 2,
            training_sizes: vec![10, 36],
            ..Self::full()
        }
    }
}

/// The "same status?" similarity trained on the separate set's true statuses
/// (the one the simulator is calibrated with).
pub use taskstudio_datasets::cloth::calibration::learned_similarity as cloth_similarity;

/// A simulated demonstration as the learner reads it.
pub fn demo_input(d: &ClothDemonstration) -> aog::Demonstration {
    aog::Demonstration {
        states: (0..d.states.len())
            .map(|i| d.states.row(i).to_vec())
            .collect(),
        utterances: d
            .utterances
            .iter()
            .filter(|u| u.span.0 < u.span.1)
            .map(|u| AlignedFrame {
                frame: u.frame.clone(),
                span: u.span,
            })
            .collect(),
    }
}

/// The true primitive actions' frames, in order.
pub fn truth_primitive(d: &ClothDemonstration) -> Vec<VerbFrame> {
    d.primitive_actions
        .iter()
        .map(|a| a.frame.clone())
        .collect()
}

/// The true complex actions with their spans.
pub fn truth_complex(d: &ClothDemonstration) -> Vec<Labelled> {
    d.complex_actions
        .iter()
        .map(|a| (a.frame.clone(), a.span))
        .collect()
}

fn labelled_fraction(g: &AndOrGraph) -> f64 {
    let nt: Vec<_> = g.non_terminals().collect();
    if nt.is_empty() {
        return 0.0;
    }
    nt.iter().filter(|n| n.name().is_some()).count() as f64 / nt.len() as f64
}

fn prf_json(p: &Prf) -> Value {
    json!({"p": p.precision(), "r": p.recall(), "f": p.f()})
}

/// A running mean: (sum, count).
type Mean = (f64, usize);

#[derive(Default)]
struct Totals {
    med: Vec<Mean>,
    med_baseline: Mean,
    /// Per k: (full parses, parses) of the tight graph at the full training size.
    full: Vec<Mean>,
    tight: Vec<Prf>,
    loose: Vec<Prf>,
    baseline: Prf,
}

/// Runs the evaluation; returns the JSON report (also printed as tables).
pub fn run(options: &BenchOptions, json_out: Option<&Path>) -> anyhow::Result<Value> {
    let data = simulate(
        &ClothConfig::with_noise_scale(options.noise_scale),
        options.seed,
    );
    let similarity = cloth_similarity(&data.similarity_set);
    let n = data.demonstrations.len();
    let fold_size = n / 5;
    let mut totals = Totals {
        med: vec![(0.0, 0); KS.len()],
        full: vec![(0.0, 0); KS.len()],
        tight: vec![Prf::default(); KS.len()],
        loose: vec![Prf::default(); KS.len()],
        ..Totals::default()
    };
    // Per training size: (size, (sum, count) of MED per k, (sum, count) of the baseline's).
    type SizeRow = (usize, Vec<Mean>, Mean);
    let mut figure5: Vec<SizeRow> = options
        .training_sizes
        .iter()
        .map(|&s| (s, vec![(0.0, 0); KS.len()], (0.0, 0)))
        .collect();
    let (mut clusters, mut frac_tight, mut frac_loose) = (Vec::new(), Vec::new(), Vec::new());
    let (mut learn_secs, mut parse_secs, mut parses) = (Vec::new(), 0.0, 0usize);
    let mut summaries = Vec::new();
    for fold in 0..options.folds {
        let test: Vec<&ClothDemonstration> = data.demonstrations
            [fold * fold_size..(fold + 1) * fold_size]
            .iter()
            .collect();
        let train: Vec<aog::Demonstration> = data
            .demonstrations
            .iter()
            .enumerate()
            .filter(|(i, _)| *i < fold * fold_size || *i >= (fold + 1) * fold_size)
            .map(|(_, d)| demo_input(d))
            .collect();
        for (size, meds, base) in figure5.iter_mut() {
            let subset = &train[..(*size).min(train.len())];
            // One clustering serves the tight graph, the loose graph and the baseline.
            let t = Instant::now();
            let (seqs, states) =
                aog::cluster_demonstrations(subset, &similarity, options.cluster_threshold);
            let g = aog::fit_clustered(&seqs, states.clone(), &induction(0.5, options));
            if *size >= train.len() {
                learn_secs.push(t.elapsed().as_secs_f64());
                clusters.push(g.states.len());
                frac_tight.push(labelled_fraction(&g));
                summaries.push(g.describe());
            }
            let baseline = MemoryBaseline::fit(&seqs);
            let loose = (*size >= train.len())
                .then(|| aog::fit_clustered(&seqs, states, &induction(0.0, options)));
            if let Some(l) = &loose {
                frac_loose.push(labelled_fraction(l));
            }
            for d in &test {
                let states: Vec<Vec<f32>> = (0..d.states.len())
                    .map(|i| d.states.row(i).to_vec())
                    .collect();
                let symbols: Vec<usize> = states.iter().map(|s| g.states.nearest(s)).collect();
                let truth = truth_primitive(d);
                let med_b = normalised_med(&truth, &baseline.primitive(&symbols));
                *base = (base.0 + med_b, base.1 + 1);
                if *size >= train.len() {
                    totals.med_baseline =
                        (totals.med_baseline.0 + med_b, totals.med_baseline.1 + 1);
                    totals
                        .baseline
                        .add(&truth_complex(d), &baseline.complex(&symbols));
                }
                for (ki, &k) in KS.iter().enumerate() {
                    let cfg = ParseConfig {
                        k,
                        ..options.parse.clone()
                    };
                    let t = Instant::now();
                    let lattice = Lattice::from_states(&g.states, &states, k, cfg.temperature);
                    let p = parse(&g, &lattice, &cfg);
                    parse_secs += t.elapsed().as_secs_f64();
                    parses += 1;
                    let med = normalised_med(&truth, &primitive_labels(&g, &p));
                    meds[ki] = (meds[ki].0 + med, meds[ki].1 + 1);
                    if *size >= train.len() {
                        totals.med[ki] = (totals.med[ki].0 + med, totals.med[ki].1 + 1);
                        let full = if p.partial { 0.0 } else { 1.0 };
                        totals.full[ki] = (totals.full[ki].0 + full, totals.full[ki].1 + 1);
                        totals.tight[ki].add(&truth_complex(d), &complex_labels(&g, &p));
                        if let Some(l) = &loose {
                            let lattice =
                                Lattice::from_states(&l.states, &states, k, cfg.temperature);
                            let lp = parse(l, &lattice, &cfg);
                            totals.loose[ki].add(&truth_complex(d), &complex_labels(l, &lp));
                        }
                    }
                }
            }
        }
    }
    let mean = |v: &[f64]| {
        if v.is_empty() {
            0.0
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let avg = |(s, c): (f64, usize)| if c == 0 { 0.0 } else { s / c as f64 };
    let clusters_f: Vec<f64> = clusters.iter().map(|&c| c as f64).collect();
    let mut primitive = serde_json::Map::new();
    primitive.insert("baseline".into(), json!(avg(totals.med_baseline)));
    let mut tight = serde_json::Map::new();
    let mut loose = serde_json::Map::new();
    let mut full = serde_json::Map::new();
    for (ki, k) in KS.iter().enumerate() {
        full.insert(format!("k{k}"), json!(avg(totals.full[ki])));
        primitive.insert(format!("k{k}"), json!(avg(totals.med[ki])));
        tight.insert(format!("k{k}"), prf_json(&totals.tight[ki]));
        loose.insert(format!("k{k}"), prf_json(&totals.loose[ki]));
    }
    let fig5: serde_json::Map<String, Value> = figure5
        .iter()
        .map(|(size, meds, base)| {
            let mut row = serde_json::Map::new();
            row.insert("baseline".into(), json!(avg(*base)));
            for (ki, k) in KS.iter().enumerate() {
                row.insert(format!("k{k}"), json!(avg(meds[ki])));
            }
            (size.to_string(), Value::Object(row))
        })
        .collect();
    let report = json!({
        "folds": options.folds,
        "seed": options.seed,
        "noise_scale": options.noise_scale,
        "beam_width": options.beam_width,
        "clusters_mean": mean(&clusters_f),
        "clusters_per_fold": clusters,
        "true_statuses": taskstudio_datasets::cloth::status_count(),
        "primitive_med": primitive,
        "primitive_med_by_training_size": fig5,
        "full_parse_fraction": full,
        "complex": {"baseline": prf_json(&totals.baseline), "loose": loose, "tight": tight},
        "labelled_nonterminal_fraction": {"loose": mean(&frac_loose), "tight": mean(&frac_tight)},
        "graphs": summaries,
        "timing": {
            "learn_seconds_per_fold": mean(&learn_secs),
            "parse_ms_per_demonstration": if parses == 0 { 0.0 } else { 1000.0 * parse_secs / parses as f64 },
        },
    });
    print_tables(&report);
    if let Some(path) = json_out {
        std::fs::write(path, serde_json::to_vec_pretty(&report)?)?;
        let svg = path.with_extension("figure5.svg");
        std::fs::write(&svg, figure5_svg(&report))?;
        let table = path.with_extension("table1.svg");
        std::fs::write(&table, table1_svg(&report))?;
        println!(
            "\nwrote {}, {} and {}",
            path.display(),
            svg.display(),
            table.display()
        );
    }
    Ok(report)
}

fn induction(lambda: f64, options: &BenchOptions) -> InductionConfig {
    InductionConfig {
        lambda,
        beam_width: options.beam_width,
        ..InductionConfig::default()
    }
}

fn print_tables(r: &Value) {
    let f = |v: &Value| v.as_f64().map_or("-".to_string(), |x| format!("{x:.2}"));
    println!(
        "\n## AoG on simulated cloth folding ({} folds, seed {}, vision noise ×{})\n",
        r["folds"], r["seed"], r["noise_scale"]
    );
    println!(
        "clusters: {:.1} on average from {} true statuses (per fold: {})",
        r["clusters_mean"].as_f64().unwrap_or(0.0),
        r["true_statuses"],
        r["clusters_per_fold"]
    );
    println!("\n### Figure 5: primitive actions, normalised MED (lower is better), tight\n");
    print!("| training demos | baseline |");
    for k in KS {
        print!(" k={k} |");
    }
    println!("\n|---|---|{}", "---|".repeat(KS.len()));
    if let Some(rows) = r["primitive_med_by_training_size"].as_object() {
        let mut sizes: Vec<&String> = rows.keys().collect();
        sizes.sort_by_key(|s| s.parse::<usize>().unwrap_or(0));
        for s in sizes {
            let row = &rows[s];
            print!("| {s} | {} |", f(&row["baseline"]));
            for k in KS {
                print!(" {} |", f(&row[format!("k{k}")]));
            }
            println!();
        }
    }
    println!("\n### Table 1: complex actions, P / R / F\n");
    print!("| | ");
    for k in KS {
        print!("k={k} | ");
    }
    println!("\n|---|{}", "---|".repeat(KS.len()));
    for setting in ["loose", "tight"] {
        for (m, name) in [("p", "Precision"), ("r", "Recall"), ("f", "F-score")] {
            print!("| {name} {setting} |");
            for k in KS {
                print!(" {} |", f(&r["complex"][setting][format!("k{k}")][m]));
            }
            println!();
        }
    }
    let b = &r["complex"]["baseline"];
    println!(
        "\nbaseline (memory-based): P {} R {} F {}",
        f(&b["p"]),
        f(&b["r"]),
        f(&b["f"])
    );
    let full: Vec<String> = KS
        .iter()
        .map(|k| {
            let f = r["full_parse_fraction"][format!("k{k}")]
                .as_f64()
                .unwrap_or(0.0);
            format!("k={k} {:.0}%", 100.0 * f)
        })
        .collect();
    println!(
        "test demonstrations parsed whole (tight, not a partial cover): {}",
        full.join(", ")
    );
    let l = &r["labelled_nonterminal_fraction"];
    println!(
        "non-terminals with a linguistic label: loose {:.0}%, tight {:.0}% (paper: 18%, 33%)",
        100.0 * l["loose"].as_f64().unwrap_or(0.0),
        100.0 * l["tight"].as_f64().unwrap_or(0.0)
    );
    let t = &r["timing"];
    println!(
        "learning {:.2} s per fold; parsing {:.2} ms per demonstration",
        t["learn_seconds_per_fold"].as_f64().unwrap_or(0.0),
        t["parse_ms_per_demonstration"].as_f64().unwrap_or(0.0)
    );
}

/// Figure 5 as a small SVG line chart: MED against training demos, a line
/// for the baseline and each k.
fn figure5_svg(r: &Value) -> String {
    let (w, h, pad) = (560.0, 360.0, 50.0);
    let rows = r["primitive_med_by_training_size"]
        .as_object()
        .cloned()
        .unwrap_or_default();
    let mut sizes: Vec<usize> = rows.keys().filter_map(|s| s.parse().ok()).collect();
    sizes.sort();
    let max_x = *sizes.last().unwrap_or(&1) as f64;
    let series: Vec<String> = std::iter::once("baseline".to_string())
        .chain(KS.iter().map(|k| format!("k{k}")))
        .collect();
    let mut max_y = 1.0f64;
    for s in &series {
        for n in &sizes {
            if let Some(v) = rows[&n.to_string()][s].as_f64() {
                max_y = max_y.max(v);
            }
        }
    }
    let x = |n: f64| pad + (w - 2.0 * pad) * n / max_x;
    let y = |v: f64| h - pad - (h - 2.0 * pad) * v / max_y;
    let colours = [
        "#888", "#d62728", "#ff7f0e", "#2ca02c", "#1f77b4", "#9467bd",
    ];
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{}\" y=\"20\" text-anchor=\"middle\">Primitive actions: normalised MED vs training demonstrations</text>\n\
         <line x1=\"{pad}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>\n<line x1=\"{pad}\" y1=\"{pad}\" x2=\"{pad}\" y2=\"{}\" stroke=\"black\"/>\n",
        w / 2.0,
        h - pad,
        w - pad,
        h - pad,
        h - pad
    );
    for n in &sizes {
        svg.push_str(&format!(
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{n}</text>\n",
            x(*n as f64),
            h - pad + 16.0
        ));
    }
    for i in 0..=4 {
        let v = max_y * i as f64 / 4.0;
        svg.push_str(&format!(
            "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{v:.2}</text>\n",
            pad - 6.0,
            y(v) + 4.0
        ));
    }
    for (si, s) in series.iter().enumerate() {
        let pts: Vec<String> = sizes
            .iter()
            .filter_map(|n| {
                rows[&n.to_string()][s]
                    .as_f64()
                    .map(|v| format!("{:.1},{:.1}", x(*n as f64), y(v)))
            })
            .collect();
        let c = colours[si % colours.len()];
        svg.push_str(&format!(
            "<polyline fill=\"none\" stroke=\"{c}\" stroke-width=\"2\" points=\"{}\"/>\n",
            pts.join(" ")
        ));
        svg.push_str(&format!(
            "<text x=\"{}\" y=\"{}\" fill=\"{c}\">{s}</text>\n",
            w - pad + 4.0,
            pad + 14.0 * si as f64
        ));
    }
    svg.push_str("</svg>\n");
    svg
}

/// Table 1's F-scores as grouped bars (loose, tight) per k, with the
/// baseline's F as a dashed line.
fn table1_svg(r: &Value) -> String {
    let (w, h, pad) = (560.0, 360.0, 50.0);
    let f = |setting: &str, k: usize| {
        r["complex"][setting][format!("k{k}")]["f"]
            .as_f64()
            .unwrap_or(0.0)
    };
    let y = |v: f64| h - pad - (h - 2.0 * pad) * v;
    let group = (w - 2.0 * pad) / KS.len() as f64;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{}\" y=\"20\" text-anchor=\"middle\">Complex actions: F-score by k (loose, tight; dashed: baseline)</text>\n\
         <line x1=\"{pad}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>\n",
        w / 2.0,
        h - pad,
        w - pad,
        h - pad
    );
    for i in 0..=4 {
        let v = i as f64 / 4.0;
        svg.push_str(&format!(
            "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{v:.2}</text>\n",
            pad - 6.0,
            y(v) + 4.0
        ));
    }
    for (i, k) in KS.iter().enumerate() {
        let x0 = pad + group * i as f64 + group * 0.15;
        let bw = group * 0.35;
        for (j, (setting, colour)) in [("loose", "#ff7f0e"), ("tight", "#1f77b4")]
            .iter()
            .enumerate()
        {
            let v = f(setting, *k);
            svg.push_str(&format!(
                "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{bw:.1}\" height=\"{:.1}\" fill=\"{colour}\"/>\n",
                x0 + bw * j as f64,
                y(v),
                h - pad - y(v)
            ));
        }
        svg.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">k={k}</text>\n",
            x0 + bw,
            h - pad + 16.0
        ));
    }
    let base = r["complex"]["baseline"]["f"].as_f64().unwrap_or(0.0);
    svg.push_str(&format!(
        "<line x1=\"{pad}\" y1=\"{0:.1}\" x2=\"{1}\" y2=\"{0:.1}\" stroke=\"#888\" stroke-dasharray=\"6 4\"/>\n",
        y(base),
        w - pad
    ));
    svg.push_str(&format!(
        "<text x=\"{}\" y=\"{}\" fill=\"#ff7f0e\">loose</text>\n<text x=\"{}\" y=\"{}\" fill=\"#1f77b4\">tight</text>\n</svg>\n",
        w - pad + 4.0,
        pad + 14.0,
        w - pad + 4.0,
        pad + 28.0
    ));
    svg
}
