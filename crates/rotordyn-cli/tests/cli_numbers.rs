//! The numbers the linear commands print and write, against independent
//! references (issue 22):
//!
//! - `matrices`: M, K, C, G in `matrices.json` and the `.npy` files against
//!   ROSS 2.3.0's global matrices (`paper_rotor_matrices_n4.json`,
//!   VALIDATION.md L4: entry by entry, 1e-12·max|A| + 1e-9·|a_ij|, the
//!   tolerance of `rotordyn-fe/tests/ross_matrices.rs`);
//! - `modal` (JSON and the printed table) and `campbell` (CSV) against ROSS's
//!   frequencies and damping ratios at 0 and 4500 rpm (L4: rel 1e-4; the
//!   table's 4 decimals);
//! - `critical` (JSON and text) against the 1X crossings of ROSS's tracks;
//! - `static` (JSON and text) of the paper preset with gravity on against
//!   g·(rotor + pedestal mass) computed here from the preset's geometry and
//!   densities;
//! - `unbalance` (CSV) against the library's harmonic solve
//!   (`rotordyn_linear::unbalance_response`) on the same model, and against
//!   a direct dense complex solve of the dynamic-stiffness system built
//!   here from the assembled matrices (a second algorithm).
//!
//! A missing `../shared` skips with a message, or fails when
//! `ROTORDYN_REQUIRE_REFERENCE` is set (as in `.ci/run`).

mod common;
use common::*;
use serde_json::Value;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn reference(name: &str) -> Option<Value> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/reference/ross")
        .join(name);
    match std::fs::read_to_string(&p) {
        Ok(t) => Some(
            serde_json::from_str(
                &t.replace("-Infinity", "-1e308")
                    .replace("Infinity", "1e308"),
            )
            .expect("reference JSON parses"),
        ),
        Err(_) => {
            assert!(
                std::env::var_os("ROTORDYN_REQUIRE_REFERENCE").is_none(),
                "reference data {} missing, and ROTORDYN_REQUIRE_REFERENCE is set (CI needs ../shared beside the clone)",
                p.display()
            );
            println!("SKIP: reference file {} not found", p.display());
            None
        }
    }
}

fn ok_stdout(args: &[&str]) -> String {
    let o = rotordyn(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).expect("UTF-8 output")
}

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&ok_stdout(args)).expect("JSON output")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .expect("matrix rows")
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect()
}

/// A 2-D little-endian f64 `.npy` file (version 1, C order), as rows.
fn npy(path: &Path) -> Vec<Vec<f64>> {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&b[..6], b"\x93NUMPY", "{}", path.display());
    let hlen = u16::from_le_bytes([b[8], b[9]]) as usize;
    let header = std::str::from_utf8(&b[10..10 + hlen]).unwrap();
    assert!(
        header.contains("'<f8'") && header.contains("'fortran_order': False"),
        "{header}"
    );
    let shape = &header[header.find("'shape': (").unwrap() + 10..];
    let dims: Vec<usize> = shape[..shape.find(')').unwrap()]
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    assert_eq!(dims.len(), 2, "{header}");
    let data = &b[10 + hlen..];
    assert_eq!(data.len(), 8 * dims[0] * dims[1]);
    (0..dims[0])
        .map(|i| {
            (0..dims[1])
                .map(|j| {
                    let k = 8 * (i * dims[1] + j);
                    f64::from_le_bytes(data[k..k + 8].try_into().unwrap())
                })
                .collect()
        })
        .collect()
}

/// Entry by entry within 1e-12·max|A| + 1e-9·|a_ij| (L4; ROSS prints 17
/// significant digits and evaluates the same closed-form elements).
fn compare(name: &str, ours: &[Vec<f64>], theirs: &[Vec<f64>]) {
    assert_eq!(ours.len(), theirs.len(), "{name} rows");
    let max = theirs.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
    for (i, (ro, rt)) in ours.iter().zip(theirs).enumerate() {
        assert_eq!(ro.len(), rt.len(), "{name} row {i}");
        for (j, (&o, &t)) in ro.iter().zip(rt).enumerate() {
            let tol = 1e-12 * max + 1e-9 * t.abs();
            assert!(
                (o - t).abs() <= tol,
                "{name}[{i},{j}]: CLI {o:e} vs ROSS {t:e}"
            );
        }
    }
}

/// `matrices paper-ross`: the JSON's m, k, c, g and M.npy … G.npy are ROSS's
/// matrices (ROSS's per-node order [x, y, α, β] is the CLI's
/// [x, y, rx, ry]); the `.npy` files hold the JSON's numbers exactly.
#[test]
fn matrices_are_ross_matrices() {
    let Some(r) = reference("paper_rotor_matrices_n4.json") else {
        return;
    };
    let dir = scratch("numbers", "matrices");
    let out = dir.to_string_lossy().into_owned();
    ok_stdout(&["matrices", "paper-ross", "--out", &out]);
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("matrices.json")).unwrap()).unwrap();
    assert_eq!(j["dofs"].as_array().unwrap().len(), 20);
    for (ours, theirs, file) in [
        ("m", "M", "M.npy"),
        ("k", "K", "K.npy"),
        ("c", "C", "C.npy"),
        ("g", "G", "G.npy"),
    ] {
        let a = matrix(&j[ours]);
        compare(theirs, &a, &matrix(&r[theirs]));
        assert_eq!(npy(&dir.join(file)), a, "{file} vs matrices.json");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// ROSS modes of `case` at `speed` ("0rpm" / "4500rpm"): (wd_hz, wn_hz, ζ,
/// whirl or None for a degenerate pair).
fn ross_modes(r: &Value, case: &str, speed: &str) -> Vec<(f64, f64, f64, Option<String>)> {
    r["cases"][case][speed]["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            let w = m["whirl"].as_str().unwrap().to_lowercase();
            (
                m["wd_hz"].as_f64().unwrap(),
                m["wn_hz"].as_f64().unwrap(),
                m["damping_ratio"].as_f64().unwrap(),
                (w == "forward" || w == "backward").then_some(w),
            )
        })
        .collect()
}

/// `modal paper-ross --speed 0 | 4500`: the first 8 modes against ROSS
/// (n4_damped): f_d and |λ|/2π to rel 1e-4 (L4), ζ to 1e-4, whirl at 4500
/// rpm, in JSON; the printed table carries the same numbers to its 4
/// decimals (half a unit in the last place, 5e-5 Hz, plus the 1e-4
/// relative of L4).
#[test]
fn modal_prints_ross_frequencies() {
    let Some(r) = reference("paper_rotor_modal_n4.json") else {
        return;
    };
    for (speed, key) in [("0", "0rpm"), ("4500", "4500rpm")] {
        let want = ross_modes(&r, "n4_damped", key);
        assert_eq!(want.len(), 8);
        let j = json(&["modal", "paper-ross", "--speed", speed, "--json"]);
        let modes = j["modes"].as_array().unwrap();
        let text = ok_stdout(&["modal", "paper-ross", "--speed", speed]);
        let rows: Vec<Vec<&str>> = text
            .lines()
            .map(|l| l.split_whitespace().collect::<Vec<_>>())
            .filter(|w| w.len() == 7 && w[0].parse::<usize>().is_ok())
            .collect();
        assert!(rows.len() >= 8, "{text}");
        for (i, (wd, wn, z, whirl)) in want.iter().enumerate() {
            let m = &modes[i];
            let (g_wd, g_wn) = (m["wd_hz"].as_f64().unwrap(), m["wn_hz"].as_f64().unwrap());
            assert!(
                rel(g_wd, *wd) < 1e-4,
                "{key} mode {i}: f_d {g_wd} vs ROSS {wd}"
            );
            assert!(
                rel(g_wn, *wn) < 1e-4,
                "{key} mode {i}: f_n {g_wn} vs ROSS {wn}"
            );
            let g_z = m["damping_ratio"].as_f64().unwrap();
            assert!(
                (g_z - z).abs() < 1e-4,
                "{key} mode {i}: ζ {g_z} vs ROSS {z}"
            );
            if let Some(w) = whirl {
                assert_eq!(m["whirl"].as_str().unwrap(), w, "{key} mode {i}");
            }
            let row = &rows[i];
            assert_eq!(row[0], i.to_string());
            let t_wd: f64 = row[1].parse().unwrap();
            let t_wn: f64 = row[2].parse().unwrap();
            assert!(
                (t_wd - wd).abs() < 5e-5 + 1e-4 * wd,
                "{key} table row {i}: {row:?}"
            );
            assert!(
                (t_wn - wn).abs() < 5e-5 + 1e-4 * wn,
                "{key} table row {i}: {row:?}"
            );
        }
    }
}

/// `campbell paper-ross --speeds 0,4500`: each CSV row's 8 tracks are ROSS's
/// 8 modes at that speed (f_d rel 1e-4, ζ 1e-4 absolute, whirl at 4500 rpm),
/// matched by frequency.
#[test]
fn campbell_csv_is_ross_frequencies() {
    let Some(r) = reference("paper_rotor_modal_n4.json") else {
        return;
    };
    let dir = scratch("numbers", "campbell");
    let out = dir.to_string_lossy().into_owned();
    ok_stdout(&[
        "campbell",
        "paper-ross",
        "--speeds",
        "0,4500",
        "--out",
        &out,
    ]);
    let mut rd = csv::Reader::from_path(dir.join("campbell.csv")).unwrap();
    let hdr = rd.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = rd.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 2);
    for (row, (speed, key)) in rows.iter().zip([(0.0, "0rpm"), (4500.0, "4500rpm")]) {
        assert_eq!(row[0].parse::<f64>().unwrap(), speed);
        let mut got: Vec<(f64, f64, String)> = (0..8)
            .map(|t| {
                let col = |s: &str| {
                    let name = format!("mode{t} {s}");
                    &row[hdr.iter().position(|h| h == name).unwrap()]
                };
                (
                    col("f [Hz]").parse().unwrap(),
                    col("zeta").parse().unwrap(),
                    col("whirl").to_string(),
                )
            })
            .collect();
        got.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (i, ((f, z, w), (wd, _, rz, rw))) in
            got.iter().zip(ross_modes(&r, "n4_damped", key)).enumerate()
        {
            assert!(rel(*f, wd) < 1e-4, "{key} {i}: {f} vs ROSS {wd} Hz");
            assert!((z - rz).abs() < 1e-4, "{key} {i}: ζ {z} vs ROSS {rz}");
            if let Some(rw) = rw {
                assert_eq!(w, &rw, "{key} {i}");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `critical paper-ross`: the first 1X crossings against ROSS's tracks. For
/// each ROSS track ω(Ω) is interpolated linearly between 0 and 4500 rpm and
/// ω = Ω solved (the tracks move by < 0.06 % over that range, so the
/// interpolation error at these crossings, all within 4015–4502 rpm, is
/// ≪ 1e-4): undamped pairs 1–2 (4 crossings) and the first damped pair,
/// rel 1e-4 in JSON; the printed speeds (0.1 rpm) to 1e-4 as well.
#[test]
fn critical_speeds_are_ross_crossings() {
    let Some(r) = reference("paper_rotor_modal_n4.json") else {
        return;
    };
    let crossings = |case: &str, n: usize, damped: bool| -> Vec<f64> {
        let (m0, m1) = (
            ross_modes(&r, case, "0rpm"),
            ross_modes(&r, case, "4500rpm"),
        );
        let mut v: Vec<f64> = (0..n)
            .map(|i| {
                let (f0, f1) = if damped {
                    (m0[i].0, m1[i].0)
                } else {
                    (m0[i].1, m1[i].1)
                };
                f0 / (1.0 / 60.0 - (f1 - f0) / 4500.0)
            })
            .collect();
        v.sort_by(f64::total_cmp);
        v
    };
    let want_damped = crossings("n4_damped", 2, true);
    let want_undamped = crossings("n4_undamped", 4, false);
    let j = json(&["critical", "paper-ross", "--json"]);
    let text = ok_stdout(&["critical", "paper-ross"]);
    let printed: Vec<f64> = text
        .lines()
        .filter(|l| l.trim_end().ends_with(|c: char| c.is_ascii_digit()) && l.contains(" rpm "))
        .filter_map(|l| l.split_whitespace().next()?.parse().ok())
        .collect();
    for (key, want) in [("damped", &want_damped), ("undamped", &want_undamped)] {
        let got: Vec<f64> = j[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["speed_rpm"].as_f64().unwrap())
            .collect();
        assert!(got.len() >= want.len(), "{key}: {got:?}");
        for (g, w) in got.iter().zip(want.iter()) {
            assert!(rel(*g, *w) < 1e-4, "{key}: {g} vs ROSS crossing {w} rpm");
            assert!(
                printed.iter().any(|p| rel(*p, *w) < 1e-4),
                "{key}: {w} rpm not printed: {text}"
            );
        }
    }
}

/// `static` on the paper preset with gravity on: the applied load and the
/// supports to ground (end bearings + the looseness support; the middle
/// bearing passes its load to the pedestal) carry g·(shaft + 2 disks +
/// pedestal), the masses computed here from the preset: steel ρ = 7810,
/// shaft d = 10 mm × 0.64 m, disks D = 80 mm, bore 10 mm, width 15 mm,
/// pedestal 1.1 kg. JSON to 1e-10 relative; the printed reactions (4
/// decimals, N) sum to it within 5 half-units.
#[test]
fn static_weight_is_g_times_mass() {
    let dir = scratch("numbers", "static");
    std::fs::create_dir_all(&dir).unwrap();
    let text = ok_stdout(&["preset", "paper"]).replace("enabled = false", "enabled = true");
    let g = 9.80665;
    assert!(text.contains(&format!("g = {g}")), "preset's g");
    let file = dir.join("paper-g.toml");
    std::fs::write(&file, &text).unwrap();
    let file = file.to_string_lossy().into_owned();
    let rho = 7810.0;
    let shaft = rho * PI * 0.010f64.powi(2) / 4.0 * 0.64;
    let disk = rho * PI * (0.080f64.powi(2) - 0.010f64.powi(2)) / 4.0 * 0.015;
    let weight = g * (shaft + 2.0 * disk + 1.1);
    let j = json(&["static", &file, "--json"]);
    let load = j["total_load_n"][1].as_f64().unwrap();
    assert!(rel(load, -weight) < 1e-12, "load {load} vs −{weight}");
    let reactions = j["reactions"].as_array().unwrap();
    let ground: f64 = reactions
        .iter()
        .filter(|r| r["to_ground"].as_bool().unwrap())
        .map(|r| r["fy_n"].as_f64().unwrap())
        .sum();
    assert!(
        rel(ground, -weight) < 1e-10,
        "Σ F_y to ground {ground} vs −{weight}"
    );
    let out = ok_stdout(&["static", &file]);
    let mut printed = 0.0;
    let mut n = 0;
    for r in reactions
        .iter()
        .filter(|r| r["to_ground"].as_bool().unwrap())
    {
        let name = r["name"].as_str().unwrap();
        let line = out
            .lines()
            .find(|l| l.trim_start().starts_with(name))
            .unwrap_or_else(|| panic!("{name} not printed: {out}"));
        let fy: f64 = line
            .split("Fy =")
            .nth(1)
            .and_then(|s| s.split_whitespace().next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("no Fy in {line:?}"));
        printed += fy;
        n += 1;
    }
    assert!(n >= 3, "{out}");
    assert!(
        (printed + weight).abs() < 5e-5 * n as f64,
        "printed Σ F_y {printed} vs −{weight}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `unbalance paper --speeds 1000:8000:250 --nodes 2,4`: every CSV amplitude
/// and lag equals `rotordyn_linear::unbalance_response` on the same model
/// (1e-12 relative; the CSV prints 17 digits) and a dense complex solve of
/// [K − Ω²M + iΩ(C + ΩG)] q̂ = Ω² Û written here (F̂_x = UΩ²e^{iφ},
/// F̂_y = −iUΩ²e^{iφ}, K with the closed looseness tangent kf3 on node6.y;
/// 1e-9 relative: the solves differ in pivoting and rounding only).
#[test]
fn unbalance_csv_is_the_harmonic_solve() {
    use faer::linalg::solvers::Solve;
    use faer::{c64, Mat};
    let dir = scratch("numbers", "unbalance");
    let out = dir.to_string_lossy().into_owned();
    ok_stdout(&[
        "unbalance",
        "paper",
        "--speeds",
        "1000:8000:250",
        "--nodes",
        "2,4",
        "--out",
        &out,
    ]);
    let mut rd = csv::Reader::from_path(dir.join("unbalance.csv")).unwrap();
    let hdr = rd.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = rd.records().map(Result::unwrap).collect();
    let speeds_rpm: Vec<f64> = (0..=28).map(|i| 1000.0 + 250.0 * i as f64).collect();
    assert_eq!(rows.len(), speeds_rpm.len());

    let model = rotordyn_model::presets::get("paper").unwrap();
    let sys = rotordyn_fe::assemble(&model).unwrap();
    let speeds: Vec<f64> = speeds_rpm.iter().map(|n| n * PI / 30.0).collect();
    let lib = rotordyn_linear::unbalance_response(
        &sys,
        &speeds,
        &[2, 4],
        rotordyn_fe::Linearization::Closed,
    )
    .unwrap();
    let n = sys.dofs.len();
    let p6 = sys.dofs.index_by_name("node6.y").unwrap();
    let kf3 = 1e9;
    let mut worst_direct: f64 = 0.0;
    for (k, (row, &w)) in rows.iter().zip(&speeds).enumerate() {
        assert!((row[0].parse::<f64>().unwrap() - speeds_rpm[k]).abs() < 1e-9);
        let d = Mat::<c64>::from_fn(n, n, |i, j| {
            let kk = sys.k[(i, j)] + if i == p6 && j == p6 { kf3 } else { 0.0 };
            c64::new(
                kk - w * w * sys.m[(i, j)],
                w * (sys.c[(i, j)] + w * sys.g[(i, j)]),
            )
        });
        let mut f = Mat::<c64>::zeros(n, 1);
        for u in &sys.unbalance {
            let a = u.magnitude_kg_m * w * w;
            let e = c64::new(u.phase_rad.cos(), u.phase_rad.sin());
            f[(u.dof_x, 0)] += e * a;
            f[(u.dof_y, 0)] += e * c64::new(0.0, -a);
        }
        let q = d.partial_piv_lu().solve(&f);
        for (ni, node) in [2usize, 4].iter().enumerate() {
            for (dir_i, dir) in ["x", "y"].iter().enumerate() {
                let name = format!("node{node}.{dir}");
                let col = |s: &str| -> f64 {
                    let h = format!("{name} {s}");
                    row[hdr
                        .iter()
                        .position(|c| c == h)
                        .unwrap_or_else(|| panic!("{h}"))]
                    .parse()
                    .unwrap()
                };
                let (amp, lag) = (col("amp [m]"), col("lag [deg]"));
                let nr = &lib.nodes[ni];
                let (l_amp, l_lag) = if dir_i == 0 {
                    (nr.amplitude_x_m[k], nr.phase_lag_x_deg[k])
                } else {
                    (nr.amplitude_y_m[k], nr.phase_lag_y_deg[k])
                };
                assert!(
                    rel(amp, l_amp) < 1e-12,
                    "{name} {}: {amp} vs {l_amp}",
                    speeds_rpm[k]
                );
                assert!((lag - l_lag).abs() < 1e-9, "{name}: lag {lag} vs {l_lag}");
                let z = q[(sys.dofs.index_by_name(&name).unwrap(), 0)];
                let e = rel(amp, z.norm());
                worst_direct = worst_direct.max(e);
                assert!(
                    e < 1e-9,
                    "{name} {} rpm: CSV {amp} vs direct {}",
                    speeds_rpm[k],
                    z.norm()
                );
                // lag_x = −arg X̂, lag_y = −arg(iŶ) (harmonic.rs phase convention)
                let zz = if dir_i == 0 {
                    z
                } else {
                    c64::new(0.0, 1.0) * z
                };
                let want_lag = (-zz.im.atan2(zz.re)).to_degrees().rem_euclid(360.0);
                let dl = (lag - want_lag).rem_euclid(360.0);
                assert!(
                    dl.min(360.0 - dl) < 1e-6,
                    "{name}: lag {lag} vs direct {want_lag}"
                );
            }
        }
    }
    println!(
        "unbalance CSV vs direct solve: worst relative amplitude difference {worst_direct:.2e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 19: the speeds a person wrote come back as written — `0:0.5:0.1`
/// gives 0.1, 0.2, 0.3 (not 0.30000000000000004, accumulated steps) in
/// plain decimals (not `3e-1`), and a frequency reads `75.03…`, not
/// `7.503…e1`; every cell still reads back to the double it was.
#[test]
fn csv_numbers_are_the_decimals_a_person_wrote() {
    let out = std::env::temp_dir().join(format!("rotordyn-csv-numbers-{}", std::process::id()));
    let o = rotordyn(&[
        "campbell",
        "paper",
        "--speeds",
        "0:0.5:0.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("campbell.csv")).unwrap();
    let speeds: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(speeds, ["0", "0.1", "0.2", "0.3", "0.4", "0.5"]);
    let f0 = csv.lines().nth(1).unwrap().split(',').nth(1).unwrap();
    assert!(f0.starts_with("75.0") && !f0.contains('e'), "{f0}");
    // the modal table prints no negative zero
    let m = rotordyn(&["modal", "paper", "--speed", "0"]);
    let text = String::from_utf8_lossy(&m.stdout);
    assert!(
        !text.contains("-0.0000 ") && !text.contains(" -0.000\n"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&out);
}
