//! Prints the calibration table of the cloth simulator (see the `cloth`
//! module doc): clusters per fold from the learner's own similarity model
//! and greedy clustering, and a few facts about the simulated data.
//!
//! `cargo run -p taskstudio-datasets --example cloth_calibration [SEED] [-v] [-d]`
//!
//! `-v` prints the first three demonstrations; `-d` how
//! spread each feature is within a status. `CLOTH_SET="name=value,…"`
//! overrides noise fields (see `set` below) for exploring.

use taskstudio_datasets::cloth::{self, ClothConfig, ClothDataset, calibration};

fn set(config: &mut ClothConfig, spec: &str) {
    for kv in spec.split(',').filter(|s| !s.is_empty()) {
        let (k, v) = kv.split_once('=').expect("name=value");
        let v: f64 = v.parse().expect("a number");
        match k {
            "fold_offset" => config.fold_offset_jitter_cm = v,
            "fold_angle" => config.fold_angle_jitter_deg = v,
            "habit" => config.fold_habit_scale = v,
            "similarity_habit" => config.similarity_fold_habit_scale = v,
            "view_scale" => config.viewpoint_scale_sd = v,
            "view_rot" => config.viewpoint_rotation_sd_deg = v,
            "place_rot" => config.placement_rotation_sd_deg = v,
            "contour" => config.contour_noise_cm = v,
            "rel" => config.sensor_noise_rel = v,
            "angle" => config.sensor_noise_angle_deg = v,
            "solidity" => config.sensor_noise_solidity = v,
            "offset" => config.sensor_noise_offset_cm = v,
            "miss" => config.missed_detection_rate = v,
            "spur" => config.spurious_state_rate = v,
            "occ" => config.occlusion_rate = v,
            _ => panic!("unknown field {k}"),
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seed = args.iter().find_map(|s| s.parse().ok()).unwrap_or(2016);
    let mut config = ClothConfig::default();
    if let Ok(spec) = std::env::var("CLOTH_SET") {
        set(&mut config, &spec);
    }
    let t = std::time::Instant::now();
    let data = cloth::simulate(&config, seed);
    let took = t.elapsed();
    let counts = calibration::fold_cluster_counts(&data, 5);
    let mean = counts.iter().sum::<usize>() as f64 / counts.len() as f64;
    let states: usize = data.demonstrations.iter().map(|d| d.states.len()).sum();
    let utterances: usize = data.demonstrations.iter().map(|d| d.utterances.len()).sum();
    let mut seen: Vec<usize> = data
        .demonstrations
        .iter()
        .flat_map(|d| d.true_status.iter().copied())
        .filter(|&s| s != cloth::SPURIOUS)
        .collect();
    seen.sort();
    seen.dedup();
    println!("seed {seed}: simulated in {took:.2?}");
    println!(
        "{} demonstrations, {states} states, {utterances} utterances, {} of {} statuses seen",
        data.demonstrations.len(),
        seen.len(),
        cloth::status_count()
    );
    println!("clusters per fold: {counts:?}, mean {mean:.1}");
    if args.iter().any(|a| a == "-v") {
        show(&data);
    }
    if args.iter().any(|a| a == "-p") {
        purity(&data);
    }
    if args.iter().any(|a| a == "-d") {
        spread(&data);
    }
}

fn show(data: &ClothDataset) {
    for d in data.demonstrations.iter().take(3) {
        println!("{} {} [{}]", d.id, d.teacher, d.strategy);
        for i in 0..d.states.len() {
            let r: Vec<String> = d.states.row(i).iter().map(|x| format!("{x:.1}")).collect();
            let s = d.true_status[i];
            let s = if s == cloth::SPURIOUS {
                "spurious".to_string()
            } else {
                format!("s{s}")
            };
            println!("  {:>6} {s:<8} {}", d.states.t_ms[i], r.join(" "));
        }
        for u in &d.utterances {
            println!(
                "  {:?} {}..{} {:?} -> {}",
                u.text, u.start_ms, u.end_ms, u.span, u.frame
            );
        }
        for a in &d.primitive_actions {
            println!("  primitive {:?} {}", a.span, a.frame);
        }
        for a in &d.complex_actions {
            println!("  complex {:?} {}", a.span, a.frame);
        }
    }
}

fn spread(data: &ClothDataset) {
    let z = calibration::Standardizer::fit(&data.similarity_set);
    let mut by: Vec<Vec<Vec<f64>>> = vec![Vec::new(); cloth::status_count()];
    for d in &data.demonstrations {
        for (i, &s) in d.true_status.iter().enumerate() {
            if s != cloth::SPURIOUS {
                by[s].push(z.apply(d.states.row(i)));
            }
        }
    }
    for (j, name) in cloth::features::NAMES.iter().enumerate() {
        let groups: Vec<&Vec<Vec<f64>>> = by.iter().filter(|v| v.len() > 1).collect();
        let var: f64 = groups
            .iter()
            .map(|v| {
                let m = v.iter().map(|r| r[j]).sum::<f64>() / v.len() as f64;
                v.iter().map(|r| (r[j] - m).powi(2)).sum::<f64>() / v.len() as f64
            })
            .sum::<f64>()
            / groups.len() as f64;
        println!("{name:>16}: within-status sd {:.2} (z units)", var.sqrt());
    }
}

/// Over all 45 demonstrations: how the learner's clusters relate to the true
/// statuses (merges: clusters holding several statuses; splits: statuses
/// spread over several clusters), counting only real states.
fn purity(data: &ClothDataset) {
    use taskstudio_learn::aog::{AogConfig, greedy_cluster};
    let similarity = calibration::learned_similarity(&data.similarity_set);
    let (rows, truth): (Vec<&[f32]>, Vec<usize>) = data
        .demonstrations
        .iter()
        .flat_map(|d| (0..d.states.len()).map(move |i| (d.states.row(i), d.true_status[i])))
        .unzip();
    let c = greedy_cluster(&rows, &similarity, AogConfig::default().cluster_threshold);
    let mut pairs: Vec<(usize, usize)> = c
        .assignment
        .iter()
        .zip(&truth)
        .filter(|(_, t)| **t != cloth::SPURIOUS)
        .map(|(&a, &t)| (a, t))
        .collect();
    pairs.sort();
    pairs.dedup();
    let clusters = c.clusters.len();
    let merged = (0..clusters)
        .filter(|&k| pairs.iter().filter(|p| p.0 == k).count() > 1)
        .count();
    let split = (0..cloth::status_count())
        .filter(|&s| pairs.iter().filter(|p| p.1 == s).count() > 1)
        .count();
    let spurious_only = (0..clusters)
        .filter(|&k| !pairs.iter().any(|p| p.0 == k))
        .count();
    println!(
        "all 45: {clusters} clusters; {merged} hold several statuses, {split} statuses are split, {spurious_only} hold only half-done folds"
    );
}
