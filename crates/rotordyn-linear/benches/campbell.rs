//! 100-speed Campbell diagram (0–10000 rpm, 8 modes) of a paper-sized rotor:
//! 32 shaft elements (33 nodes × 4 DOF) + 1 pedestal DOF = 133 DOFs, i.e. a
//! 266 × 266 real eigenproblem per speed.
//!
//! The system is synthetic (Euler–Bernoulli beam, d = 10 mm, L = 0.64 m, two disks,
//! three bearings k = 2e5 N/m, c = 2e3 N·s/m, the middle one on a 1.1 kg pedestal
//! on kf3 = 1e9 N/m): the size and stiffness spread of the paper rotor, built here
//! so the benchmark does not depend on the model crate.
//!
//! Run: `cargo bench -p rotordyn-linear --bench campbell -- --measurement-time 10`.

use criterion::{criterion_group, criterion_main, Criterion};
use faer::Mat;
use rotordyn_fe::{Direction, Dof, DofMap, NodeInfo, NodeKind, RotorSystem};
use rotordyn_linear::{campbell, Linearization};
use std::f64::consts::PI;
use std::hint::black_box;

fn synthetic_paper_rotor(n_el: usize) -> RotorSystem {
    let mut dofs = DofMap::new();
    let n_nodes = n_el + 1;
    for node in 1..=n_nodes {
        for dir in [Direction::X, Direction::Y, Direction::Rx, Direction::Ry] {
            dofs.push(Dof {
                node,
                dir,
                kind: NodeKind::Shaft,
            });
        }
    }
    let ped = dofs.push(Dof {
        node: n_nodes + 1,
        dir: Direction::Y,
        kind: NodeKind::Pedestal,
    });
    let n = dofs.len();
    let (e, rho, d, len) = (2.11e11, 7810.0, 0.01, 0.64);
    let area = PI * d * d / 4.0;
    let ei = e * PI * d.powi(4) / 64.0;
    let l = len / n_el as f64;
    let mut m = Mat::<f64>::zeros(n, n);
    let mut k = Mat::<f64>::zeros(n, n);
    let mut c = Mat::<f64>::zeros(n, n);
    let mut g = Mat::<f64>::zeros(n, n);
    let ke = [
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l],
    ];
    let me = [
        [156.0, 22.0 * l, 54.0, -13.0 * l],
        [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
        [54.0, 13.0 * l, 156.0, -22.0 * l],
        [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
    ];
    for el in 0..n_el {
        let a = 4 * el;
        let b = 4 * (el + 1);
        // (x, β) plane and (y, −α) plane.
        let xz = [a, a + 3, b, b + 3];
        let yz = [a + 1, a + 2, b + 1, b + 2];
        let sgn = [1.0, -1.0, 1.0, -1.0];
        for i in 0..4 {
            for j in 0..4 {
                let kij = ei / l.powi(3) * ke[i][j];
                let mij = rho * area * l / 420.0 * me[i][j];
                k[(xz[i], xz[j])] += kij;
                m[(xz[i], xz[j])] += mij;
                k[(yz[i], yz[j])] += sgn[i] * sgn[j] * kij;
                m[(yz[i], yz[j])] += sgn[i] * sgn[j] * mij;
            }
        }
    }
    let (md, id, ip) = (0.579659, 2.463552e-4, 4.709731e-4);
    for node in [n_el / 4, 3 * n_el / 4] {
        let a = 4 * node;
        m[(a, a)] += md;
        m[(a + 1, a + 1)] += md;
        m[(a + 2, a + 2)] += id;
        m[(a + 3, a + 3)] += id;
        g[(a + 2, a + 3)] += ip;
        g[(a + 3, a + 2)] -= ip;
    }
    let (kb, cb) = (2e5, 2e3);
    for node in [0, n_el] {
        let a = 4 * node;
        for i in [a, a + 1] {
            k[(i, i)] += kb;
            c[(i, i)] += cb;
        }
    }
    let mid = 4 * (n_el / 2);
    k[(mid, mid)] += kb;
    c[(mid, mid)] += cb;
    let y = mid + 1;
    for (i, j, s) in [(y, y, 1.0), (ped, ped, 1.0), (y, ped, -1.0), (ped, y, -1.0)] {
        k[(i, j)] += s * kb;
        c[(i, j)] += s * cb;
    }
    k[(ped, ped)] += 1e9;
    c[(ped, ped)] += 2e3;
    m[(ped, ped)] += 1.1;
    let nodes = dofs
        .nodes()
        .into_iter()
        .map(|number| NodeInfo {
            number,
            kind: if number <= n_nodes {
                NodeKind::Shaft
            } else {
                NodeKind::Pedestal
            },
            z_m: 0.0,
            label: String::new(),
        })
        .collect();
    RotorSystem {
        dofs,
        nodes,
        bearings: Vec::new(),
        m,
        c,
        k,
        g,
        tabulated: Vec::new(),
        unbalance: Vec::new(),
        gravity: vec![0.0; n],
        faults: Vec::new(),
    }
}

fn bench(cr: &mut Criterion) {
    let sys = synthetic_paper_rotor(32);
    let speeds: Vec<f64> = (0..100)
        .map(|i| 10_000.0 * PI / 30.0 * i as f64 / 99.0)
        .collect();
    let mut group = cr.benchmark_group("campbell");
    group.sample_size(10);
    group.bench_function("paper_size_133dof_100speeds_8modes", |b| {
        b.iter(|| {
            let r = campbell(
                black_box(&sys),
                black_box(&speeds),
                8,
                Linearization::Closed,
            )
            .expect("campbell");
            black_box(r)
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
