//! Planning to symbols in a map (§III-C): for each symbol of a translated
//! sequence in turn, the poses whose simulated scan its classifier accepts,
//! then the cheapest path there with the map's known dynamics.
//!
//! The dynamics are ours: poses on a lattice of 25 cm cells and 8
//! headings; a move is one cell forward along the heading (its length in
//! cost) where a disc of the robot's radius stays clear all along, or a
//! turn in place by 45° (costing as much as 15 cm of driving). The goal
//! set is found first (every reachable pose classified, on noise-free
//! scans), then A* runs to it with the straight-line distance to the
//! nearest goal pose as its heuristic (admissible: no move costs less than
//! the distance it covers). The paper leaves which satisfying pose to pick
//! open (design note §6): this takes the cheapest to reach.

use pathfinding::prelude::{astar, bfs_reach};
use std::collections::HashSet;

use super::lidar::Scanner;
use super::map::{Grid, Pose};

/// A lattice pose: cell (i, j), heading h · 45°.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Node {
    pub i: i32,
    pub j: i32,
    pub h: u8,
}

pub const HEADINGS: u8 = 8;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lattice {
    /// Cell size, metres.
    pub step: f64,
    /// The robot's radius, metres.
    pub radius: f64,
    /// A 45° turn's cost in millimetres of driving.
    pub turn_cost: u32,
}

impl Default for Lattice {
    fn default() -> Self {
        Self {
            step: 0.25,
            radius: 0.3,
            turn_cost: 150,
        }
    }
}

impl Lattice {
    pub fn pose(&self, n: Node) -> Pose {
        Pose {
            x: (f64::from(n.i) + 0.5) * self.step,
            y: (f64::from(n.j) + 0.5) * self.step,
            theta: f64::from(n.h) * std::f64::consts::FRAC_PI_4,
        }
    }

    /// The lattice pose nearest `p`.
    pub fn node(&self, p: Pose) -> Node {
        let h = (p.theta / std::f64::consts::FRAC_PI_4)
            .round()
            .rem_euclid(f64::from(HEADINGS)) as u8;
        Node {
            i: (p.x / self.step - 0.5).round() as i32,
            j: (p.y / self.step - 0.5).round() as i32,
            h,
        }
    }

    fn direction(h: u8) -> (i32, i32) {
        [
            (1, 0),
            (1, 1),
            (0, 1),
            (-1, 1),
            (-1, 0),
            (-1, -1),
            (0, -1),
            (1, -1),
        ][usize::from(h % HEADINGS)]
    }

    /// The noise-free front 90° a robot at the node sees: what a symbol's
    /// classifier is asked about.
    pub fn scan(&self, grid: &Grid, scanner: &Scanner, n: Node) -> Vec<f32> {
        scanner.exact_front(grid, self.pose(n))
    }

    /// Whether the robot fits at the node's cell.
    pub fn free(&self, grid: &Grid, n: Node) -> bool {
        let p = self.pose(n);
        grid.clear(p.x, p.y, self.radius)
    }

    /// The moves from `n` and their costs (millimetres).
    pub fn successors(&self, grid: &Grid, n: Node) -> Vec<(Node, u32)> {
        let mut out = vec![
            (
                Node {
                    h: (n.h + 1) % HEADINGS,
                    ..n
                },
                self.turn_cost,
            ),
            (
                Node {
                    h: (n.h + HEADINGS - 1) % HEADINGS,
                    ..n
                },
                self.turn_cost,
            ),
        ];
        let (di, dj) = Self::direction(n.h);
        let next = Node {
            i: n.i + di,
            j: n.j + dj,
            h: n.h,
        };
        let (a, b) = (self.pose(n), self.pose(next));
        // The disc stays clear at the quarter points too.
        let clear = (1..=4).all(|k| {
            let t = f64::from(k) / 4.0;
            grid.clear(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), self.radius)
        });
        if clear {
            let length = if di != 0 && dj != 0 {
                self.step * std::f64::consts::SQRT_2
            } else {
                self.step
            };
            // Rounded up, so no move costs less than the distance the heuristic counts.
            out.push((next, (length * 1000.0).ceil() as u32));
        }
        out
    }
}

/// Why a plan failed.
#[derive(Debug, Clone, PartialEq)]
pub enum PlanError {
    /// The start pose is inside a wall.
    StartBlocked,
    /// No reachable pose satisfies the symbol at this place in the sequence.
    Unsatisfiable { index: usize },
}

impl std::fmt::Display for PlanError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::StartBlocked => write!(f, "the start pose is not free"),
            Self::Unsatisfiable { index } => write!(
                f,
                "no pose this map lets the robot reach satisfies symbol {} of the sequence",
                index + 1
            ),
        }
    }
}

impl std::error::Error for PlanError {}

/// One leg of a plan: the lattice path to a pose satisfying one symbol.
#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    pub path: Vec<Node>,
    /// Millimetres (a turn counts as `turn_cost`).
    pub cost: u32,
}

/// The cheapest path from `start` to a pose `accept` takes (other than
/// `start` itself), or None.
pub fn plan_to(
    grid: &Grid,
    lattice: &Lattice,
    start: Node,
    accept: &mut dyn FnMut(Node) -> bool,
) -> Option<Leg> {
    let reachable: Vec<Node> = bfs_reach(start, |n| {
        lattice.successors(grid, *n).into_iter().map(|(m, _)| m)
    })
    .collect();
    let goals: HashSet<Node> = reachable
        .into_iter()
        .filter(|n| *n != start && accept(*n))
        .collect();
    if goals.is_empty() {
        return None;
    }
    let goal_points: Vec<(f64, f64)> = goals
        .iter()
        .map(|n| (lattice.pose(*n).x, lattice.pose(*n).y))
        .collect();
    let heuristic = |n: &Node| {
        let p = lattice.pose(*n);
        let d = goal_points
            .iter()
            .map(|(x, y)| (x - p.x).hypot(y - p.y))
            .fold(f64::INFINITY, f64::min);
        // Floored, so it never exceeds a cost rounded to millimetres.
        (d * 1000.0).floor().max(0.0) as u32
    };
    astar(
        &start,
        |n| lattice.successors(grid, *n),
        heuristic,
        |n| goals.contains(n),
    )
    .map(|(path, cost)| Leg { path, cost })
}

/// Plans each symbol in turn from where the last leg ended.
/// `accepts(k, node)` says whether symbol k of the sequence accepts the
/// scan at a lattice pose (see [`Lattice::scan`]; callers cache it).
pub fn plan_symbols(
    grid: &Grid,
    lattice: &Lattice,
    start: Pose,
    symbols: usize,
    accepts: &mut dyn FnMut(usize, Node) -> bool,
) -> Result<Vec<Leg>, PlanError> {
    let mut at = lattice.node(start);
    if !lattice.free(grid, at) {
        return Err(PlanError::StartBlocked);
    }
    let mut legs = Vec::with_capacity(symbols);
    for k in 0..symbols {
        let leg = plan_to(grid, lattice, at, &mut |n| accepts(k, n))
            .ok_or(PlanError::Unsatisfiable { index: k })?;
        at = *leg.path.last().unwrap_or(&at);
        legs.push(leg);
    }
    Ok(legs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::corridor::map::Grid;

    /// A 2.5 × 2.5 m room with a wall across its middle but for a gap on the right.
    fn room() -> Grid {
        let mut g = Grid::solid(2.5, 2.5);
        g.carve(0.0, 0.0, 2.5, 1.0);
        g.carve(0.0, 1.5, 2.5, 2.5);
        g.carve(1.75, 1.0, 2.5, 1.5);
        g
    }

    /// Every node's cheapest cost from `start` by relaxing every edge until nothing changes (Bellman–Ford).
    fn brute_force(
        grid: &Grid,
        lattice: &Lattice,
        start: Node,
        goal: &dyn Fn(Node) -> bool,
    ) -> Option<u32> {
        let lattice_nodes: Vec<Node> = (0..10)
            .flat_map(|i| (0..10).flat_map(move |j| (0..HEADINGS).map(move |h| Node { i, j, h })))
            .filter(|n| lattice.free(grid, *n))
            .collect();
        let mut cost: std::collections::HashMap<Node, u32> = std::collections::HashMap::new();
        cost.insert(start, 0);
        loop {
            let mut changed = false;
            for &n in &lattice_nodes {
                let Some(&c) = cost.get(&n) else { continue };
                for (m, step) in lattice.successors(grid, n) {
                    if cost.get(&m).is_none_or(|&old| c + step < old) {
                        cost.insert(m, c + step);
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        cost.iter()
            .filter(|(n, _)| **n != start && goal(**n))
            .map(|(_, c)| *c)
            .min()
    }

    #[test]
    fn plans_are_as_cheap_as_brute_force_finds() {
        let grid = room();
        let lattice = Lattice::default();
        let start = Node { i: 1, j: 1, h: 0 };
        assert!(lattice.free(&grid, start));
        for target in [
            Node { i: 1, j: 8, h: 4 },
            Node { i: 8, j: 8, h: 2 },
            Node { i: 4, j: 1, h: 6 },
            Node { i: 8, j: 2, h: 1 },
        ] {
            if !lattice.free(&grid, target) {
                continue;
            }
            let mut accept = |n: Node| n == target;
            let leg = plan_to(&grid, &lattice, start, &mut accept).expect("reachable");
            assert_eq!(
                Some(leg.cost),
                brute_force(&grid, &lattice, start, &|n| n == target),
                "{target:?}"
            );
            assert_eq!(*leg.path.last().unwrap(), target);
            // Each step of the path is a move of the lattice.
            for w in leg.path.windows(2) {
                assert!(
                    lattice
                        .successors(&grid, w[0])
                        .iter()
                        .any(|(m, _)| *m == w[1])
                );
            }
        }
        // Through the wall there is no way: the gap is the only one.
        let mut accept = |n: Node| lattice.pose(n).y > 1.5 && lattice.pose(n).x < 1.0;
        let leg = plan_to(&grid, &lattice, start, &mut accept).unwrap();
        assert!(leg.path.iter().any(|n| lattice.pose(*n).x > 1.75));
    }

    #[test]
    fn an_unsatisfiable_symbol_is_named() {
        let grid = room();
        let lattice = Lattice::default();
        let start = lattice.pose(Node { i: 1, j: 1, h: 0 });
        let err = plan_symbols(&grid, &lattice, start, 2, &mut |k, _| k == 0).unwrap_err();
        assert_eq!(err, PlanError::Unsatisfiable { index: 1 });
        assert_eq!(
            err.to_string(),
            "no pose this map lets the robot reach satisfies symbol 2 of the sequence"
        );
        let blocked = Pose {
            x: 1.0,
            y: 1.25,
            theta: 0.0,
        };
        assert_eq!(
            plan_symbols(&grid, &lattice, blocked, 1, &mut |_, _| true).unwrap_err(),
            PlanError::StartBlocked
        );
    }
}
