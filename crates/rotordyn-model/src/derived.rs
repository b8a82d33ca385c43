//! Quantities derived from a model: the shaft mesh (node positions, element
//! geometry), section properties, shear coefficients, disk inertias and the
//! Hertz structure constant. Validation and assembly both use these, so a
//! number is computed in exactly one place.
//!
//! - Circular annulus d_i < d_o: A = π(d_o² − d_i²)/4, I = π(d_o⁴ − d_i⁴)/64.
//! - Cowper (1966) κ for a hollow circle, m = d_i/d_o:
//!   κ = 6(1+ν)(1+m²)² / ((7+6ν)(1+m²)² + (20+12ν)m²) (→ 6(1+ν)/(7+6ν) solid).
//! - Hutchinson (2001) κ for a hollow circle, outer radius a, inner b:
//!   κ = 6(a²+b²)²(1+ν)² / (7a⁴+34a²b²+7b⁴ + ν(12a⁴+48a²b²+12b⁴) + ν²(4a⁴+16a²b²+4b⁴)).
//! - Disk (annulus of width w, bore d, outer D): m = ρπ(D² − d²)w/4,
//!   Ip = m(D² + d²)/8, Id = Ip/2 + m·w²/12 (ROSS `DiskElement.from_geometry`).
//! - Hertz (paper Eq. 4/5): S = (1−ν1²)/E1 + (1−ν2²)/E2;
//!   Eq. 4 a = 0.8·∛(9/16·S²·(1/ρ1 − 1/ρ2)); Eq. 5 a = 0.8·∛(9/16·S²·c/ρ1²).

use crate::schema::{Disk, Material, Model, ShearCoefficient, ShearFormula};
use std::f64::consts::PI;

/// Relative tolerance for "an axial position coincides with a node":
/// |z − z_node| ≤ 1e-9·L_shaft + 1e-12 m.
pub const POSITION_TOLERANCE: f64 = 1e-9;

/// Geometry and material of one shaft element.
#[derive(Clone, Debug, PartialEq)]
pub struct ElementGeometry {
    /// Index of the section it belongs to.
    pub section: usize,
    /// Left node number (from 1); the right node is `left_node + 1`.
    pub left_node: usize,
    /// Length (m).
    pub length: f64,
    /// Outer diameter (m).
    pub outer_diameter: f64,
    /// Inner diameter (m).
    pub inner_diameter: f64,
    /// Index into `Model::materials`.
    pub material: usize,
}

impl ElementGeometry {
    /// Cross-section area A (m²).
    pub fn area(&self) -> f64 {
        PI * (self.outer_diameter.powi(2) - self.inner_diameter.powi(2)) / 4.0
    }
    /// Second moment of area I (m⁴).
    pub fn second_moment(&self) -> f64 {
        PI * (self.outer_diameter.powi(4) - self.inner_diameter.powi(4)) / 64.0
    }
}

/// The subdivided shaft.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// Axial positions of the shaft nodes (m), node n at index n − 1.
    pub nodes_z: Vec<f64>,
    /// Elements from left to right.
    pub elements: Vec<ElementGeometry>,
}

impl Mesh {
    /// Total shaft length (m).
    pub fn length(&self) -> f64 {
        self.nodes_z.last().copied().unwrap_or(0.0)
    }

    /// Number of shaft nodes.
    pub fn n_nodes(&self) -> usize {
        self.nodes_z.len()
    }

    /// Node number (from 1) at axial position z, if z is on a node.
    pub fn node_at(&self, z: f64) -> Option<usize> {
        let tol = POSITION_TOLERANCE * self.length() + 1e-12;
        self.nodes_z
            .iter()
            .position(|&zn| (zn - z).abs() <= tol)
            .map(|i| i + 1)
    }

    /// Node nearest to z (for error messages).
    pub fn nearest_node(&self, z: f64) -> Option<(usize, f64)> {
        self.nodes_z
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - z).abs().total_cmp(&(b.1 - z).abs()))
            .map(|(i, &zn)| (i + 1, zn))
    }
}

impl Model {
    /// Index of a material by name.
    pub fn material_index(&self, name: &str) -> Option<usize> {
        self.materials.iter().position(|m| m.name == name)
    }

    /// The subdivided shaft. Unknown materials map to index 0 (validation
    /// rejects them before any use).
    pub fn mesh(&self) -> Mesh {
        if self.is_lumped() {
            return crate::lumped::mesh(self);
        }
        let mut nodes_z = vec![0.0];
        let mut elements = Vec::new();
        let mut z0 = 0.0;
        let default_mat = self.material_index(&self.shaft.material).unwrap_or(0);
        for (s, sec) in self.shaft.sections.iter().enumerate() {
            let n = sec.elements.max(1);
            let le = sec.length / n as f64;
            let mat = sec
                .material
                .as_deref()
                .and_then(|m| self.material_index(m))
                .unwrap_or(default_mat);
            for i in 0..n {
                elements.push(ElementGeometry {
                    section: s,
                    left_node: nodes_z.len(),
                    length: le,
                    outer_diameter: sec.outer_diameter,
                    inner_diameter: sec.inner_diameter,
                    material: mat,
                });
                // position from the section start to avoid drift
                nodes_z.push(z0 + sec.length * (i + 1) as f64 / n as f64);
            }
            z0 += sec.length;
        }
        Mesh { nodes_z, elements }
    }

    /// Number of shaft nodes after subdivision.
    pub fn n_shaft_nodes(&self) -> usize {
        if self.is_lumped() {
            return crate::lumped::mesh(self).n_nodes();
        }
        1 + self
            .shaft
            .sections
            .iter()
            .map(|s| s.elements.max(1))
            .sum::<usize>()
    }

    /// Node number of pedestal `i` (0-based index in `pedestals`): after the
    /// last shaft node, in list order.
    pub fn pedestal_node(&self, i: usize) -> usize {
        self.n_shaft_nodes() + i + 1
    }

    /// Spin speed Ω (rad/s).
    pub fn omega_rad_s(&self) -> f64 {
        self.operating.speed_rpm * 2.0 * PI / 60.0
    }
}

impl Material {
    /// Shear modulus G (Pa): as given, else E/(2(1+ν)).
    pub fn shear_modulus(&self) -> f64 {
        match (self.g, self.nu) {
            (Some(g), _) => g,
            (None, Some(nu)) => self.e / (2.0 * (1.0 + nu)),
            (None, None) => f64::NAN,
        }
    }

    /// Poisson's ratio ν: as given, else E/(2G) − 1.
    pub fn poisson(&self) -> f64 {
        match (self.nu, self.g) {
            (Some(nu), _) => nu,
            (None, Some(g)) => self.e / (2.0 * g) - 1.0,
            (None, None) => f64::NAN,
        }
    }
}

/// Shear coefficient κ of a circular section (outer d_o, inner d_i) for ν.
pub fn shear_coefficient(choice: ShearCoefficient, nu: f64, d_o: f64, d_i: f64) -> f64 {
    match choice {
        ShearCoefficient::Value(k) => k,
        ShearCoefficient::Formula(ShearFormula::Cowper) => {
            let m2 = (d_i / d_o).powi(2);
            let r12 = (1.0 + m2).powi(2);
            6.0 * (1.0 + nu) * r12 / ((7.0 + 6.0 * nu) * r12 + (20.0 + 12.0 * nu) * m2)
        }
        ShearCoefficient::Formula(ShearFormula::Hutchinson) => {
            let a2 = (d_o / 2.0).powi(2);
            let b2 = (d_i / 2.0).powi(2);
            let (a4, b4, ab) = (a2 * a2, b2 * b2, a2 * b2);
            6.0 * (a2 + b2).powi(2) * (1.0 + nu).powi(2)
                / (7.0 * a4
                    + 34.0 * ab
                    + 7.0 * b4
                    + nu * (12.0 * a4 + 48.0 * ab + 12.0 * b4)
                    + nu * nu * (4.0 * a4 + 16.0 * ab + 4.0 * b4))
        }
    }
}

/// Mass, diametral and polar inertia of a disk (kg, kg·m², kg·m²).
/// `None` when the disk's data are incomplete or its material unknown.
pub fn disk_properties(model: &Model, disk: &Disk) -> Option<(f64, f64, f64)> {
    if let (Some(m), Some(id), Some(ip)) = (disk.m, disk.id, disk.ip) {
        return Some((m, id, ip));
    }
    if model.is_lumped() {
        // a lumped node has no tilt DOFs: Id, Ip are 0 or absent (validated)
        return disk.m.map(|m| (m, 0.0, 0.0));
    }
    let (w, d, big_d) = (disk.width?, disk.bore?, disk.outer_diameter?);
    let mat_name = disk.material.as_deref().unwrap_or(&model.shaft.material);
    let rho = model.materials.get(model.material_index(mat_name)?)?.rho;
    Some(annulus_disk(rho, w, d, big_d))
}

/// (m, Id, Ip) of an annular disk: density ρ, width w, bore d, outer D.
pub fn annulus_disk(rho: f64, w: f64, d: f64, big_d: f64) -> (f64, f64, f64) {
    let m = rho * PI * (big_d * big_d - d * d) * w / 4.0;
    let ip = m * (big_d * big_d + d * d) / 8.0;
    let id = ip / 2.0 + m * w * w / 12.0;
    (m, id, ip)
}

/// Hertz structure constant a by the paper's Eq. 5 (m):
/// a = 0.8·∛(9/16·S²·c/ρ1²), S = (1−ν1²)/E1 + (1−ν2²)/E2.
pub fn hertz_a_eq5(e1: f64, nu1: f64, e2: f64, nu2: f64, rho1: f64, clearance: f64) -> f64 {
    let s = (1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2;
    0.8 * (9.0 / 16.0 * s * s * clearance / (rho1 * rho1)).cbrt()
}

/// Hertz structure constant a by the paper's Eq. 4:
/// a = 0.8·∛(9/16·S²·(1/ρ1 − 1/ρ2)).
pub fn hertz_a_eq4(e1: f64, nu1: f64, e2: f64, nu2: f64, rho1: f64, rho2: f64) -> f64 {
    let s = (1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2;
    0.8 * (9.0 / 16.0 * s * s * (1.0 / rho1 - 1.0 / rho2)).cbrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// MODEL.md §4: for E1 = 2.07e11, E2 = 2.15e11, ν = 0.3, ρ1 = 40 mm,
    /// c = 210 µm, Eq. 5 gives a ≈ 1.41e-8 m (3 digits stated → 0.5 % band).
    #[test]
    fn hertz_eq5_paper_value() {
        let a = hertz_a_eq5(2.07e11, 0.3, 2.15e11, 0.3, 0.04, 210e-6);
        assert!((a / 1.41e-8 - 1.0).abs() < 5e-3, "a = {a}");
    }

    /// Eq. 5 is Eq. 4's limit: 1/ρ1 − 1/ρ2 ≈ c/ρ1² for ρ2 = ρ1 + c (first
    /// order in c/ρ1 = 5e-3, so the constants agree to ~c/(3ρ1) ≈ 2e-3).
    #[test]
    fn hertz_eq4_reduces_to_eq5() {
        let a4 = hertz_a_eq4(2.07e11, 0.3, 2.15e11, 0.3, 0.04, 0.04 + 210e-6);
        let a5 = hertz_a_eq5(2.07e11, 0.3, 2.15e11, 0.3, 0.04, 210e-6);
        assert!((a4 / a5 - 1.0).abs() < 2.5e-3, "{a4} vs {a5}");
    }

    /// VALIDATION.md L2: Cowper solid κ = 6(1+ν)/(7+6ν) = 0.886364 at ν = 0.3;
    /// Hutchinson solid 6(1+ν)²/(7+12ν+4ν²) = 10.14/10.96.
    #[test]
    fn shear_coefficients_solid() {
        let c = shear_coefficient(
            ShearCoefficient::Formula(ShearFormula::Cowper),
            0.3,
            0.01,
            0.0,
        );
        assert!((c - 7.8 / 8.8).abs() < 1e-15);
        let h = shear_coefficient(
            ShearCoefficient::Formula(ShearFormula::Hutchinson),
            0.3,
            0.01,
            0.0,
        );
        assert!((h - 10.14 / 10.96).abs() < 1e-15);
    }

    /// Thin-walled tube limit m → 1: Cowper κ = 2(1+ν)/(4+3ν).
    #[test]
    fn cowper_thin_tube_limit() {
        let c = shear_coefficient(
            ShearCoefficient::Formula(ShearFormula::Cowper),
            0.3,
            1.0,
            1.0 - 1e-7,
        );
        assert!((c - 2.6 / 4.9).abs() < 1e-6);
    }

    /// ROSS reference (shared/reference/README.md): m = 0.579659 kg,
    /// Id = 2.463552e-4, Ip = 4.709731e-4 kg·m² (7 digits → 1e-6 rel).
    #[test]
    fn ross_disk_values() {
        let (m, id, ip) = annulus_disk(7810.0, 0.015, 0.01, 0.08);
        assert!((m / 0.579659 - 1.0).abs() < 1e-6);
        assert!((id / 2.463552e-4 - 1.0).abs() < 1e-6);
        assert!((ip / 4.709731e-4 - 1.0).abs() < 1e-6);
    }
}
