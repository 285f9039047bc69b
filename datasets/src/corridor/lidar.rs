//! The robot's laser scanner: rays cast through the occupancy grid from the
//! robot's pose, 270° in front of it (ours: the paper gives no field of
//! view; the design note reads the authors' 1091 beams as 360°), with range
//! limits, Gaussian range noise, noisier side beams and dropouts.
//!
//! A scan lists its beams from the robot's right (−135°) to its left
//! (+135°), one every ⅓°, so the front 90° the paper keeps for symbols
//! (§IV-B) are the 270 middle beams (`front`).

use rand::Rng;

use super::map::{Grid, Pose, RESOLUTION};
use crate::random::normal;

/// Beams per scan: 270° at ⅓°, both ends included.
pub const BEAMS: usize = 811;
/// The angle between beams, radians.
pub const STEP: f64 = std::f64::consts::PI / 540.0;
/// The first beam's angle from the heading (the robot's right).
pub const FIRST: f64 = -0.75 * std::f64::consts::PI;
/// The front 90° beams: [FRONT_START, FRONT_START + FRONT_BEAMS).
pub const FRONT_START: usize = 270;
pub const FRONT_BEAMS: usize = 270;

/// Scans per second (the Movo's LIDAR, §IV-B).
pub const RATE_HZ: f64 = 15.0;

/// The scanner's limits and noise (ours where the paper says nothing; the
/// design note's §8 suggestion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scanner {
    /// Readings beyond are `max_range` (no return).
    pub max_range: f64,
    /// Returns closer than this are dropped (reported as 0).
    pub min_range: f64,
    /// Range noise, metres (standard deviation).
    pub noise: f64,
    /// Beams further than this from straight ahead (radians) are the noisy side ones.
    pub side_from: f64,
    pub side_noise: f64,
    pub side_dropout: f64,
    /// Chance of a dropped beam anywhere (0).
    pub dropout: f64,
}

impl Default for Scanner {
    fn default() -> Self {
        Self {
            max_range: 25.0,
            min_range: 0.05,
            noise: 0.02,
            side_from: std::f64::consts::PI / 3.0,
            side_noise: 0.15,
            side_dropout: 0.2,
            dropout: 0.01,
        }
    }
}

impl Scanner {
    /// A noise-free scan: each beam's distance to the first solid cell.
    pub fn exact(&self, grid: &Grid, pose: Pose) -> Vec<f32> {
        self.exact_beams(grid, pose, 0..BEAMS)
    }

    /// The front 90° of a noise-free scan (what a symbol's classifier reads).
    pub fn exact_front(&self, grid: &Grid, pose: Pose) -> Vec<f32> {
        self.exact_beams(grid, pose, FRONT_START..FRONT_START + FRONT_BEAMS)
    }

    fn exact_beams(&self, grid: &Grid, pose: Pose, beams: std::ops::Range<usize>) -> Vec<f32> {
        beams
            .map(|b| {
                cast(
                    grid,
                    pose.x,
                    pose.y,
                    pose.theta + FIRST + b as f64 * STEP,
                    self.max_range,
                ) as f32
            })
            .collect()
    }

    /// A scan with the scanner's noise and dropouts.
    pub fn scan(&self, grid: &Grid, pose: Pose, rng: &mut impl Rng) -> Vec<f32> {
        (0..BEAMS)
            .map(|b| {
                let offset = FIRST + b as f64 * STEP;
                let range = cast(grid, pose.x, pose.y, pose.theta + offset, self.max_range);
                let side = offset.abs() > self.side_from;
                let dropout = if side {
                    self.side_dropout
                } else {
                    self.dropout
                };
                if rng.random::<f64>() < dropout {
                    return 0.0;
                }
                if range >= self.max_range {
                    return self.max_range as f32;
                }
                let sd = if side { self.side_noise } else { self.noise };
                let reading = range + sd * normal(rng);
                if reading < self.min_range {
                    0.0
                } else {
                    reading.min(self.max_range) as f32
                }
            })
            .collect()
    }
}

/// The front 90° of a scan.
pub fn front(scan: &[f32]) -> &[f32] {
    &scan[FRONT_START..FRONT_START + FRONT_BEAMS]
}

/// The distance along the ray from (x, y) at `angle` to the first solid
/// cell's edge, at most `max_range`: a walk cell by cell (Amanatides & Woo).
pub fn cast(grid: &Grid, x: f64, y: f64, angle: f64, max_range: f64) -> f64 {
    let (dx, dy) = (angle.cos(), angle.sin());
    let mut i = (x / RESOLUTION).floor() as i64;
    let mut j = (y / RESOLUTION).floor() as i64;
    if grid.solid_cell(i, j) {
        return 0.0;
    }
    let step_i = if dx > 0.0 { 1 } else { -1 };
    let step_j = if dy > 0.0 { 1 } else { -1 };
    // The ray's length to the next vertical and horizontal cell edges, and per cell.
    let next_edge = |p: f64, c: i64, d: f64| {
        if d > 0.0 {
            ((c + 1) as f64 * RESOLUTION - p) / d
        } else if d < 0.0 {
            (c as f64 * RESOLUTION - p) / d
        } else {
            f64::INFINITY
        }
    };
    let mut t_i = next_edge(x, i, dx);
    let mut t_j = next_edge(y, j, dy);
    let d_i = if dx != 0.0 {
        RESOLUTION / dx.abs()
    } else {
        f64::INFINITY
    };
    let d_j = if dy != 0.0 {
        RESOLUTION / dy.abs()
    } else {
        f64::INFINITY
    };
    loop {
        let t = t_i.min(t_j);
        if t >= max_range {
            return max_range;
        }
        if t_i < t_j {
            i += step_i;
            t_i += d_i;
        } else {
            j += step_j;
            t_j += d_j;
        }
        if grid.solid_cell(i, j) {
            return t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::corridor::map::{CorridorMap, Junction, Layout};
    use rand::SeedableRng;

    fn hallway() -> CorridorMap {
        CorridorMap::new(Layout {
            name: "h".into(),
            width: 2.0,
            length: 10.0,
            junction: None,
        })
    }

    #[test]
    fn rays_stop_at_walls() {
        let map = hallway();
        let p = map.start;
        // Side walls 1 m away; the end wall at 10 − 1.5 = 8.5 m ahead; behind, 1.5 m.
        let scanner = Scanner::default();
        let exact = scanner.exact(&map.grid, p);
        let middle = (BEAMS - 1) / 2;
        assert!((exact[middle] - 8.5).abs() < 0.01, "{}", exact[middle]);
        // ±90° are beams middle ± 270.
        assert!((exact[middle + 270] - 1.0).abs() < 0.01);
        assert!((exact[middle - 270] - 1.0).abs() < 0.01);
        // A diagonal at 45° meets the side wall at √2 m.
        assert!((exact[middle + 135] - std::f32::consts::SQRT_2).abs() < 0.01);
        assert_eq!(front(&exact).len(), FRONT_BEAMS);
        assert_eq!(front(&exact), scanner.exact_front(&map.grid, p).as_slice());
        assert!((front(&exact)[135] - 8.5).abs() < 0.01);
    }

    #[test]
    fn an_open_branch_reads_max_range() {
        let map = CorridorMap::new(Layout {
            name: "t".into(),
            width: 1.6,
            length: 5.0,
            junction: Some(Junction {
                left: 40.0,
                right: 2.0,
                ahead: 0.0,
            }),
        });
        let (x, y) = map.end;
        assert_eq!(cast(&map.grid, x, y, std::f64::consts::PI, 25.0), 25.0);
        // 0.8 to the corridor's side and 2 m of branch.
        assert!((cast(&map.grid, x, y, 0.0, 25.0) - 2.8).abs() < 0.01);
    }

    #[test]
    fn noise_and_dropouts_are_as_set() {
        let map = hallway();
        let scanner = Scanner::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let exact = scanner.exact(&map.grid, map.start);
        let scans: Vec<Vec<f32>> = (0..200)
            .map(|_| scanner.scan(&map.grid, map.start, &mut rng))
            .collect();
        let middle = (BEAMS - 1) / 2;
        let readings: Vec<f64> = scans
            .iter()
            .map(|s| f64::from(s[middle]))
            .filter(|&r| r > 0.0)
            .collect();
        let mean = readings.iter().sum::<f64>() / readings.len() as f64;
        let sd = (readings.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / readings.len() as f64)
            .sqrt();
        assert!(
            (mean - f64::from(exact[middle])).abs() < 0.01 && (sd - 0.02).abs() < 0.006,
            "mean {mean}, sd {sd}"
        );
        // Side beams drop out about a fifth of the time.
        let dropped = scans.iter().filter(|s| s[10] == 0.0).count();
        assert!((25..=60).contains(&dropped), "{dropped}");
    }
}
