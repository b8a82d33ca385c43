//! `start = "state"` (issue 16 item 5): a run started from given values or
//! from an earlier run's `end_state.json`.
//!
//! References: the linear rotor's periodic orbit is its harmonic response
//! q(t) = Re(Q e^{iΩt}) (rotordyn-linear's dense complex solve of
//! (K − Ω²M + iΩ(C + ΩG)) Q = F); a run started on it has no transient up
//! to Newmark's O((ωΔt)²) error, checked by its rate (halving Δt divides the
//! deviation by ≈ 4), while a rest start deviates by the orbit's size. A
//! resumed run is compared with one longer run over the overlap.

use rotordyn_study::{Case, CaseConfig, EndState, LoadedModel, RunOverrides, VerdictChecks};

/// The paper rotor with its faults off (a linear system), its `start`
/// replaced by `start`, and `extra` appended (TOML).
fn linear_paper(start: &str, extra: &str) -> String {
    let text = LoadedModel::preset("paper").unwrap().text;
    assert!(text.contains("\nstart = \"rest\"\n"));
    let text = text.replacen(
        "\nstart = \"rest\"\n",
        &format!("\nstart = \"{start}\"\n"),
        1,
    );
    format!("{text}\n{extra}")
}

fn case(text: &str, name: &str, revs: usize, steps: usize) -> Case {
    let lm = LoadedModel::from_toml(text, name).unwrap();
    let config = CaseConfig {
        overrides: RunOverrides {
            revs: Some(revs),
            discard: Some(0),
            steps_per_rev: Some(steps),
            ..RunOverrides::default()
        },
        no_faults: true,
        ..CaseConfig::default()
    };
    Case::configure(lm, &config).unwrap()
}

/// Largest deviation of `node4.y` from the harmonic response over a run
/// of 10 revolutions from `start` (with `values` for a state start),
/// relative to the orbit's amplitude |Q_y|.
fn deviation_from_orbit(start: &str, steps: usize) -> f64 {
    let probe = case(&linear_paper("rest", ""), "orbit", 1, 64);
    let sys = probe.system();
    let omega = probe.speed_rpm() * std::f64::consts::PI / 30.0;
    let lin = rotordyn_fe::linearization_of(probe.model());
    let q = rotordyn_linear::harmonic_response(sys, omega, lin).unwrap();
    let mut values = String::from("[integrator.start_values]\n");
    for (i, z) in q.iter().enumerate() {
        // d/dt Re(Q e^{iΩt}) at t = 0 = −Ω Im Q
        values += &format!(
            "\"{}\" = [{:e}, {:e}]\n",
            sys.dofs.name(i),
            z.re,
            -omega * z.im
        );
    }
    let extra = if start == "state" {
        values
    } else {
        String::new()
    };
    let c = case(&linear_paper(start, &extra), "orbit", 10, steps);
    let run = c.run(&VerdictChecks::default()).unwrap();
    let iy = sys.dofs.index_by_name("node4.y").unwrap();
    let y = run.probe("node4.y").unwrap();
    let amp = q[iy].norm();
    run.time()
        .iter()
        .zip(y)
        .map(|(&t, &y)| {
            let exact = q[iy].re * (omega * t).cos() - q[iy].im * (omega * t).sin();
            (y - exact).abs() / amp
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_linear_rotor_started_on_its_orbit_has_no_transient() {
    let d256 = deviation_from_orbit("state", 256);
    let d512 = deviation_from_orbit("state", 512);
    let rest = deviation_from_orbit("rest", 256);
    eprintln!("orbit start: {d256:.3e} (256 steps), {d512:.3e} (512); rest start: {rest:.3e}");
    // Newmark's phase error on the forced orbit is (ΩΔt)²/12 ≈ 5.0e-5 at
    // 256 steps per revolution (measured 8.8e-5, the modes' share added)
    assert!(d256 < 3e-4, "{d256}");
    // second order: the deviation is the integrator's, not a transient
    let rate = d256 / d512;
    assert!(
        (3.5..4.5).contains(&rate),
        "Δt halved: deviation ratio {rate}"
    );
    // a rest start is off by the orbit's size at first (measured 0.59)
    assert!(rest > 0.3, "{rest}");
}

#[test]
fn a_run_resumed_from_its_end_state_continues_one_longer_run() {
    let dir = std::env::temp_dir().join(format!("rotordyn-start-state-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let checks = VerdictChecks::default();
    let first = case(&linear_paper("rest", ""), "first", 6, 256);
    let r1 = first.run(&checks).unwrap();
    let end = EndState::of(
        first.model(),
        first.system(),
        &r1.outcome.response,
        first.speed_rpm(),
    );
    rotordyn_io::write_json(&dir.join("end_state.json"), &end).unwrap();
    // the model file next to the state file, which it names relatively
    let model_path = dir.join("resume.toml");
    let text = linear_paper("state", "").replacen(
        "\nstart = \"state\"\n",
        "\nstart = \"state\"\nstart_file = \"end_state.json\"\n",
        1,
    );
    std::fs::write(&model_path, &text).unwrap();
    let config = CaseConfig {
        overrides: RunOverrides {
            revs: Some(4),
            discard: Some(0),
            steps_per_rev: Some(256),
            ..RunOverrides::default()
        },
        no_faults: true,
        ..CaseConfig::default()
    };
    let lm = LoadedModel::from_file(model_path.to_str().unwrap()).unwrap();
    let resumed = Case::configure(lm, &config).unwrap().run(&checks).unwrap();
    let long = case(&linear_paper("rest", ""), "long", 10, 256)
        .run(&checks)
        .unwrap();
    let (tr, yr) = (resumed.time(), resumed.probe("node4.y").unwrap());
    let (tl, yl) = (long.time(), long.probe("node4.y").unwrap());
    // the long run's samples from the end of the first run on
    let k0 = tl.len() - tr.len();
    assert!((tl[k0] - tr[0]).abs() < 1e-12, "{} vs {}", tl[k0], tr[0]);
    let scale = yl.iter().fold(0.0_f64, |m, y| m.max(y.abs()));
    let worst = yr
        .iter()
        .zip(&yl[k0..])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("resumed vs one run: {:.3e} of {scale:.3e}", worst);
    // measured 1e-18 of 2e-4: rounding (the grid is t₀ + kΔt, not (N + k)Δt)
    assert!(worst <= 1e-12 * scale, "{worst} of {scale}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_state_file_of_another_system_or_bad_values_are_refused() {
    let dir = std::env::temp_dir().join(format!("rotordyn-start-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let first = case(&linear_paper("rest", ""), "first", 1, 64);
    let r1 = first.run(&VerdictChecks::default()).unwrap();
    let mut end = EndState::of(
        first.model(),
        first.system(),
        &r1.outcome.response,
        first.speed_rpm(),
    );
    // a state of the model with its faults (another system hash)
    end.system_hash = LoadedModel::preset("paper")
        .unwrap()
        .model
        .system_hash()
        .unwrap();
    let file = dir.join("other.json");
    rotordyn_io::write_json(&file, &end).unwrap();
    let text = linear_paper("state", "").replacen(
        "\nstart = \"state\"\n",
        &format!(
            "\nstart = \"state\"\nstart_file = {:?}\n",
            file.to_str().unwrap()
        ),
        1,
    );
    let e = case(&text, "resume.toml", 1, 64)
        .run(&VerdictChecks::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("other.json") && e.contains("another rotor-bearing system"),
        "{e}"
    );
    // a DOF that does not exist, a value that is not finite: line and field
    let e = LoadedModel::from_toml(
        &linear_paper(
            "state",
            "[integrator.start_values]\n\"node9.x\" = [1e-6, 0.0]\n",
        ),
        "bad.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("bad.toml:") && e.contains("integrator.start_values.node9.x"),
        "{e}"
    );
    assert!(e.contains("no such DOF"), "{e}");
    let e = LoadedModel::from_toml(
        &linear_paper(
            "state",
            "[integrator.start_values]\n\"node2.x\" = [1e-6, inf]\n",
        ),
        "bad.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("node2.x[1]") && e.contains("must be finite"),
        "{e}"
    );
    // `state` without a state, or values with another start
    let e = LoadedModel::from_toml(&linear_paper("state", ""), "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("integrator.start") && e.contains("start_file"),
        "{e}"
    );
    let e = LoadedModel::from_toml(
        &linear_paper(
            "rest",
            "[integrator.start_values]\n\"node2.x\" = [1e-6, 0.0]\n",
        ),
        "bad.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("needs `start = \"state\"`"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn absent_start_keys_leave_the_model_and_its_hash_as_before() {
    // the preset's text parses to a model whose canonical TOML has no new
    // key, so its hash is that of the text without them
    let m = LoadedModel::preset("paper").unwrap().model;
    let canon = m.to_toml_string().unwrap();
    for key in ["start_file", "start_values", "rest_capture"] {
        assert!(!canon.contains(key), "{key} in\n{canon}");
    }
}
