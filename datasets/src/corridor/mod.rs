//! The corridor world of the learned-symbols paper (Gopalan et al. 2020,
//! §IV-B), simulated: 2D occupancy maps of hallways, junctions and dead
//! ends; a robot driven through them by a teleoperator; its LIDAR; and the
//! crowd's instructions for what it did.
//!
//! - [`map`]: the grid and the layouts; [`lidar`]: ray-cast scans;
//! - [`drive`]: the behaviours driven at 45 Hz, with the simulator's truth
//!   (each row's skill, each segment's end);
//! - [`instructions`]: sentences per demonstration, typos, off-task ones,
//!   and the cleaning rule;
//! - [`plan`]: planning to a sequence of symbols on a pose lattice (A*).
//!
//! The paper trained at 5 locations in one building (75 demonstrations) and
//! tested in a corridor whose width differs from every training corridor's
//! by at least 10 cm (§IV-B): [`training_maps`] and [`test_maps`] keep that
//! rule, and [`corpus`] draws the demonstrations.

pub mod drive;
pub mod instructions;
pub mod lidar;
pub mod map;
pub mod plan;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

pub use drive::{Behaviour, Drive, Driver, Segment, Skill, drive};
pub use instructions::{Instruction, instructions, keep};
pub use lidar::Scanner;
pub use map::{CorridorMap, Junction, Layout, Pose};

fn layout(name: &str, width: f64, length: f64, junction: Option<(f64, f64, f64)>) -> Layout {
    Layout {
        name: name.into(),
        width,
        length,
        junction: junction.map(|(left, right, ahead)| Junction { left, right, ahead }),
    }
}

/// The five training locations (ours): T-junctions with a short branch (a
/// wall soon after the turn) on one side and a long one on the other, a
/// crossing, a dead end and a corner, in corridors 1.4 to 2.3 m wide.
pub fn training_maps() -> Vec<CorridorMap> {
    [
        layout("atrium", 1.6, 9.0, Some((3.0, 30.0, 0.0))),
        layout("library", 1.9, 12.0, Some((30.0, 3.5, 0.0))),
        layout("kitchen", 2.3, 8.0, Some((4.0, 25.0, 20.0))),
        layout("long-hall", 1.4, 14.0, None),
        layout("clock-corner", 1.6, 10.0, Some((25.0, 0.0, 0.0))),
    ]
    .into_iter()
    .map(CorridorMap::new)
    .collect()
}

/// Widths of the training corridors, for the test maps' rule.
pub fn training_widths() -> Vec<f64> {
    training_maps().iter().map(|m| m.layout.width).collect()
}

/// Maps never seen in training, 1.75 m wide: at least 10 cm from every
/// training width (§IV-B).
pub fn test_maps() -> Vec<CorridorMap> {
    [
        layout("test-t", 1.75, 10.0, Some((2.8, 28.0, 0.0))),
        layout("test-end", 1.75, 11.0, None),
        layout("test-cross", 1.75, 7.5, Some((26.0, 3.2, 15.0))),
    ]
    .into_iter()
    .map(CorridorMap::new)
    .collect()
}

/// One demonstration: where, what was driven, and what the crowd wrote.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Demonstration {
    pub location: String,
    pub drive: Drive,
    /// The seed of this demonstration's LIDAR noise ([`scans`]).
    pub scan_seed: u64,
    pub instructions: Vec<Instruction>,
}

/// How many demonstrations and sentences to draw. The defaults are the
/// paper's sizes: 75 demonstrations at 5 locations, 913 sentences (12 or 13
/// a demonstration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorpusSize {
    pub per_location: usize,
    pub sentences: usize,
}

impl Default for CorpusSize {
    fn default() -> Self {
        Self {
            per_location: 15,
            sentences: 913,
        }
    }
}

/// Demonstrations at every training location, cycling through the
/// behaviours that fit each, with the sentences shared out evenly.
pub fn corpus(size: CorpusSize, seed: u64) -> Vec<Demonstration> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let maps = training_maps();
    let total = size.per_location * maps.len();
    let mut out = Vec::with_capacity(total);
    for map in &maps {
        let fitting: Vec<Behaviour> = Behaviour::ALL.into_iter().filter(|b| b.fits(map)).collect();
        for k in 0..size.per_location {
            let behaviour = fitting[k % fitting.len()];
            let drive = drive::drive(map, behaviour, &Driver::default(), &mut rng);
            let index = out.len();
            let count = size.sentences / total + usize::from(index < size.sentences % total);
            out.push(Demonstration {
                location: map.layout.name.clone(),
                drive,
                scan_seed: rng.random(),
                instructions: instructions::instructions(behaviour, count, &mut rng),
            });
        }
    }
    out
}

/// Command rows per scan: 45 Hz actions, 15 Hz LIDAR.
pub const ROWS_PER_SCAN: usize = 3;

/// A demonstration's scans, one every [`ROWS_PER_SCAN`] rows from row 0:
/// (row, ranges).
pub fn scans(
    map: &CorridorMap,
    demonstration: &Demonstration,
    scanner: &Scanner,
) -> Vec<(usize, Vec<f32>)> {
    let mut rng = ChaCha8Rng::seed_from_u64(demonstration.scan_seed);
    demonstration
        .drive
        .poses
        .iter()
        .enumerate()
        .step_by(ROWS_PER_SCAN)
        .map(|(row, pose)| (row, scanner.scan(&map.grid, *pose, &mut rng)))
        .collect()
}

/// The map a demonstration was driven in.
pub fn map_named<'a>(maps: &'a [CorridorMap], name: &str) -> Option<&'a CorridorMap> {
    maps.iter().find(|m| m.layout.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[test]
    fn test_widths_differ_from_training_by_ten_centimetres() {
        for m in test_maps() {
            for w in training_widths() {
                assert!(
                    (m.layout.width - w).abs() >= 0.1 - 1e-9,
                    "{} vs {w}",
                    m.layout.name
                );
            }
        }
    }

    #[test]
    fn the_corpus_has_the_papers_sizes_and_every_behaviour() {
        let demos = corpus(CorpusSize::default(), 1);
        assert_eq!(demos.len(), 75);
        assert_eq!(
            demos.iter().map(|d| d.instructions.len()).sum::<usize>(),
            913
        );
        let mut by: BTreeMap<Behaviour, usize> = BTreeMap::new();
        for d in &demos {
            *by.entry(d.drive.behaviour).or_default() += 1;
        }
        assert_eq!(by.len(), Behaviour::ALL.len(), "{by:?}");
        // Every drive stays clear of the walls.
        let maps = training_maps();
        for d in &demos {
            let map = map_named(&maps, &d.location).unwrap();
            assert!(
                d.drive.poses.iter().all(|p| map.grid.clear(p.x, p.y, 0.25)),
                "{} {}",
                d.location,
                d.drive.behaviour.key()
            );
        }
        // Scans at 15 Hz, reproducible from the seed.
        let map = map_named(&maps, &demos[0].location).unwrap();
        let a = scans(map, &demos[0], &Scanner::default());
        assert_eq!(a.len(), demos[0].drive.poses.len().div_ceil(3));
        assert_eq!(a, scans(map, &demos[0], &Scanner::default()));
    }
}
