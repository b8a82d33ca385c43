//! Reading a file written by ROSS 2.x `Rotor.save(path)` into typed ROSS
//! elements, checking every field's type (no mapping yet: see
//! [`crate::import`]).
//!
//! # The format (as ROSS 2.3.0 writes it)
//!
//! ```toml
//! ross_version = "2.3.0"
//! [parameters]                       # Rotor(...) keyword arguments (usually empty)
//! ["ShaftElement_Shaft Element 0"]   # one table per element: `Class_tag`
//! L = 0.25                           # m
//! idl = 0.0                          # inner / outer diameters, left and right (m)
//! odl = 0.05
//! idr = 0.0
//! odr = 0.05
//! n = 0                              # element number = its left station (from 0)
//! axial_force = 0                    # N
//! torque = 0                         # N·m
//! shear_effects = true
//! rotary_inertia = true
//! gyroscopic = true
//! shear_method_calc = "cowper"       # or "hutchinson"
//! alpha = 0.0                        # proportional damping C = αM + βK
//! beta = 0.0
//! ["ShaftElement_Shaft Element 0".material]
//! name = "Steel"
//! rho = 7810.0                       # kg/m³
//! E = 211000000000.0                 # Pa
//! G_s = 81200000000.0                # Pa
//! ["DiskElement_Disk 0"]             # n, m (kg), Id, Ip (kg·m²)
//! ["BearingElement_Bearing 0"]       # n, [n_link], kxx… cxx… mxx… (lists), [frequency] (rad/s)
//! ["PointMass_Point Mass 0"]         # n, mx, my, mz (kg)
//! ```
//!
//! Bearing coefficients are lists with one value per `frequency` (rad/s), or
//! one value without `frequency`. A bearing subclass whose own constructor
//! arguments are not all stored (ROSS's magnetic bearing) is written under
//! its base class name with its extra fields; ROSS itself reads it back as a
//! plain `BearingElement` with the saved coefficients.
//!
//! Numbers may be written as TOML integers (`n = 0`, `m = 20`) or floats.

use crate::error::RossError;
use std::collections::BTreeMap;
use toml::{Table, Value};

/// A ROSS `Material` as saved with each shaft element.
#[derive(Clone, Debug, PartialEq)]
pub struct RossMaterial {
    /// Name.
    pub name: String,
    /// Density ρ (kg/m³).
    pub rho: f64,
    /// Young's modulus E (Pa).
    pub e: f64,
    /// Shear modulus G (Pa); ROSS's Poisson ratio is E/(2G) − 1.
    pub g_s: f64,
}

/// A ROSS `ShaftElement` (possibly tapered: left and right diameters).
#[derive(Clone, Debug, PartialEq)]
pub struct RossShaft {
    /// Table name in the file (`ShaftElement_<tag>`).
    pub table: String,
    /// Element number; its stations are `n` and `n + 1` (from 0).
    pub n: usize,
    /// Length (m).
    pub l: f64,
    /// Inner diameter, left (m).
    pub idl: f64,
    /// Outer diameter, left (m).
    pub odl: f64,
    /// Inner diameter, right (m).
    pub idr: f64,
    /// Outer diameter, right (m).
    pub odr: f64,
    /// Axial force (N): a geometric stiffness in ROSS.
    pub axial_force: f64,
    /// Torque (N·m): a geometric stiffness in ROSS.
    pub torque: f64,
    /// Timoshenko shear deformation.
    pub shear_effects: bool,
    /// Rotary inertia ρI per length in M.
    pub rotary_inertia: bool,
    /// Gyroscopic matrix 2ρI per length.
    pub gyroscopic: bool,
    /// Shear coefficient formula: `cowper` or `hutchinson`.
    pub shear_method_calc: String,
    /// Mass-proportional damping factor α (1/s): C += αM.
    pub alpha: f64,
    /// Stiffness-proportional damping factor β (s): C += βK.
    pub beta: f64,
    /// Material.
    pub material: RossMaterial,
}

/// A ROSS `DiskElement` (rigid disk by inertia).
#[derive(Clone, Debug, PartialEq)]
pub struct RossDisk {
    /// Table name.
    pub table: String,
    /// Tag (label), if any.
    pub tag: Option<String>,
    /// Station (from 0).
    pub n: usize,
    /// Mass (kg).
    pub m: f64,
    /// Diametral inertia (kg·m²).
    pub id: f64,
    /// Polar inertia (kg·m²).
    pub ip: f64,
}

/// The coefficient names of a ROSS bearing, in file order of rotordyn's use:
/// stiffness (N/m), damping (N·s/m), added mass (kg); `zz` act on the axial DOF.
pub const COEFFICIENTS: [&str; 15] = [
    "kxx", "kxy", "kyx", "kyy", "kzz", "cxx", "cxy", "cyx", "cyy", "czz", "mxx", "mxy", "myx",
    "myy", "mzz",
];

/// A ROSS `BearingElement` or one of its subclasses (seals, rolling bearings).
#[derive(Clone, Debug, PartialEq)]
pub struct RossBearing {
    /// Table name.
    pub table: String,
    /// Class name as saved (`BearingElement`, `SealElement`, …).
    pub class: String,
    /// Tag (label), if any.
    pub tag: Option<String>,
    /// Station (from 0).
    pub n: usize,
    /// The node of the bearing's outer side, when not ground (a support
    /// structure node).
    pub n_link: Option<i64>,
    /// Frequencies (rad/s) of the coefficient tables.
    pub frequency: Option<Vec<f64>>,
    /// Coefficients by name (see [`COEFFICIENTS`]); absent ones are zero.
    pub coefficients: BTreeMap<&'static str, Vec<f64>>,
    /// Fields this converter does not use (a subclass's own parameters).
    pub extra_fields: Vec<String>,
}

/// A ROSS `PointMass` (translational masses per direction).
#[derive(Clone, Debug, PartialEq)]
pub struct RossPointMass {
    /// Table name.
    pub table: String,
    /// Tag (label), if any.
    pub tag: Option<String>,
    /// Station (from 0).
    pub n: usize,
    /// Mass on x (kg).
    pub mx: f64,
    /// Mass on y (kg).
    pub my: f64,
}

/// A whole saved ROSS rotor, elements in file order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RossRotor {
    /// `ross_version` of the writer.
    pub version: Option<String>,
    /// Keys of the `[parameters]` table (Rotor keyword arguments).
    pub parameters: Vec<String>,
    /// Shaft elements.
    pub shafts: Vec<RossShaft>,
    /// Disks.
    pub disks: Vec<RossDisk>,
    /// Bearings and seals.
    pub bearings: Vec<RossBearing>,
    /// Point masses.
    pub point_masses: Vec<RossPointMass>,
}

/// Bearing classes whose saved coefficients are what ROSS uses in its
/// linear analyses.
const BEARING_CLASSES: [&str; 6] = [
    "BearingElement",
    "SealElement",
    "BallBearingElement",
    "RollerBearingElement",
    "MagneticBearingElement",
    "BearingFluidFlow",
];

/// One element table with the file path, for typed field access.
struct Elem<'a> {
    path: &'a str,
    name: &'a str,
    t: &'a Table,
}

impl<'a> Elem<'a> {
    fn err(&self, field: &str, message: impl Into<String>) -> RossError {
        RossError::Field {
            path: self.path.to_string(),
            element: format!("\"{}\"", self.name),
            field: field.to_string(),
            message: message.into(),
        }
    }

    fn number(&self, field: &str, v: &Value) -> Result<f64, RossError> {
        let x = match v {
            Value::Float(x) => *x,
            Value::Integer(i) => *i as f64,
            other => {
                return Err(self.err(
                    field,
                    format!("expected a number, found {}", other.type_str()),
                ))
            }
        };
        if !x.is_finite() {
            return Err(self.err(field, format!("= {x}: must be finite")));
        }
        Ok(x)
    }

    fn f64(&self, field: &str) -> Result<f64, RossError> {
        match self.t.get(field) {
            Some(v) => self.number(field, v),
            None => Err(self.err(field, "missing (a number)")),
        }
    }

    fn f64_or(&self, field: &str, default: f64) -> Result<f64, RossError> {
        match self.t.get(field) {
            Some(v) => self.number(field, v),
            None => Ok(default),
        }
    }

    fn bool(&self, field: &str) -> Result<bool, RossError> {
        match self.t.get(field) {
            Some(Value::Boolean(b)) => Ok(*b),
            Some(other) => Err(self.err(
                field,
                format!("expected true or false, found {}", other.type_str()),
            )),
            None => Err(self.err(field, "missing (true or false)")),
        }
    }

    fn station(&self, field: &str) -> Result<usize, RossError> {
        match self.t.get(field) {
            Some(Value::Integer(i)) if *i >= 0 => Ok(*i as usize),
            Some(other) => Err(self.err(
                field,
                format!(
                    "= {other}: expected a station number, an integer >= 0 (ROSS counts from 0)"
                ),
            )),
            None => Err(self.err(field, "missing (a station number from 0)")),
        }
    }

    fn string(&self, field: &str) -> Result<Option<String>, RossError> {
        match self.t.get(field) {
            Some(Value::String(s)) => Ok(Some(s.clone())),
            Some(other) => Err(self.err(
                field,
                format!("expected a string, found {}", other.type_str()),
            )),
            None => Ok(None),
        }
    }

    fn list(&self, field: &str) -> Result<Option<Vec<f64>>, RossError> {
        match self.t.get(field) {
            None => Ok(None),
            Some(Value::Array(a)) => {
                let v = a
                    .iter()
                    .map(|x| self.number(field, x))
                    .collect::<Result<Vec<_>, _>>()?;
                if v.is_empty() {
                    return Err(self.err(field, "empty list (one value per frequency)"));
                }
                Ok(Some(v))
            }
            Some(v) => Ok(Some(vec![self.number(field, v)?])),
        }
    }

    /// Errors on a key outside `known` (a ROSS feature this converter does
    /// not know could change the physics).
    fn only(&self, known: &[&str]) -> Result<(), RossError> {
        for k in self.t.keys() {
            if !known.contains(&k.as_str()) {
                return Err(self.err(
                    k,
                    format!(
                        "unknown field for this element class (known: {})",
                        known.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Parses the text of a saved ROSS rotor; `path` names it in errors.
pub fn read_str(text: &str, path: &str) -> Result<RossRotor, RossError> {
    let doc: Table = text
        .parse()
        .map_err(|e: toml::de::Error| RossError::Syntax {
            path: path.to_string(),
            message: e.to_string().trim().replace('\n', " "),
        })?;
    let mut rotor = RossRotor::default();
    for (name, value) in &doc {
        match name.as_str() {
            "ross_version" => {
                rotor.version = Some(match value {
                    Value::String(s) => s.clone(),
                    other => other.to_string(),
                })
            }
            "parameters" => {
                if let Value::Table(t) = value {
                    rotor.parameters = t.keys().cloned().collect();
                }
            }
            _ if name.starts_with('_') => {}
            _ => {
                let Value::Table(t) = value else {
                    return Err(RossError::Rotor {
                        path: path.to_string(),
                        message: format!(
                            "top-level key `{name}` is not an element table (`[\"Class_tag\"]`)"
                        ),
                    });
                };
                let e = Elem { path, name, t };
                let class = name.split('_').next().unwrap_or_default();
                match class {
                    "ShaftElement" => rotor.shafts.push(shaft(&e)?),
                    "DiskElement" => rotor.disks.push(disk(&e)?),
                    "PointMass" => rotor.point_masses.push(point_mass(&e)?),
                    c if BEARING_CLASSES.contains(&c) => rotor.bearings.push(bearing(&e, c)?),
                    c => {
                        return Err(RossError::UnknownElement {
                            path: path.to_string(),
                            element: format!("\"{name}\""),
                            class: c.to_string(),
                            reason: format!(
                                "converted are ShaftElement, DiskElement, PointMass and the bearing classes {}",
                                BEARING_CLASSES.join(", ")
                            ),
                        })
                    }
                }
            }
        }
    }
    Ok(rotor)
}

fn shaft(e: &Elem<'_>) -> Result<RossShaft, RossError> {
    e.only(&[
        "L",
        "idl",
        "odl",
        "idr",
        "odr",
        "n",
        "axial_force",
        "torque",
        "shear_effects",
        "rotary_inertia",
        "gyroscopic",
        "shear_method_calc",
        "tag",
        "alpha",
        "beta",
        "material",
    ])?;
    let material = match e.t.get("material") {
        Some(Value::Table(m)) => {
            let me = Elem {
                path: e.path,
                name: e.name,
                t: m,
            };
            let field = |f: &str| {
                me.f64(f).map_err(|_| {
                    e.err(
                        &format!("material.{f}"),
                        "missing or not a finite number (ROSS saves name, rho, E, G_s)",
                    )
                })
            };
            RossMaterial {
                name: me.string("name")?.unwrap_or_else(|| "material".to_string()),
                rho: field("rho")?,
                e: field("E")?,
                g_s: field("G_s")?,
            }
        }
        Some(_) => return Err(e.err("material", "expected a table (name, rho, E, G_s)")),
        None => return Err(e.err("material", "missing (a table: name, rho, E, G_s)")),
    };
    let idl = e.f64("idl")?;
    let odl = e.f64("odl")?;
    Ok(RossShaft {
        table: e.name.to_string(),
        n: e.station("n")?,
        l: e.f64("L")?,
        idl,
        odl,
        idr: e.f64_or("idr", idl)?,
        odr: e.f64_or("odr", odl)?,
        axial_force: e.f64_or("axial_force", 0.0)?,
        torque: e.f64_or("torque", 0.0)?,
        shear_effects: e.bool("shear_effects")?,
        rotary_inertia: e.bool("rotary_inertia")?,
        gyroscopic: e.bool("gyroscopic")?,
        shear_method_calc: e
            .string("shear_method_calc")?
            .unwrap_or_else(|| "cowper".to_string()),
        alpha: e.f64_or("alpha", 0.0)?,
        beta: e.f64_or("beta", 0.0)?,
        material,
    })
}

fn disk(e: &Elem<'_>) -> Result<RossDisk, RossError> {
    e.only(&["n", "m", "Id", "Ip", "tag", "scale_factor", "color"])?;
    Ok(RossDisk {
        table: e.name.to_string(),
        tag: e.string("tag")?,
        n: e.station("n")?,
        m: e.f64("m")?,
        id: e.f64("Id")?,
        ip: e.f64("Ip")?,
    })
}

fn point_mass(e: &Elem<'_>) -> Result<RossPointMass, RossError> {
    e.only(&["n", "m", "mx", "my", "mz", "tag", "scale_factor", "color"])?;
    let m = match e.t.get("m") {
        Some(v) => Some(e.number("m", v)?),
        None => None,
    };
    let dir = |f: &str| match (e.t.get(f), m) {
        (Some(v), _) => e.number(f, v),
        (None, Some(m)) => Ok(m),
        (None, None) => Err(e.err(f, "missing (give m, or mx and my)")),
    };
    Ok(RossPointMass {
        table: e.name.to_string(),
        tag: e.string("tag")?,
        n: e.station("n")?,
        mx: dir("mx")?,
        my: dir("my")?,
    })
}

fn bearing(e: &Elem<'_>, class: &str) -> Result<RossBearing, RossError> {
    let mut coefficients = BTreeMap::new();
    for c in COEFFICIENTS {
        if let Some(v) = e.list(c)? {
            coefficients.insert(c, v);
        }
    }
    let n_link = match e.t.get("n_link") {
        None => None,
        Some(Value::Integer(i)) => Some(*i),
        Some(Value::String(s)) if s == "None" => None,
        Some(other) => return Err(e.err("n_link", format!("= {other}: expected a node number"))),
    };
    let known = ["n", "n_link", "frequency", "tag", "color", "scale_factor"];
    let extra_fields =
        e.t.keys()
            .filter(|k| !known.contains(&k.as_str()) && !COEFFICIENTS.contains(&k.as_str()))
            .cloned()
            .collect();
    Ok(RossBearing {
        table: e.name.to_string(),
        class: class.to_string(),
        tag: e.string("tag")?,
        n: e.station("n")?,
        n_link,
        frequency: e.list("frequency")?,
        coefficients,
        extra_fields,
    })
}
