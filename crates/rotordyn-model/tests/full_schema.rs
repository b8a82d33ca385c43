//! A model using every schema feature parses, validates, round-trips and
//! resolves its derived values; unknown keys are rejected in every table,
//! including the tagged pedestal support.

use rotordyn_model::*;

const FULL: &str = r#"
title = "everything"
linearization = "open"

[operating]
speed_rpm = 3000

[gravity]
enabled = true

[[materials]]
name = "steel"
E = 2.11e11
rho = 7810.0
G = 8.115384615384615e10

[[materials]]
name = "alu"
E = 7e10
rho = 2700.0
nu = 0.33

[shaft]
material = "steel"
theory = "rayleigh"
shear_coefficient = 0.9
gyroscopic = false

[[shaft.sections]]
length = 0.2
outer_diameter = 0.05
inner_diameter = 0.02
elements = 2

[[shaft.sections]]
length = 0.3
outer_diameter = 0.04
elements = 3
material = "alu"

[[disks]]
node = 3
m = 2.0
Id = 0.01
Ip = 0.02
outer_diameter = 0.3
unbalance = 1e-4
unbalance_phase_deg = 90

[[disks]]
z = 0.4
material = "alu"
width = 0.02
bore = 0.04
outer_diameter = 0.2

[[point_masses]]
z = 0.0
m = 0.5

[[bearings]]
name = "tab"
z = 0.0
speeds_rpm = [0, 1000, 5000]
kxx = [100000, 200000, 300000]
kyy = 2e5
kxy = [0.0, 1e4, 2e4]
cxx = 100
cyy = 100
pedestal = "p"

[[bearings]]
node = 6
kxx = 1e6
kyy = 2e6
cxy = -5.0

[[pedestals]]
name = "p"
directions = ["x", "y"]
mass = 3.0
c_f = 10.0
[pedestals.support]
law = "linear"
k = 1e8

[[unbalance]]
node = 5
magnitude = 2e-5
phase_deg = -45

[[faults.rub]]
z = 0.2
clearance = 1e-4
normal = "hertz"
hertz_formula = "eq4"
E1 = 2.07e11
nu1 = 0.3
E2 = 2.15e11
nu2 = 0.3
rho2 = 0.2
friction_coefficient = 0.1
friction = "eq8"

[integrator]
scheme = "hht"
alpha = -0.05
steps_per_rev = 512
revs = 50
discard_revs = 20
start = "linear-steady"
event_location = false

[output]
probes = ["node3.x", "y6", "7.x", "node7.y"]
"#;

#[test]
fn full_model_parses_and_round_trips() {
    let m = Model::from_toml_str(FULL, "full.toml").unwrap();
    assert_eq!(m.n_shaft_nodes(), 6);
    assert_eq!(m.pedestal_node(0), 7);
    assert_eq!(m.linearization, LinearizationChoice::Open);
    assert_eq!(m.integrator.gamma(), 0.55);
    assert!((m.integrator.beta() - 1.05f64.powi(2) / 4.0).abs() < 1e-15);
    // ν from G: E/(2G) − 1 = 0.3
    assert!((m.materials[0].poisson() - 0.3).abs() < 1e-12);
    // rub at z = 0.2 (node 3) takes the inertia-form disk's outer radius
    assert_eq!(m.rub_contact_radius(0, 3), Some(0.15));
    // Eq. 4 by hand (MODEL.md §4), ρ1 = 0.15 m (disk radius), ρ2 = 0.2 m:
    //   S = (1 − 0.3²)/2.07e11 + (1 − 0.3²)/2.15e11
    //     = 4.39613527e-12 + 4.23255814e-12 = 8.62869341e-12 m²/N
    //   1/ρ1 − 1/ρ2 = 6.6666667 − 5 = 5/3 m⁻¹
    //   9/16·S²·5/3 = 15/16 · 7.44543e-23 = 6.98009530e-23
    //   a = 0.8·∛(6.98009530e-23) = 0.8 · 4.11737526e-8 = 3.29390021e-8 m
    // nine digits written → rel 1e-8.
    let a = m.rub_hertz_a(0, 3).unwrap();
    assert!((a / 3.29390021e-8 - 1.0).abs() < 1e-8, "a = {a}");
    let (dm, _, _) = m.disk_inertia(1).unwrap();
    let w = 2700.0 * std::f64::consts::PI * (0.2f64.powi(2) - 0.04f64.powi(2)) / 4.0 * 0.02;
    assert!((dm / w - 1.0).abs() < 1e-14);
    let canon = m.to_toml_string().unwrap();
    let back = Model::from_toml_str(&canon, "canon.toml").unwrap();
    assert_eq!(back, m);
    // overrides inside tables and arrays
    let o = apply_overrides(
        FULL,
        "full.toml",
        &[
            ("bearings[0].kxx[1]", 2.5e5),
            ("pedestals[0].support.k", 2e8),
        ],
    )
    .unwrap();
    assert_eq!(
        o.bearings[0].kxx,
        Some(Coefficient::Table(vec![1e5, 2.5e5, 3e5]))
    );
}

#[test]
fn unknown_keys_rejected_everywhere() {
    for (anchor, extra) in [
        ("[operating]\n", "sped = 1\n"),
        ("[gravity]\n", "gg = 1\n"),
        ("[shaft]\n", "theroy = \"x\"\n"),
        ("law = \"linear\"\n", "kk = 1\n"),
        ("[integrator]\n", "step = 1\n"),
        ("[output]\n", "probe = []\n"),
        ("[[unbalance]]\n", "mag = 1\n"),
    ] {
        let text = FULL.replacen(anchor, &format!("{anchor}{extra}"), 1);
        let e = Model::from_toml_str(&text, "full.toml")
            .unwrap_err()
            .to_string();
        let key = extra.split(' ').next().unwrap();
        assert!(
            e.contains(&format!("unknown field `{key}`")),
            "{anchor}: {e}"
        );
        assert!(e.starts_with("full.toml:"), "{e}");
    }
    let e = Model::from_toml_str(&format!("top = 1\n{FULL}"), "full.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown field `top`"), "{e}");
}

#[test]
fn tabulated_table_length_and_order_checked() {
    let t = FULL.replace("kxx = [100000, 200000, 300000]", "kxx = [1e5, 2e5]");
    let e = Model::from_toml_str(&t, "f.toml").unwrap_err().to_string();
    assert!(
        e.contains("bearings[0].kxx = [2 values]: must have one value per speed in speeds_rpm (3)"),
        "{e}"
    );
    let t = FULL.replace(
        "speeds_rpm = [0, 1000, 5000]",
        "speeds_rpm = [0, 5000, 1000]",
    );
    let e = Model::from_toml_str(&t, "f.toml").unwrap_err().to_string();
    assert!(
        e.contains("bearings[0].speeds_rpm[2] = 1000: speeds must be strictly increasing"),
        "{e}"
    );
}
