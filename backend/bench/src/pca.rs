//! The PCA plots of a logic-words model's memory cells (Figs. 6–9): the
//! states projected on their first two components (`learn::rnn::pca`),
//! drawn as an SVG scatter coloured by a part of the instruction.

const COLOURS: [&str; 10] = [
    "#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// The legend's width, right of the points.
const LEGEND: f64 = 170.0;

/// A scatter of `points` (PC1, PC2) coloured by their group, with a legend.
pub fn scatter_svg(title: &str, points: &[([f64; 2], String)]) -> String {
    let (w, h, pad) = (620.0, 420.0, 40.0);
    let mut groups: Vec<&str> = points.iter().map(|(_, g)| g.as_str()).collect();
    groups.sort();
    groups.dedup();
    let span = |k: usize| {
        let lo = points
            .iter()
            .map(|(p, _)| p[k])
            .fold(f64::INFINITY, f64::min);
        let hi = points
            .iter()
            .map(|(p, _)| p[k])
            .fold(f64::NEG_INFINITY, f64::max);
        if lo.is_finite() && hi > lo {
            (lo, hi)
        } else {
            (-1.0, 1.0)
        }
    };
    let ((x0, x1), (y0, y1)) = (span(0), span(1));
    let x = |v: f64| pad + (w - 2.0 * pad - LEGEND) * (v - x0) / (x1 - x0);
    let y = |v: f64| h - pad - (h - 2.0 * pad) * (v - y0) / (y1 - y0);
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"10\" y=\"20\">{title}</text>\n\
         <text x=\"{}\" y=\"{}\" text-anchor=\"middle\">PC1</text>\n\
         <text x=\"12\" y=\"{}\" transform=\"rotate(-90 12 {})\" text-anchor=\"middle\">PC2</text>\n",
        (w - LEGEND) / 2.0,
        h - 10.0,
        h / 2.0,
        h / 2.0
    );
    for (p, g) in points {
        let k = groups.iter().position(|x| x == g).unwrap_or(0) % COLOURS.len();
        svg.push_str(&format!(
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"2.5\" fill=\"{}\" fill-opacity=\"0.7\"/>\n",
            x(p[0]),
            y(p[1]),
            COLOURS[k]
        ));
    }
    for (k, g) in groups.iter().enumerate() {
        let ly = pad + 18.0 * k as f64;
        svg.push_str(&format!(
            "<circle cx=\"{}\" cy=\"{ly}\" r=\"5\" fill=\"{}\"/><text x=\"{}\" y=\"{}\">{g}</text>\n",
            w - LEGEND,
            COLOURS[k % COLOURS.len()],
            w - LEGEND + 10.0,
            ly + 4.0
        ));
    }
    svg.push_str("</svg>\n");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_point_and_group_is_drawn() {
        let svg = scatter_svg("t", &[([1.0, 2.0], "a".into()), ([0.0, 1.0], "b".into())]);
        // Two points and two legend marks.
        assert_eq!(svg.matches("<circle").count(), 4);
        assert!(svg.contains(">a</text>") && svg.contains(">b</text>"));
    }
}
