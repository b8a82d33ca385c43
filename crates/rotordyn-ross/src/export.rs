//! rotordyn [`Model`] → ROSS 2.x rotor file (the format `Rotor.load` reads).
//!
//! The mapping is the inverse of [`crate::import`] where that is exact:
//! every shaft element of the subdivided mesh becomes a `ShaftElement`
//! (uniform, left = right diameters) with its material (`G_s` = the
//! model's G, so ROSS's ν = E/(2G) − 1 is the model's), disks become
//! `DiskElement`s with their mass and inertias (geometry disks computed as
//! ROSS's `from_geometry` does), constant bearings `BearingElement`s to
//! ground, point masses `DiskElement`s with m and Id = Ip = 0 (ROSS's
//! `PointMass` is a support-structure node with DOFs of its own, not a mass
//! on a shaft station).
//!
//! Refused ([`RossError::NotExportable`]), because ROSS would compute
//! something else: a numeric or Hutchinson shear coefficient (ROSS has
//! Cowper's formula and a different Hutchinson formula), tabulated bearings
//! (ROSS interpolates with a smoothing spline and extrapolates), bearings on
//! a moving pedestal, pedestals with DOFs (linear or looseness supports),
//! enabled rub contacts (nonlinear). Not part of a ROSS rotor and dropped
//! with a [`Warning`]: unbalances (ROSS takes them as arguments of
//! `run_unbalance_response`), gravity, the operating speed, integrator and
//! output settings.

use crate::error::RossError;
use crate::import::Warning;
use rotordyn_model::{Coefficient, ElementTheory, Model, ShearCoefficient, ShearFormula, Support};
use toml::{Table, Value};

/// The ROSS version whose file format is written.
pub const ROSS_FORMAT_VERSION: &str = "2.3.0";

/// An exported rotor: the ROSS file text and what was dropped.
#[derive(Clone, Debug, PartialEq)]
pub struct Exported {
    /// TOML text for ROSS's `Rotor.load`.
    pub text: String,
    /// Model parts that are not part of a ROSS rotor.
    pub warnings: Vec<Warning>,
}

fn not(field: impl Into<String>, reason: impl Into<String>) -> RossError {
    RossError::NotExportable {
        field: field.into(),
        reason: reason.into(),
    }
}

/// Inserts element `[Class_tag]`, making the tag unique (ROSS keys its
/// elements by it) by appending ` (2)`, ` (3)`, ….
fn insert_element(doc: &mut Table, class: &str, tag: String, mut t: Table) {
    let mut unique = tag.clone();
    let mut k = 1;
    while doc.contains_key(&format!("{class}_{unique}")) {
        k += 1;
        unique = format!("{tag} ({k})");
    }
    t.insert("tag".into(), Value::String(unique.clone()));
    doc.insert(format!("{class}_{unique}"), Value::Table(t));
}

fn list(v: f64) -> Value {
    Value::Array(vec![Value::Float(v)])
}

/// Converts a validated model to a ROSS rotor file.
pub fn export_model(model: &Model) -> Result<Exported, RossError> {
    model.validate().map_err(|source| RossError::Model {
        path: "model".to_string(),
        source: Box::new(source),
    })?;
    let mut warnings = Vec::new();
    let mut warn = |field: &str, message: &str| {
        warnings.push(Warning {
            element: "model".to_string(),
            field: field.to_string(),
            message: message.to_string(),
        })
    };
    let shaft = &model.shaft;
    if shaft.theory == ElementTheory::Timoshenko {
        match shaft.shear_coefficient {
            ShearCoefficient::Formula(ShearFormula::Cowper) => {}
            other => {
                return Err(not(
                    "shaft.shear_coefficient",
                    format!(
                        "{other:?}: ROSS computes kappa by Cowper's formula (or its own Hutchinson \
                         formula, which is not rotordyn's); only \"cowper\" exports exactly"
                    ),
                ))
            }
        }
    }
    for (i, p) in model.pedestals.iter().enumerate() {
        if !matches!(p.support, Support::Rigid) {
            return Err(not(
                format!("pedestals[{i}]"),
                "a pedestal with DOFs: a ROSS support structure (n_link node, point mass, second \
                 bearing) is not generated; only rigid pedestals (bearings to ground) export",
            ));
        }
    }
    for (i, r) in model.faults.rub.iter().enumerate() {
        if r.enabled {
            return Err(not(
                format!("faults.rub[{i}]"),
                "a nonlinear rub contact has no place in a ROSS rotor (set `enabled = false` to \
                 export the linear rotor)",
            ));
        }
    }
    if model.disks.iter().any(|d| d.unbalance != 0.0) || !model.unbalance.is_empty() {
        warn(
            "unbalance",
            "not part of a ROSS rotor: pass it to Rotor.run_unbalance_response (node = rotordyn node - 1)",
        );
    }
    if model.gravity.enabled {
        warn(
            "gravity",
            "not part of a ROSS rotor (ROSS's static analysis applies its own gravity)",
        );
    }
    let mesh = model.mesh();
    let mut doc = Table::new();
    doc.insert(
        "ross_version".into(),
        Value::String(ROSS_FORMAT_VERSION.into()),
    );
    doc.insert("parameters".into(), Value::Table(Table::new()));
    for (i, el) in mesh.elements.iter().enumerate() {
        let mat = &model.materials[el.material];
        let tag = format!("Shaft Element {i}");
        let mut t = Table::new();
        t.insert("L".into(), Value::Float(el.length));
        t.insert("idl".into(), Value::Float(el.inner_diameter));
        t.insert("odl".into(), Value::Float(el.outer_diameter));
        t.insert("idr".into(), Value::Float(el.inner_diameter));
        t.insert("odr".into(), Value::Float(el.outer_diameter));
        t.insert("n".into(), Value::Integer(i as i64));
        t.insert("axial_force".into(), Value::Float(0.0));
        t.insert("torque".into(), Value::Float(0.0));
        t.insert(
            "shear_effects".into(),
            Value::Boolean(shaft.theory == ElementTheory::Timoshenko),
        );
        t.insert(
            "rotary_inertia".into(),
            Value::Boolean(shaft.has_rotary_inertia()),
        );
        t.insert("gyroscopic".into(), Value::Boolean(shaft.has_gyroscopic()));
        t.insert("shear_method_calc".into(), Value::String("cowper".into()));
        t.insert("alpha".into(), Value::Float(0.0));
        t.insert("beta".into(), Value::Float(0.0));
        let mut m = Table::new();
        m.insert("name".into(), Value::String(mat.name.clone()));
        m.insert("rho".into(), Value::Float(mat.rho));
        m.insert("E".into(), Value::Float(mat.e));
        m.insert("G_s".into(), Value::Float(mat.shear_modulus()));
        t.insert("material".into(), Value::Table(m));
        insert_element(&mut doc, "ShaftElement", tag, t);
    }
    let station = |z: Option<f64>, node: Option<usize>| -> i64 {
        // validated: the item sits on a shaft node
        model.locate(&mesh, z, node).map_or(0, |n| n as i64 - 1)
    };
    for (i, d) in model.disks.iter().enumerate() {
        let (m, id, ip) = model
            .disk_inertia(i)
            .ok_or_else(|| not(format!("disks[{i}]"), "incomplete disk data"))?;
        let tag = d.name.clone().unwrap_or_else(|| format!("Disk {i}"));
        let mut t = Table::new();
        t.insert("n".into(), Value::Integer(station(d.z, d.node)));
        t.insert("m".into(), Value::Float(m));
        t.insert("Id".into(), Value::Float(id));
        t.insert("Ip".into(), Value::Float(ip));
        t.insert("scale_factor".into(), Value::Float(1.0));
        insert_element(&mut doc, "DiskElement", tag, t);
    }
    for (i, b) in model.bearings.iter().enumerate() {
        let field = format!("bearings[{i}]");
        if b.speeds_rpm.is_some() {
            return Err(not(
                format!("{field}.speeds_rpm"),
                "a tabulated bearing: ROSS interpolates its coefficient tables with a smoothing \
                 spline and extrapolates, rotordyn linearly with held ends; the two differ \
                 between the table speeds",
            ));
        }
        if let Some(p) = &b.pedestal {
            let rigid = model
                .pedestals
                .iter()
                .any(|q| &q.name == p && matches!(q.support, Support::Rigid));
            if !rigid {
                return Err(not(
                    format!("{field}.pedestal"),
                    "a bearing on a moving pedestal",
                ));
            }
        }
        let value = |c: &Option<Coefficient>, iso: &Option<Coefficient>| -> f64 {
            match c.as_ref().or(iso.as_ref()) {
                Some(Coefficient::Value(v)) => *v,
                _ => 0.0,
            }
        };
        let none = None;
        let tag = b.name.clone().unwrap_or_else(|| format!("Bearing {i}"));
        let mut t = Table::new();
        for (key, v) in [
            ("kxx", value(&b.kxx, &b.k)),
            ("kyy", value(&b.kyy, &b.k)),
            ("kxy", value(&b.kxy, &none)),
            ("kyx", value(&b.kyx, &none)),
            ("cxx", value(&b.cxx, &b.c)),
            ("cyy", value(&b.cyy, &b.c)),
            ("cxy", value(&b.cxy, &none)),
            ("cyx", value(&b.cyx, &none)),
            ("kzz", 0.0),
            ("czz", 0.0),
            ("mxx", 0.0),
            ("mxy", 0.0),
            ("myx", 0.0),
            ("myy", 0.0),
            ("mzz", 0.0),
        ] {
            t.insert(key.into(), list(v));
        }
        t.insert("n".into(), Value::Integer(station(b.z, b.node)));
        t.insert("scale_factor".into(), Value::Float(1.0));
        insert_element(&mut doc, "BearingElement", tag, t);
    }
    // ROSS's PointMass is a node of its own (3 DOFs of a support structure,
    // linked by bearings with n_link); on a shaft station it leaves those DOFs
    // without mass. A disk with m and no inertia is the same lateral physics.
    for (i, p) in model.point_masses.iter().enumerate() {
        let tag = p.name.clone().unwrap_or_else(|| format!("Point Mass {i}"));
        let mut t = Table::new();
        t.insert("n".into(), Value::Integer(station(p.z, p.node)));
        t.insert("m".into(), Value::Float(p.m));
        t.insert("Id".into(), Value::Float(0.0));
        t.insert("Ip".into(), Value::Float(0.0));
        t.insert("scale_factor".into(), Value::Float(1.0));
        insert_element(&mut doc, "DiskElement", tag, t);
    }
    let text = toml::to_string(&doc).map_err(|e| not("model", e.to_string()))?;
    Ok(Exported { text, warnings })
}
