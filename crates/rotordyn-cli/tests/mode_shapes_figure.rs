//! `rotordyn modal --out DIR` draws the mode shapes it computes, and only
//! when asked: on a uniform Euler–Bernoulli shaft on two very stiff bearings
//! at its ends (pinned–pinned, at rest, undamped) the bending modes are
//! sin(kπz/L) in every direction, so each whirl orbit's signed major
//! semi-axis, normalised, is ±sin(kπz/L). The curves read back from the
//! SVG's polylines (pixels → z and amplitude through the plot's axis line and
//! the curve's end nodes at z = 0 and L) follow it for k = 1 (the first
//! forward/backward pair, modes 1–2) and k = 2 (modes 3–4).
//!
//! Tolerance, in normalised amplitude: the SVG rounds every point and the
//! axis ends to the pixel (½ px each for the point, ½ px for each reference,
//! so 1 px in y and in z), i.e. 2.2/H per px in y and kπ·(1 px)/W in z for
//! a plot H px high over [−1.1, 1.1] and a curve W px wide over L; plus the
//! finite-element error of cubic (Hermite) elements, O((kπ/N)⁴) for N
//! elements (bounded by that term), and the bearings' compliance, k_shaft/k_b
//! (48EI/L³ ≈ 8e4 N/m against 1e10 N/m).

use std::f64::consts::PI;

mod common;

const INK: &str = "#191919";
const N_ELEMENTS: usize = 32;

fn model() -> String {
    format!(
        r#"
title = "uniform shaft, pinned-pinned"

[operating]
speed_rpm = 0.0

[[materials]]
name = "steel"
E = 2.11e11
rho = 7810.0
nu = 0.3

[shaft]
material = "steel"
theory = "euler-bernoulli"
gyroscopic = false

[[shaft.sections]]
length = 1.0
outer_diameter = 0.02
elements = {N_ELEMENTS}

[[bearings]]
name = "left pin"
z = 0.0
k = 1e10
c = 0.0

[[bearings]]
name = "right pin"
z = 1.0
k = 1e10
c = 0.0
"#
    )
}

/// (stroke colour, points) of every `<polyline>` in an SVG.
fn polylines(svg: &str) -> Vec<(String, Vec<(f64, f64)>)> {
    let attr = |line: &str, name: &str| -> Option<String> {
        let start = line.find(&format!(" {name}=\""))? + name.len() + 3;
        let end = start + line[start..].find('"')?;
        Some(line[start..end].to_string())
    };
    svg.lines()
        .filter(|l| l.trim_start().starts_with("<polyline"))
        .filter_map(|l| {
            let pts = attr(l, "points")?
                .split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect();
            Some((attr(l, "stroke")?, pts))
        })
        .collect()
}

fn hex(i: usize) -> String {
    let c = rotordyn_plot::palette::series(i);
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

#[test]
fn modal_draws_the_pinned_pinned_sine_shapes_only_when_asked() {
    let dir = common::scratch("modal", "shapes");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("pinned.toml");
    std::fs::write(&file, model()).unwrap();
    let f = file.to_str().unwrap();

    // no --out: a printed table, no figure anywhere
    let o = common::rotordyn(&["modal", f]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let entries: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(entries.len(), 1, "modal without --out wrote files");

    let out = dir.join("o");
    let o = common::rotordyn(&["modal", f, "--out", out.to_str().unwrap(), "--shapes", "4"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        std::fs::metadata(out.join("mode_shapes.png"))
            .unwrap()
            .len()
            > 1000
    );
    let svg = std::fs::read_to_string(out.join("mode_shapes.svg")).unwrap();
    for label in ["left pin", "right pin"] {
        assert!(svg.contains(label), "station {label} not marked");
    }
    let lines = polylines(&svg);
    // the y axis: the long vertical ink line, from +1.1 (top) to −1.1 (bottom)
    let axis = lines
        .iter()
        .find(|(s, p)| {
            s == INK && p.len() == 2 && p[0].0 == p[1].0 && (p[1].1 - p[0].1).abs() > 300.0
        })
        .map(|(_, p)| p.clone())
        .expect("y axis line");
    let (y_top, y_bot) = (axis[0].1.min(axis[1].1), axis[0].1.max(axis[1].1));
    let h = y_bot - y_top;
    let amp = |py: f64| 1.1 - 2.2 * (py - y_top) / h;
    for (i, k) in [(0usize, 1.0f64), (1, 1.0), (2, 2.0), (3, 2.0)] {
        let curve: Vec<(f64, f64)> = lines
            .iter()
            .filter(|(s, p)| *s == hex(i) && p.len() > 2)
            .flat_map(|(_, p)| p.iter().copied())
            .collect();
        assert!(curve.len() > 10, "mode {} has no curve", i + 1);
        let (x0, x1) = (curve[0].0, curve[curve.len() - 1].0);
        let w = x1 - x0;
        let z = |px: f64| (px - x0) / w;
        // global sign of the drawn shape (a mode shape has none of its own)
        let dot: f64 = curve
            .iter()
            .map(|&(px, py)| amp(py) * (k * PI * z(px)).sin())
            .sum();
        let sign = dot.signum();
        let tol = 1.0 * 2.2 / h + k * PI / w + (k * PI / N_ELEMENTS as f64).powi(4) + 1e-5;
        let worst = curve
            .iter()
            .map(|&(px, py)| (amp(py) - sign * (k * PI * z(px)).sin()).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= tol,
            "mode {}: drawn shape departs from sin({k}πz/L) by {worst:.4} > {tol:.4}",
            i + 1
        );
    }
}
