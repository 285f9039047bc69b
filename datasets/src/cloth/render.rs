//! Video frames of a demonstration: the table seen from above, the shirt's
//! layers (the turned-over inside darker, each layer outlined), and a hand
//! that reaches for the part to fold, carries it across and goes back.
//!
//! Each distinct cloth shape is drawn once; a frame is a copy of the current
//! shape's picture with the hand composited on top, which keeps generation
//! fast enough for the server's first start in a debug build.

use super::demo::Recording;
use super::shape::{Pose, map_polygon, rings, scanline};
use geo::{Coord, MultiPolygon};

pub const WIDTH: u32 = 320;
pub const HEIGHT: u32 = 240;
pub const FPS: u32 = 15;
/// Pixels per camera centimetre; the view is centred on (0, 36) cm.
const PX_PER_CM: f64 = 2.0;

const TABLE: [u8; 3] = [52, 46, 40];
const FACE: [u8; 3] = [70, 130, 205];
const INSIDE: [u8; 3] = [40, 85, 150];
const EDGE: [u8; 3] = [20, 35, 60];
const SKIN: [u8; 3] = [225, 180, 150];

fn to_px(c: Coord<f64>) -> Coord<f64> {
    Coord {
        x: WIDTH as f64 / 2.0 + c.x * PX_PER_CM,
        y: HEIGHT as f64 / 2.0 - (c.y - 36.0) * PX_PER_CM,
    }
}

fn put(canvas: &mut [u8], x: i64, y: i64, rgb: [u8; 3]) {
    if x >= 0 && y >= 0 && (x as u32) < WIDTH && (y as u32) < HEIGHT {
        let i = ((y as u32 * WIDTH + x as u32) * 3) as usize;
        canvas[i..i + 3].copy_from_slice(&rgb);
    }
}

fn fill(canvas: &mut [u8], m: &MultiPolygon<f64>, rgb: [u8; 3]) {
    for y in 0..HEIGHT {
        for (a, b) in scanline(rings(m), y as f64 + 0.5) {
            let (x0, x1) = (
                a.round().max(0.0) as i64,
                b.round().min(WIDTH as f64) as i64,
            );
            for x in x0..x1 {
                put(canvas, x, y as i64, rgb);
            }
        }
    }
}

fn line(canvas: &mut [u8], a: Coord<f64>, b: Coord<f64>, rgb: [u8; 3]) {
    let steps = (b - a).x.abs().max((b - a).y.abs()).ceil().max(1.0) as usize;
    for s in 0..=steps {
        let p = a + (b - a) * (s as f64 / steps as f64);
        put(canvas, p.x.round() as i64, p.y.round() as i64, rgb);
    }
}

fn disc(canvas: &mut [u8], c: Coord<f64>, r: f64, rgb: [u8; 3]) {
    let ri = r.ceil() as i64;
    let (cx, cy) = (c.x.round() as i64, c.y.round() as i64);
    for dy in -ri..=ri {
        for dx in -ri..=ri {
            if ((dx * dx + dy * dy) as f64) <= r * r {
                put(canvas, cx + dx, cy + dy, rgb);
            }
        }
    }
}

/// Draws the cloth's layers, bottom first, in the pose the camera sees.
pub fn draw_cloth(cloth: &super::shape::Cloth, pose: &Pose) -> Vec<u8> {
    let mut canvas = TABLE.repeat((WIDTH * HEIGHT) as usize);
    for (depth, layer) in cloth.layers.iter().enumerate() {
        let px = map_polygon(&layer.polygon, |c| to_px(pose.apply(c)));
        let base = if layer.flips % 2 == 1 { INSIDE } else { FACE };
        let shade = (depth.min(6) * 6) as u8;
        let rgb = base.map(|v| v.saturating_sub(shade));
        let m = MultiPolygon(vec![px]);
        fill(&mut canvas, &m, rgb);
        for ring in rings(&m) {
            for seg in ring.0.windows(2) {
                line(&mut canvas, seg[0], seg[1], EDGE);
            }
        }
    }
    canvas
}

/// Where the hand is at `t` (pixels), and whether it is holding cloth.
fn hand_at(rec: &Recording, t: i64) -> (Coord<f64>, bool) {
    let rest = Coord {
        x: WIDTH as f64 / 2.0,
        y: HEIGHT as f64 + 6.0,
    };
    let lerp = |a: Coord<f64>, b: Coord<f64>, u: f64| a + (b - a) * u.clamp(0.0, 1.0);
    let hand = &rec.hand;
    for (k, &(grip, release, g, r)) in hand.iter().enumerate() {
        let (g, r) = (to_px(g), to_px(r));
        // Reach and return each take at most half the pause around the fold.
        let before = k.checked_sub(1).map_or(i64::MAX, |j| grip - hand[j].1);
        let after = hand.get(k + 1).map_or(i64::MAX, |n| n.0 - release);
        let reach = (before / 2).clamp(1, 600);
        let back = (after / 2).clamp(1, 500);
        if t >= grip - reach && t < grip {
            return (
                lerp(rest, g, (t - grip + reach) as f64 / reach as f64),
                false,
            );
        }
        if t >= grip && t < release {
            let u = (t - grip) as f64 / (release - grip).max(1) as f64;
            return (lerp(g, r, u), true);
        }
        if t >= release && t < release + back {
            return (lerp(r, rest, (t - release) as f64 / back as f64), false);
        }
    }
    (rest, false)
}

/// The frames of a recording, RGB, [`WIDTH`] × [`HEIGHT`] at [`FPS`].
pub fn frames(rec: &Recording) -> impl Iterator<Item = Vec<u8>> + '_ {
    let drawn: Vec<Vec<u8>> = rec
        .shapes
        .iter()
        .map(|(_, cloth, pose)| draw_cloth(cloth, pose))
        .collect();
    let n = (rec.end_ms * FPS as i64 / 1000).max(1);
    (0..n).map(move |i| {
        let t = i * 1000 / FPS as i64;
        let k = rec.shapes.iter().rposition(|s| s.0 <= t).unwrap_or(0);
        let mut c = drawn[k].clone();
        let (hand, holding) = hand_at(rec, t);
        // The forearm comes in from the bottom edge.
        let elbow = Coord {
            x: WIDTH as f64 / 2.0 + (hand.x - WIDTH as f64 / 2.0) * 0.6,
            y: HEIGHT as f64 + 40.0,
        };
        let steps = 24;
        for s in 0..=steps {
            let p = hand + (elbow - hand) * (s as f64 / steps as f64);
            disc(&mut c, p, 6.0, SKIN.map(|v| v.saturating_sub(25)));
        }
        disc(&mut c, hand, if holding { 12.0 } else { 10.0 }, SKIN);
        c
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cloth::{ClothConfig, main_demo};

    fn cloth_pixels(frame: &[u8]) -> usize {
        frame
            .chunks_exact(3)
            .filter(|p| p[2] as i32 > p[0] as i32 + 40) // blue: the shirt
            .count()
    }

    #[test]
    fn frames_cover_the_demonstration_and_show_the_folding() {
        let (demo, rec) = main_demo(&ClothConfig::default(), 1, 0);
        let frames: Vec<Vec<u8>> = frames(&rec).collect();
        assert_eq!(frames.len() as i64, rec.end_ms * FPS as i64 / 1000);
        assert!(
            frames
                .iter()
                .all(|f| f.len() == (WIDTH * HEIGHT * 3) as usize)
        );
        // The last state is observed before the video ends.
        assert!(*demo.states.t_ms.last().unwrap() < rec.end_ms);
        let (first, last) = (
            cloth_pixels(&frames[0]),
            cloth_pixels(frames.last().unwrap()),
        );
        assert!(last < first * 6 / 10, "{first} -> {last}");
        // The hand moves: some consecutive frames differ while the cloth is the same.
        assert!(frames.windows(2).any(|w| w[0] != w[1]));
    }
}
