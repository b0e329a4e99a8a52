//! The paper's line styles on an SVG drawn by [`crate::plot::render`].
//!
//! `render` colours each series from its palette index and knows nothing of dashes. The
//! data polylines (`<polyline clip-path=...>`) and the legend swatches (`<line ...
//! stroke-width="2.5"/>`) come out in series order, panel by panel, one per series; this
//! adds each series' `stroke-dasharray` to both, in that order. If the counts do not match
//! (the renderer changed its layout), the SVG is returned unchanged: solid lines, but
//! still a correct plot.

pub fn apply_dashes(svg: &str, dashes: &[Option<&str>]) -> String {
    let is_data = |l: &str| l.starts_with("<polyline clip-path=");
    let is_swatch = |l: &str| l.starts_with("<line ") && l.contains("stroke-width=\"2.5\"");
    let (data, swatches) = svg.lines().fold((0, 0), |(d, s), l| {
        (d + usize::from(is_data(l)), s + usize::from(is_swatch(l)))
    });
    if data != dashes.len() || swatches != dashes.len() {
        return svg.to_string();
    }
    let (mut d, mut s) = (0, 0);
    let mut out = String::with_capacity(svg.len() + 32 * dashes.len());
    for l in svg.split_inclusive('\n') {
        let dash = if is_data(l) {
            d += 1;
            dashes[d - 1]
        } else if is_swatch(l) {
            s += 1;
            dashes[s - 1]
        } else {
            None
        };
        match (dash, l.find(" stroke=")) {
            (Some(pattern), Some(at)) => {
                out.push_str(&l[..at]);
                out.push_str(" stroke-dasharray=\"");
                out.push_str(pattern);
                out.push('"');
                out.push_str(&l[at..]);
            }
            _ => out.push_str(l),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashes_go_to_data_and_legend_in_order() {
        let svg = "<svg>\n<polyline clip-path=\"url(#c0)\" fill=\"none\" stroke=\"#a\" points=\"\"/>\n<polyline clip-path=\"url(#c0)\" fill=\"none\" stroke=\"#b\" points=\"\"/>\n<line x1=\"1\" stroke=\"#a\" stroke-width=\"2.5\"/>\n<line x1=\"1\" stroke=\"#b\" stroke-width=\"2.5\"/>\n<line x1=\"0\" stroke=\"#e4e4e4\"/>\n</svg>\n";
        let out = apply_dashes(svg, &[None, Some("7 4")]);
        assert_eq!(
            out.matches("stroke-dasharray=\"7 4\" stroke=\"#b\"")
                .count(),
            2
        );
        assert_eq!(out.matches("stroke-dasharray").count(), 2);
        // A mismatch leaves the drawing alone.
        assert_eq!(apply_dashes(svg, &[Some("1 1")]), svg);
    }
}
