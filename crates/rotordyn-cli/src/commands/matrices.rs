//! `rotordyn matrices MODEL --out DIR`: export M, K, C, G with the DOF table.
//!
//! Files: `M.npy`, `K.npy`, `C.npy`, `G.npy` (row-major f64, n×n), the load
//! vectors `F_gravity.npy` (N) and `U_re.npy`, `U_im.npy` (kg·m, the
//! unbalance phasor per DOF), and `matrices.json` with the DOF table, the
//! matrices as nested arrays, the load vectors, the speed at which K and C
//! were evaluated and the equation they belong to.
//!
//! Load conventions (F on the right of the equation):
//! - gravity: F_g = −g·M·e_y (N), constant; zero unless `[gravity]` is enabled;
//! - unbalance: F_u(t) = Ω²·Re(û·e^{iΩt}) with û = U·e^{iφ} on x and
//!   −i·U·e^{iφ} on y, i.e. F_x = UΩ² cos(Ωt + φ), F_y = UΩ² sin(Ωt + φ)
//!   (Ω in rad/s, positive from x to y). `unbalance_force_re/im` in the JSON
//!   are Ω²û at the export speed (N).

use super::common::{assemble, load_model, rpm_to_rad_s};
use crate::error::CliResult;
use faer::Mat;
use rotordyn_fe::DofRow;
use serde::Serialize;
use std::path::Path;

#[derive(Serialize)]
struct Export {
    model: String,
    equation: &'static str,
    units: &'static str,
    speed_rpm: f64,
    linearization: rotordyn_fe::Linearization,
    dofs: Vec<DofRow>,
    m: Vec<Vec<f64>>,
    k: Vec<Vec<f64>>,
    c: Vec<Vec<f64>>,
    g: Vec<Vec<f64>>,
    loads: &'static str,
    gravity_n: Vec<f64>,
    unbalance_re_kg_m: Vec<f64>,
    unbalance_im_kg_m: Vec<f64>,
    unbalance_force_re_n: Vec<f64>,
    unbalance_force_im_n: Vec<f64>,
}

fn rows(m: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn flat(m: &Mat<f64>) -> Vec<f64> {
    rows(m).into_iter().flatten().collect()
}

/// Runs the command; K includes the looseness tangent of the model's
/// linearisation choice, K and C are evaluated at `speed_rpm`.
pub fn run(model_arg: &str, out: &Path, speed_rpm: Option<f64>) -> CliResult<()> {
    let lm = load_model(model_arg)?;
    let sys = assemble(&lm.model, &lm.name)?;
    let lin = rotordyn_fe::linearization_of(&lm.model);
    let rpm = speed_rpm.unwrap_or(0.0);
    let omega = rpm_to_rad_s(rpm);
    let k = sys.k_linearized(omega, lin);
    let c = sys.c_at(omega);
    let n = sys.dofs.len();
    for (name, mat) in [("M", &sys.m), ("K", &k), ("C", &c), ("G", &sys.g)] {
        rotordyn_io::write_npy(&out.join(format!("{name}.npy")), &flat(mat), n, Some(n))?;
    }
    // û per DOF (kg·m): Ω² û is the unbalance force phasor at Ω.
    let u_hat = rotordyn_linear::unbalance_force(&sys, 1.0)
        .map_err(|e| crate::error::CliError::runtime(format!("{}: {e}", lm.name)))?;
    let u_re: Vec<f64> = u_hat.iter().map(|z| z.re).collect();
    let u_im: Vec<f64> = u_hat.iter().map(|z| z.im).collect();
    rotordyn_io::write_npy(&out.join("F_gravity.npy"), &sys.gravity, n, None)?;
    rotordyn_io::write_npy(&out.join("U_re.npy"), &u_re, n, None)?;
    rotordyn_io::write_npy(&out.join("U_im.npy"), &u_im, n, None)?;
    let w2 = omega * omega;
    let dofs = sys.dofs.table();
    let export = Export {
        model: lm.name.clone(),
        equation: "M q'' + (C + Omega G) q' + K q = F, Omega in rad/s positive from x to y",
        units: "SI: kg, N/m, N s/m, kg m^2; rotations rx = -dy/dz, ry = +dx/dz",
        speed_rpm: rpm,
        linearization: lin,
        dofs,
        m: rows(&sys.m),
        k: rows(&k),
        c: rows(&c),
        g: rows(&sys.g),
        loads: "F = F_gravity + Omega^2 Re((U_re + i U_im) e^{i Omega t}): F_x = U Omega^2 cos(Omega t + phase), F_y = U Omega^2 sin(Omega t + phase); gravity -g M e_y (N)",
        gravity_n: sys.gravity.clone(),
        unbalance_force_re_n: u_re.iter().map(|v| w2 * v).collect(),
        unbalance_force_im_n: u_im.iter().map(|v| w2 * v).collect(),
        unbalance_re_kg_m: u_re,
        unbalance_im_kg_m: u_im,
    };
    rotordyn_io::write_json(&out.join("matrices.json"), &export)?;
    println!(
        "wrote M.npy K.npy C.npy G.npy F_gravity.npy U_re.npy U_im.npy matrices.json ({n} DOF) to {}",
        out.display()
    );
    Ok(())
}
