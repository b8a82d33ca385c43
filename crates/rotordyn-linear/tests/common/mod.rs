//! Hand-built rotor systems for the integration tests.
#![allow(dead_code)]

use faer::Mat;
use rotordyn_fe::{
    BearingRecord, Direction, Dof, DofMap, NodeInfo, NodeKind, RotorSystem, UnbalanceLoad,
};
use std::path::PathBuf;

/// Empty system over a DOF map.
pub fn blank(dofs: DofMap) -> RotorSystem {
    let n = dofs.len();
    let nodes = dofs
        .nodes()
        .into_iter()
        .map(|number| NodeInfo {
            number,
            kind: NodeKind::Shaft,
            z_m: 0.0,
            label: String::new(),
        })
        .collect();
    RotorSystem {
        dofs,
        nodes,
        bearings: Vec::new(),
        m: Mat::zeros(n, n),
        c: Mat::zeros(n, n),
        k: Mat::zeros(n, n),
        g: Mat::zeros(n, n),
        tabulated: Vec::new(),
        unbalance: Vec::new(),
        harmonic: Vec::new(),
        gravity: vec![0.0; n],
        faults: Vec::new(),
    }
}

/// Appends the DOFs of one shaft node (`dirs` in order) and returns their indices.
pub fn push_node(map: &mut DofMap, node: usize, dirs: &[Direction]) -> Vec<usize> {
    dirs.iter()
        .map(|&dir| {
            map.push(Dof {
                node,
                dir,
                kind: NodeKind::Shaft,
            })
        })
        .collect()
}

/// VALIDATION.md L1: Jeffcott rotor m = 10 kg, k = 1e6 N/m, ζ = 0.05, e = 1e-4 m,
/// isotropic, one shaft node with x, y only; bearing record to ground for reactions.
pub const JM: f64 = 10.0;
pub const JK: f64 = 1e6;
pub const JZETA: f64 = 0.05;
pub const JE: f64 = 1e-4;

pub fn jeffcott(zeta: f64) -> RotorSystem {
    let mut map = DofMap::new();
    let ix = push_node(&mut map, 1, &[Direction::X, Direction::Y]);
    let mut s = blank(map);
    let c = 2.0 * zeta * (JK * JM).sqrt();
    for &i in &ix {
        s.m[(i, i)] = JM;
        s.k[(i, i)] = JK;
        s.c[(i, i)] = c;
    }
    s.unbalance.push(UnbalanceLoad {
        node: 1,
        dof_x: ix[0],
        dof_y: ix[1],
        magnitude_kg_m: JM * JE,
        phase_rad: 0.0,
    });
    s.bearings.push(BearingRecord {
        name: "spring".into(),
        node: 1,
        inner: (Some(ix[0]), Some(ix[1])),
        outer: (None, None),
        k: [JK, 0.0, 0.0, JK],
        c: [c, 0.0, 0.0, c],
    });
    s
}

/// Overhung disk on a massless cantilever (one node, [x, y, rx, ry]):
/// stiffness [[k11, k12], [k12, k22]] in (x, β) and (y, −α); disk m, Id, Ip with
/// the gyroscopic block G[rx][ry] = +Ip, G[ry][rx] = −Ip (the ROSS convention, see
/// the reference matrices: disk node 2 has G[α][β] = +4.713e-4 ≈ Ip).
#[derive(Clone, Copy, Debug)]
pub struct Overhung {
    pub m: f64,
    pub id: f64,
    pub ip: f64,
    pub k11: f64,
    pub k12: f64,
    pub k22: f64,
    /// Translational damping at the disk (N·s/m).
    pub c: f64,
}

pub const OVERHUNG: Overhung = Overhung {
    m: 2.0,
    id: 0.01,
    ip: 0.018,
    k11: 12.0 * 200.0 / 0.027,
    k12: -6.0 * 200.0 / 0.09,
    k22: 4.0 * 200.0 / 0.3,
    c: 0.0,
};

pub fn add_overhung(s: &mut RotorSystem, idx: &[usize], p: Overhung) {
    let (x, y, rx, ry) = (idx[0], idx[1], idx[2], idx[3]);
    s.m[(x, x)] = p.m;
    s.m[(y, y)] = p.m;
    s.m[(rx, rx)] = p.id;
    s.m[(ry, ry)] = p.id;
    s.g[(rx, ry)] = p.ip;
    s.g[(ry, rx)] = -p.ip;
    s.k[(x, x)] = p.k11;
    s.k[(x, ry)] = p.k12;
    s.k[(ry, x)] = p.k12;
    s.k[(ry, ry)] = p.k22;
    s.k[(y, y)] = p.k11;
    s.k[(y, rx)] = -p.k12;
    s.k[(rx, y)] = -p.k12;
    s.k[(rx, rx)] = p.k22;
    s.c[(x, x)] = p.c;
    s.c[(y, y)] = p.c;
}

pub fn overhung(p: Overhung) -> RotorSystem {
    let mut map = DofMap::new();
    let idx = push_node(
        &mut map,
        1,
        &[Direction::X, Direction::Y, Direction::Rx, Direction::Ry],
    );
    let mut s = blank(map);
    add_overhung(&mut s, &idx, p);
    s
}

/// Roots ω of the overhung disk's whirl equation at spin Ω, in complex
/// coordinates z = x + iy, φ = β − iα with z, φ ∝ e^{iωt}:
/// (k11 − mω²)(k22 − Id ω² + Ip Ω ω) = k12² (undamped). Positive ω = forward
/// whirl, negative ω = backward whirl at |ω|. Found by bisection on a fine grid
/// (independent of the crate under test).
pub fn overhung_whirl_roots(p: Overhung, spin: f64) -> Vec<f64> {
    let f =
        |w: f64| (p.k11 - p.m * w * w) * (p.k22 - p.id * w * w + p.ip * spin * w) - p.k12 * p.k12;
    let mut roots = Vec::new();
    let wmax = 5000.0;
    let n = 200_000;
    let mut a = -wmax;
    let mut fa = f(a);
    for i in 1..=n {
        let b = -wmax + 2.0 * wmax * i as f64 / n as f64;
        let fb = f(b);
        if fa == 0.0 || fa * fb < 0.0 {
            let (mut lo, mut hi, mut flo) = (a, b, fa);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                let fm = f(mid);
                if (fm < 0.0) == (flo < 0.0) {
                    lo = mid;
                    flo = fm;
                } else {
                    hi = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        a = b;
        fa = fb;
    }
    roots
}

/// `<crate>/../../../shared/reference/ross/<name>`, or `None` (with a message).
pub fn reference(name: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/reference/ross")
        .join(name);
    if p.exists() {
        Some(p)
    } else {
        assert!(
            std::env::var_os("ROTORDYN_REQUIRE_REFERENCE").is_none(),
            "reference data {} missing, and ROTORDYN_REQUIRE_REFERENCE is set (CI needs ../shared beside the clone)",
            p.display()
        );
        println!("SKIP: reference file {} not found", p.display());
        None
    }
}

/// Parses a reference JSON file (skips with a message when absent). ROSS writes
/// `Infinity` for the log decrement of critically damped roots, which is not JSON:
/// it is read as 1e308. A file that exists but does not parse is a test failure.
pub fn reference_json(name: &str) -> Option<serde_json::Value> {
    let path = reference(name)?;
    let text = std::fs::read_to_string(&path).expect("reference file readable");
    let text = text
        .replace("-Infinity", "-1e308")
        .replace("Infinity", "1e308");
    Some(serde_json::from_str(&text).expect("reference JSON parses"))
}

/// The seed rotor's global matrices from ROSS (paper_rotor_matrices_n4.json):
/// 5 shaft nodes × [x, y, α, β] = our [x, y, rx, ry]; damped bearings (c = 2e3).
pub fn ross_paper_system() -> Option<RotorSystem> {
    let v = reference_json("paper_rotor_matrices_n4.json")?;
    let mut map = DofMap::new();
    for node in 1..=5 {
        push_node(
            &mut map,
            node,
            &[Direction::X, Direction::Y, Direction::Rx, Direction::Ry],
        );
    }
    let mut s = blank(map);
    let n = 20;
    let read = |key: &str, m: &mut Mat<f64>| {
        let rows = v[key].as_array().expect("matrix rows");
        assert_eq!(rows.len(), n, "{key} rows");
        for (i, r) in rows.iter().enumerate() {
            let r = r.as_array().expect("matrix row");
            for (j, x) in r.iter().enumerate() {
                m[(i, j)] = x.as_f64().expect("number");
            }
        }
    };
    read("M", &mut s.m);
    read("K", &mut s.k);
    read("C", &mut s.c);
    read("G", &mut s.g);
    Some(s)
}

/// Relative difference.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
