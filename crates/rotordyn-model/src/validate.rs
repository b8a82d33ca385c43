//! Validation of a parsed model: every number is checked for finiteness, sign
//! and range; every reference (material, pedestal, node, axial position) is
//! resolved. The first violation is returned as a one-line [`ModelError`]
//! naming the field path, the rule with its unit, the value and, when the
//! model came from text, the `line:column` of the value.

/// Largest accepted `integrator.steps_per_rev`.
pub const MAX_STEPS_PER_REV: usize = 1 << 20;
/// Largest accepted `integrator.revs`.
pub const MAX_REVS: usize = 10_000_000;
/// Largest accepted number of time steps of one run (steps_per_rev × revs).
pub const MAX_TOTAL_STEPS: usize = 10_000_000_000;
use crate::ranges::ValueText;
pub use crate::ranges::{range_of, MAX_SPEED_RPM, RANGES};

use crate::derived::{disk_properties, Mesh};
use crate::error::{Location, ModelError};
use crate::schema::*;
use crate::spans::SpanIndex;

/// Checks numbers and references, with positions from a span index.
pub(crate) struct Checker<'a> {
    source: &'a str,
    spans: &'a SpanIndex,
}

type R = Result<(), ModelError>;

/// Largest number of shaft elements in a model: assembly builds dense
/// matrices (4 DOF per node), so 1000 elements ≈ 4000 DOF ≈ 128 MB per matrix.
pub const MAX_ELEMENTS: usize = 1000;

impl<'a> Checker<'a> {
    pub(crate) fn new(source: &'a str, spans: &'a SpanIndex) -> Self {
        Checker { source, spans }
    }

    fn location(&self, path: &str) -> Location {
        let span = self.spans.locate_span(path);
        Location {
            source_name: self.source.to_string(),
            line_col: span.as_ref().map(|s| self.spans.line_col(s.start)),
            span,
        }
    }

    /// An `Invalid` error for `path = value: rule`.
    pub(crate) fn invalid(
        &self,
        path: &str,
        value: impl ValueText,
        rule: impl Into<String>,
    ) -> ModelError {
        ModelError::Invalid {
            location: Box::new(self.location(path)),
            path: path.to_string(),
            value: value.text(),
            rule: rule.into(),
        }
    }

    /// A `Structure` error at a table path.
    pub(crate) fn structure(&self, path: &str, message: impl Into<String>) -> ModelError {
        ModelError::Structure {
            location: Box::new(self.location(path)),
            path: path.to_string(),
            message: message.into(),
        }
    }

    /// Checks a finite `v` against the range of `unit` ([`RANGES`]):
    /// |v| at most the upper bound and, unless zero (or `signed`), at least
    /// the lower one.
    fn in_range(&self, path: &str, v: f64, unit: &str, signed: bool) -> R {
        let Some((lo, hi)) = range_of(unit) else {
            return Ok(());
        };
        let a = v.abs();
        if a > hi || (!signed && a != 0.0 && a < lo) {
            const TAIL: &str = "outside it the results overflow or lose their meaning";
            // bounds are powers of ten: 1e-9, 1e12
            let rule = if signed {
                format!("must lie in [-{hi:e}, {hi:e}] ({unit}): {TAIL}")
            } else if lo == 0.0 {
                format!("must lie in [0, {hi:e}] ({unit}): {TAIL}")
            } else {
                format!("must lie in [{lo:e}, {hi:e}] ({unit}): {TAIL}")
            };
            return Err(self.invalid(path, v, rule));
        }
        Ok(())
    }

    pub(crate) fn positive(&self, path: &str, v: f64, unit: &str) -> R {
        if v.is_finite() && v > 0.0 {
            self.in_range(path, v, unit, false)
        } else {
            Err(self.invalid(path, v, format!("must be finite and > 0 ({unit})")))
        }
    }

    pub(crate) fn nonneg(&self, path: &str, v: f64, unit: &str) -> R {
        if v.is_finite() && v >= 0.0 {
            self.in_range(path, v, unit, false)
        } else {
            Err(self.invalid(path, v, format!("must be finite and >= 0 ({unit})")))
        }
    }

    fn finite(&self, path: &str, v: f64, unit: &str) -> R {
        if v.is_finite() {
            self.in_range(path, v, unit, true)
        } else {
            Err(self.invalid(path, v, format!("must be finite ({unit})")))
        }
    }

    fn poisson(&self, path: &str, v: f64) -> R {
        if v.is_finite() && v > 0.0 && v < 0.5 {
            Ok(())
        } else {
            Err(self.invalid(path, v, "must be finite with 0 < nu < 0.5 (-)"))
        }
    }

    /// Resolves `z` / `node` of an item at `path` to a shaft node number.
    pub(crate) fn position(
        &self,
        path: &str,
        z: Option<f64>,
        node: Option<usize>,
        mesh: &Mesh,
    ) -> Result<usize, ModelError> {
        let n = mesh.n_nodes();
        match (z, node) {
            (Some(_), Some(_)) => {
                Err(self.structure(path, "give either `z` (m) or `node`, not both"))
            }
            (None, None) => {
                Err(self.structure(path, "missing axial position: give `z` (m) or `node`"))
            }
            (None, Some(k)) => {
                if (1..=n).contains(&k) {
                    Ok(k)
                } else {
                    Err(self.invalid(
                        &format!("{path}.node"),
                        k,
                        format!("must be a shaft node, 1 <= node <= {n}"),
                    ))
                }
            }
            (Some(z), None) => {
                let p = format!("{path}.z");
                self.finite(&p, z, "m")?;
                let len = mesh.length();
                let tol = crate::derived::POSITION_TOLERANCE * len + 1e-12;
                if z < -tol || z > len + tol {
                    return Err(self.invalid(
                        &p,
                        z,
                        format!("must lie on the shaft, 0 <= z <= {len} (m)"),
                    ));
                }
                mesh.node_at(z).ok_or_else(|| {
                    let near = mesh
                        .nearest_node(z)
                        .map(|(k, zn)| format!(" (nearest: node {k} at z = {zn} m)"))
                        .unwrap_or_default();
                    self.invalid(
                        &p,
                        z,
                        format!("must coincide with a shaft node after subdivision{near}"),
                    )
                })
            }
        }
    }
}

/// Validates a model (see the module doc); `source` names it in messages.
pub(crate) fn validate(model: &Model, ck: &Checker<'_>) -> R {
    ck.nonneg("operating.speed_rpm", model.operating.speed_rpm, "rpm")?;
    ck.positive("gravity.g", model.gravity.g, "m/s^2")?;
    materials(model, ck)?;
    let mesh = if model.is_lumped() {
        crate::lumped::validate(model, ck)?
    } else {
        if !model.couplings.is_empty() {
            return Err(ck.structure(
                "couplings",
                "[[couplings]] connect the nodes of a lumped rotor (no [shaft]); a shaft couples its nodes itself",
            ));
        }
        shaft(model, ck)?;
        let mesh = model.mesh();
        disks(model, ck, &mesh)?;
        mesh
    };
    for (i, p) in model.point_masses.iter().enumerate() {
        let path = format!("point_masses[{i}]");
        ck.position(&path, p.z, p.node, &mesh)?;
        ck.nonneg(&format!("{path}.m"), p.m, "kg")?;
    }
    pedestals(model, ck)?;
    bearings(model, ck, &mesh)?;
    pedestals_carried(model, ck)?;
    if model.is_lumped() {
        crate::lumped::grounded(model, ck, &mesh)?;
    }
    for (i, u) in model.unbalance.iter().enumerate() {
        let path = format!("unbalance[{i}]");
        ck.position(&path, u.z, u.node, &mesh)?;
        ck.nonneg(&format!("{path}.magnitude"), u.magnitude, "kg*m")?;
        ck.finite(&format!("{path}.phase_deg"), u.phase_deg, "deg")?;
    }
    crate::harmonic::validate(model, ck, &mesh)?;
    rubs(model, ck, &mesh)?;
    integrator(&model.integrator, ck)?;
    crate::start::validate(model, ck)?;
    probes(model, ck)
}

fn materials(model: &Model, ck: &Checker<'_>) -> R {
    if model.materials.is_empty() && !model.is_lumped() {
        return Err(ck.structure("materials", "at least one [[materials]] entry is required"));
    }
    for (i, m) in model.materials.iter().enumerate() {
        let p = format!("materials[{i}]");
        if m.name.trim().is_empty() {
            return Err(ck.invalid(&format!("{p}.name"), "\"\"", "must be a non-empty name"));
        }
        if model.materials[..i].iter().any(|o| o.name == m.name) {
            return Err(ck.invalid(&format!("{p}.name"), &m.name, "duplicate material name"));
        }
        ck.positive(&format!("{p}.E"), m.e, "Pa")?;
        ck.positive(&format!("{p}.rho"), m.rho, "kg/m^3")?;
        match (m.nu, m.g) {
            (None, None) => {
                return Err(ck.structure(&p, "give Poisson's ratio `nu` or shear modulus `G`"))
            }
            (Some(nu), None) => ck.poisson(&format!("{p}.nu"), nu)?,
            (None, Some(g)) => {
                ck.positive(&format!("{p}.G"), g, "Pa")?;
                ck.poisson(&format!("{p}.G"), m.e / (2.0 * g) - 1.0)
                    .map_err(|_| {
                        ck.invalid(
                            &format!("{p}.G"),
                            g,
                            "implies nu = E/(2G) - 1 outside (0, 0.5)",
                        )
                    })?;
            }
            (Some(nu), Some(g)) => {
                ck.poisson(&format!("{p}.nu"), nu)?;
                ck.positive(&format!("{p}.G"), g, "Pa")?;
                let g_nu = m.e / (2.0 * (1.0 + nu));
                if ((g - g_nu) / g_nu).abs() > 1e-6 {
                    return Err(ck.invalid(
                        &format!("{p}.G"),
                        g,
                        format!("must equal E/(2(1+nu)) = {g_nu} Pa to 1e-6 when both nu and G are given"),
                    ));
                }
            }
        }
    }
    Ok(())
}

fn material_ref(model: &Model, ck: &Checker<'_>, path: &str, name: &str) -> R {
    if model.material_index(name).is_some() {
        Ok(())
    } else {
        let known: Vec<&str> = model.materials.iter().map(|m| m.name.as_str()).collect();
        Err(ck.invalid(
            path,
            format!("\"{name}\""),
            format!("unknown material (defined: {})", known.join(", ")),
        ))
    }
}

fn shaft(model: &Model, ck: &Checker<'_>) -> R {
    let s = &model.shaft;
    material_ref(model, ck, "shaft.material", &s.material)?;
    if let ShearCoefficient::Value(k) = s.shear_coefficient {
        if !(k.is_finite() && k > 0.0 && k <= 1.0) {
            return Err(ck.invalid(
                "shaft.shear_coefficient",
                k,
                "must be \"cowper\", \"hutchinson\" or a number with 0 < kappa <= 1",
            ));
        }
    }
    let total: usize = s
        .sections
        .iter()
        .map(|x| x.elements)
        .fold(0, usize::saturating_add);
    if total > MAX_ELEMENTS {
        return Err(ck.invalid(
            "shaft.sections",
            format!("{total} elements in total"),
            format!(
                "must be <= {MAX_ELEMENTS} elements in total (dense matrices of 4 DOF per node)"
            ),
        ));
    }
    if s.sections.is_empty() {
        return Err(ck.structure(
            "shaft.sections",
            "at least one [[shaft.sections]] entry is required",
        ));
    }
    for (i, sec) in s.sections.iter().enumerate() {
        let p = format!("shaft.sections[{i}]");
        ck.positive(&format!("{p}.length"), sec.length, "m")?;
        ck.positive(&format!("{p}.outer_diameter"), sec.outer_diameter, "m")?;
        let pi = format!("{p}.inner_diameter");
        ck.nonneg(&pi, sec.inner_diameter, "m")?;
        if sec.inner_diameter >= sec.outer_diameter {
            return Err(ck.invalid(
                &pi,
                sec.inner_diameter,
                format!("must be < outer_diameter = {} (m)", sec.outer_diameter),
            ));
        }
        if !(1..=MAX_ELEMENTS).contains(&sec.elements) {
            return Err(ck.invalid(
                &format!("{p}.elements"),
                sec.elements,
                format!("must be an integer with 1 <= elements <= {MAX_ELEMENTS}"),
            ));
        }
        if let Some(m) = &sec.material {
            material_ref(model, ck, &format!("{p}.material"), m)?;
        }
    }
    Ok(())
}

pub(crate) fn disks(model: &Model, ck: &Checker<'_>, mesh: &Mesh) -> R {
    for (i, d) in model.disks.iter().enumerate() {
        let p = format!("disks[{i}]");
        ck.position(&p, d.z, d.node, mesh)?;
        let geometry = d.width.is_some() || d.bore.is_some();
        let inertia = d.m.is_some() || d.id.is_some() || d.ip.is_some();
        if let Some(od) = d.outer_diameter {
            ck.positive(&format!("{p}.outer_diameter"), od, "m")?;
        }
        match (geometry, inertia) {
            (true, true) => {
                return Err(ck.structure(
                    &p,
                    "give geometry (width, bore, outer_diameter) or inertia (m, Id, Ip), not both",
                ))
            }
            (false, false) => return Err(ck.structure(
                &p,
                "missing disk data: give width, bore, outer_diameter (and material) or m, Id, Ip",
            )),
            (true, false) => {
                let (Some(w), Some(b), Some(od)) = (d.width, d.bore, d.outer_diameter) else {
                    return Err(ck.structure(
                        &p,
                        "geometry form needs all of `width`, `bore`, `outer_diameter` (m)",
                    ));
                };
                ck.positive(&format!("{p}.width"), w, "m")?;
                ck.nonneg(&format!("{p}.bore"), b, "m")?;
                if b >= od {
                    return Err(ck.invalid(
                        &format!("{p}.bore"),
                        b,
                        format!("must be < outer_diameter = {od} (m)"),
                    ));
                }
                if let Some(m) = &d.material {
                    material_ref(model, ck, &format!("{p}.material"), m)?;
                }
            }
            (false, true) => {
                let (Some(m), Some(id), Some(ip)) = (d.m, d.id, d.ip) else {
                    return Err(ck.structure(
                        &p,
                        "inertia form needs all of `m` (kg), `Id`, `Ip` (kg*m^2)",
                    ));
                };
                ck.positive(&format!("{p}.m"), m, "kg")?;
                ck.nonneg(&format!("{p}.Id"), id, "kg*m^2")?;
                ck.nonneg(&format!("{p}.Ip"), ip, "kg*m^2")?;
                if d.material.is_some() {
                    return Err(ck.structure(
                        &p,
                        "`material` belongs to the geometry form; remove it or give width/bore",
                    ));
                }
            }
        }
        ck.nonneg(&format!("{p}.unbalance"), d.unbalance, "kg*m")?;
        ck.finite(
            &format!("{p}.unbalance_phase_deg"),
            d.unbalance_phase_deg,
            "deg",
        )?;
    }
    Ok(())
}

/// The coefficient names of a bearing with their values and sign rule
/// (true = direct, must be ≥ 0).
pub(crate) fn bearing_coefficients(
    b: &Bearing,
) -> [(&'static str, Option<&Coefficient>, bool); 10] {
    [
        ("k", b.k.as_ref(), true),
        ("c", b.c.as_ref(), true),
        ("kxx", b.kxx.as_ref(), true),
        ("kyy", b.kyy.as_ref(), true),
        ("kxy", b.kxy.as_ref(), false),
        ("kyx", b.kyx.as_ref(), false),
        ("cxx", b.cxx.as_ref(), true),
        ("cyy", b.cyy.as_ref(), true),
        ("cxy", b.cxy.as_ref(), false),
        ("cyx", b.cyx.as_ref(), false),
    ]
}

fn bearings(model: &Model, ck: &Checker<'_>, mesh: &Mesh) -> R {
    for (i, b) in model.bearings.iter().enumerate() {
        let p = format!("bearings[{i}]");
        ck.position(&p, b.z, b.node, mesh)?;
        if b.k.is_some() && (b.kxx.is_some() || b.kyy.is_some()) {
            return Err(ck.structure(&p, "give the isotropic `k` or `kxx`/`kyy`, not both"));
        }
        if b.c.is_some() && (b.cxx.is_some() || b.cyy.is_some()) {
            return Err(ck.structure(&p, "give the isotropic `c` or `cxx`/`cyy`, not both"));
        }
        let n_speeds = match &b.speeds_rpm {
            None => None,
            Some(s) => {
                if s.is_empty() {
                    return Err(
                        ck.structure(&format!("{p}.speeds_rpm"), "must list at least one speed")
                    );
                }
                for (j, &v) in s.iter().enumerate() {
                    ck.nonneg(&format!("{p}.speeds_rpm[{j}]"), v, "rpm")?;
                    if j > 0 && v <= s[j - 1] {
                        return Err(ck.invalid(
                            &format!("{p}.speeds_rpm[{j}]"),
                            v,
                            format!(
                                "speeds must be strictly increasing (previous {} rpm)",
                                s[j - 1]
                            ),
                        ));
                    }
                }
                Some(s.len())
            }
        };
        for (name, coef, direct) in bearing_coefficients(b) {
            let Some(coef) = coef else { continue };
            let unit = if name.starts_with('k') {
                "N/m"
            } else {
                "N*s/m"
            };
            let cp = format!("{p}.{name}");
            let values: Vec<(String, f64)> = match coef {
                Coefficient::Value(v) => vec![(cp.clone(), *v)],
                Coefficient::Table(t) => {
                    match n_speeds {
                        None => {
                            return Err(ck.structure(
                                &cp,
                                "a list of values needs `speeds_rpm` in the same bearing",
                            ))
                        }
                        Some(n) if n != t.len() => {
                            return Err(ck.invalid(
                                &cp,
                                format!("[{} values]", t.len()),
                                format!("must have one value per speed in speeds_rpm ({n})"),
                            ))
                        }
                        _ => {}
                    }
                    t.iter()
                        .enumerate()
                        .map(|(j, v)| (format!("{cp}[{j}]"), *v))
                        .collect()
                }
            };
            for (vp, v) in values {
                if direct {
                    ck.nonneg(&vp, v, unit)?;
                } else {
                    ck.finite(&vp, v, unit)?;
                }
            }
        }
        if let Some(name) = &b.pedestal {
            if let Some(q) = model.pedestals.iter().find(|q| &q.name == name) {
                if b.speeds_rpm.is_some() && q.directions.len() != 2 {
                    return Err(ck.invalid(
                        &format!("{p}.pedestal"),
                        format!("\"{name}\""),
                        "a tabulated bearing (speeds_rpm) needs a pedestal with directions = [\"x\", \"y\"]",
                    ));
                }
            }
            if !model.pedestals.iter().any(|q| &q.name == name) {
                let known: Vec<&str> = model.pedestals.iter().map(|q| q.name.as_str()).collect();
                return Err(ck.invalid(
                    &format!("{p}.pedestal"),
                    format!("\"{name}\""),
                    format!(
                        "unknown pedestal (defined: {})",
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known.join(", ")
                        }
                    ),
                ));
            }
        }
    }
    Ok(())
}

fn pedestals(model: &Model, ck: &Checker<'_>) -> R {
    for (i, q) in model.pedestals.iter().enumerate() {
        let p = format!("pedestals[{i}]");
        if q.name.trim().is_empty() {
            return Err(ck.invalid(&format!("{p}.name"), "\"\"", "must be a non-empty name"));
        }
        if model.pedestals[..i].iter().any(|o| o.name == q.name) {
            return Err(ck.invalid(&format!("{p}.name"), &q.name, "duplicate pedestal name"));
        }
        let dirs = &q.directions;
        if dirs.is_empty() || dirs.len() > 2 || (dirs.len() == 2 && dirs[0] == dirs[1]) {
            return Err(ck.invalid(
                &format!("{p}.directions"),
                format!("{dirs:?}"),
                "must be [\"y\"], [\"x\"] or [\"x\", \"y\"]",
            ));
        }
        ck.positive(&format!("{p}.mass"), q.mass, "kg")?;
        ck.nonneg(&format!("{p}.c_f"), q.c_f, "N*s/m")?;
        let sp = format!("{p}.support");
        match &q.support {
            Support::Linear { k } => ck.positive(&format!("{sp}.k"), *k, "N/m")?,
            Support::Rigid => {}
            Support::Looseness {
                gap,
                kf1,
                kf2,
                kf3,
                direction,
                k_other,
                ..
            } => {
                ck.positive(&format!("{sp}.gap"), *gap, "m")?;
                ck.positive(&format!("{sp}.kf2"), *kf2, "N/m")?;
                ck.positive(&format!("{sp}.kf3"), *kf3, "N/m")?;
                if let Some(k1) = kf1 {
                    ck.nonneg(&format!("{sp}.kf1"), *k1, "N/m")?;
                }
                if kf1.is_none() && kf3 < kf2 {
                    if let Support::Looseness {
                        pieces: Pieces::ThreePiece,
                        ..
                    } = q.support
                    {
                        return Err(ck.invalid(
                            &format!("{sp}.kf3"),
                            kf3,
                            format!("default kf1 = kf3 - kf2 would be negative: give kf1 or make kf3 >= kf2 = {kf2}"),
                        ));
                    }
                }
                if !dirs.contains(direction) {
                    return Err(ck.invalid(
                        &format!("{sp}.direction"),
                        format!("{direction:?}").to_lowercase(),
                        "must be one of the pedestal's directions",
                    ));
                }
                if let Some(k) = k_other {
                    ck.positive(&format!("{sp}.k_other"), *k, "N/m")?;
                }
            }
        }
    }
    Ok(())
}

/// Every pedestal carries a bearing. Checked after the bearings, so that a
/// misspelled `bearings[i].pedestal` is reported as the bad reference it is,
/// not as the pedestal it was meant for carrying nothing.
fn pedestals_carried(model: &Model, ck: &Checker<'_>) -> R {
    for (i, q) in model.pedestals.iter().enumerate() {
        if !model
            .bearings
            .iter()
            .any(|b| b.pedestal.as_deref() == Some(q.name.as_str()))
        {
            return Err(ck.structure(&format!("pedestals[{i}]"), format!("pedestal \"{}\" carries no bearing (set `pedestal = \"{}\"` in a [[bearings]] entry)", q.name, q.name)));
        }
    }
    Ok(())
}

fn rubs(model: &Model, ck: &Checker<'_>, mesh: &Mesh) -> R {
    for (i, r) in model.faults.rub.iter().enumerate() {
        let p = format!("faults.rub[{i}]");
        let node = ck.position(&p, r.z, r.node, mesh)?;
        ck.positive(&format!("{p}.clearance"), r.clearance, "m")?;
        ck.nonneg(
            &format!("{p}.friction_coefficient"),
            r.friction_coefficient,
            "-",
        )?;
        ck.nonneg(&format!("{p}.v_reg"), r.v_reg, "m/s")?;
        if let Some(rc) = r.contact_radius {
            ck.positive(&format!("{p}.contact_radius"), rc, "m")?;
        } else if model.rub_contact_radius(i, node).is_none() {
            return Err(ck.structure(
                &p,
                format!("no disk with an outer_diameter at node {node}: give `contact_radius` (m)"),
            ));
        }
        let hertz_fields = r.a.is_some()
            || r.hertz_formula.is_some()
            || r.e1.is_some()
            || r.e2.is_some()
            || r.nu1.is_some()
            || r.nu2.is_some()
            || r.rho1.is_some()
            || r.rho2.is_some();
        match r.normal {
            NormalKind::Linear => {
                if hertz_fields {
                    return Err(ck.structure(&p, "Hertz fields (a, hertz_formula, E1, nu1, E2, nu2, rho1, rho2) need `normal = \"hertz\"`"));
                }
                match r.k_r {
                    None => return Err(ck.structure(&p, "`normal = \"linear\"` needs `k_r` (N/m)")),
                    Some(k) => ck.positive(&format!("{p}.k_r"), k, "N/m")?,
                }
            }
            NormalKind::Hertz => {
                if r.k_r.is_some() {
                    return Err(ck.structure(&p, "`k_r` belongs to `normal = \"linear\"`"));
                }
                match (r.a, r.hertz_formula) {
                    (Some(_), Some(_)) => return Err(ck.structure(&p, "give `a` or `hertz_formula`, not both")),
                    (None, None) => {
                        return Err(ck.structure(&p, "`normal = \"hertz\"` needs `a` (m) or `hertz_formula = \"eq4\"|\"eq5\"` with E1, nu1, E2, nu2"))
                    }
                    (Some(a), None) => ck.positive(&format!("{p}.a"), a, "m")?,
                    (None, Some(f)) => {
                        let (Some(e1), Some(nu1), Some(e2), Some(nu2)) = (r.e1, r.nu1, r.e2, r.nu2) else {
                            return Err(ck.structure(&p, "`hertz_formula` needs E1, nu1, E2, nu2"));
                        };
                        ck.positive(&format!("{p}.E1"), e1, "Pa")?;
                        ck.positive(&format!("{p}.E2"), e2, "Pa")?;
                        ck.poisson(&format!("{p}.nu1"), nu1)?;
                        ck.poisson(&format!("{p}.nu2"), nu2)?;
                        if let Some(r1) = r.rho1 {
                            ck.positive(&format!("{p}.rho1"), r1, "m")?;
                        }
                        let rho1 = model.rub_rho1(i, node).unwrap_or(f64::NAN);
                        match f {
                            HertzFormula::Eq5 => {
                                if r.rho2.is_some() {
                                    return Err(ck.structure(&p, "`rho2` is used by `hertz_formula = \"eq4\"` only"));
                                }
                            }
                            HertzFormula::Eq4 => match r.rho2 {
                                None => return Err(ck.structure(&p, "`hertz_formula = \"eq4\"` needs `rho2` (m)")),
                                Some(r2) => {
                                    if !(r2.is_finite() && r2 > rho1) {
                                        return Err(ck.invalid(
                                            &format!("{p}.rho2"),
                                            r2,
                                            format!("must be finite and > rho1 = {rho1} (m)"),
                                        ));
                                    }
                                }
                            },
                        }
                    }
                }
            }
        }
    }
    Ok(())
}

fn integrator(it: &Integrator, ck: &Checker<'_>) -> R {
    let p = "integrator";
    match it.scheme {
        Scheme::Newmark => {
            if it.alpha != 0.0 {
                return Err(ck.invalid(
                    "integrator.alpha",
                    it.alpha,
                    "must be 0 for scheme = \"newmark\" (use scheme = \"hht\")",
                ));
            }
        }
        Scheme::Hht => {
            if !(it.alpha.is_finite() && (-1.0 / 3.0..=0.0).contains(&it.alpha)) {
                return Err(ck.invalid(
                    "integrator.alpha",
                    it.alpha,
                    "must be finite with -1/3 <= alpha <= 0",
                ));
            }
        }
    }
    if let Some(g) = it.gamma {
        if !(g.is_finite() && (0.5..=1.0).contains(&g)) {
            return Err(ck.invalid(
                "integrator.gamma",
                g,
                "must be finite with 0.5 <= gamma <= 1",
            ));
        }
    }
    if let Some(b) = it.beta {
        if !(b.is_finite() && b > 0.0 && b <= 0.5) {
            return Err(ck.invalid("integrator.beta", b, "must be finite with 0 < beta <= 0.5"));
        }
    }
    if !(1..=MAX_STEPS_PER_REV).contains(&it.steps_per_rev) {
        return Err(ck.invalid(
            "integrator.steps_per_rev",
            it.steps_per_rev,
            format!("must be an integer in [1, {MAX_STEPS_PER_REV}]"),
        ));
    }
    if !(1..=MAX_REVS).contains(&it.revs) {
        return Err(ck.invalid(
            "integrator.revs",
            it.revs,
            format!("must be an integer in [1, {MAX_REVS}]"),
        ));
    }
    if it.steps_per_rev.saturating_mul(it.revs) > MAX_TOTAL_STEPS {
        return Err(ck.invalid(
            "integrator.revs",
            it.revs,
            format!(
                "steps_per_rev × revs = {} exceeds the bound of {MAX_TOTAL_STEPS} time steps per run",
                it.steps_per_rev.saturating_mul(it.revs)
            ),
        ));
    }
    if it.discard_revs >= it.revs {
        return Err(ck.invalid(
            "integrator.discard_revs",
            it.discard_revs,
            format!("must be < revs = {}", it.revs),
        ));
    }
    ck.positive("integrator.tol_residual", it.tol_residual, "-")?;
    ck.positive("integrator.tol_increment", it.tol_increment, "-")?;
    if it.max_iterations < 1 {
        return Err(ck.invalid(
            "integrator.max_iterations",
            it.max_iterations,
            "must be an integer >= 1",
        ));
    }
    let _ = p;
    Ok(())
}

/// Parses `node4.y`, `4.y` or `y4` into (node, direction name).
pub fn parse_probe(name: &str) -> Option<(usize, &'static str)> {
    let s = name.trim().to_ascii_lowercase();
    let dir = |d: &str| -> Option<&'static str> {
        match d {
            "x" => Some("x"),
            "y" => Some("y"),
            "rx" => Some("rx"),
            "ry" => Some("ry"),
            _ => None,
        }
    };
    if let Some((n, d)) = s.split_once('.') {
        let n = n.strip_prefix("node").unwrap_or(n);
        return Some((n.parse().ok()?, dir(d)?));
    }
    for prefix in ["rx", "ry", "x", "y"] {
        if let Some(rest) = s.strip_prefix(prefix) {
            if let Ok(n) = rest.parse() {
                return Some((n, dir(prefix)?));
            }
        }
    }
    None
}

fn probes(model: &Model, ck: &Checker<'_>) -> R {
    let n_shaft = model.n_shaft_nodes();
    for (i, name) in model.output.probes.iter().enumerate() {
        let p = format!("output.probes[{i}]");
        // physical names (`disk2.y`, `pedestal.y`, `z=0.48.x`): crate::probe_names
        match model.probe_dof(name) {
            Ok(Some(_)) => continue,
            Ok(None) => {}
            Err(rule) => return Err(ck.invalid(&p, format!("\"{name}\""), rule)),
        }
        let Some((node, dir)) = parse_probe(name) else {
            return Err(ck.invalid(
                &p,
                format!("\"{name}\""),
                "must name a DOF like \"node4.y\" (directions x, y, rx, ry)",
            ));
        };
        if !model.has_dof(node, dir) {
            return Err(ck.invalid(
                &p,
                format!("\"{name}\""),
                format!(
                    "no such DOF: {} nodes 1..={n_shaft} have {}; pedestal nodes {} have only their directions (a rigid pedestal has none)",
                    if model.is_lumped() { "lumped" } else { "shaft" },
                    if model.is_lumped() { "x, y" } else { "x, y, rx, ry" },
                    if model.pedestals.is_empty() {
                        "(none)".to_string()
                    } else {
                        format!("{}..={}", n_shaft + 1, n_shaft + model.pedestals.len())
                    }
                ),
            ));
        }
    }
    Ok(())
}

impl Model {
    /// Contact radius of rub `i` at shaft node `node` (m): the explicit
    /// `contact_radius`, else half the outer diameter of a disk at that node.
    pub fn rub_contact_radius(&self, i: usize, node: usize) -> Option<f64> {
        let r = self.faults.rub.get(i)?;
        if let Some(rc) = r.contact_radius {
            return Some(rc);
        }
        let mesh = self.mesh();
        self.disks
            .iter()
            .filter(|d| self.locate(&mesh, d.z, d.node) == Some(node))
            .find_map(|d| d.outer_diameter.map(|od| od / 2.0))
    }

    /// Hertz ρ1 of rub `i` (m): `rho1`, else the contact radius.
    pub fn rub_rho1(&self, i: usize, node: usize) -> Option<f64> {
        let r = self.faults.rub.get(i)?;
        r.rho1.or_else(|| self.rub_contact_radius(i, node))
    }

    /// Hertz structure constant a of rub `i` (m): given, or by Eq. 4 / Eq. 5.
    pub fn rub_hertz_a(&self, i: usize, node: usize) -> Option<f64> {
        let r = self.faults.rub.get(i)?;
        if let Some(a) = r.a {
            return Some(a);
        }
        let (e1, nu1, e2, nu2) = (r.e1?, r.nu1?, r.e2?, r.nu2?);
        let rho1 = self.rub_rho1(i, node)?;
        Some(match r.hertz_formula? {
            HertzFormula::Eq5 => crate::derived::hertz_a_eq5(e1, nu1, e2, nu2, rho1, r.clearance),
            HertzFormula::Eq4 => crate::derived::hertz_a_eq4(e1, nu1, e2, nu2, rho1, r.rho2?),
        })
    }

    /// Shaft node of an item placed by `z` or `node` (None if neither, both,
    /// or not on a node).
    pub fn locate(&self, mesh: &Mesh, z: Option<f64>, node: Option<usize>) -> Option<usize> {
        match (z, node) {
            (Some(z), None) => mesh.node_at(z),
            (None, Some(n)) if (1..=mesh.n_nodes()).contains(&n) => Some(n),
            _ => None,
        }
    }

    /// Mass, diametral and polar inertia of disk `i` (kg, kg·m²).
    pub fn disk_inertia(&self, i: usize) -> Option<(f64, f64, f64)> {
        disk_properties(self, self.disks.get(i)?)
    }
}
