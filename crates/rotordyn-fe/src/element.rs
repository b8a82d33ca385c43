//! Shaft beam element matrices (Friswell et al. 2010, Ch. 5; ROSS `ShaftElement`).
//!
//! Local DOF order `[x1, y1, α1, β1, x2, y2, α2, β2]` with β = +dx/dz,
//! α = −dy/dz. In each bending plane the standard element in
//! `[u1, ψ1, u2, ψ2]` (ψ = du/dz) is, with φ = 12EI/(κGAL²) (0 without shear):
//!
//! ```text
//! K  = EI/(L³(1+φ)) [12, 6L, −12, 6L; ·, (4+φ)L², −6L, (2−φ)L²; ·, ·, 12, −6L; ·, ·, ·, (4+φ)L²]
//! MT = ρAL/(840(1+φ)²) [312+588φ+280φ², (44+77φ+35φ²)L, 108+252φ+140φ², −(26+63φ+35φ²)L;
//!                       ·, (8+14φ+7φ²)L², (26+63φ+35φ²)L, −(6+14φ+7φ²)L²; ·, ·, 312+…, −(44+…)L; ·, ·, ·, (8+…)L²]
//! MR = ρI/(30L(1+φ)²) [36, (3−15φ)L, −36, (3−15φ)L; ·, (4+5φ+10φ²)L², −(3−15φ)L, (−1−5φ+5φ²)L²;
//!                      ·, ·, 36, −(3−15φ)L; ·, ·, ·, (4+5φ+10φ²)L²]
//! ```
//!
//! The x–z plane uses `(x, β)` = `(u, ψ)`; the y–z plane uses `(y, −α)` =
//! `(u, ψ)`, i.e. sign vector s = (1, −1, 1, −1) on `(y1, α1, y2, α2)`.
//! Rotary inertia MR = ρI∫ΨΨᵀ, where Ψ are the rotation shape functions; the
//! gyroscopic matrix follows from the polar inertia 2ρI per unit length and
//! the rotation fields α(z) = −Σ sᵢΨᵢ q_yz,i, β(z) = Σ Ψⱼ q_xz,j:
//! `G[α-plane i, β-plane j] = −sᵢ·2·MR[i][j]`, `G = −Gᵀ`. For a disk this
//! reduces to `G[α, β] = +Ip`, `G[β, α] = −Ip` (Ω positive from x to y).

/// Theory-dependent switches of one element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElementData {
    /// Length L (m).
    pub length: f64,
    /// Young's modulus E (Pa).
    pub e: f64,
    /// Shear modulus G (Pa).
    pub g: f64,
    /// Density ρ (kg/m³).
    pub rho: f64,
    /// Area A (m²).
    pub area: f64,
    /// Second moment of area I (m⁴).
    pub inertia: f64,
    /// Shear coefficient κ; `None` = no shear deformation (φ = 0).
    pub kappa: Option<f64>,
    /// Include rotary inertia MR in M.
    pub rotary_inertia: bool,
    /// Include the gyroscopic matrix (built from MR whether or not MR is in M:
    /// ROSS's `rotary_inertia=False, gyroscopic=True`).
    pub gyroscopic: bool,
}

/// An 8×8 element matrix, row-major.
pub type Mat8 = [[f64; 8]; 8];

/// Element matrices M, K, G in the local order of the module doc.
#[derive(Clone, Debug, PartialEq)]
pub struct ElementMatrices {
    /// Consistent mass (translational + rotary).
    pub m: Mat8,
    /// Stiffness (bending + shear).
    pub k: Mat8,
    /// Gyroscopic (skew), multiplied by Ω.
    pub g: Mat8,
    /// Shear parameter φ used.
    pub phi: f64,
}

/// Local indices of (u1, ψ1, u2, ψ2) in the x–z and y–z planes.
const XZ: [usize; 4] = [0, 3, 4, 7];
const YZ: [usize; 4] = [1, 2, 5, 6];
/// ψ = s·(local DOF) in the y–z plane.
const S_YZ: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

fn sym4(upper: [[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut m = upper;
    for i in 0..4 {
        for j in 0..i {
            m[i][j] = m[j][i];
        }
    }
    m
}

/// Planar stiffness in `[u1, ψ1, u2, ψ2]`.
pub fn planar_stiffness(ei: f64, l: f64, phi: f64) -> [[f64; 4]; 4] {
    let f = ei / (l.powi(3) * (1.0 + phi));
    let l2 = l * l;
    sym4([
        [12.0 * f, 6.0 * l * f, -12.0 * f, 6.0 * l * f],
        [
            0.0,
            (4.0 + phi) * l2 * f,
            -6.0 * l * f,
            (2.0 - phi) * l2 * f,
        ],
        [0.0, 0.0, 12.0 * f, -6.0 * l * f],
        [0.0, 0.0, 0.0, (4.0 + phi) * l2 * f],
    ])
}

/// Planar translational mass in `[u1, ψ1, u2, ψ2]`.
pub fn planar_translational_mass(rho_a: f64, l: f64, phi: f64) -> [[f64; 4]; 4] {
    let f = rho_a * l / (840.0 * (1.0 + phi).powi(2));
    let p2 = phi * phi;
    let a = (312.0 + 588.0 * phi + 280.0 * p2) * f;
    let b = (44.0 + 77.0 * phi + 35.0 * p2) * l * f;
    let c = (108.0 + 252.0 * phi + 140.0 * p2) * f;
    let d = (26.0 + 63.0 * phi + 35.0 * p2) * l * f;
    let e = (8.0 + 14.0 * phi + 7.0 * p2) * l * l * f;
    let h = (6.0 + 14.0 * phi + 7.0 * p2) * l * l * f;
    sym4([
        [a, b, c, -d],
        [0.0, e, d, -h],
        [0.0, 0.0, a, -b],
        [0.0, 0.0, 0.0, e],
    ])
}

/// Planar rotary inertia in `[u1, ψ1, u2, ψ2]`.
pub fn planar_rotary_mass(rho_i: f64, l: f64, phi: f64) -> [[f64; 4]; 4] {
    let f = rho_i / (30.0 * l * (1.0 + phi).powi(2));
    let p2 = phi * phi;
    let a = 36.0 * f;
    let b = (3.0 - 15.0 * phi) * l * f;
    let e = (4.0 + 5.0 * phi + 10.0 * p2) * l * l * f;
    let h = (-1.0 - 5.0 * phi + 5.0 * p2) * l * l * f;
    sym4([
        [a, b, -a, b],
        [0.0, e, -b, h],
        [0.0, 0.0, a, -b],
        [0.0, 0.0, 0.0, e],
    ])
}

/// Element matrices of one shaft element.
pub fn shaft_element(d: &ElementData) -> ElementMatrices {
    let l = d.length;
    let phi = match d.kappa {
        Some(kappa) => 12.0 * d.e * d.inertia / (kappa * d.g * d.area * l * l),
        None => 0.0,
    };
    let kp = planar_stiffness(d.e * d.inertia, l, phi);
    let mut mp = planar_translational_mass(d.rho * d.area, l, phi);
    let mr = planar_rotary_mass(d.rho * d.inertia, l, phi);
    if d.rotary_inertia {
        for i in 0..4 {
            for j in 0..4 {
                mp[i][j] += mr[i][j];
            }
        }
    }
    let mut m = [[0.0; 8]; 8];
    let mut k = [[0.0; 8]; 8];
    let mut g = [[0.0; 8]; 8];
    for i in 0..4 {
        for j in 0..4 {
            m[XZ[i]][XZ[j]] = mp[i][j];
            k[XZ[i]][XZ[j]] = kp[i][j];
            let s = S_YZ[i] * S_YZ[j];
            m[YZ[i]][YZ[j]] = s * mp[i][j];
            k[YZ[i]][YZ[j]] = s * kp[i][j];
            if d.gyroscopic {
                let gij = -S_YZ[i] * 2.0 * mr[i][j];
                g[YZ[i]][XZ[j]] = gij;
                g[XZ[j]][YZ[i]] = -gij;
            }
        }
    }
    ElementMatrices { m, k, g, phi }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data() -> ElementData {
        let d: f64 = 0.01;
        ElementData {
            length: 0.16,
            e: 2.11e11,
            g: 2.11e11 / 2.6,
            rho: 7810.0,
            area: std::f64::consts::PI * d * d / 4.0,
            inertia: std::f64::consts::PI * d.powi(4) / 64.0,
            kappa: Some(6.0 * 1.3 / (7.0 + 1.8)),
            rotary_inertia: true,
            gyroscopic: true,
        }
    }

    /// Rigid-body motions (translation, and rotation about node 1) produce no
    /// elastic force: K·q = 0 (exact up to rounding, 1e-9 of ‖K‖).
    #[test]
    fn rigid_body_modes_free_of_stiffness() {
        let e = shaft_element(&data());
        let l = 0.16;
        // translation in x; rotation β = 1 about node 1: x = z, β = 1
        let modes: [[f64; 8]; 3] = [
            [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0, l, 0.0, 0.0, 1.0],
            // y = z means α = −dy/dz = −1
            [0.0, 0.0, -1.0, 0.0, 0.0, l, -1.0, 0.0],
        ];
        let kmax = e.k.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
        for q in modes {
            for row in &e.k {
                let f: f64 = row.iter().zip(q).map(|(a, b)| a * b).sum();
                assert!(f.abs() < 1e-12 * kmax, "K q = {f}");
            }
        }
    }

    /// ROSS's `rotary_inertia=False, gyroscopic=True` (Euler–Bernoulli with
    /// shaft gyroscopics): M has no rotary part, G keeps it. Hand-derived
    /// entries (φ = 0): G[α1][β1] = −s₁·2·MR[ψ1][ψ1] = 2·4ρIL/30 = 8ρIL/30;
    /// M[β1][β1] = ρAL·8L²/840 (translational only); G = −Gᵀ.
    #[test]
    fn euler_bernoulli_with_gyroscopics() {
        let mut d = data();
        d.kappa = None;
        d.rotary_inertia = false;
        let e = shaft_element(&d);
        let l = d.length;
        let g_ab = 8.0 * d.rho * d.inertia * l / 30.0;
        assert!(
            (e.g[2][3] / g_ab - 1.0).abs() < 1e-14,
            "{} vs {g_ab}",
            e.g[2][3]
        );
        assert_eq!(e.g[3][2], -e.g[2][3]);
        let m_bb = d.rho * d.area * l * 8.0 * l * l / 840.0;
        assert!(
            (e.m[3][3] / m_bb - 1.0).abs() < 1e-14,
            "{} vs {m_bb}",
            e.m[3][3]
        );
        // and G equals that of the Rayleigh element (same MR), M differs.
        let mut r = d;
        r.rotary_inertia = true;
        let er = shaft_element(&r);
        assert_eq!(e.g, er.g);
        assert!(er.m[3][3] > e.m[3][3]);
        // gyroscopic off: G = 0.
        d.gyroscopic = false;
        assert!(shaft_element(&d).g.iter().flatten().all(|&x| x == 0.0));
    }

    /// A rigid translation carries the element mass ρAL: qᵀMq = ρAL
    /// (rotary inertia contributes nothing to a pure translation).
    #[test]
    fn translation_kinetic_energy_is_element_mass() {
        let d = data();
        let e = shaft_element(&d);
        let q = [0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0];
        let mut qmq = 0.0;
        for i in 0..8 {
            for j in 0..8 {
                qmq += q[i] * e.m[i][j] * q[j];
            }
        }
        let mass = d.rho * d.area * d.length;
        assert!((qmq / mass - 1.0).abs() < 1e-14, "{qmq} vs {mass}");
    }
}
