//! A 2-D sweep over log-spaced values draws its motion map on a log axis
//! labelled with the parameter's unit: `faults.rub[0].k_r = 2e5, 5e6, 8e7`
//! (uneven steps, even ratios: the rule of `sweep::figures::scale_of`)
//! crossed with two speeds. Read back from the SVG: the k_r axis's tick
//! labels are powers of ten (`10⁵`, `10⁶`, …) with consecutive exponents,
//! at equal pixel spacing (log-equal: equal ratios at equal distances; the
//! SVG rounds each label's x to the pixel, so spacings agree to 1 px), and
//! the axis description carries "N/m".

mod common;

/// `(x, text)` of every `<text>` element (content on its own line or inline).
fn texts(svg: &str) -> Vec<(f64, String)> {
    let mut out = Vec::new();
    let mut lines = svg.lines();
    while let Some(l) = lines.next() {
        let l = l.trim_start();
        if !l.starts_with("<text") {
            continue;
        }
        let Some(x) = l
            .find(" x=\"")
            .and_then(|i| l[i + 4..].split('"').next())
            .and_then(|v| v.parse().ok())
        else {
            continue;
        };
        let inline = l
            .split_once('>')
            .map(|(_, r)| r.trim_end_matches("</text>"));
        let content = match inline {
            Some(c) if !c.is_empty() => c.to_string(),
            _ => lines.next().unwrap_or("").trim().to_string(),
        };
        out.push((x, content));
    }
    out
}

/// The exponent of a label `10ⁿ` written with superscript digits, if it is one.
fn power_of_ten(s: &str) -> Option<i32> {
    let e = s.strip_prefix("10")?;
    if e.is_empty() {
        return None;
    }
    let mut v = String::new();
    for c in e.chars() {
        v.push(match c {
            '⁻' => '-',
            '⁰' => '0',
            '¹' => '1',
            '²' => '2',
            '³' => '3',
            '⁴' => '4',
            '⁵' => '5',
            '⁶' => '6',
            '⁷' => '7',
            '⁸' => '8',
            '⁹' => '9',
            _ => return None,
        });
    }
    v.parse().ok()
}

#[test]
fn log_spaced_sweep_gets_a_log_axis_with_units() {
    let dir = common::scratch("sweep", "logaxis");
    let out = dir.join("o");
    let o = common::rotordyn(&[
        "sweep",
        "paper",
        "--param",
        "faults.rub[0].k_r=2e5,5e6,8e7",
        "--param",
        "speed=4000,4500",
        "--revs",
        "30",
        "--discard",
        "10",
        "--steps-per-rev",
        "64",
        "--figures",
        "svg",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(out.join("motion-map.svg")).unwrap();
    let all = texts(&svg);
    assert!(
        all.iter().any(|(_, t)| t == "faults.rub[0].k_r (N/m)"),
        "no axis label with the unit N/m"
    );
    let mut ticks: Vec<(f64, i32)> = all
        .iter()
        .filter_map(|(x, t)| Some((*x, power_of_ten(t)?)))
        .collect();
    ticks.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert!(ticks.len() >= 3, "powers-of-ten ticks: {ticks:?}");
    let step = ticks[1].1 - ticks[0].1;
    assert!(step >= 1, "{ticks:?}");
    let px = ticks[1].0 - ticks[0].0;
    for w in ticks.windows(2) {
        assert_eq!(
            w[1].1 - w[0].1,
            step,
            "exponents not evenly stepped: {ticks:?}"
        );
        assert!(
            ((w[1].0 - w[0].0) - px).abs() <= 1.0,
            "decades not equally spaced: {ticks:?}"
        );
    }
}
