//! Occupancy maps of the corridor world: a grid of 5 cm cells, solid except
//! where corridors and rooms are carved out, and the layouts the
//! demonstrations are driven in (a straight run that ends in a wall or in a
//! junction with a left and/or a right branch of some length).

use serde::{Deserialize, Serialize};

/// A robot's place in a map: metres, and radians counter-clockwise from +x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
}

/// Cell size in metres.
pub const RESOLUTION: f64 = 0.05;

/// A rectangular occupancy grid; cell (i, j) covers x ∈ [i·r, (i+1)·r),
/// y ∈ [j·r, (j+1)·r).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub columns: usize,
    pub rows: usize,
    /// Row-major from the bottom (j = 0), `true` where solid.
    pub solid: Vec<bool>,
}

impl Grid {
    /// A solid block `width` × `height` metres.
    pub fn solid(width: f64, height: f64) -> Self {
        let columns = (width / RESOLUTION).ceil() as usize;
        let rows = (height / RESOLUTION).ceil() as usize;
        Self {
            columns,
            rows,
            solid: vec![true; columns * rows],
        }
    }

    /// Carves the rectangle [x0, x1] × [y0, y1] (metres) free.
    pub fn carve(&mut self, x0: f64, y0: f64, x1: f64, y1: f64) {
        // Edges to the nearest cell boundary, so a rectangle at whole cells is exact.
        let edge = |v: f64| (v / RESOLUTION).round() as i64;
        let (i0, i1) = (edge(x0.min(x1)), edge(x0.max(x1)));
        let (j0, j1) = (edge(y0.min(y1)), edge(y0.max(y1)));
        for j in j0.max(0)..j1.min(self.rows as i64) {
            for i in i0.max(0)..i1.min(self.columns as i64) {
                self.solid[j as usize * self.columns + i as usize] = false;
            }
        }
    }

    /// Whether the cell holding (x, y) is solid; outside the grid is solid.
    pub fn is_solid(&self, x: f64, y: f64) -> bool {
        self.solid_cell(cell(x), cell(y))
    }

    pub fn solid_cell(&self, i: i64, j: i64) -> bool {
        if i < 0 || j < 0 || i >= self.columns as i64 || j >= self.rows as i64 {
            return true;
        }
        self.solid[j as usize * self.columns + i as usize]
    }

    /// Whether a disc of `radius` at (x, y) touches no solid cell.
    pub fn clear(&self, x: f64, y: f64, radius: f64) -> bool {
        let reach = (radius / RESOLUTION).ceil() as i64;
        let (ci, cj) = (cell(x), cell(y));
        for j in cj - reach..=cj + reach {
            for i in ci - reach..=ci + reach {
                // The cell's nearest point to the centre.
                let nx = x.clamp(i as f64 * RESOLUTION, (i + 1) as f64 * RESOLUTION);
                let ny = y.clamp(j as f64 * RESOLUTION, (j + 1) as f64 * RESOLUTION);
                if (nx - x).hypot(ny - y) < radius && self.solid_cell(i, j) {
                    return false;
                }
            }
        }
        true
    }
}

fn cell(v: f64) -> i64 {
    (v / RESOLUTION).floor() as i64
}

/// Where the main corridor meets a cross corridor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Junction {
    /// The left and right branches' lengths from the main corridor's side
    /// (0: no branch that way).
    pub left: f64,
    pub right: f64,
    /// How far the main corridor goes on past the junction (0: a wall).
    pub ahead: f64,
}

/// A corridor layout: a main corridor of `width` running north from the
/// start for `length` metres, then a wall (no junction) or a junction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Layout {
    pub name: String,
    pub width: f64,
    pub length: f64,
    pub junction: Option<Junction>,
}

/// Space around the carved corridors (solid), and behind the start.
const MARGIN: f64 = 1.0;
const BEHIND: f64 = 1.5;

/// A layout drawn as a grid, with the places its behaviours refer to.
#[derive(Debug, Clone, PartialEq)]
pub struct CorridorMap {
    pub layout: Layout,
    pub grid: Grid,
    /// Where demonstrations start: the main corridor's middle, BEHIND from its
    /// bottom end, facing north.
    pub start: Pose,
    /// The junction's centre, or the point a robot stops at before the end wall.
    pub end: (f64, f64),
}

impl CorridorMap {
    pub fn new(layout: Layout) -> Self {
        let w = layout.width;
        let (left, right) = layout.junction.map_or((0.0, 0.0), |j| (j.left, j.right));
        let width = MARGIN * 2.0 + left + w + right;
        let top = layout.length + layout.junction.map_or(0.0, |j| w + j.ahead);
        let height = MARGIN * 2.0 + top;
        let mut grid = Grid::solid(width, height);
        let cx = MARGIN + left + w / 2.0;
        let bottom = MARGIN;
        grid.carve(cx - w / 2.0, bottom, cx + w / 2.0, bottom + top);
        let end = match layout.junction {
            Some(_) => {
                let y = bottom + layout.length;
                grid.carve(cx - w / 2.0 - left, y, cx + w / 2.0 + right, y + w);
                (cx, y + w / 2.0)
            }
            None => (cx, bottom + layout.length - STOP_BEFORE_WALL),
        };
        let start = Pose {
            x: cx,
            y: bottom + BEHIND,
            theta: std::f64::consts::FRAC_PI_2,
        };
        Self {
            layout,
            grid,
            start,
            end,
        }
    }
}

/// How far from the end wall a robot told to go to the end stops.
pub const STOP_BEFORE_WALL: f64 = 0.8;

#[cfg(test)]
mod tests {
    use super::*;

    fn tee() -> CorridorMap {
        CorridorMap::new(Layout {
            name: "t".into(),
            width: 1.6,
            length: 8.0,
            junction: Some(Junction {
                left: 3.0,
                right: 6.0,
                ahead: 0.0,
            }),
        })
    }

    #[test]
    fn corridors_are_free_and_the_rest_solid() {
        let map = tee();
        let (sx, sy) = (map.start.x, map.start.y);
        assert!(!map.grid.is_solid(sx, sy));
        assert!(map.grid.clear(sx, sy, 0.3));
        // The side walls are just beyond half the width.
        assert!(map.grid.is_solid(sx - 0.85, sy) && map.grid.is_solid(sx + 0.85, sy));
        assert!(!map.grid.is_solid(sx - 0.75, sy) && !map.grid.is_solid(sx + 0.75, sy));
        // The branches: 3 m to the left, 6 m to the right of the corridor's sides.
        let (ex, ey) = map.end;
        assert!(!map.grid.is_solid(ex - 0.8 - 2.9, ey) && map.grid.is_solid(ex - 0.8 - 3.1, ey));
        assert!(!map.grid.is_solid(ex + 0.8 + 5.9, ey) && map.grid.is_solid(ex + 0.8 + 6.1, ey));
        // Beyond the cross corridor, solid.
        assert!(map.grid.is_solid(ex, ey + 0.85));
        assert!(map.grid.is_solid(-1.0, 0.0));
    }

    #[test]
    fn a_dead_end_stops_before_its_wall() {
        let map = CorridorMap::new(Layout {
            name: "end".into(),
            width: 1.4,
            length: 6.0,
            junction: None,
        });
        let (ex, ey) = map.end;
        assert!(map.grid.clear(ex, ey, 0.3));
        assert!(map.grid.is_solid(ex, ey + STOP_BEFORE_WALL + 0.05));
    }
}
