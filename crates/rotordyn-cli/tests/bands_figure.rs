//! `rotordyn bands` draws what it computes: on a signal of two tones whose
//! band energies are known (sin 2π·48t + ½ sin 2π·144t at 1024 Hz: bands 2
//! and 5 of 16 hold the power 1 : ¼), the bar chart's bars, read back from
//! the SVG's `<rect>` elements, sit one per band at a constant pitch in band
//! order, and their heights follow log₁₀ of `bands.csv`'s ratios (an affine
//! map, to the pixel: the ratio axis is logarithmic from the decade below the
//! smallest ratio); the CSV's ratios hold the tones' power ratio.

use std::path::Path;

mod common;

/// The series colour of the first (only) group of bars.
const BAR_FILL: &str = "#0072B2";

/// `(x, y, width, height)` of every `<rect>` filled with `fill`.
fn rects(svg: &str, fill: &str) -> Vec<[f64; 4]> {
    let attr = |line: &str, name: &str| -> Option<f64> {
        let key = format!(" {name}=\"");
        let start = line.find(&key)? + key.len();
        let end = start + line[start..].find('"')?;
        line[start..end].parse().ok()
    };
    svg.lines()
        .map(str::trim_start)
        .filter(|l| l.starts_with("<rect") && l.contains(&format!("fill=\"{fill}\"")))
        .filter_map(|l| {
            Some([
                attr(l, "x")?,
                attr(l, "y")?,
                attr(l, "width")?,
                attr(l, "height")?,
            ])
        })
        .collect()
}

/// The `ratio` column of `bands.csv`, band 1 first.
fn ratios(path: &Path) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "ratio")
        .expect("ratio column");
    lines
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn the_bar_chart_draws_the_csv_ratios_in_band_order() {
    let dir = common::scratch("bands", "figure");
    std::fs::create_dir_all(&dir).unwrap();
    let (fs, n) = (1024.0, 8192);
    let mut csv = String::from("time,x\n");
    for i in 0..n {
        let t = i as f64 / fs;
        let x = (2.0 * std::f64::consts::PI * 48.0 * t).sin()
            + 0.5 * (2.0 * std::f64::consts::PI * 144.0 * t + 0.3).sin();
        csv.push_str(&format!("{t},{x}\n"));
    }
    let sig = dir.join("two_tones.csv");
    std::fs::write(&sig, csv).unwrap();
    let out = dir.join("o");
    let o = common::rotordyn(&[
        "bands",
        sig.to_str().unwrap(),
        "--resample",
        "0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    // the computed ratios: the tones' power 1 : ¼ in bands 2 and 5 (db44's
    // finite roll-off leaks a little into the neighbours: 4 % allowed)
    let r = ratios(&out.join("bands.csv"));
    assert_eq!(r.len(), 16);
    assert!((r.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    let power = r[1] / r[4];
    assert!(
        (power / 4.0 - 1.0).abs() < 0.04,
        "band 2 / band 5 = {power}"
    );
    assert!(r[1] + r[4] > 0.95, "bands 2 and 5 hold {}", r[1] + r[4]);

    // the drawn bars: the legend swatch has the same fill, but not the
    // bars' width
    let svg = std::fs::read_to_string(out.join("bands.svg")).unwrap();
    let all = rects(&svg, BAR_FILL);
    let width = all.iter().map(|b| b[2]).fold(0.0, f64::max);
    let mut bars: Vec<[f64; 4]> = all.into_iter().filter(|b| b[2] == width).collect();
    assert_eq!(bars.len(), 16, "one bar per band");
    bars.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let pitch = (bars[15][0] - bars[0][0]) / 15.0;
    for (b, bar) in bars.iter().enumerate() {
        let expected = bars[0][0] + b as f64 * pitch;
        assert!(
            (bar[0] - expected).abs() <= 1.0,
            "bar {b} at x = {}",
            bar[0]
        );
    }
    // every bar stands on the same floor
    let floor = bars[0][1] + bars[0][3];
    assert!(bars.iter().all(|b| (b[1] + b[3] - floor).abs() <= 1.0));

    // heights against log10(ratio): least-squares line, residuals ≤ 1 px
    let pts: Vec<(f64, f64)> = r
        .iter()
        .zip(&bars)
        .map(|(r, b)| (r.log10(), b[3]))
        .collect();
    let m = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mx, my) = (sx / m, sy / m);
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let slope = sxy / sxx;
    assert!(slope > 20.0, "{slope} px per decade");
    for (b, p) in pts.iter().enumerate() {
        let fit = my + slope * (p.0 - mx);
        assert!(
            (p.1 - fit).abs() <= 1.0,
            "band {}: height {} px, the log map gives {fit:.2}",
            b + 1,
            p.1
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
