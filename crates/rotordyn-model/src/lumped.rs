//! Lumped rotors: disks on springs, without a beam shaft.
//!
//! A model without a `[shaft]` table is lumped. Its nodes are its disks:
//! each disk gives an axial position `z` (m, ≥ 0, distinct) and the nodes
//! are numbered 1, 2, … in increasing z. Every other item (bearings, point
//! masses, unbalances, harmonic forces, rubs) is placed at a node by `z` or
//! `node` as on a shaft.
//!
//! DOFs: a lumped node has **x and y only** (m). A point mass on springs has
//! no tilt stiffness, so tilt DOFs would make K singular (and, with Id = 0,
//! M too); they are left out instead, and a disk's `Id`, `Ip` must be 0 or
//! absent (no gyroscopic terms). The nodes are joined by `[[couplings]]`:
//! isotropic translational springs k (N/m, > 0) with optional dampers c
//! (N·s/m), f_a = −k (q_a − q_b) − c (q̇_a − q̇_b).
//!
//! M = diag(m) is non-singular (m > 0); K is non-singular when every
//! group of nodes joined by couplings has a bearing with positive direct
//! stiffness in x and y — checked ([`grounded`]), refused otherwise.

use crate::derived::Mesh;
use crate::error::ModelError;
use crate::schema::{Coefficient, Model};
use crate::validate::Checker;

type R = Result<(), ModelError>;

impl Model {
    /// True without a `[shaft]`: the rotor is lumped (see [`crate::lumped`]).
    pub fn is_lumped(&self) -> bool {
        self.shaft.is_absent()
    }
}

/// The lumped rotor's nodes: the disks' z, sorted (no elements).
pub(crate) fn mesh(model: &Model) -> Mesh {
    let mut nodes_z: Vec<f64> = model.disks.iter().filter_map(|d| d.z).collect();
    nodes_z.sort_by(f64::total_cmp);
    nodes_z.dedup();
    Mesh {
        nodes_z,
        elements: Vec::new(),
    }
}

/// Checks the disks and couplings of a lumped model; returns its mesh.
pub(crate) fn validate(model: &Model, ck: &Checker<'_>) -> Result<Mesh, ModelError> {
    if model.disks.is_empty() {
        return Err(ck.structure(
            "disks",
            "a model without [shaft] is a lumped rotor: it needs at least one [[disks]] entry (its nodes)",
        ));
    }
    for (i, d) in model.disks.iter().enumerate() {
        let p = format!("disks[{i}]");
        let Some(z) = d.z.filter(|_| d.node.is_none()) else {
            return Err(ck.structure(
                &p,
                "a lumped rotor (no [shaft]) has one node per disk: give the disk's `z` (m), not `node`",
            ));
        };
        ck.nonneg(&format!("{p}.z"), z, "m")?;
        if model.disks[..i].iter().any(|o| o.z == Some(z)) {
            return Err(ck.invalid(
                &format!("{p}.z"),
                z,
                "must differ from the other disks' z: each disk of a lumped rotor is its own node",
            ));
        }
        if d.width.is_some() || d.bore.is_some() || d.material.is_some() {
            return Err(ck.structure(
                &p,
                "a lumped rotor's disks give their mass `m` (kg); width, bore and material describe a disk on a shaft",
            ));
        }
        let Some(m) = d.m else {
            return Err(ck.structure(&p, "a lumped rotor's disk needs its mass `m` (kg)"));
        };
        ck.positive(&format!("{p}.m"), m, "kg")?;
        for (key, v) in [("Id", d.id), ("Ip", d.ip)] {
            if let Some(v) = v.filter(|&v| v != 0.0) {
                return Err(ck.invalid(
                    &format!("{p}.{key}"),
                    v,
                    "must be 0 or absent: a lumped node has x and y only (no tilt DOFs, so no diametral or polar inertia)",
                ));
            }
        }
        if let Some(od) = d.outer_diameter {
            ck.positive(&format!("{p}.outer_diameter"), od, "m")?;
        }
        ck.nonneg(&format!("{p}.unbalance"), d.unbalance, "kg*m")?;
        if !d.unbalance_phase_deg.is_finite() {
            return Err(ck.invalid(
                &format!("{p}.unbalance_phase_deg"),
                d.unbalance_phase_deg,
                "must be finite (deg)",
            ));
        }
    }
    let mesh = mesh(model);
    let n = mesh.n_nodes();
    for (i, c) in model.couplings.iter().enumerate() {
        let p = format!("couplings[{i}]");
        for &node in &c.nodes {
            if !(1..=n).contains(&node) {
                return Err(ck.invalid(
                    &format!("{p}.nodes"),
                    node,
                    format!(
                        "must be lumped nodes, 1 <= node <= {n} (one per disk, by increasing z)"
                    ),
                ));
            }
        }
        if c.nodes[0] == c.nodes[1] {
            return Err(ck.invalid(
                &format!("{p}.nodes"),
                format!("{:?}", c.nodes),
                "must be two different nodes",
            ));
        }
        ck.positive(&format!("{p}.k"), c.k, "N/m")?;
        ck.nonneg(&format!("{p}.c"), c.c, "N*s/m")?;
    }
    Ok(mesh)
}

/// Positive at every table speed.
fn positive(c: Option<&Coefficient>) -> bool {
    match c {
        Some(Coefficient::Value(v)) => *v > 0.0,
        Some(Coefficient::Table(t)) => !t.is_empty() && t.iter().all(|v| *v > 0.0),
        None => false,
    }
}

/// Refuses a lumped rotor whose K would be singular: every group of nodes
/// joined by couplings needs a bearing with kxx > 0 and kyy > 0 (at every
/// table speed). Run after the bearings are validated.
pub(crate) fn grounded(model: &Model, ck: &Checker<'_>, mesh: &Mesh) -> R {
    let n = mesh.n_nodes();
    // union–find over the nodes (0-based)
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for c in &model.couplings {
        let (a, b) = (
            root(&mut parent, c.nodes[0] - 1),
            root(&mut parent, c.nodes[1] - 1),
        );
        parent[a] = b;
    }
    let mut supported = vec![false; n];
    for b in &model.bearings {
        let Some(node) = model.locate(mesh, b.z, b.node) else {
            continue;
        };
        if positive(b.kxx.as_ref().or(b.k.as_ref())) && positive(b.kyy.as_ref().or(b.k.as_ref())) {
            let r = root(&mut parent, node - 1);
            supported[r] = true;
        }
    }
    for (i, d) in model.disks.iter().enumerate() {
        let Some(node) = d.z.and_then(|z| mesh.node_at(z)) else {
            continue;
        };
        let r = root(&mut parent, node - 1);
        if !supported[r] {
            return Err(ck.structure(
                &format!("disks[{i}]"),
                format!(
                    "lumped node {node} has no stiffness path to ground in x and y (K would be singular: a free rigid-body mode); add a bearing with k > 0 at it, or a [[couplings]] spring to a supported node"
                ),
            ));
        }
    }
    Ok(())
}
