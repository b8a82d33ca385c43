//! ROSS rotor → rotordyn [`Model`]: the mapping rules.
//!
//! # Mapping
//!
//! | ROSS | rotordyn |
//! |---|---|
//! | `ShaftElement` n (stations n, n+1 from 0) | `[[shaft.sections]]` i = n, `elements = 1`; nodes n+1, n+2 (from 1) |
//! | `L`, `odl`, `idl` | `length`, `outer_diameter`, `inner_diameter` |
//! | `material` name, ρ, E, G_s | `[[materials]]` name, `rho`, `E`, `G` (ν = E/(2G) − 1 as in ROSS) |
//! | `shear_effects`, `rotary_inertia`, `gyroscopic` | `theory` (timoshenko / rayleigh / euler-bernoulli), `rotary_inertia`, `gyroscopic` |
//! | `shear_method_calc = "cowper"` | `shear_coefficient = "cowper"` (the same formula, solid and hollow) |
//! | `shear_method_calc = "hutchinson"` | `shear_coefficient` = ROSS's κ as a number (ROSS's Hutchinson formula is not rotordyn's `"hutchinson"`) |
//! | `DiskElement` n, m, Id, Ip | `[[disks]]` node n+1, inertia form `m`, `Id`, `Ip` |
//! | `BearingElement` (and seals…) kxx…cyx | `[[bearings]]` node n+1 to ground, `kxx`…`cyx` |
//! | `frequency` (rad/s) with varying coefficients | `speeds_rpm` = 60·ω/(2π), coefficient lists |
//! | `PointMass` n (a shaft station), mx = my | `[[point_masses]]` node n+1, `m` (warned: in ROSS a point mass is a node of its own) |
//!
//! Both programs use the DOF order `[x, y, α, β]` per node with α = −dy/dz,
//! β = +dx/dz, spin from x to y, M q̈ + (C + ΩG) q̇ + K q = F, and force on
//! the shaft f = −K q − C q̇ at a bearing with K = [[kxx, kxy], [kyx, kyy]]:
//! the coefficients are copied without change of sign. ROSS 2.x adds an
//! axial (z) and a torsional (θ) DOF per node, which its linear element
//! matrices do not couple to the lateral ones; they are not converted
//! (`kzz`, `czz`, `mzz`, a point mass's `mz` are dropped).
//!
//! # Refused (an error naming element and field): the result would differ
//!
//! tapered elements (idl ≠ idr or odl ≠ odr), two shaft elements on one
//! station (layers), a second (coaxial) shaft, an axial force or torque (geometric stiffness),
//! proportional damping α, β ≠ 0, element flags or shear formulas that differ
//! between elements (rotordyn has one beam theory per shaft), a Hutchinson
//! κ that differs between elements, bearing added-mass coefficients
//! mxx…myy ≠ 0, a bearing `n_link` (support structure), disks, bearings or
//! point masses off the shaft stations, point masses with mx ≠ my.
//!
//! # Warned (an approximation, said what it is)
//!
//! Speed-dependent coefficients: ROSS interpolates its tables with a cubic
//! smoothing spline (4 or more frequencies), a quadratic (3) or a line (2),
//! and extrapolates outside; rotordyn interpolates linearly and holds the
//! end values. Both use the table values at the table speeds (ROSS's
//! smoothing spline to its residual), not between or outside them. Fields a
//! bearing subclass saves besides its coefficients (a magnetic bearing's
//! controller gains) are not used: the saved coefficients are what ROSS
//! itself uses after `Rotor.load`.

mod bearing;

use crate::error::RossError;
use crate::read::{RossRotor, RossShaft};
use rotordyn_model::{
    Disk, ElementTheory, Material, Model, Operating, PointMass, Section, Shaft, ShearCoefficient,
    ShearFormula,
};
use std::fmt;

/// Choices the ROSS file does not hold.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImportOptions {
    /// Operating speed of the model (rpm), `operating.speed_rpm`; ROSS
    /// rotors have none (default 0).
    pub speed_rpm: f64,
}

/// An approximation made in the conversion, with what it is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// ROSS element table (`"SealElement_Seal 1"`), or `rotor`.
    pub element: String,
    /// Field concerned.
    pub field: String,
    /// What was approximated and how the results differ.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{}: {}", self.element, self.field, self.message)
    }
}

/// A converted rotor: the validated model and the approximations made.
#[derive(Clone, Debug, PartialEq)]
pub struct Imported {
    /// The rotordyn model (validated).
    pub model: Model,
    /// Approximations, in element order.
    pub warnings: Vec<Warning>,
}

/// rad/s → rpm.
pub(crate) fn rpm(omega: f64) -> f64 {
    omega * 60.0 / (2.0 * std::f64::consts::PI)
}

/// ROSS's shear coefficient κ of an element (`shaft_element.py`), with
/// r = mean inner / mean outer diameter, ν = E/(2G) − 1:
/// Cowper κ = 6(1+r²)²(1+ν) / ((1+r²)²(7+6ν) + r²(20+12ν));
/// Hutchinson κ = 6(1+r²)²(1+ν) / ((1+r²)²(7+12ν+4ν²) + 4r²(5+6ν+2ν²)).
pub fn ross_kappa(s: &RossShaft) -> Option<f64> {
    let r = ((s.idl + s.idr) / 2.0) / ((s.odl + s.odr) / 2.0);
    let r2 = r * r;
    let r12 = (1.0 + r2).powi(2);
    let nu = s.material.e / (2.0 * s.material.g_s) - 1.0;
    match s.shear_method_calc.as_str() {
        "cowper" => {
            Some(6.0 * r12 * (1.0 + nu) / (r12 * (7.0 + 6.0 * nu) + r2 * (20.0 + 12.0 * nu)))
        }
        "hutchinson" => Some(
            6.0 * r12 * (1.0 + nu)
                / (r12 * (7.0 + 12.0 * nu + 4.0 * nu * nu)
                    + 4.0 * r2 * (5.0 + 6.0 * nu + 2.0 * nu * nu)),
        ),
        _ => None,
    }
}

/// The conversion's context: the file name for messages, the warnings so far.
pub(crate) struct Ctx<'a> {
    pub(crate) path: &'a str,
    pub(crate) warnings: Vec<Warning>,
}

impl Ctx<'_> {
    pub(crate) fn unsupported(
        &self,
        element: &str,
        field: &str,
        value: impl fmt::Display,
        reason: impl Into<String>,
    ) -> RossError {
        RossError::Unsupported {
            path: self.path.to_string(),
            element: format!("\"{element}\""),
            field: field.to_string(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    pub(crate) fn warn(&mut self, element: &str, field: &str, message: impl Into<String>) {
        self.warnings.push(Warning {
            element: format!("\"{element}\""),
            field: field.to_string(),
            message: message.into(),
        });
    }
}

/// Converts a parsed ROSS rotor; `path` names the file in messages.
pub fn import_rotor(
    rotor: &RossRotor,
    path: &str,
    options: &ImportOptions,
) -> Result<Imported, RossError> {
    let mut cx = Ctx {
        path,
        warnings: Vec::new(),
    };
    match rotor.version.as_deref() {
        Some(v) if v.starts_with("2.") => {}
        Some(v) => cx.warn(
            "rotor",
            "ross_version",
            format!("written by ROSS {v}; this converter follows the format of ROSS 2.x"),
        ),
        None => cx.warn(
            "rotor",
            "ross_version",
            "missing; this converter follows the format of ROSS 2.x",
        ),
    }
    for p in &rotor.parameters {
        cx.warn(
            "parameters",
            p,
            "Rotor keyword argument not converted (no effect on ROSS's element matrices)",
        );
    }
    let mut shafts: Vec<&RossShaft> = rotor.shafts.iter().collect();
    shafts.sort_by_key(|s| s.n);
    if shafts.is_empty() {
        return Err(RossError::Rotor {
            path: path.to_string(),
            message: "no ShaftElement: rotordyn needs a shaft".to_string(),
        });
    }
    for (i, s) in shafts.iter().enumerate() {
        if s.n != i {
            if i > 0 && s.n == shafts[i - 1].n {
                return Err(cx.unsupported(
                    &s.table,
                    "n",
                    s.n,
                    format!(
                        "a second shaft element on station {} (\"{}\" is there too): parallel \
                         elements (layers, sleeves) have no rotordyn equivalent, whose shaft is \
                         one element per station",
                        s.n,
                        shafts[i - 1].table
                    ),
                ));
            }
            if i > 0 && s.n > shafts[i - 1].n + 1 {
                return Err(cx.unsupported(
                    &s.table,
                    "n",
                    s.n,
                    format!(
                        "starts a second shaft (the stations jump from {} to {}): ROSS numbers \
                         a coaxial or second shaft after the first; rotordyn models one shaft",
                        shafts[i - 1].n + 1,
                        s.n
                    ),
                ));
            }
            return Err(RossError::Rotor {
                path: path.to_string(),
                message: format!(
                    "shaft element numbers must start at 0: \"{}\" has n = {}",
                    s.table, s.n
                ),
            });
        }
    }
    let first = shafts[0];
    let materials = shaft_checks(&mut cx, &shafts)?;
    let shear_coefficient = shear(&mut cx, &shafts)?;
    let (theory, rotary_inertia) = match (first.shear_effects, first.rotary_inertia) {
        (true, true) => (ElementTheory::Timoshenko, None),
        (true, false) => (ElementTheory::Timoshenko, Some(false)),
        (false, true) => (ElementTheory::Rayleigh, None),
        (false, false) => (ElementTheory::EulerBernoulli, Some(false)),
    };
    let material_of = |s: &RossShaft| -> String {
        materials
            .iter()
            .find(|(m, _)| same_material(m, s))
            .map(|(_, name)| name.clone())
            .unwrap_or_default()
    };
    let shaft_material = material_of(first);
    let sections = shafts
        .iter()
        .map(|s| {
            let mat = material_of(s);
            Section {
                length: s.l,
                outer_diameter: s.odl,
                inner_diameter: s.idl,
                elements: 1,
                material: (mat != shaft_material).then_some(mat),
            }
        })
        .collect();
    let n_stations = shafts.len() + 1;
    let on_shaft = |cx: &Ctx<'_>, table: &str, n: usize| -> Result<usize, RossError> {
        if n < n_stations {
            Ok(n + 1)
        } else {
            Err(cx.unsupported(
                table,
                "n",
                n,
                format!(
                    "not a shaft station (0..={}): elements on extra nodes (support structures) \
                     have no rotordyn equivalent besides pedestals, not converted",
                    n_stations - 1
                ),
            ))
        }
    };
    // items in station order (ties by table name): the file's order is not
    // kept by the TOML reader, and ROSS sorts by station too
    let mut ross_disks: Vec<_> = rotor.disks.iter().collect();
    ross_disks.sort_by(|a, b| (a.n, &a.table).cmp(&(b.n, &b.table)));
    let mut ross_masses: Vec<_> = rotor.point_masses.iter().collect();
    ross_masses.sort_by(|a, b| (a.n, &a.table).cmp(&(b.n, &b.table)));
    let mut ross_bearings: Vec<_> = rotor.bearings.iter().collect();
    ross_bearings.sort_by(|a, b| (a.n, &a.table).cmp(&(b.n, &b.table)));
    let mut disks = Vec::new();
    for d in ross_disks {
        disks.push(Disk {
            name: d.tag.clone(),
            z: None,
            node: Some(on_shaft(&cx, &d.table, d.n)?),
            material: None,
            width: None,
            bore: None,
            outer_diameter: None,
            m: Some(d.m),
            id: Some(d.id),
            ip: Some(d.ip),
            unbalance: 0.0,
            unbalance_phase_deg: 0.0,
        });
    }
    let mut point_masses = Vec::new();
    for p in ross_masses {
        let node = on_shaft(&cx, &p.table, p.n)?;
        if p.mx != p.my {
            return Err(cx.unsupported(
                &p.table,
                "my",
                p.my,
                format!(
                    "differs from mx = {}: rotordyn's point mass is the same on x and y",
                    p.mx
                ),
            ));
        }
        cx.warn(
            &p.table,
            "n",
            format!(
                "ROSS gives each PointMass 3 DOFs of its own (a support-structure node linked by \
                 bearings with n_link); on shaft station {} those stay without mass and ROSS's \
                 M is singular. Converted as m on node {node}'s x and y (what a DiskElement with \
                 Id = Ip = 0 is in ROSS)",
                p.n
            ),
        );
        point_masses.push(PointMass {
            name: p.tag.clone(),
            z: None,
            node: Some(node),
            m: p.mx,
        });
    }
    let mut bearings = Vec::new();
    for b in ross_bearings {
        let node = on_shaft(&cx, &b.table, b.n)?;
        bearings.push(bearing::convert(&mut cx, b, node)?);
    }
    let model = Model {
        title: format!(
            "imported from ROSS {}",
            rotor.version.as_deref().unwrap_or("(version unknown)")
        ),
        linearization: Default::default(),
        operating: Operating {
            speed_rpm: options.speed_rpm,
        },
        gravity: Default::default(),
        materials: materials
            .iter()
            .map(|(s, name)| Material {
                name: name.clone(),
                e: s.material.e,
                rho: s.material.rho,
                nu: None,
                g: Some(s.material.g_s),
            })
            .collect(),
        shaft: Shaft {
            material: shaft_material,
            theory,
            shear_coefficient,
            gyroscopic: first.gyroscopic,
            rotary_inertia,
            sections,
        },
        disks,
        point_masses,
        bearings,
        pedestals: Vec::new(),
        couplings: Vec::new(),
        unbalance: Vec::new(),
        harmonic_forces: Vec::new(),
        faults: Default::default(),
        integrator: Default::default(),
        output: Default::default(),
    };
    model.validate().map_err(|source| RossError::Model {
        path: path.to_string(),
        source: Box::new(source),
    })?;
    Ok(Imported {
        model,
        warnings: cx.warnings,
    })
}

fn same_material(a: &RossShaft, b: &RossShaft) -> bool {
    a.material == b.material
}

/// Per-element checks; returns the distinct materials (a representative
/// element and a unique name), in order of first use.
fn shaft_checks<'a>(
    cx: &mut Ctx<'_>,
    shafts: &[&'a RossShaft],
) -> Result<Vec<(&'a RossShaft, String)>, RossError> {
    let first = shafts[0];
    let mut materials: Vec<(&RossShaft, String)> = Vec::new();
    for s in shafts {
        if s.idl != s.idr || s.odl != s.odr {
            let (field, l, r) = if s.odl != s.odr {
                ("odr", s.odl, s.odr)
            } else {
                ("idr", s.idl, s.idr)
            };
            return Err(cx.unsupported(
                &s.table,
                field,
                r,
                format!(
                    "a tapered element (left {l} m, right {r} m): rotordyn's sections are uniform"
                ),
            ));
        }
        if s.axial_force != 0.0 {
            return Err(cx.unsupported(
                &s.table,
                "axial_force",
                s.axial_force,
                "ROSS adds an axial-force geometric stiffness; rotordyn's model has none",
            ));
        }
        if s.torque != 0.0 {
            return Err(cx.unsupported(
                &s.table,
                "torque",
                s.torque,
                "ROSS adds a torque geometric stiffness; rotordyn's model has none",
            ));
        }
        for (field, v) in [("alpha", s.alpha), ("beta", s.beta)] {
            if v != 0.0 {
                return Err(cx.unsupported(
                    &s.table,
                    field,
                    v,
                    "proportional shaft damping C = alpha*M + beta*K: rotordyn's model has no shaft damping",
                ));
            }
        }
        for (field, a, b) in [
            ("shear_effects", s.shear_effects, first.shear_effects),
            ("rotary_inertia", s.rotary_inertia, first.rotary_inertia),
            ("gyroscopic", s.gyroscopic, first.gyroscopic),
        ] {
            if a != b {
                return Err(cx.unsupported(
                    &s.table,
                    field,
                    a,
                    format!(
                        "differs from \"{}\" ({b}): rotordyn applies one beam theory to the whole shaft",
                        first.table
                    ),
                ));
            }
        }
        if s.shear_method_calc != first.shear_method_calc {
            return Err(cx.unsupported(
                &s.table,
                "shear_method_calc",
                format!("\"{}\"", s.shear_method_calc),
                format!(
                    "differs from \"{}\" (\"{}\"): rotordyn uses one shear formula for the whole shaft",
                    first.table, first.shear_method_calc
                ),
            ));
        }
        if !materials.iter().any(|(m, _)| same_material(m, s)) {
            let base = s.material.name.clone();
            let taken = materials
                .iter()
                .filter(|(m, _)| m.material.name == base)
                .count();
            let name = if taken == 0 {
                base
            } else {
                let renamed = format!("{base} ({})", taken + 1);
                cx.warn(
                    &s.table,
                    "material.name",
                    format!(
                        "\"{base}\" is used with other values elsewhere; this one is named \"{renamed}\""
                    ),
                );
                renamed
            };
            materials.push((s, name));
        }
    }
    Ok(materials)
}

fn shear(cx: &mut Ctx<'_>, shafts: &[&RossShaft]) -> Result<ShearCoefficient, RossError> {
    let first = shafts[0];
    match first.shear_method_calc.as_str() {
        "cowper" => Ok(ShearCoefficient::Formula(ShearFormula::Cowper)),
        "hutchinson" if !first.shear_effects => Ok(ShearCoefficient::default()),
        "hutchinson" => {
            let k0 = ross_kappa(first).unwrap_or(f64::NAN);
            for s in shafts {
                let k = ross_kappa(s).unwrap_or(f64::NAN);
                if k != k0 {
                    return Err(cx.unsupported(
                        &s.table,
                        "shear_method_calc",
                        "\"hutchinson\"",
                        format!(
                            "ROSS's Hutchinson kappa here is {k}, at \"{}\" {k0}: rotordyn takes \
                             one number for the whole shaft (its own \"hutchinson\" is another formula)",
                            first.table
                        ),
                    ));
                }
            }
            cx.warn(
                &first.table,
                "shear_method_calc",
                format!(
                    "ROSS's Hutchinson formula is not rotordyn's \"hutchinson\"; its value \
                     kappa = {k0} is written as shear_coefficient (exact)"
                ),
            );
            Ok(ShearCoefficient::Value(k0))
        }
        other => Err(cx.unsupported(
            &first.table,
            "shear_method_calc",
            format!("\"{other}\""),
            "not a ROSS shear formula (cowper, hutchinson)",
        )),
    }
}
