//! Assembly of a validated [`Model`] into a [`RotorSystem`].
//!
//! DOFs: shaft node n (from 1) owns global indices 4(n−1)..4(n−1)+3 in the
//! order `[x, y, rx, ry]`; pedestal DOFs follow all shaft DOFs, pedestal by
//! pedestal, `x` before `y`. A lumped rotor (no `[shaft]`,
//! `rotordyn_model::lumped`) has x, y only: node n owns 2(n−1), 2(n−1)+1;
//! its `[[couplings]]` add k, c between two nodes' x and y.
//!
//! - Shaft elements ([`crate::element`]) add M, K, G (rotary inertia and G as
//!   [`Shaft::has_rotary_inertia`](rotordyn_model::Shaft::has_rotary_inertia) and
//!   [`Shaft::has_gyroscopic`](rotordyn_model::Shaft::has_gyroscopic) say).
//! - Disks: m on x, y; Id on rx, ry; `G[rx, ry] += Ip`, `G[ry, rx] −= Ip`.
//! - Point masses: m on x, y.
//! - Bearings: f_inner = −K_b (q_inner − q_outer) − C_b (q̇_inner − q̇_outer),
//!   outer = pedestal DOFs or ground (a direction the pedestal lacks is
//!   ground). Tabulated bearings go to `RotorSystem::tabulated`, not to K, C.
//! - Pedestals: mass on their DOFs, c_f to ground, linear support k into K;
//!   a looseness support adds nothing to K (its `k_other` on the other
//!   direction does) and becomes a [`FaultSpec::Looseness`]; with `enabled =
//!   false` it is the linear spring kf3 instead (no fault). A `rigid` pedestal
//!   has no DOFs and no node: its bearings act to ground.
//! - Unbalance U at phase φ; gravity F = −g·M·e_y (consistent load, e_y = 1
//!   on every y DOF) when enabled.
//! - Rubs become [`FaultSpec::Rub`] with the resolved Hertz constant and
//!   contact radius; rubs with `enabled = false` are left out.

use crate::dofs::{Direction, Dof, DofMap, NodeKind};
use crate::element::{shaft_element, ElementData};
use crate::error::FeError;
use crate::system::*;
use faer::Mat;
use rotordyn_model::{
    shear_coefficient, Bearing, Coefficient, ElementTheory, Form, FrictionKind, Model, NormalKind,
    PedestalDirection, Pieces, Support,
};
use std::f64::consts::PI;

/// Global index of (shaft node, direction) with `per` DOFs per node (4 on
/// a shaft, 2 — x, y — on a lumped rotor, whose nodes have no rx, ry).
fn shaft_dof(per: usize, node: usize, dir: Direction) -> usize {
    per * (node - 1)
        + match dir {
            Direction::X => 0,
            Direction::Y => 1,
            Direction::Rx => 2,
            Direction::Ry => 3,
        }
}

fn unresolved(item: impl Into<String>, message: impl Into<String>) -> FeError {
    FeError::Unresolved {
        item: item.into(),
        message: message.into(),
    }
}

/// Expands a bearing's coefficients into per-speed `[xx, xy, yx, yy]`
/// arrays for stiffness and damping (`n` = number of table speeds, 1 if
/// constant).
pub fn bearing_tables(b: &Bearing, n: usize) -> (Vec<[f64; 4]>, Vec<[f64; 4]>) {
    let at = |c: Option<&Coefficient>, j: usize| -> f64 {
        match c {
            None => 0.0,
            Some(Coefficient::Value(v)) => *v,
            Some(Coefficient::Table(t)) => t.get(j).copied().unwrap_or(0.0),
        }
    };
    let mut k = Vec::with_capacity(n);
    let mut c = Vec::with_capacity(n);
    for j in 0..n {
        let kxx = at(b.kxx.as_ref().or(b.k.as_ref()), j);
        let kyy = at(b.kyy.as_ref().or(b.k.as_ref()), j);
        k.push([kxx, at(b.kxy.as_ref(), j), at(b.kyx.as_ref(), j), kyy]);
        let cxx = at(b.cxx.as_ref().or(b.c.as_ref()), j);
        let cyy = at(b.cyy.as_ref().or(b.c.as_ref()), j);
        c.push([cxx, at(b.cxy.as_ref(), j), at(b.cyx.as_ref(), j), cyy]);
    }
    (k, c)
}

/// Adds a 2×2 connection `[xx, xy, yx, yy]` between inner and outer DOFs.
pub(crate) fn add_connection(
    mat: &mut Mat<f64>,
    coef: &[f64; 4],
    inner: (Option<usize>, Option<usize>),
    outer: (Option<usize>, Option<usize>),
) {
    let inn = [inner.0, inner.1];
    let out = [outer.0, outer.1];
    for a in 0..2 {
        for b in 0..2 {
            let v = coef[2 * a + b];
            if v == 0.0 {
                continue;
            }
            if let (Some(ia), Some(ib)) = (inn[a], inn[b]) {
                mat[(ia, ib)] += v;
            }
            if let (Some(ia), Some(ob)) = (inn[a], out[b]) {
                mat[(ia, ob)] -= v;
            }
            if let (Some(oa), Some(ib)) = (out[a], inn[b]) {
                mat[(oa, ib)] -= v;
            }
            if let (Some(oa), Some(ob)) = (out[a], out[b]) {
                mat[(oa, ob)] += v;
            }
        }
    }
}

/// Assembles a model (validated first) into the system matrices and the
/// lists of loads, bearings and nonlinear elements.
pub fn assemble(model: &Model) -> Result<RotorSystem, FeError> {
    model.validate()?;
    let mesh = model.mesh();
    let n_shaft = mesh.n_nodes();
    let lumped = model.is_lumped();
    let (per, dirs): (usize, &[Direction]) = if lumped {
        (2, &[Direction::X, Direction::Y])
    } else {
        (
            4,
            &[Direction::X, Direction::Y, Direction::Rx, Direction::Ry],
        )
    };

    // DOF map
    let mut dofs = DofMap::new();
    for node in 1..=n_shaft {
        for &dir in dirs {
            dofs.push(Dof {
                node,
                dir,
                kind: NodeKind::Shaft,
            });
        }
    }
    let mut ped_dofs: Vec<(Option<usize>, Option<usize>)> = Vec::new();
    for (i, p) in model.pedestals.iter().enumerate() {
        let node = model.pedestal_node(i);
        let mut pair = (None, None);
        if p.support == Support::Rigid {
            // No DOFs: the bearings on this pedestal act to ground.
            ped_dofs.push(pair);
            continue;
        }
        if p.directions.contains(&PedestalDirection::X) {
            pair.0 = Some(dofs.push(Dof {
                node,
                dir: Direction::X,
                kind: NodeKind::Pedestal,
            }));
        }
        if p.directions.contains(&PedestalDirection::Y) {
            pair.1 = Some(dofs.push(Dof {
                node,
                dir: Direction::Y,
                kind: NodeKind::Pedestal,
            }));
        }
        ped_dofs.push(pair);
    }
    let n = dofs.len();
    let mut m = Mat::<f64>::zeros(n, n);
    let mut c = Mat::<f64>::zeros(n, n);
    let mut k = Mat::<f64>::zeros(n, n);
    let mut g = Mat::<f64>::zeros(n, n);

    // shaft
    let shaft = &model.shaft;
    for (ie, el) in mesh.elements.iter().enumerate() {
        let mat = model
            .materials
            .get(el.material)
            .ok_or_else(|| unresolved(format!("shaft element {}", ie + 1), "unknown material"))?;
        let nu = mat.poisson();
        let kappa = match shaft.theory {
            ElementTheory::Timoshenko => Some(shear_coefficient(
                shaft.shear_coefficient,
                nu,
                el.outer_diameter,
                el.inner_diameter,
            )),
            _ => None,
        };
        let data = ElementData {
            length: el.length,
            e: mat.e,
            g: mat.shear_modulus(),
            rho: mat.rho,
            area: el.area(),
            inertia: el.second_moment(),
            kappa,
            rotary_inertia: shaft.has_rotary_inertia(),
            gyroscopic: shaft.has_gyroscopic(),
        };
        let em = shaft_element(&data);
        let base = 4 * (el.left_node - 1);
        for i in 0..8 {
            for j in 0..8 {
                m[(base + i, base + j)] += em.m[i][j];
                k[(base + i, base + j)] += em.k[i][j];
                g[(base + i, base + j)] += em.g[i][j];
            }
        }
    }

    let mut labels: Vec<Vec<String>> = vec![Vec::new(); n_shaft + model.pedestals.len()];
    let mut label = |node: usize, text: String| {
        if let Some(l) = labels.get_mut(node - 1) {
            l.push(text);
        }
    };

    // disks
    let mut unbalance = Vec::new();
    for (i, d) in model.disks.iter().enumerate() {
        let item = format!("disks[{i}]");
        let node = model
            .locate(&mesh, d.z, d.node)
            .ok_or_else(|| unresolved(&item, "position is not a shaft node"))?;
        let (dm, id, ip) = model
            .disk_inertia(i)
            .ok_or_else(|| unresolved(&item, "incomplete disk data"))?;
        let (ix, iy) = (
            shaft_dof(per, node, Direction::X),
            shaft_dof(per, node, Direction::Y),
        );
        m[(ix, ix)] += dm;
        m[(iy, iy)] += dm;
        if !lumped {
            // a lumped node has no tilt DOFs (its Id = Ip = 0, validated)
            let (irx, iry) = (
                shaft_dof(per, node, Direction::Rx),
                shaft_dof(per, node, Direction::Ry),
            );
            m[(irx, irx)] += id;
            m[(iry, iry)] += id;
            g[(irx, iry)] += ip;
            g[(iry, irx)] -= ip;
        }
        label(
            node,
            d.name.clone().unwrap_or_else(|| format!("disk {}", i + 1)),
        );
        if d.unbalance != 0.0 {
            unbalance.push(UnbalanceLoad {
                node,
                dof_x: ix,
                dof_y: iy,
                magnitude_kg_m: d.unbalance,
                phase_rad: d.unbalance_phase_deg * PI / 180.0,
            });
        }
    }
    for (i, u) in model.unbalance.iter().enumerate() {
        let node = model
            .locate(&mesh, u.z, u.node)
            .ok_or_else(|| unresolved(format!("unbalance[{i}]"), "position is not a shaft node"))?;
        unbalance.push(UnbalanceLoad {
            node,
            dof_x: shaft_dof(per, node, Direction::X),
            dof_y: shaft_dof(per, node, Direction::Y),
            magnitude_kg_m: u.magnitude,
            phase_rad: u.phase_deg * PI / 180.0,
        });
    }

    let mut harmonic = Vec::new();
    for (i, h) in model.harmonic_forces.iter().enumerate() {
        let node = model.locate(&mesh, h.z, h.node).ok_or_else(|| {
            unresolved(
                format!("harmonic_forces[{i}]"),
                "position is not a shaft node",
            )
        })?;
        let dir = match h.direction {
            rotordyn_model::harmonic::ForceDirection::X => Direction::X,
            rotordyn_model::harmonic::ForceDirection::Y => Direction::Y,
        };
        harmonic.push(HarmonicLoad {
            node,
            dof: shaft_dof(per, node, dir),
            amplitude_n: h.amplitude,
            phase_rad: h.phase_deg * PI / 180.0,
        });
    }

    // point masses
    for (i, p) in model.point_masses.iter().enumerate() {
        let node = model.locate(&mesh, p.z, p.node).ok_or_else(|| {
            unresolved(format!("point_masses[{i}]"), "position is not a shaft node")
        })?;
        m[(
            shaft_dof(per, node, Direction::X),
            shaft_dof(per, node, Direction::X),
        )] += p.m;
        m[(
            shaft_dof(per, node, Direction::Y),
            shaft_dof(per, node, Direction::Y),
        )] += p.m;
        label(
            node,
            p.name
                .clone()
                .unwrap_or_else(|| format!("point mass {}", i + 1)),
        );
    }

    // bearings
    let mut bearings = Vec::new();
    let mut tabulated = Vec::new();
    let mut pedestal_z: Vec<Option<f64>> = vec![None; model.pedestals.len()];
    for (i, b) in model.bearings.iter().enumerate() {
        let item = format!("bearings[{i}]");
        let node = model
            .locate(&mesh, b.z, b.node)
            .ok_or_else(|| unresolved(&item, "position is not a shaft node"))?;
        let inner = (
            Some(shaft_dof(per, node, Direction::X)),
            Some(shaft_dof(per, node, Direction::Y)),
        );
        let outer = match &b.pedestal {
            None => (None, None),
            Some(name) => {
                let pi = model
                    .pedestals
                    .iter()
                    .position(|p| &p.name == name)
                    .ok_or_else(|| unresolved(&item, format!("unknown pedestal {name}")))?;
                if pedestal_z[pi].is_none() {
                    pedestal_z[pi] = Some(mesh.nodes_z[node - 1]);
                }
                ped_dofs[pi]
            }
        };
        let name = b
            .name
            .clone()
            .unwrap_or_else(|| format!("bearing {}", i + 1));
        label(node, name.clone());
        match &b.speeds_rpm {
            None => {
                let (kt, ct) = bearing_tables(b, 1);
                add_connection(&mut k, &kt[0], inner, outer);
                add_connection(&mut c, &ct[0], inner, outer);
                bearings.push(BearingRecord {
                    name,
                    node,
                    inner,
                    outer,
                    k: kt[0],
                    c: ct[0],
                });
            }
            Some(speeds) => {
                let (kt, ct) = bearing_tables(b, speeds.len());
                let outer_pair = match outer {
                    (Some(ox), Some(oy)) => Some((ox, oy)),
                    (None, None) => None,
                    _ => {
                        return Err(unresolved(
                            &item,
                            "tabulated bearing on a pedestal with one direction",
                        ))
                    }
                };
                bearings.push(BearingRecord {
                    name,
                    node,
                    inner,
                    outer,
                    k: kt[0],
                    c: ct[0],
                });
                tabulated.push(TabulatedBearing {
                    dof_x: shaft_dof(per, node, Direction::X),
                    dof_y: shaft_dof(per, node, Direction::Y),
                    outer: outer_pair,
                    speeds_rad_s: speeds.iter().map(|s| s * 2.0 * PI / 60.0).collect(),
                    k: kt,
                    c: ct,
                });
            }
        }
    }

    // lumped-rotor couplings: isotropic k, c between two nodes' x and y
    for cp in &model.couplings {
        let [a, b] = cp.nodes;
        let pair = |node: usize| {
            (
                Some(shaft_dof(per, node, Direction::X)),
                Some(shaft_dof(per, node, Direction::Y)),
            )
        };
        add_connection(&mut k, &[cp.k, 0.0, 0.0, cp.k], pair(a), pair(b));
        add_connection(&mut c, &[cp.c, 0.0, 0.0, cp.c], pair(a), pair(b));
    }

    // pedestals
    let mut faults = Vec::new();
    for (i, p) in model.pedestals.iter().enumerate() {
        let node = model.pedestal_node(i);
        let pd = ped_dofs[i];
        if p.support == Support::Rigid {
            continue;
        }
        for d in [pd.0, pd.1].into_iter().flatten() {
            m[(d, d)] += p.mass;
            c[(d, d)] += p.c_f;
        }
        let (kx, ky) = match &p.support {
            Support::Linear { k: ks } => (*ks, *ks),
            Support::Rigid => (0.0, 0.0),
            Support::Looseness {
                kf3,
                direction,
                k_other,
                enabled: false,
                ..
            } => {
                // Looseness off: the pedestal rests on its foundation (kf3).
                let ko = k_other.unwrap_or(*kf3);
                match direction {
                    PedestalDirection::X => (*kf3, ko),
                    PedestalDirection::Y => (ko, *kf3),
                }
            }
            Support::Looseness {
                pieces,
                form,
                gap,
                kf1,
                kf2,
                kf3,
                direction,
                k_other,
                enabled: true,
            } => {
                let (dof, other) = match direction {
                    PedestalDirection::X => (pd.0, pd.1),
                    PedestalDirection::Y => (pd.1, pd.0),
                };
                let dof = dof.ok_or_else(|| {
                    unresolved(
                        format!("pedestals[{i}].support"),
                        "looseness direction not a pedestal DOF",
                    )
                })?;
                faults.push(FaultSpec::Looseness(LoosenessSpec {
                    dof,
                    pieces: match pieces {
                        Pieces::TwoPiece => LoosenessPieces::TwoPiece,
                        Pieces::ThreePiece => LoosenessPieces::ThreePiece,
                    },
                    form: match form {
                        Form::Continuous => LoosenessForm::Continuous,
                        Form::Secant => LoosenessForm::Secant,
                    },
                    gap_m: *gap,
                    kf1: kf1.unwrap_or((kf3 - kf2).max(0.0)),
                    kf2: *kf2,
                    kf3: *kf3,
                }));
                let ko = if other.is_some() {
                    k_other.unwrap_or(*kf3)
                } else {
                    0.0
                };
                match direction {
                    PedestalDirection::X => (0.0, ko),
                    PedestalDirection::Y => (ko, 0.0),
                }
            }
        };
        let kc = [
            if pd.0.is_some() { kx } else { 0.0 },
            0.0,
            0.0,
            if pd.1.is_some() { ky } else { 0.0 },
        ];
        add_connection(&mut k, &kc, pd, (None, None));
        bearings.push(BearingRecord {
            name: format!("{} support", p.name),
            node,
            inner: pd,
            outer: (None, None),
            k: kc,
            c: [
                if pd.0.is_some() { p.c_f } else { 0.0 },
                0.0,
                0.0,
                if pd.1.is_some() { p.c_f } else { 0.0 },
            ],
        });
        label(node, p.name.clone());
    }

    // rubs
    for (i, r) in model.faults.rub.iter().enumerate() {
        if !r.enabled {
            continue;
        }
        let item = format!("faults.rub[{i}]");
        let node = model
            .locate(&mesh, r.z, r.node)
            .ok_or_else(|| unresolved(&item, "position is not a shaft node"))?;
        let normal = match r.normal {
            NormalKind::Linear => NormalLaw::Linear {
                k_r: r.k_r.ok_or_else(|| unresolved(&item, "missing k_r"))?,
            },
            NormalKind::Hertz => NormalLaw::Hertz {
                a_m: model
                    .rub_hertz_a(i, node)
                    .ok_or_else(|| unresolved(&item, "cannot resolve the Hertz constant a"))?,
            },
        };
        let contact_radius_m = model
            .rub_contact_radius(i, node)
            .ok_or_else(|| unresolved(&item, "cannot resolve the contact radius"))?;
        faults.push(FaultSpec::Rub(RubSpec {
            node,
            dof_x: shaft_dof(per, node, Direction::X),
            dof_y: shaft_dof(per, node, Direction::Y),
            clearance_m: r.clearance,
            normal,
            friction_coefficient: r.friction_coefficient,
            friction: match r.friction {
                FrictionKind::Eq8 => FrictionLaw::Eq8,
                FrictionKind::Slip => FrictionLaw::Slip { v_reg_m_s: r.v_reg },
            },
            contact_radius_m,
        }));
        label(
            node,
            r.name.clone().unwrap_or_else(|| format!("rub {}", i + 1)),
        );
    }

    // gravity: F = −g M e_y
    let mut gravity = vec![0.0; n];
    if model.gravity.enabled {
        let ey: Vec<usize> = (0..n)
            .filter(|&i| dofs.get(i).map(|d| d.dir == Direction::Y).unwrap_or(false))
            .collect();
        for (row, gr) in gravity.iter_mut().enumerate() {
            *gr = -model.gravity.g * ey.iter().map(|&j| m[(row, j)]).sum::<f64>();
        }
    }

    // nodes
    let mut nodes = Vec::new();
    for node in 1..=n_shaft {
        nodes.push(NodeInfo {
            number: node,
            kind: NodeKind::Shaft,
            z_m: mesh.nodes_z[node - 1],
            label: labels[node - 1].join(", "),
        });
    }
    for (i, p) in model.pedestals.iter().enumerate() {
        if p.support == Support::Rigid {
            continue;
        }
        let node = model.pedestal_node(i);
        nodes.push(NodeInfo {
            number: node,
            kind: NodeKind::Pedestal,
            z_m: pedestal_z[i].unwrap_or(0.0),
            label: labels[node - 1].join(", "),
        });
    }

    for (name, mat) in [("M", &m), ("C", &c), ("K", &k), ("G", &g)] {
        for col in 0..n {
            for row in 0..n {
                let v = mat[(row, col)];
                if !v.is_finite() {
                    return Err(FeError::NonFinite {
                        matrix: name,
                        row,
                        col,
                        row_dof: dofs.name(row),
                        col_dof: dofs.name(col),
                        value: v,
                    });
                }
            }
        }
    }

    Ok(RotorSystem {
        dofs,
        nodes,
        bearings,
        m,
        c,
        k,
        g,
        tabulated,
        unbalance,
        harmonic,
        gravity,
        faults,
    })
}
