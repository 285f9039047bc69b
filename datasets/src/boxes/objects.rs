//! The objects of the box study and the colour histograms the trackers
//! see: 32 hue bins over the hue circle (§III-C: "color bin size of 32").
//!
//! A histogram here is what CamShift's back-projection uses: the share of
//! the pixels of a patch whose hue falls in each of [`HUE_BINS`] bins of
//! 11.25°, bin `k` centred on `(k + ½) · 11.25°`, summing to 1. CamShift
//! masks out pixels too dark or too grey to have a reliable hue, so what
//! is left of a coloured surface is a bump around its hue (a circular
//! Gaussian of some width) over a low flat floor, the few pixels (edges,
//! shading) that pass the mask with other hues; the floor's share is
//! `1 − saturation` in [`surface`]. A white or grey surface passes few
//! pixels, with hues at random: nearly flat. That is how [`colour_name`]
//! tells white from the hues: a histogram whose tallest bin is under
//! [`WHITE_PEAK`] times the flat share is "white".

/// Colour bins over the hue circle.
pub const HUE_BINS: usize = 32;
/// Degrees of hue per bin.
pub const BIN_DEG: f64 = 360.0 / HUE_BINS as f64;
/// A histogram whose largest bin is below this multiple of `1 / HUE_BINS`
/// has no dominant hue: [`colour_name`] calls it "white".
pub const WHITE_PEAK: f64 = 3.0;

/// One object a participant can choose.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxObject {
    /// What the study calls it: "red sponge doll", "blue water bottle".
    pub name: String,
    /// Its colour word, as [`colour_name`] reads its histogram.
    pub colour: String,
    /// What participants call it after the colour ("doll", "bottle").
    pub noun: String,
    /// Its true colour histogram ([`HUE_BINS`] bins, sums to 1).
    pub histogram: Vec<f64>,
    /// Fragile things want placing, not dropping (the ceramic doll).
    pub fragile: bool,
}

impl BoxObject {
    /// "blue bottle": how a participant names it.
    pub fn spoken(&self) -> String {
        format!("{} {}", self.colour, self.noun)
    }
}

/// The circular distance between two hues, in degrees (0..=180).
fn hue_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// A surface of hue `hue_deg`: a circular Gaussian bump of `width_deg`
/// holding a `saturation` share, the rest spread flat over the circle.
pub fn surface(hue_deg: f64, width_deg: f64, saturation: f64) -> Vec<f64> {
    let bump: Vec<f64> = (0..HUE_BINS)
        .map(|k| {
            let d = hue_distance((k as f64 + 0.5) * BIN_DEG, hue_deg);
            (-d * d / (2.0 * width_deg * width_deg)).exp()
        })
        .collect();
    let total: f64 = bump.iter().sum();
    let flat = (1.0 - saturation) / HUE_BINS as f64;
    bump.iter().map(|b| flat + saturation * b / total).collect()
}

/// `Σ w_i h_i`, renormalised to sum to 1 (weights need not sum to 1).
pub fn mix(parts: &[(f64, &[f64])]) -> Vec<f64> {
    let mut out = vec![0.0; HUE_BINS];
    for (w, h) in parts {
        for (o, x) in out.iter_mut().zip(h.iter()) {
            *o += w.max(0.0) * x;
        }
    }
    normalised(out)
}

/// `h` scaled to sum to 1 (flat when it sums to nothing).
pub fn normalised(mut h: Vec<f64>) -> Vec<f64> {
    let total: f64 = h.iter().sum();
    if total > 0.0 && total.is_finite() {
        h.iter_mut().for_each(|x| *x /= total);
        h
    } else {
        vec![1.0 / HUE_BINS as f64; HUE_BINS]
    }
}

/// Skin as the face patch shows it (hue 15°, 8° wide, saturation 0.7);
/// `hue_offset_deg` shifts it (a hand's skin under the table lights is not
/// exactly the face's).
pub fn skin(hue_offset_deg: f64) -> Vec<f64> {
    surface(15.0 + hue_offset_deg, 8.0, 0.95)
}

/// The table around the objects: a pale, nearly grey wood (hue 40°, wide,
/// saturation 0.25).
pub fn table() -> Vec<f64> {
    surface(40.0, 25.0, 0.8)
}

/// The inside of the cardboard box, what the object tracker's window sees
/// once the object is in it: brown (hue 30°, 12° wide, saturation 0.6).
pub fn box_inside() -> Vec<f64> {
    surface(30.0, 12.0, 0.95)
}

/// A specular highlight or a lighting change: white, flat.
pub fn highlight() -> Vec<f64> {
    vec![1.0 / HUE_BINS as f64; HUE_BINS]
}

/// The six objects of §IV: two sponge dolls (red, green), a white ceramic
/// doll (fragile), two fruits (a yellow banana, a red apple) and a blue
/// water bottle (translucent, so less saturated).
pub fn catalogue() -> Vec<BoxObject> {
    let object = |name: &str, colour: &str, noun: &str, h: Vec<f64>, fragile| BoxObject {
        name: name.into(),
        colour: colour.into(),
        noun: noun.into(),
        histogram: h,
        fragile,
    };
    vec![
        object(
            "red sponge doll",
            "red",
            "doll",
            surface(355.0, 10.0, 0.97),
            false,
        ),
        object(
            "green sponge doll",
            "green",
            "doll",
            surface(120.0, 12.0, 0.97),
            false,
        ),
        object(
            "white ceramic doll",
            "white",
            "doll",
            surface(40.0, 30.0, 0.1),
            true,
        ),
        object(
            "yellow banana",
            "yellow",
            "banana",
            surface(55.0, 8.0, 0.97),
            false,
        ),
        object("red apple", "red", "apple", surface(5.0, 8.0, 0.97), false),
        object(
            "blue water bottle",
            "blue",
            "bottle",
            surface(215.0, 12.0, 0.9),
            false,
        ),
    ]
}

/// The colour word of a histogram: "white" when no hue dominates (see
/// [`WHITE_PEAK`]), otherwise the name of the hue around the tallest bin
/// (the circular mean of it and its two neighbours): red below 15° and from
/// 345°, orange to 40°, yellow to 75°, green to 165°, cyan to 195°, blue
/// to 260°, purple to 300°, pink to 345°.
pub fn colour_name(histogram: &[f64]) -> String {
    let n = histogram.len();
    let total: f64 = histogram.iter().sum();
    if n == 0 || total <= 0.0 {
        return "white".into();
    }
    let (peak, &max) = histogram
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .expect("not empty");
    if max / total * (n as f64) < WHITE_PEAK {
        return "white".into();
    }
    let bin_deg = 360.0 / n as f64;
    let (mut sx, mut sy) = (0.0, 0.0);
    for k in [peak + n - 1, peak, peak + 1] {
        let k = k % n;
        let angle = ((k as f64 + 0.5) * bin_deg).to_radians();
        sx += histogram[k] * angle.cos();
        sy += histogram[k] * angle.sin();
    }
    let hue = sy.atan2(sx).to_degrees().rem_euclid(360.0);
    let name = match hue {
        h if !(15.0..345.0).contains(&h) => "red",
        h if h < 40.0 => "orange",
        h if h < 75.0 => "yellow",
        h if h < 165.0 => "green",
        h if h < 195.0 => "cyan",
        h if h < 260.0 => "blue",
        h if h < 300.0 => "purple",
        _ => "pink",
    };
    name.into()
}
