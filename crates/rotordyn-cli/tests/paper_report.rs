//! Builds the `--quick` paper report and checks its structure: every stage's
//! section, every figure referenced exists (SVG and PNG, non-empty), every
//! table has its rows, the provenance block is there. Then, when Chromium is
//! available, renders `index.html` to a PNG screenshot for a person to look at
//! (skipped with a message otherwise).

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_rotordyn"))
}

fn out_dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotordyn-paper-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Figure stems referenced by the Markdown report (`![..](figures/x.svg)`).
fn figure_refs(md: &str) -> Vec<String> {
    md.lines()
        .filter_map(|l| l.strip_prefix("!["))
        .filter_map(|l| l.split("](").nth(1))
        .filter_map(|l| l.strip_suffix(".svg)"))
        .map(str::to_string)
        .collect()
}

/// Data rows of the Markdown table that follows the line containing `header`.
fn table_rows(md: &str, header: &str) -> usize {
    let lines: Vec<&str> = md.lines().collect();
    let Some(start) = lines
        .iter()
        .position(|l| l.starts_with('|') && l.contains(header))
    else {
        return 0;
    };
    lines[start + 2..]
        .iter()
        .take_while(|l| l.starts_with('|'))
        .count()
}

/// The fraction of dark pixels (luma < 96) of a PNG and its luma variance.
fn ink(path: &Path) -> (f64, f64) {
    let decoder = png::Decoder::new(std::fs::File::open(path).expect("screenshot opens"));
    let mut reader = decoder.read_info().expect("screenshot is a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("screenshot decodes");
    let channels = info.color_type.samples();
    assert!(
        channels >= 3 && info.bit_depth == png::BitDepth::Eight,
        "{info:?}"
    );
    let px = &buf[..info.buffer_size()];
    let lumas: Vec<f64> = px
        .chunks_exact(channels)
        .map(|p| 0.299 * p[0] as f64 + 0.587 * p[1] as f64 + 0.114 * p[2] as f64)
        .collect();
    let n = lumas.len() as f64;
    let mean = lumas.iter().sum::<f64>() / n;
    let var = lumas.iter().map(|l| (l - mean) * (l - mean)).sum::<f64>() / n;
    let dark = lumas.iter().filter(|&&l| l < 96.0).count() as f64 / n;
    (dark, var)
}

fn screenshot(index: &Path, png: &Path) {
    let chromium = ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find(|c| {
            Command::new(c)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        });
    let required = std::env::var_os("ROTORDYN_REQUIRE_REFERENCE").is_some();
    let Some(chromium) = chromium else {
        assert!(
            !required,
            "no chromium on this machine, and ROTORDYN_REQUIRE_REFERENCE is set (CI installs Debian's `chromium`)"
        );
        eprintln!("SKIP screenshot: no chromium on this machine (the CI script installs Debian's `chromium`)");
        return;
    };
    let profile = std::env::temp_dir().join(format!("rotordyn-chromium-{}", std::process::id()));
    let status = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--window-size=1300,4000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--screenshot={}", png.display()))
        .arg(format!("file://{}", index.display()))
        .output();
    match status {
        Ok(o) if o.status.success() && png.exists() => {
            let (dark, variance) = ink(png);
            eprintln!(
                "screenshot of the report: {} ({:.2} % dark pixels, luma variance {variance:.0})",
                png.display(),
                100.0 * dark
            );
            // a blank or one-colour page has neither; the report's text,
            // tables and figures cover a few per cent with dark ink
            assert!(
                dark > 0.005,
                "screenshot nearly blank: {:.3} % dark",
                100.0 * dark
            );
            assert!(
                variance > 100.0,
                "screenshot nearly uniform: variance {variance}"
            );
        }
        Ok(o) => {
            let why = String::from_utf8_lossy(&o.stderr)
                .lines()
                .last()
                .unwrap_or("")
                .to_string();
            assert!(!required, "chromium failed: {why}");
            eprintln!("SKIP screenshot: chromium failed: {why}");
        }
        Err(e) => {
            assert!(!required, "cannot start chromium: {e}");
            eprintln!("SKIP screenshot: cannot start chromium: {e}");
        }
    }
    let _ = std::fs::remove_dir_all(&profile);
}

/// The text a browser shows: the body without its tags and style sheet,
/// one line per text node, entities decoded (the few the writer uses).
fn visible_text(html: &str) -> String {
    let body = &html[html.find("<body>").unwrap_or(0)..];
    let mut out = String::new();
    let mut in_tag = false;
    for c in body.chars() {
        match (in_tag, c) {
            (false, '<') => {
                in_tag = true;
                out.push('\n');
            }
            (true, '>') => in_tag = false,
            (false, c) => out.push(c),
            (true, _) => {}
        }
    }
    out.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&")
}

#[test]
fn quick_report_has_every_section_figure_and_table() {
    let out = out_dir();
    let o = Command::new(bin())
        .args(["paper", "--quick", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "paper --quick failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    for section in [
        "## 1. The model",
        "## 2. Linear analysis",
        "## 3.1 Influence of the rub stiffness",
        "## 3.2 Influence of the looseness stiffness",
        "## 3.3 Influence of the rotational speed",
        "## 4. Waterfall",
        "## 5. Wavelet packet band energies",
        "## 6. Bifurcation diagrams",
        "## 7. Comparison with the paper",
        "## How this report was produced",
    ] {
        assert!(md.contains(section), "report.md lacks `{section}`");
        let title = section.trim_start_matches("## ");
        assert!(html.contains(title), "index.html lacks `{title}`");
    }
    let figs = figure_refs(&md);
    // Rotor, Campbell, Bode, 9 cases, 2 waterfalls, bands, 4 bifurcations.
    assert!(
        figs.len() >= 19,
        "only {} figures referenced: {figs:?}",
        figs.len()
    );
    for f in &figs {
        for ext in ["svg", "png"] {
            let p = out.join(format!("{f}.{ext}"));
            let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
            assert!(
                len > 1000,
                "{} missing or nearly empty ({len} bytes)",
                p.display()
            );
        }
        assert!(
            html.contains(&format!("{f}.svg")),
            "index.html does not show {f}"
        );
    }
    for (header, rows) in [
        ("| item | value | source |", 10),
        ("bearings / linearisation", 3),
        ("| case | looseness law |", 6),
        ("| band |", 16),
        ("| case | paper |", 9),
    ] {
        let n = table_rows(&md, header);
        assert!(
            n >= rows,
            "table `{header}` has {n} rows, expected ≥ {rows}"
        );
    }
    // Three case tables of 6 rows each (3 cases × 2 looseness laws).
    assert_eq!(md.matches("| case | looseness law |").count(), 3);
    for data in [
        "data/campbell.csv",
        "data/bands.csv",
        "data/comparison.csv",
        "data/rub-5e6.parquet",
    ] {
        assert!(out.join(data).exists(), "{data} missing");
    }
    assert!(
        md.contains("model hash") || md.contains("hash `"),
        "provenance lacks the model hash"
    );
    // issue 15: the quick report says which parts of the certificate it
    // skips; the verdict tables show the certificate; 6000 rpm is in full
    // annular rub (disk-2 orbit ≈ 9 mm against 210 µm), outside the rub
    // law's validity, and the comparison says so instead of a verdict
    assert!(
        md.contains("Quick mode: the certificate is its cheap part only"),
        "the quick report does not say what it skips"
    );
    assert!(md.contains("| verdict (Δt) | certificate |"));
    let row = md
        .lines()
        .find(|l| l.starts_with("| 6000 rpm (pedestal.y) |"))
        .expect("comparison row for 6000 rpm");
    assert!(row.contains("outside model validity (rub@node4"), "{row}");
    assert!(!row.contains("agree") && !row.contains("differ"), "{row}");
    // issue 22: numbers in data/. The Campbell diagram's 0 rpm row holds
    // the damped frequencies `modal` prints at rest (the same eigenproblem
    // through another command: to 1e-9), and each band-energy column sums
    // to 1 (ratios of one decomposition: to rounding, 16 terms).
    let campbell = std::fs::read_to_string(out.join("data/campbell.csv")).unwrap();
    let row0: Vec<f64> = campbell
        .lines()
        .nth(1)
        .expect("a 0 rpm row")
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(row0[0], 0.0, "first Campbell row is not 0 rpm");
    let modal = Command::new(bin())
        .args(["modal", "paper", "--speed", "0", "--json"])
        .output()
        .unwrap();
    assert!(modal.status.success());
    let modal: serde_json::Value = serde_json::from_slice(&modal.stdout).unwrap();
    let mut f_modal: Vec<f64> = modal["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["wd_hz"].as_f64().unwrap())
        .collect();
    f_modal.sort_by(f64::total_cmp);
    let mut f_camp = row0[1..].to_vec();
    f_camp.sort_by(f64::total_cmp);
    for (i, f) in f_camp.iter().enumerate() {
        let rel = (f - f_modal[i]).abs() / f_modal[i];
        assert!(
            rel < 1e-9,
            "mode {i}: Campbell {f} Hz vs modal {} Hz",
            f_modal[i]
        );
    }
    let bands = std::fs::read_to_string(out.join("data/bands.csv")).unwrap();
    let rows: Vec<Vec<f64>> = bands
        .lines()
        .skip(1)
        .map(|l| l.split(',').skip(1).map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 16, "16 bands");
    for col in 0..rows[0].len() {
        let sum: f64 = rows.iter().map(|r| r[col]).sum();
        assert!(
            (sum - 1.0).abs() < 16.0 * f64::EPSILON * 4.0,
            "band ratios of column {col} sum to {sum}"
        );
        assert!(rows.iter().all(|r| r[col] >= 0.0));
    }
    // issue 19: the header's model hash is the one `rotordyn run paper`
    // writes (its flags change the run, not the model's hash)
    let run_dir = out.join("run-hash");
    let run = Command::new(bin())
        .args([
            "run",
            "paper",
            "--revs",
            "2",
            "--discard",
            "1",
            "--steps-per-rev",
            "64",
            "--no-figure",
            "--out",
        ])
        .arg(&run_dir)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run_dir.join("summary.json")).unwrap())
            .unwrap();
    let run_hash = summary["model_hash"].as_str().unwrap();
    assert!(
        md.contains(&format!("Model hash `{}`", &run_hash[..16])),
        "report header hash differs from run paper's {run_hash}"
    );
    assert!(md.contains(&format!("hash `{run_hash}`")));
    // issue 19: report.md's Markdown is rendered, never shown literally:
    // the visible text of index.html (outside tags and the style sheet)
    // has no backtick or asterisk, while report.md has code spans and
    // emphasis that became <code>, <em>, <strong>
    assert!(md.contains('`') && md.contains("**") && md.contains(" *"));
    assert!(html.contains("<code>") && html.contains("<strong>") && html.contains("<em>"));
    let text = visible_text(&html);
    for mark in ['`', '*'] {
        let leak: Vec<&str> = text.lines().filter(|l| l.contains(mark)).collect();
        assert!(leak.is_empty(), "literal {mark} in index.html: {leak:?}");
    }
    screenshot(
        &out.join("index.html"),
        &std::env::temp_dir().join("rotordyn-report-screenshot.png"),
    );
    let _ = std::fs::remove_dir_all(&out);
}
