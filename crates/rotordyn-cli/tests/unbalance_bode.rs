//! `rotordyn unbalance` writes `unbalance.csv` and the Bode plot `bode.svg` /
//! `bode.png` (README and `--help`: "CSV + Bode plot"), and the plot shows the
//! CSV's data: read back from the SVG's polylines (pixels), the amplitude
//! peak of a node sits at the CSV's peak speed to within the pixel and speed
//! resolution; a phase lag that wraps 360° → 0° in the CSV (node 6) is drawn
//! unwrapped (no jump across the panel); every node has its own colour and
//! the styles cycle solid, dashed, dotted, so equal curves (nodes 2 and 4 of
//! the symmetric paper rotor) do not hide one another.

use std::collections::BTreeMap;
use std::path::Path;

mod common;

const INK: &str = "#191919";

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

/// The data curves (not axes, ticks, guides or the 2-point legend samples) of
/// the amplitude panel (top) and the phase panel (bottom), by colour.
type Panels = (
    BTreeMap<String, Vec<Vec<(f64, f64)>>>,
    BTreeMap<String, Vec<Vec<(f64, f64)>>>,
);

fn curves(svg: &str, split_y: f64) -> Panels {
    let (mut top, mut bottom) = (BTreeMap::new(), BTreeMap::new());
    for (stroke, pts) in polylines(svg) {
        if stroke == INK || stroke == "#6E6E6E" || pts.len() < 2 {
            continue;
        }
        let legend = pts.len() == 2 && (pts[0].1 - pts[1].1).abs() < 0.5;
        if legend && pts.iter().all(|p| (p.0 - pts[0].0).abs() < 60.0) {
            continue;
        }
        let panel = if pts[0].1 < split_y {
            &mut top
        } else {
            &mut bottom
        };
        panel.entry(stroke).or_insert_with(Vec::new).push(pts);
    }
    (top, bottom)
}

fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (head, rows)
}

fn unbalance(out: &Path, extra: &[&str]) {
    let o = out.to_string_lossy().into_owned();
    let mut args = vec!["unbalance", "paper", "--speeds", "0:8000:10", "--out", &o];
    args.extend_from_slice(extra);
    let r = common::rotordyn(&args);
    assert!(
        r.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&r.stderr)
    );
}

/// The vertical pixel between the two panels: below the amplitude panel's
/// y-axis line (the first long vertical ink line, drawn top to bottom).
fn split(svg: &str) -> f64 {
    polylines(svg)
        .into_iter()
        .find(|(s, p)| s == INK && p.len() == 2 && p[0].0 == p[1].0 && (p[1].1 - p[0].1) > 200.0)
        .map(|(_, p)| p[1].1 + 10.0)
        .expect("the amplitude panel's y axis")
}

fn hex(i: usize) -> String {
    let c = rotordyn_plot::palette::series(i);
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

#[test]
fn bode_plot_is_written_and_shows_the_csv() {
    let root = common::scratch("unbalance", "bode");
    // one node: its amplitude peak read back from the pixels
    let one = root.join("node4");
    unbalance(&one, &["--nodes", "4"]);
    for f in ["bode.svg", "bode.png", "unbalance.csv"] {
        let len = std::fs::metadata(one.join(f)).map(|m| m.len()).unwrap_or(0);
        assert!(len > 1000, "{f}: {len} bytes");
    }
    let (head, rows) = csv(&one.join("unbalance.csv"));
    let col = head.iter().position(|h| h == "node4.y amp [m]").unwrap();
    let (ipk, _) =
        rows.iter().enumerate().fold(
            (0, 0.0),
            |a, (i, r)| if r[col] > a.1 { (i, r[col]) } else { a },
        );
    let peak_rpm = rows[ipk][0];
    let svg = std::fs::read_to_string(one.join("bode.svg")).unwrap();
    assert!(svg.contains("node4.y"), "legend label missing");
    let (top, bottom) = curves(&svg, split(&svg));
    assert_eq!(top.len(), 1, "one amplitude curve: {:?}", top.keys());
    assert_eq!(bottom.len(), 1, "one phase curve");
    let amp = &top.values().next().unwrap()[0];
    // the log axis starts at the first nonzero amplitude (10 rpm) and ends at 8000 rpm
    let (p0, p1) = (amp[0].0, amp[amp.len() - 1].0);
    let ymin = amp.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let xs: Vec<f64> = amp.iter().filter(|p| p.1 == ymin).map(|p| p.0).collect();
    let px = xs.iter().sum::<f64>() / xs.len() as f64;
    let rpm_per_px = (8000.0 - 10.0) / (p1 - p0);
    let drawn_rpm = 10.0 + (px - p0) * rpm_per_px;
    let tol = 10.0 + 2.0 * rpm_per_px; // one speed step + the pixel rounding of both ends
    assert!(
        (drawn_rpm - peak_rpm).abs() <= tol,
        "peak drawn at {drawn_rpm:.0} rpm, CSV peak at {peak_rpm} rpm (±{tol:.0})"
    );

    // all nodes: one colour each, styles cycling; node 6's lag unwrapped
    let all = root.join("all");
    unbalance(&all, &[]);
    let svg = std::fs::read_to_string(all.join("bode.svg")).unwrap();
    for n in 1..=6 {
        assert!(
            svg.contains(&format!("node{n}.y")),
            "no legend entry node{n}.y"
        );
    }
    let (top, bottom) = curves(&svg, split(&svg));
    assert_eq!(top.len(), 6, "six amplitude colours: {:?}", top.keys());
    let solid = top.values().filter(|pieces| pieces.len() == 1).count();
    assert_eq!(
        solid, 2,
        "curves 1 and 4 solid, the others dashed or dotted"
    );
    let (head, rows) = csv(&all.join("unbalance.csv"));
    let lag = head.iter().position(|h| h == "node6.y lag [deg]").unwrap();
    let wraps = rows
        .windows(2)
        .filter(|w| (w[1][lag] - w[0][lag]).abs() > 180.0)
        .count();
    assert!(
        wraps > 0,
        "node 6's lag wraps in the CSV (the case under test)"
    );
    // Node 6 is the 6th curve. Its lag wraps 360° → 0° near 10 and 1230 rpm:
    // drawn as given it would span the whole 0°–360° range; unwrapped it
    // spans its continuous range (about −1° to 143°). The pixels per degree
    // come from node 1, whose lag (0° to 227°) does not wrap.
    let extent = |colour: String| {
        let ys: Vec<f64> = bottom[&colour].iter().flatten().map(|p| p.1).collect();
        ys.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
            - ys.iter().fold(f64::INFINITY, |a, &b| a.min(b))
    };
    let range = |name: &str, unwrap: bool| {
        let c = head.iter().position(|h| h == name).unwrap();
        let (mut off, mut last, mut lo, mut hi) =
            (0.0, None::<f64>, f64::INFINITY, f64::NEG_INFINITY);
        for r in &rows {
            let mut v = r[c] + off;
            if let (true, Some(prev)) = (unwrap, last) {
                if (v - prev).abs() > 180.0 {
                    off -= 360.0 * ((v - prev) / 360.0).round();
                    v = r[c] + off;
                }
            }
            last = Some(v);
            (lo, hi) = (lo.min(v), hi.max(v));
        }
        hi - lo
    };
    let px_per_deg = extent(hex(0)) / range("node1.y lag [deg]", false);
    let drawn_deg = extent(hex(5)) / px_per_deg;
    let (unwrapped, raw) = (
        range("node6.y lag [deg]", true),
        range("node6.y lag [deg]", false),
    );
    assert!(
        raw > 350.0 && unwrapped < 200.0,
        "node 6: raw {raw}°, unwrapped {unwrapped}°"
    );
    assert!(
        (drawn_deg - unwrapped).abs() < 3.0 / px_per_deg + 1.0,
        "node 6's phase drawn over {drawn_deg:.1}°; unwrapped CSV range {unwrapped:.1}°, raw {raw:.1}°"
    );
    let _ = std::fs::remove_dir_all(&root);
}
