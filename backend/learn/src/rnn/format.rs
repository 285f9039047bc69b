//! The model file: one JSON format for the studio's model body and
//! `taskstudio rnn export` — `{"cell": "peephole" | "plain", "input_size",
//! "hidden_size", "output_size", "w_ih" (4H rows of I, gate order i, f, g,
//! o), "w_hh" (4H × H), "b" (4H), "p_i", "p_f", "p_o" (H each; absent or
//! zeros for plain), "w_out" (O × H), "b_out" (O)}`.

use super::lstm::{Cell, Lstm};
use serde::{Deserialize, Serialize};

/// The model file (see the module's first lines).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    pub cell: Cell,
    pub input_size: usize,
    pub hidden_size: usize,
    pub output_size: usize,
    pub w_ih: Vec<Vec<f32>>,
    pub w_hh: Vec<Vec<f32>>,
    pub b: Vec<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p_i: Option<Vec<f32>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p_f: Option<Vec<f32>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p_o: Option<Vec<f32>>,
    pub w_out: Vec<Vec<f32>>,
    pub b_out: Vec<f32>,
}

fn rows(flat: &[f32], width: usize) -> Vec<Vec<f32>> {
    flat.chunks(width.max(1)).map(<[f32]>::to_vec).collect()
}

impl From<&Lstm> for ModelFile {
    fn from(m: &Lstm) -> ModelFile {
        let peep = |p: &Vec<f32>| (m.cell == Cell::Peephole).then(|| p.clone());
        ModelFile {
            cell: m.cell,
            input_size: m.input_size,
            hidden_size: m.hidden_size,
            output_size: m.output_size,
            w_ih: rows(&m.w_ih, m.input_size),
            w_hh: rows(&m.w_hh, m.hidden_size),
            b: m.b.clone(),
            p_i: peep(&m.p_i),
            p_f: peep(&m.p_f),
            p_o: peep(&m.p_o),
            w_out: rows(&m.w_out, m.hidden_size),
            b_out: m.b_out.clone(),
        }
    }
}

/// `rows` × `width`, flattened, or what is wrong with it.
fn matrix(name: &str, m: &[Vec<f32>], rows: usize, width: usize) -> Result<Vec<f32>, String> {
    if m.len() != rows {
        return Err(format!("{name} has {} rows; it needs {rows}", m.len()));
    }
    if let Some((r, row)) = m.iter().enumerate().find(|(_, row)| row.len() != width) {
        return Err(format!(
            "{name} row {r} has {} values; it needs {width}",
            row.len()
        ));
    }
    Ok(m.concat())
}

fn vector(name: &str, v: &[f32], len: usize) -> Result<Vec<f32>, String> {
    if v.len() != len {
        return Err(format!("{name} has {} values; it needs {len}", v.len()));
    }
    Ok(v.to_vec())
}

impl TryFrom<&ModelFile> for Lstm {
    type Error = String;

    /// The parameters, every shape checked against the sizes (the error names the field).
    fn try_from(f: &ModelFile) -> Result<Lstm, String> {
        let (i, h, o) = (f.input_size, f.hidden_size, f.output_size);
        if i == 0 || h == 0 || o == 0 {
            return Err("input_size, hidden_size and output_size must be at least 1".into());
        }
        let values = [&f.b, &f.b_out]
            .into_iter()
            .chain(f.w_ih.iter())
            .chain(f.w_hh.iter())
            .chain(f.w_out.iter());
        if values.flat_map(|v| v.iter()).any(|x| !x.is_finite()) {
            return Err("every weight must be a finite number".into());
        }
        let peep = |name: &str, p: &Option<Vec<f32>>| match (f.cell, p) {
            (Cell::Peephole, Some(p)) => vector(name, p, h),
            (Cell::Peephole, None) => Err(format!("a peephole cell needs {name}")),
            (Cell::Plain, Some(p)) if p.iter().any(|&x| x != 0.0) => Err(format!(
                "a plain cell has no peepholes, but {name} is not zero"
            )),
            (Cell::Plain, _) => Ok(vec![0.0; h]),
        };
        Ok(Lstm {
            cell: f.cell,
            input_size: i,
            hidden_size: h,
            output_size: o,
            w_ih: matrix("w_ih", &f.w_ih, 4 * h, i)?,
            w_hh: matrix("w_hh", &f.w_hh, 4 * h, h)?,
            b: vector("b", &f.b, 4 * h)?,
            p_i: peep("p_i", &f.p_i)?,
            p_f: peep("p_f", &f.p_f)?,
            p_o: peep("p_o", &f.p_o)?,
            w_out: matrix("w_out", &f.w_out, o, h)?,
            b_out: vector("b_out", &f.b_out, o)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_model_round_trips_through_the_file_format() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for cell in [Cell::Peephole, Cell::Plain] {
            let m = Lstm::new(cell, 3, 4, 2, &mut rng);
            let text = serde_json::to_string(&ModelFile::from(&m)).unwrap();
            let back: ModelFile = serde_json::from_str(&text).unwrap();
            assert_eq!(Lstm::try_from(&back).unwrap(), m);
            assert_eq!(text.contains("p_i"), cell == Cell::Peephole, "{text}");
            let v: serde_json::Value = serde_json::from_str(&text).unwrap();
            assert_eq!(v["w_ih"].as_array().unwrap().len(), 16);
            assert_eq!(v["w_ih"][0].as_array().unwrap().len(), 3);
        }
    }

    #[test]
    fn a_wrong_shape_is_refused_with_the_field_named() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut f = ModelFile::from(&Lstm::new(Cell::Peephole, 3, 4, 2, &mut rng));
        f.w_hh.pop();
        assert_eq!(
            Lstm::try_from(&f).unwrap_err(),
            "w_hh has 15 rows; it needs 16"
        );
        let mut f = ModelFile::from(&Lstm::new(Cell::Peephole, 3, 4, 2, &mut rng));
        f.p_o = None;
        assert!(Lstm::try_from(&f).unwrap_err().contains("p_o"));
        let mut f = ModelFile::from(&Lstm::new(Cell::Plain, 3, 4, 2, &mut rng));
        f.p_i = Some(vec![0.5; 4]);
        assert!(Lstm::try_from(&f).unwrap_err().contains("plain cell"));
    }
}
