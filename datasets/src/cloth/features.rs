//! The visual state vector: what the paper's vision system measured from the
//! detected T-shirt, here measured from the cloth's visible outline as the
//! camera frames it (centimetres at the nominal camera distance, so a camera
//! that sits closer sees everything larger).
//!
//! | dim | name | what |
//! | --- | --- | --- |
//! | 0 | `rect_w_cm` | smallest enclosing rotated rectangle: the side nearer the image x-axis |
//! | 1 | `rect_h_cm` | … the other side |
//! | 2 | `rect_angle_deg` | … its tilt from the image axes, in [−45°, 45°) |
//! | 3 | `inscribed_w_cm` | largest axis-aligned rectangle inside the cloth (grid search): width |
//! | 4 | `inscribed_h_cm` | … height |
//! | 5 | `area_cm2` | visible area |
//! | 6 | `perimeter_cm` | length of all outline rings |
//! | 7 | `solidity` | area / convex-hull area |
//! | 8 | `centroid_dx_cm` | area centroid minus the axis-aligned bounding box's centre, x |
//! | 9 | `centroid_dy_cm` | … y |

use super::shape::{rings, scanline};
use geo::{Area, BoundingRect, Centroid, ConvexHull, MinimumRotatedRect, MultiPolygon};

/// The number of features per state.
pub const DIM: usize = 10;

/// The names of the features, in order (the `states` stream's schema).
pub const NAMES: [&str; DIM] = [
    "rect_w_cm",
    "rect_h_cm",
    "rect_angle_deg",
    "inscribed_w_cm",
    "inscribed_h_cm",
    "area_cm2",
    "perimeter_cm",
    "solidity",
    "centroid_dx_cm",
    "centroid_dy_cm",
];

/// Measures the visible outline. `grid` is the number of cells along the
/// longer side of the bounding box in the inscribed-rectangle search.
pub fn measure(outline: &MultiPolygon<f64>, grid: usize) -> [f64; DIM] {
    let mut f = [0.0; DIM];
    let Some(bbox) = outline.bounding_rect() else {
        return f;
    };
    if let Some(rect) = outline.minimum_rotated_rect() {
        let c = &rect.exterior().0;
        let e1 = c[1] - c[0];
        let e2 = c[2] - c[1];
        let (l1, l2) = (e1.x.hypot(e1.y), e2.x.hypot(e2.y));
        let theta = e1.y.atan2(e1.x).to_degrees();
        let t = theta.rem_euclid(180.0);
        let (w, h) = if !(45.0..135.0).contains(&t) {
            (l1, l2)
        } else {
            (l2, l1)
        };
        f[0] = w;
        f[1] = h;
        f[2] = (theta + 45.0).rem_euclid(90.0) - 45.0;
    }
    let (iw, ih) = inscribed_rect(outline, grid);
    f[3] = iw;
    f[4] = ih;
    let area = outline.unsigned_area();
    f[5] = area;
    f[6] = rings(outline)
        .map(|r| {
            r.0.windows(2)
                .map(|s| (s[1] - s[0]).x.hypot((s[1] - s[0]).y))
                .sum::<f64>()
        })
        .sum();
    let hull = outline.convex_hull().unsigned_area();
    f[7] = if hull > 0.0 { area / hull } else { 0.0 };
    if let Some(c) = outline.centroid() {
        let mid = bbox.center();
        f[8] = c.x() - mid.x;
        f[9] = c.y() - mid.y;
    }
    f
}

/// The largest axis-aligned rectangle of grid cells whose centres all lie
/// inside the outline (the maximal-rectangle-in-a-histogram method, row by
/// row); returns its width and height.
pub fn inscribed_rect(outline: &MultiPolygon<f64>, grid: usize) -> (f64, f64) {
    let Some(bbox) = outline.bounding_rect() else {
        return (0.0, 0.0);
    };
    let cell = bbox.width().max(bbox.height()) / grid.max(1) as f64;
    if cell <= 0.0 {
        return (0.0, 0.0);
    }
    let cols = (bbox.width() / cell).ceil() as usize;
    let rows = (bbox.height() / cell).ceil() as usize;
    let mut heights = vec![0usize; cols];
    let mut best = (0usize, 0usize, 0usize);
    for r in 0..rows {
        let y = bbox.min().y + (r as f64 + 0.5) * cell;
        let spans = scanline(rings(outline), y);
        for (c, h) in heights.iter_mut().enumerate() {
            let x = bbox.min().x + (c as f64 + 0.5) * cell;
            let inside = spans.iter().any(|&(a, b)| a <= x && x <= b);
            *h = if inside { *h + 1 } else { 0 };
        }
        // Largest rectangle under the histogram `heights`.
        let mut stack: Vec<usize> = Vec::new();
        for c in 0..=cols {
            let h = if c < cols { heights[c] } else { 0 };
            while let Some(&top) = stack.last() {
                if heights[top] < h {
                    break;
                }
                stack.pop();
                let left = stack.last().map_or(0, |&l| l + 1);
                let width = c - left;
                let area = width * heights[top];
                if area > best.0 {
                    best = (area, width, heights[top]);
                }
            }
            stack.push(c);
        }
    }
    (best.1 as f64 * cell, best.2 as f64 * cell)
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::{LineString, Polygon};

    fn rect(w: f64, h: f64) -> MultiPolygon<f64> {
        MultiPolygon(vec![Polygon::new(
            LineString::from(vec![(0.0, 0.0), (w, 0.0), (w, h), (0.0, h), (0.0, 0.0)]),
            vec![],
        )])
    }

    #[test]
    fn a_rectangle_measures_as_itself() {
        let f = measure(&rect(40.0, 20.0), 40);
        assert!(
            (f[0] - 40.0).abs() < 1e-6 && (f[1] - 20.0).abs() < 1e-6,
            "{f:?}"
        );
        assert!(f[2].abs() < 1e-6);
        assert!(
            (f[3] - 40.0).abs() < 1.01 && (f[4] - 20.0).abs() < 1.01,
            "{f:?}"
        );
        assert!((f[5] - 800.0).abs() < 1e-6);
        assert!((f[6] - 120.0).abs() < 1e-6);
        assert!((f[7] - 1.0).abs() < 1e-9);
        assert!(f[8].abs() < 1e-9 && f[9].abs() < 1e-9);
    }

    #[test]
    fn an_l_shape_is_not_solid_and_its_centroid_is_off_centre() {
        let l = MultiPolygon(vec![Polygon::new(
            LineString::from(vec![
                (0.0, 0.0),
                (20.0, 0.0),
                (20.0, 10.0),
                (10.0, 10.0),
                (10.0, 20.0),
                (0.0, 20.0),
                (0.0, 0.0),
            ]),
            vec![],
        )]);
        let f = measure(&l, 40);
        assert!(f[7] < 0.9, "{f:?}");
        assert!(f[8] < 0.0 && f[9] < 0.0, "{f:?}");
        // The inscribed rectangle is one arm: 20 × 10.
        assert!((f[3] * f[4] - 200.0).abs() < 20.0, "{f:?}");
    }
}
