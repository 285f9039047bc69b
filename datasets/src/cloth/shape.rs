//! The cloth as geometry: the T-shirt outline and folding it along a line.
//!
//! Coordinates are centimetres in the shirt's own frame: x to the wearer's
//! right as the camera sees the shirt lying face down, y up (collar at the
//! top, hem at y = 0). The cloth is a stack of layers, each a polygon that
//! remembers how often it has been flipped (for shading). A fold moves every
//! part of every layer beyond the fold line; fully done, that is a reflection
//! across the line. A half-done fold (the cloth lifted by an angle φ about the
//! line) projects the moving part onto the table at `d·cos φ` from the line,
//! so one formula gives both the finished fold and the spurious "in the
//! middle of a fold" states the camera sometimes reports. What the camera
//! sees is the union of all layers ([`Cloth::outline`]); its area can only
//! shrink under a fold, since `|A ∪ B| ≤ |A| + |B|`.

use geo::orient::{Direction, Orient};
use geo::{BooleanOps, Coord, LineString, MultiPolygon, Polygon, unary_union};

/// The T-shirt lying flat: torso 50 × 72 cm, two short sleeves, a collar dip.
pub fn tshirt() -> Polygon<f64> {
    let right: [(f64, f64); 6] = [
        (25.0, 0.0),
        (25.0, 50.0),
        (41.0, 43.0),
        (48.0, 58.0),
        (24.0, 69.0),
        (9.0, 72.0),
    ];
    let mut pts: Vec<(f64, f64)> = right.to_vec();
    pts.extend([(5.0, 67.0), (0.0, 65.5), (-5.0, 67.0)]);
    pts.extend(right.iter().rev().map(|&(x, y)| (-x, y)));
    Polygon::new(LineString::from(pts), vec![]).orient(Direction::Default)
}

/// A fold line: the points `p + t·(−n.y, n.x)`; `n` (unit) points to the side
/// that moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoldLine {
    pub p: Coord<f64>,
    pub n: Coord<f64>,
}

impl FoldLine {
    /// The line through `p` whose moving side is in direction `n` (normalised here).
    pub fn new(p: (f64, f64), n: (f64, f64)) -> FoldLine {
        let len = (n.0 * n.0 + n.1 * n.1).sqrt();
        FoldLine {
            p: Coord { x: p.0, y: p.1 },
            n: Coord {
                x: n.0 / len,
                y: n.1 / len,
            },
        }
    }

    /// Shifted by `offset` cm along `n` and turned by `angle_deg` about `p`.
    pub fn jittered(self, offset: f64, angle_deg: f64) -> FoldLine {
        let (s, c) = angle_deg.to_radians().sin_cos();
        let n = Coord {
            x: self.n.x * c - self.n.y * s,
            y: self.n.x * s + self.n.y * c,
        };
        FoldLine {
            p: self.p + self.n * offset,
            n,
        }
    }

    /// Signed distance of `q` from the line, positive on the moving side.
    pub fn distance(&self, q: Coord<f64>) -> f64 {
        (q.x - self.p.x) * self.n.x + (q.y - self.p.y) * self.n.y
    }

    /// Where a point on the moving side ends up after the fold has gone
    /// `progress` of the way (1 = flat on the other side).
    pub fn apply(&self, q: Coord<f64>, progress: f64) -> Coord<f64> {
        let d = self.distance(q);
        let k = d * (1.0 - (std::f64::consts::PI * progress).cos());
        q - self.n * k
    }

    /// A large quadrilateral covering one side of the line (`moving` or not).
    fn half_plane(&self, moving: bool) -> Polygon<f64> {
        const L: f64 = 1000.0;
        let t = Coord {
            x: -self.n.y,
            y: self.n.x,
        };
        let n = if moving { self.n } else { -self.n };
        let pts = vec![
            self.p - t * L,
            self.p + t * L,
            self.p + t * L + n * L,
            self.p - t * L + n * L,
        ];
        Polygon::new(LineString::from(pts), vec![]).orient(Direction::Default)
    }
}

/// One layer of cloth and how many times it has been turned over.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    pub polygon: Polygon<f64>,
    pub flips: u32,
}

/// The cloth as a stack of layers, bottom first.
#[derive(Debug, Clone, PartialEq)]
pub struct Cloth {
    pub layers: Vec<Layer>,
}

impl Cloth {
    /// The flat T-shirt.
    pub fn flat() -> Cloth {
        Cloth {
            layers: vec![Layer {
                polygon: tshirt(),
                flips: 0,
            }],
        }
    }

    /// The cloth after folding along `line`, `progress` of the way
    /// (1 = a finished fold). Moved pieces go on top, in reverse order, as a
    /// folded stack does.
    pub fn fold(&self, line: &FoldLine, progress: f64) -> Cloth {
        let stay = line.half_plane(false);
        let go = line.half_plane(true);
        let mut layers = Vec::new();
        let mut moved = Vec::new();
        for layer in &self.layers {
            for p in layer.polygon.intersection(&stay) {
                if tiny(&p) {
                    continue;
                }
                layers.push(Layer {
                    polygon: p,
                    flips: layer.flips,
                });
            }
            for p in layer.polygon.intersection(&go) {
                if tiny(&p) {
                    continue;
                }
                let polygon = map_polygon(&p, |c| line.apply(c, progress));
                let flips = layer.flips + u32::from(progress > 0.5);
                moved.push(Layer { polygon, flips });
            }
        }
        layers.extend(moved.into_iter().rev());
        Cloth { layers }
    }

    /// What a camera above the table sees: the union of all layers, closed
    /// (dilated and eroded by 0.5 mm, so pieces that meet along a fold line
    /// merge even where floating point leaves a hairline between them) and
    /// cleaned of slivers and spikes (see [`clean`]).
    pub fn outline(&self) -> MultiPolygon<f64> {
        use geo::Buffer;
        use geo::algorithm::buffer::{BufferStyle, LineJoin};
        const EPS: f64 = 0.05;
        let polys: Vec<&Polygon<f64>> = self.layers.iter().map(|l| &l.polygon).collect();
        let union = clean(&unary_union(polys));
        let style = |d: f64| BufferStyle::new(d).line_join(LineJoin::Miter(4.0));
        let closed = union
            .buffer_with_style(style(EPS))
            .buffer_with_style(style(-EPS));
        clean(&closed)
    }

    /// The centroid of the part of the cloth beyond `line` (where a hand
    /// grips to fold it), or `None` when nothing lies there.
    pub fn grip_point(&self, line: &FoldLine) -> Option<Coord<f64>> {
        use geo::{Area, Centroid};
        let go = line.half_plane(true);
        let mut sum = Coord { x: 0.0, y: 0.0 };
        let mut area = 0.0;
        for layer in &self.layers {
            for p in layer.polygon.intersection(&go) {
                let a = p.unsigned_area();
                if let Some(c) = p.centroid() {
                    sum = sum + c.0 * a;
                    area += a;
                }
            }
        }
        (area > 1e-6).then(|| sum / area)
    }
}

/// Removes what a camera's contour extraction would never report: runs of
/// vertices closer than 0.1 mm, spikes (a vertex where the outline turns
/// back on itself, within 3°), and rings thinner than 3 mm on average
/// (2·area / perimeter): zero-width slits, slivers and pin holes left where
/// layers meet along a fold line.
pub fn clean(m: &MultiPolygon<f64>) -> MultiPolygon<f64> {
    fn ring(l: &LineString<f64>) -> Option<LineString<f64>> {
        let mut pts: Vec<Coord<f64>> = Vec::new();
        for &c in &l.0 {
            if pts
                .last()
                .is_none_or(|&p: &Coord<f64>| (c - p).x.hypot((c - p).y) > 1e-2)
            {
                pts.push(c);
            }
        }
        while pts.len() > 1 && {
            let d = pts[0] - pts[pts.len() - 1];
            d.x.hypot(d.y) <= 1e-2
        } {
            pts.pop();
        }
        let cos_limit = -(3.0f64.to_radians().cos());
        loop {
            let n = pts.len();
            if n < 3 {
                return None;
            }
            let spike = (0..n).find(|&i| {
                let (a, b, c) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
                let (u, v) = (b - a, c - b);
                let (lu, lv) = (u.x.hypot(u.y), v.x.hypot(v.y));
                lu < 1e-2 || lv < 1e-2 || (u.x * v.x + u.y * v.y) < cos_limit * lu * lv
            });
            match spike {
                Some(i) => {
                    pts.remove(i);
                }
                None => break,
            }
        }
        pts.push(pts[0]);
        let ls = LineString::from(pts);
        let p = Polygon::new(ls.clone(), vec![]);
        use geo::Area;
        let perimeter: f64 =
            ls.0.windows(2)
                .map(|s| (s[1] - s[0]).x.hypot((s[1] - s[0]).y))
                .sum();
        (2.0 * p.unsigned_area() / perimeter >= 0.3).then_some(ls)
    }
    MultiPolygon(
        m.0.iter()
            .filter_map(|p| {
                let ext = ring(p.exterior())?;
                let holes = p.interiors().iter().filter_map(ring).collect();
                Some(Polygon::new(ext, holes).orient(Direction::Default))
            })
            .collect(),
    )
}

/// Pieces below a square millimetre are slivers from a fold line that only
/// grazes the cloth; they are dropped.
fn tiny(p: &Polygon<f64>) -> bool {
    use geo::Area;
    p.unsigned_area() < 0.01
}

/// Applies `f` to every vertex, re-orienting the result (a reflection turns
/// counter-clockwise rings clockwise).
pub fn map_polygon(p: &Polygon<f64>, f: impl Fn(Coord<f64>) -> Coord<f64>) -> Polygon<f64> {
    let ring =
        |l: &LineString<f64>| LineString::from(l.0.iter().map(|&c| f(c)).collect::<Vec<_>>());
    Polygon::new(ring(p.exterior()), p.interiors().iter().map(ring).collect())
        .orient(Direction::Default)
}

/// Applies `f` to every vertex of every polygon.
pub fn map_multi(m: &MultiPolygon<f64>, f: impl Fn(Coord<f64>) -> Coord<f64>) -> MultiPolygon<f64> {
    MultiPolygon(m.0.iter().map(|p| map_polygon(p, &f)).collect())
}

/// A similarity transform: scale, rotate (degrees, counter-clockwise) about
/// the origin, then translate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub scale: f64,
    pub rotation_deg: f64,
    pub offset: (f64, f64),
}

impl Pose {
    pub const IDENTITY: Pose = Pose {
        scale: 1.0,
        rotation_deg: 0.0,
        offset: (0.0, 0.0),
    };

    pub fn apply(&self, c: Coord<f64>) -> Coord<f64> {
        let (s, co) = self.rotation_deg.to_radians().sin_cos();
        Coord {
            x: self.scale * (c.x * co - c.y * s) + self.offset.0,
            y: self.scale * (c.x * s + c.y * co) + self.offset.1,
        }
    }

    /// This pose followed by `then`.
    pub fn then(&self, then: &Pose) -> Pose {
        let (s, c) = then.rotation_deg.to_radians().sin_cos();
        let (ox, oy) = self.offset;
        Pose {
            scale: self.scale * then.scale,
            rotation_deg: self.rotation_deg + then.rotation_deg,
            offset: (
                then.scale * (ox * c - oy * s) + then.offset.0,
                then.scale * (ox * s + oy * c) + then.offset.1,
            ),
        }
    }
}

/// The inside of a set of polygons along the horizontal line at `y`, as
/// sorted `(x0, x1)` intervals (even–odd rule over all rings, so holes and
/// separate pieces are right).
pub fn scanline<'a>(rings: impl Iterator<Item = &'a LineString<f64>>, y: f64) -> Vec<(f64, f64)> {
    let mut xs = Vec::new();
    for ring in rings {
        for seg in ring.0.windows(2) {
            let (a, b) = (seg[0], seg[1]);
            if (a.y <= y) != (b.y <= y) {
                xs.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
            }
        }
    }
    xs.sort_by(f64::total_cmp);
    xs.chunks_exact(2).map(|p| (p[0], p[1])).collect()
}

/// All rings (exteriors and holes) of a multipolygon.
pub fn rings(m: &MultiPolygon<f64>) -> impl Iterator<Item = &LineString<f64>> {
    m.0.iter()
        .flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::Area;

    #[test]
    fn the_shirt_is_a_plausible_size() {
        let a = tshirt().unsigned_area();
        assert!((3800.0..4600.0).contains(&a), "{a}");
    }

    #[test]
    fn a_finished_fold_reflects_and_a_half_fold_stands_up() {
        let line = FoldLine::new((0.0, 0.0), (1.0, 0.0));
        let q = Coord { x: 3.0, y: 1.0 };
        let r = line.apply(q, 1.0);
        assert!((r.x + 3.0).abs() < 1e-9 && (r.y - 1.0).abs() < 1e-9);
        let h = line.apply(q, 0.5);
        assert!(h.x.abs() < 1e-9);
    }

    #[test]
    fn folding_in_half_halves_the_visible_area() {
        let flat = Cloth::flat();
        let a0 = flat.outline().unsigned_area();
        let half = flat.fold(&FoldLine::new((0.0, 0.0), (-1.0, 0.0)), 1.0);
        let a1 = half.outline().unsigned_area();
        assert!((a1 - a0 / 2.0).abs() < 1.0, "{a0} {a1}");
        assert_eq!(half.layers.len(), 2);
        assert_eq!(half.layers[1].flips, 1);
    }

    #[test]
    fn cleaning_removes_a_spike_and_a_slit_but_keeps_the_shape() {
        let spiky = MultiPolygon(vec![Polygon::new(
            LineString::from(vec![
                (0.0, 0.0),
                (10.0, 0.0),
                (10.0, 5.0),
                (10.001, 9.0),
                (10.0, 5.0001),
                (10.0, 10.0),
                (0.0, 10.0),
                (0.0, 0.0),
            ]),
            vec![LineString::from(vec![
                (2.0, 2.0),
                (2.0, 8.0),
                (2.001, 8.0),
                (2.001, 2.0),
                (2.0, 2.0),
            ])],
        )]);
        let c = clean(&spiky);
        assert_eq!(c.0.len(), 1);
        assert!(c.0[0].interiors().is_empty());
        let xs: Vec<f64> = c.0[0].exterior().0.iter().map(|p| p.y).collect();
        assert!(!xs.contains(&9.0), "{c:?}");
        assert!((c.unsigned_area() - 100.0).abs() < 0.01);
    }

    #[test]
    fn scanline_of_a_square() {
        let sq = MultiPolygon(vec![Polygon::new(
            LineString::from(vec![
                (0.0, 0.0),
                (2.0, 0.0),
                (2.0, 2.0),
                (0.0, 2.0),
                (0.0, 0.0),
            ]),
            vec![],
        )]);
        assert_eq!(scanline(rings(&sq), 1.0), vec![(0.0, 2.0)]);
        assert!(scanline(rings(&sq), 3.0).is_empty());
    }
}
