//! The SI unit of a numeric model field, by its dotted path, for axis
//! labels and messages: `faults.rub[0].k_r` → `N/m`, `speed` → `rpm`,
//! `pedestals[0].support.kf2` → `N/m`.
//!
//! Paths are those of the canonical TOML tree (see
//! [`crate::overrides`]); indices are ignored (`bearings[2].k` is
//! `bearings.k`). The override aliases resolve the same way: `speed` (and
//! `speed_rpm`) is `operating.speed_rpm`, `rub.<field>` is
//! `faults.rub.<field>`, `looseness.<field>` is `pedestals.support.<field>`,
//! and otherwise a `<head>.<field>` or bare `<field>` is the one field of
//! the table that ends in it (and has a segment `<head>`). Anything else is
//! unknown: `None`, and callers say "model-file units".
//!
//! Units are written for reading (`N·s/m`, `kg·m²`); dimensionless fields
//! are `-`, counts (`elements`, `revs`) are not listed.

/// Index-free field path → unit, for every physical number of a model file.
pub const FIELD_UNITS: &[(&str, &str)] = &[
    ("operating.speed_rpm", "rpm"),
    ("gravity.g", "m/s²"),
    ("materials.E", "Pa"),
    ("materials.G", "Pa"),
    ("materials.rho", "kg/m³"),
    ("materials.nu", "-"),
    ("shaft.sections.length", "m"),
    ("shaft.sections.outer_diameter", "m"),
    ("shaft.sections.inner_diameter", "m"),
    ("disks.z", "m"),
    ("disks.width", "m"),
    ("disks.bore", "m"),
    ("disks.outer_diameter", "m"),
    ("disks.m", "kg"),
    ("disks.Id", "kg·m²"),
    ("disks.Ip", "kg·m²"),
    ("disks.unbalance", "kg·m"),
    ("disks.unbalance_phase_deg", "deg"),
    ("point_masses.z", "m"),
    ("point_masses.m", "kg"),
    ("bearings.z", "m"),
    ("bearings.k", "N/m"),
    ("bearings.kxx", "N/m"),
    ("bearings.kyy", "N/m"),
    ("bearings.kxy", "N/m"),
    ("bearings.kyx", "N/m"),
    ("bearings.c", "N·s/m"),
    ("bearings.cxx", "N·s/m"),
    ("bearings.cyy", "N·s/m"),
    ("bearings.cxy", "N·s/m"),
    ("bearings.cyx", "N·s/m"),
    ("bearings.speeds_rpm", "rpm"),
    ("pedestals.mass", "kg"),
    ("pedestals.c_f", "N·s/m"),
    ("pedestals.support.k", "N/m"),
    ("pedestals.support.gap", "m"),
    ("pedestals.support.kf1", "N/m"),
    ("pedestals.support.kf2", "N/m"),
    ("pedestals.support.kf3", "N/m"),
    ("pedestals.support.k_other", "N/m"),
    ("unbalance.z", "m"),
    ("unbalance.magnitude", "kg·m"),
    ("unbalance.phase_deg", "deg"),
    ("harmonic_forces.z", "m"),
    ("harmonic_forces.amplitude", "N"),
    ("harmonic_forces.phase_deg", "deg"),
    ("faults.rub.z", "m"),
    ("faults.rub.clearance", "m"),
    ("faults.rub.k_r", "N/m"),
    ("faults.rub.a", "m"),
    ("faults.rub.E1", "Pa"),
    ("faults.rub.E2", "Pa"),
    ("faults.rub.nu1", "-"),
    ("faults.rub.nu2", "-"),
    ("faults.rub.rho1", "m"),
    ("faults.rub.rho2", "m"),
    ("faults.rub.friction_coefficient", "-"),
    ("faults.rub.v_reg", "m/s"),
    ("faults.rub.contact_radius", "m"),
    ("integrator.alpha", "-"),
    ("integrator.beta", "-"),
    ("integrator.gamma", "-"),
    ("integrator.tol_residual", "-"),
    ("integrator.tol_increment", "-"),
];

/// `path` without `[i]` indices, or `None` when it is not a dotted path.
fn strip_indices(path: &str) -> Option<String> {
    let mut out = Vec::new();
    for part in path.trim().split('.') {
        let key = part.split('[').next().unwrap_or("");
        if key.is_empty() {
            return None;
        }
        out.push(key);
    }
    Some(out.join("."))
}

/// The unit of the model field at `path` (see the module doc), `None` when
/// the path is not a known physical field.
pub fn unit_of_path(path: &str) -> Option<&'static str> {
    let p = strip_indices(path)?;
    let p = match p.as_str() {
        "speed" | "speed_rpm" => "operating.speed_rpm".to_string(),
        _ => match p.split_once('.') {
            Some(("rub", f)) => format!("faults.rub.{f}"),
            Some(("looseness", f)) => format!("pedestals.support.{f}"),
            _ => p,
        },
    };
    if let Some((_, u)) = FIELD_UNITS.iter().find(|(k, _)| *k == p) {
        return Some(u);
    }
    // `<head>.<field>` or `<field>`: the one table entry ending in `.<field>`
    // (with a segment `<head>`).
    let (head, field) = match p.rsplit_once('.') {
        Some((h, f)) => (Some(h), f),
        None => (None, p.as_str()),
    };
    let mut hits = FIELD_UNITS.iter().filter(|(k, _)| {
        let segs: Vec<&str> = k.split('.').collect();
        segs.last() == Some(&field)
            && head.is_none_or(|h| h.split('.').all(|s| segs[..segs.len() - 1].contains(&s)))
    });
    match (hits.next(), hits.next()) {
        (Some((_, u)), None) => Some(u),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{numeric_paths, presets, Model};

    #[test]
    fn paths_and_aliases() {
        assert_eq!(unit_of_path("faults.rub[0].k_r"), Some("N/m"));
        assert_eq!(unit_of_path("rub.k_r"), Some("N/m"));
        assert_eq!(unit_of_path("speed"), Some("rpm"));
        assert_eq!(unit_of_path("pedestals[0].support.kf2"), Some("N/m"));
        assert_eq!(unit_of_path("looseness.gap"), Some("m"));
        assert_eq!(unit_of_path("bearings[1].c"), Some("N·s/m"));
        assert_eq!(unit_of_path("pedestals[0].mass"), Some("kg"));
        assert_eq!(unit_of_path("clearance"), Some("m"));
        // `z` ends many fields, `m` two: ambiguous without a head
        assert_eq!(unit_of_path("z"), None);
        assert_eq!(unit_of_path("disks.m"), Some("kg"));
        assert_eq!(unit_of_path("shaft.sections[0].elements"), None);
        assert_eq!(unit_of_path("nonsense.path"), None);
    }

    // Every entry of the table is a field of a real model: each exists among
    // the numeric paths of a preset (indices stripped) or is an optional
    // field the presets leave out or their canonical tree omits at its
    // default (listed here by name).
    #[test]
    fn table_entries_are_model_fields() {
        let mut known: Vec<String> = Vec::new();
        for name in presets::names() {
            let m = Model::from_toml_str(presets::toml(name).unwrap(), name).unwrap();
            known.extend(
                numeric_paths(&m)
                    .unwrap()
                    .iter()
                    .filter_map(|p| strip_indices(p)),
            );
        }
        let optional = [
            "shaft.sections.inner_diameter",
            "disks.unbalance_phase_deg",
            "materials.G",
            "disks.m",
            "disks.Id",
            "disks.Ip",
            "point_masses.z",
            "point_masses.m",
            "bearings.kxx",
            "bearings.kyy",
            "bearings.kxy",
            "bearings.kyx",
            "bearings.cxx",
            "bearings.cyy",
            "bearings.cxy",
            "bearings.cyx",
            "bearings.speeds_rpm",
            "pedestals.support.k",
            "pedestals.support.kf1",
            "pedestals.support.k_other",
            "unbalance.z",
            "unbalance.magnitude",
            "unbalance.phase_deg",
            "harmonic_forces.z",
            "harmonic_forces.amplitude",
            "harmonic_forces.phase_deg",
            "faults.rub.a",
            "faults.rub.E1",
            "faults.rub.E2",
            "faults.rub.nu1",
            "faults.rub.nu2",
            "faults.rub.rho1",
            "faults.rub.rho2",
            "faults.rub.contact_radius",
            "integrator.beta",
            "integrator.gamma",
        ];
        let missing: Vec<&str> = FIELD_UNITS
            .iter()
            .map(|(k, _)| *k)
            .filter(|k| !(known.iter().any(|p| p == k) || optional.contains(k)))
            .collect();
        assert!(missing.is_empty(), "not fields of any preset: {missing:?}");
    }
}
