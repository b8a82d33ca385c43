//! Import of hand-written ROSS-format snippets: the mapping rules against
//! closed forms (assembled with rotordyn-fe), and the refusals' messages.
//!
//! The snippets follow the format ROSS 2.3.0's `Rotor.save` writes (see
//! `src/read.rs`), written by hand for these tests.

use rotordyn_fe::{assemble, Direction};
use rotordyn_ross::{import_str, ImportOptions, RossError};
use std::f64::consts::PI;

const STEEL: &str = r#"name = "Steel"
rho = 7810.0
E = 211000000000.0
G_s = 81200000000.0
"#;

/// A uniform shaft element table `ShaftElement_s{n}` with steel.
fn shaft(n: usize, l: f64, id: f64, od: f64, extra: &str) -> String {
    format!(
        "[\"ShaftElement_s{n}\"]\nL = {l:?}\nidl = {id:?}\nodl = {od:?}\nidr = {id:?}\nodr = {od:?}\n\
         n = {n}\naxial_force = 0\ntorque = 0\nshear_effects = true\nrotary_inertia = true\n\
         gyroscopic = true\nshear_method_calc = \"cowper\"\ntag = \"s{n}\"\nalpha = 0.0\nbeta = 0.0\n{extra}\
         [\"ShaftElement_s{n}\".material]\n{STEEL}\n"
    )
}

/// A bearing at station `n` with the given coefficient lines.
fn bearing(tag: &str, n: usize, lines: &str) -> String {
    format!("[\"BearingElement_{tag}\"]\nn = {n}\ntag = \"{tag}\"\n{lines}\n")
}

/// Two elements (0.3 m, d = 50 mm solid; 0.2 m, 60/20 mm hollow), a disk at
/// station 1, bearings at 0 and 2, a point mass at 2.
fn rotor() -> String {
    let mut s = String::from("ross_version = \"2.3.0\"\n\n[parameters]\n\n");
    s += &shaft(0, 0.3, 0.0, 0.05, "");
    s += &shaft(1, 0.2, 0.02, 0.06, "");
    s += "[\"DiskElement_d0\"]\nn = 1\nm = 32.5\nId = 0.178\nIp = 0.329\ntag = \"d0\"\nscale_factor = 1.0\ncolor = \"Firebrick\"\n\n";
    s += &bearing(
        "b0",
        0,
        "kxx = [1e6]\nkyy = [8e5]\nkxy = [2e4]\nkyx = [-3e4]\ncxx = [100.0]\ncyy = [200.0]\ncxy = [5.0]\ncyx = [-7.0]\nkzz = [0]\nczz = [0]\nmxx = [0]\nmxy = [0]\nmyx = [0]\nmyy = [0]\nmzz = [0]",
    );
    s += &bearing("b1", 2, "kxx = [1e6]\nkyy = [1e6]\ncxx = [0]\ncyy = [0]");
    s += "[\"PointMass_p0\"]\nn = 2\nm = 2.5\nmx = 2.5\nmy = 2.5\nmz = 2.5\ntag = \"p0\"\n";
    s
}

fn import(text: &str) -> Result<rotordyn_ross::Imported, RossError> {
    import_str(text, "rotor.toml", &ImportOptions::default())
}

fn err(text: &str) -> String {
    match import(text) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

/// Unit vector of direction `d` at every shaft node (a rigid translation).
fn translation(sys: &rotordyn_fe::RotorSystem, d: Direction) -> Vec<f64> {
    let mut v = vec![0.0; sys.n_dofs()];
    for n in sys.dofs.nodes() {
        if let Some(i) = sys.dofs.index(n, d) {
            v[i] = 1.0;
        }
    }
    v
}

fn quad(a: &faer::Mat<f64>, u: &[f64], v: &[f64]) -> f64 {
    let mut s = 0.0;
    for i in 0..u.len() {
        for j in 0..v.len() {
            s += u[i] * a[(i, j)] * v[j];
        }
    }
    s
}

/// Source: rigid-body kinetic energy. A rigid x-translation q = 1 (all x
/// DOFs) gives qᵀMq = total mass = Σ ρ·A·L + m_disk + m_point (the
/// consistent beam mass is exact for rigid motion). Tolerance 1e-13
/// relative: a few dozen rounded products.
#[test]
fn total_mass_is_rho_a_l_plus_disk_plus_point_mass() {
    let imported = import(&rotor()).unwrap();
    // the one approximation: a ROSS point mass is meant as a node of its own
    assert_eq!(imported.warnings.len(), 1, "{:?}", imported.warnings);
    assert_eq!(imported.warnings[0].element, "\"PointMass_p0\"");
    let sys = assemble(&imported.model).unwrap();
    let rho = 7810.0;
    let a0 = PI * 0.05f64.powi(2) / 4.0;
    let a1 = PI * (0.06f64.powi(2) - 0.02f64.powi(2)) / 4.0;
    let expected = rho * (a0 * 0.3 + a1 * 0.2) + 32.5 + 2.5;
    for d in [Direction::X, Direction::Y] {
        let q = translation(&sys, d);
        let m = quad(&sys.m, &q, &q);
        assert!(
            ((m - expected) / expected).abs() < 1e-13,
            "{d:?}: {m} vs {expected}"
        );
    }
}

/// Source: the bearing law f = −K q with K = [[kxx, kxy], [kyx, kyy]]
/// (ROSS `BearingElement.K`, rotordyn `[[bearings]]`). A rigid translation
/// does not strain the shaft, so e_aᵀ K e_b sums the bearings' k_ab; the
/// same for C. Tolerance 1e-9 relative to the largest entry: the shaft's
/// EI/L³ ~ 1e8 cancels in the sum.
#[test]
fn bearing_coefficients_keep_their_signs_and_indices() {
    let sys = assemble(&import(&rotor()).unwrap().model).unwrap();
    let (x, y) = (
        translation(&sys, Direction::X),
        translation(&sys, Direction::Y),
    );
    let cases = [
        (&sys.k, &x, &x, 2e6),
        (&sys.k, &y, &y, 1.8e6),
        (&sys.k, &x, &y, 2e4),  // row x, column y: kxy
        (&sys.k, &y, &x, -3e4), // row y, column x: kyx
        (&sys.c, &x, &x, 100.0),
        (&sys.c, &y, &y, 200.0),
        (&sys.c, &x, &y, 5.0),
        (&sys.c, &y, &x, -7.0),
    ];
    for (i, (a, u, v, want)) in cases.iter().enumerate() {
        let got = quad(a, u, v);
        assert!(
            (got - want).abs() <= 1e-9 * 2e6,
            "case {i}: {got} vs {want}"
        );
    }
}

/// Source: ROSS numbers stations from 0, rotordyn nodes from 1; the disk's
/// m, Id, Ip are copied: the same rotor with the disk's data replaced by
/// (1e-6 kg, 0, 0) differs by m on node 2's x, Id on its rx and Ip in G
/// between its rx and ry (G's disk block ±Ip), and nowhere else. Tolerance
/// 1e-12 relative.
#[test]
fn disk_sits_on_node_n_plus_one_with_its_inertias() {
    let with = assemble(&import(&rotor()).unwrap().model).unwrap();
    let text = rotor().replace(
        "m = 32.5\nId = 0.178\nIp = 0.329",
        "m = 1e-6\nId = 0.0\nIp = 0.0",
    );
    let without = assemble(&import(&text).unwrap().model).unwrap();
    let x = with.dofs.index(2, Direction::X).unwrap();
    let y = with.dofs.index(2, Direction::Y).unwrap();
    let r = with.dofs.index(2, Direction::Rx).unwrap();
    let s = with.dofs.index(2, Direction::Ry).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    for i in 0..with.n_dofs() {
        for j in 0..with.n_dofs() {
            let dm = with.m[(i, j)] - without.m[(i, j)];
            let dg = with.g[(i, j)] - without.g[(i, j)];
            let want_m = if i == j && (i == x || i == y) {
                32.5 - 1e-6
            } else if i == j && (i == r || i == s) {
                0.178
            } else {
                0.0
            };
            let want_g = if (i, j) == (r, s) || (i, j) == (s, r) {
                0.329
            } else {
                0.0
            };
            assert!(
                close(dm, want_m),
                "M[{i},{j}] changed by {dm}, expected {want_m}"
            );
            assert!(
                close(dg.abs(), want_g),
                "G[{i},{j}] changed by {dg}, expected ±{want_g}"
            );
        }
    }
}

/// Source: ROSS's material is (E, G_s): ν = E/(2G) − 1 (ROSS `Material`).
/// The model keeps G and derives the same ν. Tolerance: exact (the same
/// expression).
#[test]
fn material_keeps_g_and_poisson_is_e_over_2g_minus_1() {
    let m = import(&rotor()).unwrap().model;
    assert_eq!(m.materials.len(), 1);
    let mat = &m.materials[0];
    assert_eq!(mat.shear_modulus(), 81.2e9);
    assert_eq!(mat.poisson(), 211e9 / (2.0 * 81.2e9) - 1.0);
}

/// Source: ROSS's Hutchinson formula (shaft_element.py) for a solid
/// section, κ = 6(1+ν)/(7+12ν+4ν²), which is not rotordyn's "hutchinson"
/// (6(1+ν)²/(7+12ν+4ν²)): the value is written as a number, with a
/// warning. Tolerance 1e-15 relative (one division apart).
#[test]
fn ross_hutchinson_becomes_its_kappa_value() {
    let mut text = String::from("ross_version = \"2.3.0\"\n");
    text += &shaft(0, 0.5, 0.0, 0.05, "").replace("\"cowper\"", "\"hutchinson\"");
    let imported = import(&text).unwrap();
    let nu = 211e9 / (2.0 * 81.2e9) - 1.0;
    let want = 6.0 * (1.0 + nu) / (7.0 + 12.0 * nu + 4.0 * nu * nu);
    match imported.model.shaft.shear_coefficient {
        rotordyn_model::ShearCoefficient::Value(k) => {
            assert!(((k - want) / want).abs() < 1e-15, "{k} vs {want}")
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(imported.warnings.len(), 1);
    assert!(imported.warnings[0].message.contains("Hutchinson"));
}

/// Source: ROSS's switches (shear_effects, rotary_inertia, gyroscopic) and
/// the beam theories they mean (Friswell Ch. 5): each of the 8 cases keeps
/// its rotary inertia and gyroscopic terms, and shear exactly when
/// shear_effects.
#[test]
fn element_flags_map_to_theory_rotary_inertia_and_gyroscopic() {
    for shear in [true, false] {
        for rot in [true, false] {
            for gyro in [true, false] {
                let text = format!("ross_version = \"2.3.0\"\n{}", shaft(0, 0.5, 0.0, 0.05, ""))
                    .replace("shear_effects = true", &format!("shear_effects = {shear}"))
                    .replace("rotary_inertia = true", &format!("rotary_inertia = {rot}"))
                    .replace("gyroscopic = true", &format!("gyroscopic = {gyro}"));
                let s = import(&text).unwrap().model.shaft;
                assert_eq!(s.has_rotary_inertia(), rot, "{shear} {rot} {gyro}");
                assert_eq!(s.has_gyroscopic(), gyro, "{shear} {rot} {gyro}");
                assert_eq!(
                    s.theory == rotordyn_model::ElementTheory::Timoshenko,
                    shear,
                    "{shear} {rot} {gyro}"
                );
            }
        }
    }
}

/// Source: rad/s → rpm is ×60/(2π); at a table speed the tabulated bearing
/// gives the table value (rotordyn interpolates linearly, ROSS's 2-point
/// interpolation is linear too). Tolerance 1e-12 relative (the rpm ↔ rad/s
/// round trip moves the speed by an ulp). Constant columns stay constants;
/// the interpolation difference is warned about.
#[test]
fn speed_dependent_bearing_becomes_a_table_in_rpm() {
    let mut text = String::from("ross_version = \"2.3.0\"\n");
    text += &shaft(0, 0.5, 0.0, 0.05, "");
    text += &bearing(
        "s",
        0,
        "frequency = [100.0, 300.0]\nkxx = [1e6, 2e6]\nkyy = [1e6, 1e6]\nkxy = [0, 5e4]\ncxx = [10.0, 30.0]\ncyy = [10.0, 10.0]",
    );
    text += &bearing("g", 1, "kxx = [1e6]\nkyy = [1e6]");
    let imported = import(&text).unwrap();
    let b = &imported.model.bearings[0];
    assert_eq!(b.name.as_deref(), Some("s"), "bearings in station order");
    let rpm = b.speeds_rpm.as_ref().unwrap();
    assert!((rpm[0] - 100.0 * 60.0 / (2.0 * PI)).abs() < 1e-12 * rpm[0]);
    assert_eq!(b.kyy, Some(rotordyn_model::Coefficient::Value(1e6)));
    assert_eq!(imported.warnings.len(), 1);
    assert!(imported.warnings[0].message.contains("straight line"));
    let sys = assemble(&imported.model).unwrap();
    let t = &sys.tabulated[0];
    for (w, kxx, kxy, cxx) in [
        (100.0, 1e6, 0.0, 10.0),
        (300.0, 2e6, 5e4, 30.0),
        (200.0, 1.5e6, 2.5e4, 20.0),
    ] {
        let k = t.k_at(w);
        let c = t.c_at(w);
        assert!((k[0] - kxx).abs() < 1e-12 * kxx, "{w}: {k:?}");
        assert!((k[1] - kxy).abs() < 1e-12 * 5e4, "{w}: {k:?}");
        assert!((c[0] - cxx).abs() < 1e-12 * cxx, "{w}: {c:?}");
    }
}

/// Source: `Model::to_toml_string` / `Model::from_toml_str` (rotordyn's
/// reader): the written file, header comments included, reads back to the
/// same model.
#[test]
fn written_model_file_reads_back_equal() {
    let imported = import(&rotor()).unwrap();
    let text = rotordyn_ross::model_file_text(&imported, "rotor.toml").unwrap();
    let back = rotordyn_model::Model::from_toml_str(&text, "out.toml").unwrap();
    assert_eq!(back, imported.model);
}

/// Export then import: every shaft element, disk (geometry → inertia),
/// bearing and point mass survives, so the assembled matrices are equal.
/// Source: the preset `paper-ross` assembled directly. Tolerance 1e-14
/// relative to the largest entry (the geometry disk's m, Id, Ip computed
/// once in each path, the same expression).
#[test]
fn export_then_import_assembles_the_same_matrices() {
    let mut model = rotordyn_model::presets::get("paper-ross").unwrap();
    model.point_masses.push(rotordyn_model::PointMass {
        name: None,
        z: Some(0.32),
        node: None,
        m: 0.7,
    });
    let exported = rotordyn_ross::export_model(&model).unwrap();
    assert_eq!(exported.warnings.len(), 1, "{:?}", exported.warnings); // the disks' unbalance
    let back = import(&exported.text).unwrap();
    let (a, b) = (assemble(&model).unwrap(), assemble(&back.model).unwrap());
    for (name, x, y) in [
        ("M", &a.m, &b.m),
        ("K", &a.k, &b.k),
        ("C", &a.c, &b.c),
        ("G", &a.g, &b.g),
    ] {
        let scale = (0..x.nrows())
            .flat_map(|i| (0..x.ncols()).map(move |j| (i, j)))
            .map(|(i, j)| x[(i, j)].abs())
            .fold(0.0, f64::max);
        for i in 0..x.nrows() {
            for j in 0..x.ncols() {
                assert!(
                    (x[(i, j)] - y[(i, j)]).abs() <= 1e-14 * scale,
                    "{name}[{i},{j}]: {} vs {}",
                    x[(i, j)],
                    y[(i, j)]
                );
            }
        }
    }
}

// ---- refusals: each names the file, the element and the field ----

#[test]
fn tapered_element_is_refused() {
    let text = rotor().replace("odr = 0.06", "odr = 0.07");
    let e = err(&text);
    assert!(
        e.starts_with("rotor.toml: \"ShaftElement_s1\".odr = 0.07: cannot convert"),
        "{e}"
    );
    assert!(e.contains("tapered"), "{e}");
}

#[test]
fn two_elements_on_one_station_are_refused() {
    let text = format!(
        "{}{}",
        rotor(),
        shaft(1, 0.2, 0.06, 0.08, "").replace("s1", "sleeve")
    );
    let e = err(&text);
    assert!(e.contains(".n = 1: cannot convert"), "{e}");
    assert!(e.contains("layers"), "{e}");
}

#[test]
fn proportional_damping_axial_force_and_torque_are_refused() {
    for (from, to, field) in [
        ("alpha = 0.0", "alpha = 8.05", "alpha = 8.05"),
        ("beta = 0.0", "beta = 1e-5", "beta = 0.00001"),
        (
            "axial_force = 0",
            "axial_force = 1000",
            "axial_force = 1000",
        ),
        ("torque = 0", "torque = 50", "torque = 50"),
    ] {
        let e = err(&rotor().replacen(from, to, 1));
        assert!(
            e.contains(&format!("\"ShaftElement_s0\".{field}: cannot convert")),
            "{e}"
        );
    }
}

#[test]
fn a_second_shaft_is_refused() {
    let text = format!(
        "ross_version = \"2.3.0\"\n{}{}",
        shaft(0, 0.3, 0.0, 0.05, ""),
        shaft(2, 0.3, 0.0, 0.05, "")
    );
    let e = err(&text);
    assert!(
        e.contains("\"ShaftElement_s2\".n = 2: cannot convert: starts a second shaft"),
        "{e}"
    );
}

#[test]
fn differing_element_flags_are_refused() {
    let text = format!(
        "ross_version = \"2.3.0\"\n{}{}",
        shaft(0, 0.3, 0.0, 0.05, ""),
        shaft(1, 0.3, 0.0, 0.05, "").replace("gyroscopic = true", "gyroscopic = false")
    );
    let e = err(&text);
    assert!(
        e.contains("\"ShaftElement_s1\".gyroscopic = false: cannot convert"),
        "{e}"
    );
    assert!(e.contains("one beam theory"), "{e}");
}

#[test]
fn bearing_mass_coefficients_and_links_are_refused() {
    let e = err(&rotor().replace("mxy = [0]", "mxy = [1.5]"));
    assert!(
        e.contains("\"BearingElement_b0\".mxy = 1.5: cannot convert"),
        "{e}"
    );
    assert!(e.contains("added-mass"), "{e}");
    let e = err(&rotor().replace(
        "[\"BearingElement_b1\"]\nn = 2",
        "[\"BearingElement_b1\"]\nn = 2\nn_link = 3",
    ));
    assert!(
        e.contains("\"BearingElement_b1\".n_link = 3: cannot convert"),
        "{e}"
    );
}

#[test]
fn off_shaft_items_and_anisotropic_point_masses_are_refused() {
    let e = err(&rotor().replace("[\"DiskElement_d0\"]\nn = 1", "[\"DiskElement_d0\"]\nn = 7"));
    assert!(
        e.contains("\"DiskElement_d0\".n = 7: cannot convert: not a shaft station (0..=2)"),
        "{e}"
    );
    let e = err(&rotor().replace("my = 2.5", "my = 3.0"));
    assert!(e.contains("\"PointMass_p0\".my = 3: cannot convert"), "{e}");
}

#[test]
fn unknown_classes_fields_and_bad_values_are_named() {
    let e = err(&format!("{}[\"CouplingElement_c\"]\nn = 1\n", rotor()));
    assert!(
        e.contains("\"CouplingElement_c\": cannot convert element class `CouplingElement`"),
        "{e}"
    );
    let e = err(&rotor().replace("L = 0.3\n", ""));
    assert_eq!(e, "rotor.toml: \"ShaftElement_s0\".L: missing (a number)");
    let e = err(&rotor().replace("L = 0.3\n", "L = \"long\"\n"));
    assert_eq!(
        e,
        "rotor.toml: \"ShaftElement_s0\".L: expected a number, found string"
    );
    let e = err(&rotor().replace("L = 0.3\n", "L = 0.3\nwobble = 1\n"));
    assert!(
        e.starts_with("rotor.toml: \"ShaftElement_s0\".wobble: unknown field"),
        "{e}"
    );
    let e = err(&rotor().replace(
        "[\"DiskElement_d0\"]\nn = 1",
        "[\"DiskElement_d0\"]\nn = 1.5",
    ));
    assert!(
        e.contains("\"DiskElement_d0\".n: = 1.5: expected a station number"),
        "{e}"
    );
    let e = err("ross_version = \"2.3.0\"\n[\"ShaftElement_s0\"\n");
    assert!(e.starts_with("rotor.toml: TOML syntax error"), "{e}");
    let e = err(&rotor().replace("kxx = [1e6]\nkyy = [1e6]", "kxx = [1e6, 2e6]\nkyy = [1e6]"));
    assert!(
        e.contains("\"BearingElement_b1\".kxx: has 2 values but the bearing has no frequency"),
        "{e}"
    );
}

#[test]
fn decreasing_frequencies_are_refused() {
    let mut text = String::from("ross_version = \"2.3.0\"\n");
    text += &shaft(0, 0.5, 0.0, 0.05, "");
    text += &bearing(
        "s",
        0,
        "frequency = [300.0, 100.0]\nkxx = [1e6, 2e6]\nkyy = [1e6, 1e6]",
    );
    let e = err(&text);
    assert!(e.contains("\"BearingElement_s\".frequency[1]: = 100: frequencies must be >= 0 and strictly increasing"), "{e}");
}

#[test]
fn a_negative_direct_stiffness_fails_rotordyn_validation_with_the_field() {
    let e = err(&rotor().replace("kxx = [1e6]\nkyy = [8e5]", "kxx = [-1e6]\nkyy = [8e5]"));
    assert!(e.contains("the converted model is invalid"), "{e}");
    assert!(e.contains("bearings[0].kxx"), "{e}");
}

/// Source: rotordyn's own Cowper formula (`rotordyn_model::derived`,
/// written from Cowper 1966) against ROSS's (`shaft_element.py`, as
/// transcribed in `rotordyn_ross::import::ross_kappa`): mapping
/// `"cowper"` to `"cowper"` is exact for hollow sections too. Swept over
/// d_i/d_o in [0, 0.95] and ν in {0.1, 0.3, 0.45}; tolerance 1e-15 relative
/// (the two group the same terms differently: a few ulps).
#[test]
fn ross_cowper_equals_rotordyn_cowper_for_hollow_sections() {
    for nu in [0.1, 0.3, 0.45] {
        for k in 0..20 {
            let (d_o, d_i) = (0.08, 0.08 * 0.05 * k as f64);
            let g = 2e11 / (2.0 * (1.0 + nu));
            let s = rotordyn_ross::read::RossShaft {
                table: "s".into(),
                n: 0,
                l: 0.1,
                idl: d_i,
                odl: d_o,
                idr: d_i,
                odr: d_o,
                axial_force: 0.0,
                torque: 0.0,
                shear_effects: true,
                rotary_inertia: true,
                gyroscopic: true,
                shear_method_calc: "cowper".into(),
                alpha: 0.0,
                beta: 0.0,
                material: rotordyn_ross::read::RossMaterial {
                    name: "m".into(),
                    rho: 7800.0,
                    e: 2e11,
                    g_s: g,
                },
            };
            let ross = rotordyn_ross::import::ross_kappa(&s).unwrap();
            let nu_ross = 2e11 / (2.0 * g) - 1.0;
            let ours = rotordyn_model::derived::shear_coefficient(
                rotordyn_model::ShearCoefficient::Formula(rotordyn_model::ShearFormula::Cowper),
                nu_ross,
                d_o,
                d_i,
            );
            assert!(
                ((ross - ours) / ours).abs() < 1e-15,
                "nu {nu}, m {}: {ross} vs {ours}",
                d_i / d_o
            );
        }
    }
}
