//! The `paper` preset assembled: pedestal coupling (MODEL.md §3: vertical
//! bearing between y3 and y6, horizontal from x3 to ground), faults, loads,
//! gravity, linearisation; plus tabulated bearings, Hertz rub and hollow
//! sections. Expected values are the model's inputs or closed-form sums, so
//! equalities hold to rounding (1e-12 relative unless stated).

mod common;
use rotordyn_fe::*;
use rotordyn_model::{apply_overrides, presets, Model};

fn paper() -> (Model, RotorSystem) {
    let m = presets::get("paper").unwrap();
    let s = assemble(&m).unwrap();
    (m, s)
}

fn idx(s: &RotorSystem, name: &str) -> usize {
    s.dofs
        .index_by_name(name)
        .unwrap_or_else(|| panic!("{name}"))
}

#[test]
fn pedestal_coupling_and_dofs() {
    let (_, s) = paper();
    assert_eq!(s.n_dofs(), 21);
    let (x3, y3, y6) = (idx(&s, "node3.x"), idx(&s, "node3.y"), idx(&s, "node6.y"));
    assert_eq!(y6, 20);
    assert!(s.dofs.index_by_name("node6.x").is_none());
    // K: bearing 2e5 between y3 and y6; looseness adds nothing to K
    assert_eq!(s.k[(y3, y6)], -2e5);
    assert_eq!(s.k[(y6, y3)], -2e5);
    assert_eq!(s.k[(y6, y6)], 2e5);
    // C: bearing 2e3 between y3 and y6, plus c_f = 2e3 to ground on y6
    assert_eq!(s.c[(y3, y6)], -2e3);
    assert_eq!(s.c[(y6, y6)], 4e3);
    // horizontal middle bearing to ground: x3 couples to no pedestal DOF
    assert_eq!(s.k[(x3, y6)], 0.0);
    let ross = assemble(&presets::get("paper-ross").unwrap()).unwrap();
    assert!((s.k[(x3, x3)] - ross.k[(x3, x3)]).abs() < 1e-9 * ross.k[(x3, x3)]);
    assert!((s.k[(y3, y3)] - ross.k[(y3, y3)]).abs() < 1e-9 * ross.k[(y3, y3)]);
    assert_eq!(s.m[(y6, y6)], 1.1);
    assert_eq!(s.nodes.len(), 6);
    assert_eq!(s.nodes[5].kind, NodeKind::Pedestal);
    assert!((s.nodes[5].z_m - 0.32).abs() < 1e-15);
    assert!(s.nodes[1].label.contains("disk 1"));
}

#[test]
fn faults_and_loads() {
    let (_, s) = paper();
    let y6 = idx(&s, "node6.y");
    let loose: Vec<&LoosenessSpec> = s
        .faults
        .iter()
        .filter_map(|f| {
            if let FaultSpec::Looseness(l) = f {
                Some(l)
            } else {
                None
            }
        })
        .collect();
    assert_eq!(loose.len(), 1);
    let l = loose[0];
    assert_eq!(
        (l.dof, l.gap_m, l.kf2, l.kf3, l.kf1),
        (y6, 10e-6, 8e5, 1e9, 1e9 - 8e5)
    );
    assert_eq!(
        (l.pieces, l.form),
        (LoosenessPieces::TwoPiece, LoosenessForm::Continuous)
    );
    let rub = s
        .faults
        .iter()
        .find_map(|f| {
            if let FaultSpec::Rub(r) = f {
                Some(r)
            } else {
                None
            }
        })
        .unwrap();
    assert_eq!(
        (rub.node, rub.dof_x, rub.dof_y),
        (4, idx(&s, "node4.x"), idx(&s, "node4.y"))
    );
    assert_eq!(rub.normal, NormalLaw::Linear { k_r: 5e6 });
    // The paper preset regularises the friction sign at 0.01 m/s (preset comment).
    assert_eq!(rub.friction, FrictionLaw::Slip { v_reg_m_s: 0.01 });
    assert_eq!(
        (
            rub.clearance_m,
            rub.friction_coefficient,
            rub.contact_radius_m
        ),
        (210e-6, 0.3, 0.04)
    );
    assert_eq!(s.unbalance.len(), 2);
    assert_eq!(
        s.unbalance.iter().map(|u| u.node).collect::<Vec<_>>(),
        vec![2, 4]
    );
    assert!(s
        .unbalance
        .iter()
        .all(|u| u.magnitude_kg_m == 156e-6 && u.phase_rad == 0.0));
    assert!(s.gravity.iter().all(|g| *g == 0.0));
    assert_eq!(s.bearings.len(), 4); // 3 bearings + pedestal support record
}

#[test]
fn linearization_adds_looseness_tangent() {
    let (m, s) = paper();
    let y6 = idx(&s, "node6.y");
    let w = m.omega_rad_s();
    let kc = s.k_linearized(w, Linearization::Closed);
    let ko = s.k_linearized(w, Linearization::Open);
    assert_eq!(kc[(y6, y6)] - s.k[(y6, y6)], 1e9);
    assert_eq!(ko[(y6, y6)] - s.k[(y6, y6)], 8e5);
    assert_eq!(linearization_of(&m), Linearization::Closed);
    // everything else untouched
    let mut diff = 0.0f64;
    for i in 0..s.n_dofs() {
        for j in 0..s.n_dofs() {
            if (i, j) != (y6, y6) {
                diff = diff.max((kc[(i, j)] - s.k[(i, j)]).abs());
            }
        }
    }
    assert_eq!(diff, 0.0);
}

/// Consistent gravity load F = −g M e_y sums to the total weight −g·Σm
/// (shaft 0.39257 kg + disks 2×0.57966 kg (ROSS total 1.55189179 kg) +
/// pedestal 1.1 kg) and has no x component.
#[test]
fn gravity_sums_to_weight() {
    let text = presets::toml("paper")
        .unwrap()
        .replace("enabled = false", "enabled = true");
    let m = Model::from_toml_str(&text, "g.toml").unwrap();
    let s = assemble(&m).unwrap();
    let fy: f64 = (0..s.n_dofs())
        .filter(|&i| s.dofs.get(i).unwrap().dir == Direction::Y)
        .map(|i| s.gravity[i])
        .sum();
    let fx: f64 = (0..s.n_dofs())
        .filter(|&i| s.dofs.get(i).unwrap().dir == Direction::X)
        .map(|i| s.gravity[i])
        .sum();
    let want = -9.80665 * (1.55189179300192 + 1.1);
    assert!((fy / want - 1.0).abs() < 1e-12, "{fy} vs {want}");
    assert_eq!(fx, 0.0);
}

/// Hertz rub by Eq. 5 with the paper's materials: a ≈ 1.41e-8 m (MODEL.md §4).
#[test]
fn hertz_rub_resolves_a() {
    let text = presets::toml("paper").unwrap().replace(
        "normal = \"linear\"\nk_r = 5e6",
        "normal = \"hertz\"\nhertz_formula = \"eq5\"\nE1 = 2.07e11\nnu1 = 0.3\nE2 = 2.15e11\nnu2 = 0.3",
    );
    let m = Model::from_toml_str(&text, "hertz.toml").unwrap();
    let s = assemble(&m).unwrap();
    let rub = s
        .faults
        .iter()
        .find_map(|f| {
            if let FaultSpec::Rub(r) = f {
                Some(r)
            } else {
                None
            }
        })
        .unwrap();
    let NormalLaw::Hertz { a_m } = rub.normal else {
        panic!("{:?}", rub.normal)
    };
    assert!((a_m / 1.41e-8 - 1.0).abs() < 5e-3, "a = {a_m}");
}

/// A tabulated bearing stays out of K, C and is interpolated by k_at/c_at.
#[test]
fn tabulated_bearing_interpolates() {
    let text = presets::toml("paper-ross").unwrap().replace(
        "name = \"right bearing\"\nz = 0.64\nk = 2e5\nc = 2e3",
        "name = \"right bearing\"\nz = 0.64\nspeeds_rpm = [0.0, 6000.0]\nkxx = [1e5, 3e5]\nkyy = 2e5\nkxy = [0.0, 6e4]\nc = [1e3, 2e3]",
    );
    let m = Model::from_toml_str(&text, "tab.toml").unwrap();
    let s = assemble(&m).unwrap();
    let base = assemble(&presets::get("paper-ross").unwrap()).unwrap();
    let (x5, y5) = (idx(&s, "node5.x"), idx(&s, "node5.y"));
    assert_eq!(s.tabulated.len(), 1);
    assert!((base.k[(x5, x5)] - s.k[(x5, x5)] - 2e5).abs() < 1e-6);
    let w3000 = 3000.0 * std::f64::consts::PI / 30.0;
    let k = s.k_at(w3000);
    let c = s.c_at(w3000);
    assert!((k[(x5, x5)] - s.k[(x5, x5)] - 2e5).abs() < 1e-6);
    assert!((k[(x5, y5)] - s.k[(x5, y5)] - 3e4).abs() < 1e-9);
    assert!((k[(y5, y5)] - s.k[(y5, y5)] - 2e5).abs() < 1e-6);
    assert!((c[(y5, y5)] - s.c[(y5, y5)] - 1.5e3).abs() < 1e-9);
    // held constant above the table
    let k = s.k_at(1e4);
    assert!((k[(x5, x5)] - s.k[(x5, x5)] - 3e5).abs() < 1e-6);
}

/// Hollow, stepped shaft: e_xᵀ M e_x = total mass ρΣA_iL_i (+ disks).
#[test]
fn hollow_stepped_mass() {
    let text = r#"
[operating]
speed_rpm = 0.0
[[materials]]
name = "steel"
E = 2.11e11
rho = 7810.0
G = 8.115384615384615e10
[shaft]
material = "steel"
[[shaft.sections]]
length = 0.3
outer_diameter = 0.05
inner_diameter = 0.03
elements = 3
[[shaft.sections]]
length = 0.2
outer_diameter = 0.04
elements = 2
"#;
    let m = Model::from_toml_str(text, "hollow.toml").unwrap();
    let s = assemble(&m).unwrap();
    let ex: Vec<usize> = (0..s.n_dofs())
        .filter(|&i| s.dofs.get(i).unwrap().dir == Direction::X)
        .collect();
    let total: f64 = ex
        .iter()
        .flat_map(|&i| ex.iter().map(move |&j| (i, j)))
        .map(|(i, j)| s.m[(i, j)])
        .sum();
    let pi = std::f64::consts::PI;
    let want = 7810.0
        * (pi * (0.05f64.powi(2) - 0.03f64.powi(2)) / 4.0 * 0.3 + pi * 0.04f64.powi(2) / 4.0 * 0.2);
    assert!((total / want - 1.0).abs() < 1e-12, "{total} vs {want}");
    assert_eq!(s.n_shaft_nodes(), 6);
}

/// Overrides reach the assembled system (finer mesh renumbers the pedestal).
#[test]
fn overrides_reach_assembly() {
    let text = presets::toml("paper").unwrap();
    let m = apply_overrides(text, "paper.toml", &[("shaft.sections[0].elements", 8.0)]).unwrap();
    let s = assemble(&m).unwrap();
    assert_eq!(s.n_dofs(), 9 * 4 + 1);
    assert_eq!(s.dofs.index_by_name("node10.y"), Some(36));
    let rub = s
        .faults
        .iter()
        .find_map(|f| {
            if let FaultSpec::Rub(r) = f {
                Some(r)
            } else {
                None
            }
        })
        .unwrap();
    assert_eq!(rub.node, 7); // z = 0.48 m on the 8-element mesh
}

/// A tabulated bearing on a two-direction pedestal couples shaft and
/// pedestal DOFs in k_at: K(Ω)[x5, px] = −kxx(Ω), K(Ω)[px, px] ⊇ +kxx(Ω).
#[test]
fn tabulated_bearing_to_pedestal() {
    let text = presets::toml("paper-ross").unwrap().replace(
        "name = \"right bearing\"\nz = 0.64\nk = 2e5\nc = 2e3",
        "name = \"right bearing\"\nz = 0.64\nspeeds_rpm = [0.0, 6000.0]\nkxx = [1e5, 3e5]\nkyy = 2e5\npedestal = \"p\"",
    ) + "\n[[pedestals]]\nname = \"p\"\ndirections = [\"x\", \"y\"]\nmass = 2.0\n[pedestals.support]\nlaw = \"linear\"\nk = 1e7\n";
    let m = Model::from_toml_str(&text, "tabped.toml").unwrap();
    let s = assemble(&m).unwrap();
    let (x5, px, py) = (idx(&s, "node5.x"), idx(&s, "node6.x"), idx(&s, "node6.y"));
    assert_eq!((px, py), (20, 21));
    assert_eq!(s.k[(px, px)], 1e7);
    let w = 3000.0 * std::f64::consts::PI / 30.0;
    let k = s.k_at(w);
    assert!((k[(x5, px)] + 2e5).abs() < 1e-6);
    assert!((k[(px, px)] - 1e7 - 2e5).abs() < 1e-6);
    assert!((k[(py, py)] - 1e7 - 2e5).abs() < 1e-6);
}
