//! Video frames of a clip, one per 100 ms step, as the camera would show
//! the scene: the table, the box (its inside darker), the object as a disc
//! of its colour (hidden once it is in the box) and the hand as a skin
//! disc, each where its tracker put it. Enough for a teacher to see what
//! happened beside the detector tiers; the detectors never read these pixels.

use super::{Clip, STEP_MS, StudyConfig};

pub const WIDTH: u32 = 320;
pub const HEIGHT: u32 = 240;
/// One frame per time step.
pub const FPS: u32 = (1000 / STEP_MS) as u32;

const TABLE: [u8; 3] = [150, 128, 100];
const BOX_WALL: [u8; 3] = [120, 80, 45];
const BOX_INSIDE: [u8; 3] = [70, 45, 25];
const SKIN: [u8; 3] = [225, 180, 150];
const EDGE: [u8; 3] = [30, 25, 20];

/// An RGB colour for a colour word.
fn rgb(colour: &str) -> [u8; 3] {
    match colour {
        "red" => [200, 40, 40],
        "orange" => [230, 130, 30],
        "yellow" => [235, 210, 50],
        "green" => [50, 160, 70],
        "cyan" => [40, 180, 190],
        "blue" => [40, 90, 210],
        "purple" => [130, 60, 170],
        "pink" => [230, 120, 170],
        _ => [235, 235, 230],
    }
}

fn disc(canvas: &mut [u8], centre: [f64; 2], radius: f64, fill: [u8; 3]) {
    let (x0, x1) = (
        (centre[0] - radius).floor() as i64,
        (centre[0] + radius).ceil() as i64,
    );
    let (y0, y1) = (
        (centre[1] - radius).floor() as i64,
        (centre[1] + radius).ceil() as i64,
    );
    for y in y0..=y1 {
        for x in x0..=x1 {
            let d = ((x as f64 - centre[0]).powi(2) + (y as f64 - centre[1]).powi(2)).sqrt();
            if d <= radius {
                put(canvas, x, y, if d > radius - 1.5 { EDGE } else { fill });
            }
        }
    }
}

fn rect(canvas: &mut [u8], centre: [f64; 2], size: [f64; 2], fill: [u8; 3]) {
    let (x0, x1) = (
        (centre[0] - size[0] / 2.0) as i64,
        (centre[0] + size[0] / 2.0) as i64,
    );
    let (y0, y1) = (
        (centre[1] - size[1] / 2.0) as i64,
        (centre[1] + size[1] / 2.0) as i64,
    );
    for y in y0..=y1 {
        for x in x0..=x1 {
            put(canvas, x, y, fill);
        }
    }
}

fn put(canvas: &mut [u8], x: i64, y: i64, rgb: [u8; 3]) {
    if x >= 0 && y >= 0 && (x as u32) < WIDTH && (y as u32) < HEIGHT {
        let i = ((y as u32 * WIDTH + x as u32) * 3) as usize;
        canvas[i..i + 3].copy_from_slice(&rgb);
    }
}

/// The clip's frames, one per step.
pub fn frames<'a>(clip: &'a Clip, config: &'a StudyConfig) -> impl Iterator<Item = Vec<u8>> + 'a {
    let mut scene = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    for px in scene.chunks_mut(3) {
        px.copy_from_slice(&TABLE);
    }
    rect(&mut scene, clip.box_position, config.box_size_px, BOX_WALL);
    let [w, h] = config.box_size_px;
    rect(
        &mut scene,
        clip.box_position,
        [w - 8.0, h - 8.0],
        BOX_INSIDE,
    );
    let object = rgb(&clip.object.colour);
    let radius = config.object_size_px / 2.0;
    // Once in the box the object stays out of sight.
    let hidden: Vec<bool> = clip
        .truth
        .iter()
        .scan(false, |gone, t| {
            *gone |= *t == "ogone";
            Some(*gone)
        })
        .collect();
    (0..clip.truth.len()).map(move |i| {
        let mut canvas = scene.clone();
        if !hidden[i] {
            disc(&mut canvas, clip.object_track[i], radius, object);
        }
        disc(&mut canvas, clip.hand[i], radius * 0.7, SKIN);
        canvas
    })
}
