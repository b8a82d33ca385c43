//! The one colour palette of the crate.
//!
//! * Series colours: the Okabe–Ito colour-blind-safe set (Okabe & Ito 2008), reordered so the
//!   first colours are the darkest (readable as thin lines on white); yellow is darkened.
//! * Motion classes: fixed colours so that a period-2 region is the same colour in every
//!   motion map and bifurcation diagram.
//! * Colour maps: viridis (perceptually uniform, monotone lightness), sampled at 9 anchors of
//!   the published table and interpolated linearly in sRGB.

use plotters::style::RGBColor;

/// Near-black used for axes, text and frames.
pub const INK: RGBColor = RGBColor(25, 25, 25);
/// Mid grey for secondary annotations (order lines, guides).
pub const GUIDE: RGBColor = RGBColor(110, 110, 110);
/// Light grey for fills (ground hatching, casing).
pub const LIGHT: RGBColor = RGBColor(200, 200, 200);

/// Okabe–Ito series colours: blue, vermillion, bluish green, reddish purple, orange, sky blue,
/// black, dark yellow.
pub const SERIES: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(170, 150, 0),
];

/// Colour of series number `i` (cycles after 8).
pub fn series(i: usize) -> RGBColor {
    SERIES[i % SERIES.len()]
}

const VIRIDIS: [(f64, f64, f64); 9] = [
    (68.0, 1.0, 84.0),
    (71.0, 44.0, 122.0),
    (59.0, 81.0, 139.0),
    (44.0, 113.0, 142.0),
    (33.0, 144.0, 141.0),
    (39.0, 173.0, 129.0),
    (92.0, 200.0, 99.0),
    (170.0, 220.0, 50.0),
    (253.0, 231.0, 37.0),
];

/// Viridis colour at `t ∈ [0, 1]` (clamped; NaN maps to 0).
pub fn viridis(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round().clamp(0.0, 255.0) as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    // Source: viridis end points of the published matplotlib table, #440154 and #fde725.
    #[test]
    fn viridis_end_points_match_published_table() {
        assert_eq!(viridis(0.0), RGBColor(0x44, 0x01, 0x54));
        assert_eq!(viridis(1.0), RGBColor(0xfd, 0xe7, 0x25));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
    }

    // Viridis is designed with monotonically increasing lightness; check the luma of the
    // interpolated map increases strictly along 101 samples.
    #[test]
    fn viridis_luma_is_monotone() {
        let luma = |c: RGBColor| 0.299 * c.0 as f64 + 0.587 * c.1 as f64 + 0.114 * c.2 as f64;
        let mut last = -1.0;
        for k in 0..=100 {
            let l = luma(viridis(k as f64 / 100.0));
            assert!(l > last, "luma not increasing at t = {}", k as f64 / 100.0);
            last = l;
        }
    }
}
