//! Degree-of-freedom map: the one place that answers "which index is node 4's y?".
//!
//! Every node carries named DOFs. A shaft node has four, in the internal order
//! `[x, y, rx, ry]` (the ROSS order `[x, y, α, β]`):
//! - `x`, `y`: lateral displacements (m); `x` horizontal, `y` vertical;
//! - `rx` = α = −dy/dz and `ry` = β = +dx/dz: rotations (rad), right-handed
//!   about the x and y axes with z along the shaft axis.
//!
//! The spin Ω is positive from x towards y. A pedestal node (the paper's node
//! 6) carries only the DOFs its support has (`y`, or `x` and `y`). Nodes are
//! numbered from 1 in axial order along the shaft, pedestal nodes after the
//! last shaft node, as in the paper's Fig. 5.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Direction of one degree of freedom at a node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Horizontal displacement (m).
    X,
    /// Vertical displacement (m).
    Y,
    /// Rotation about x, α = −dy/dz (rad).
    Rx,
    /// Rotation about y, β = +dx/dz (rad).
    Ry,
}

impl Direction {
    /// Short lowercase name used in every output: `x`, `y`, `rx`, `ry`.
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::X => "x",
            Direction::Y => "y",
            Direction::Rx => "rx",
            Direction::Ry => "ry",
        }
    }

    /// Parses `x`, `y`, `rx`, `ry` (also `thetax`/`θx`, `thetay`/`θy`).
    pub fn parse(s: &str) -> Option<Direction> {
        match s {
            "x" => Some(Direction::X),
            "y" => Some(Direction::Y),
            "rx" | "thetax" | "θx" => Some(Direction::Rx),
            "ry" | "thetay" | "θy" => Some(Direction::Ry),
            _ => None,
        }
    }
}

/// What kind of node a DOF belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NodeKind {
    /// A node on the shaft axis (4 DOF).
    Shaft,
    /// A support mass under a bearing (1 or 2 DOF).
    Pedestal,
}

/// One named degree of freedom.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Dof {
    /// Node number, from 1.
    pub node: usize,
    /// Direction at that node.
    pub dir: Direction,
    /// Shaft or pedestal node.
    pub kind: NodeKind,
}

impl fmt::Display for Dof {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "node{}.{}", self.node, self.dir.as_str())
    }
}

/// Ordered list of the model's DOFs with lookup by (node, direction).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DofMap {
    dofs: Vec<Dof>,
}

impl DofMap {
    /// Empty map.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a DOF and returns its global index.
    pub fn push(&mut self, dof: Dof) -> usize {
        self.dofs.push(dof);
        self.dofs.len() - 1
    }

    /// Number of DOFs.
    pub fn len(&self) -> usize {
        self.dofs.len()
    }

    /// True when the map has no DOF.
    pub fn is_empty(&self) -> bool {
        self.dofs.is_empty()
    }

    /// All DOFs in global order.
    pub fn dofs(&self) -> &[Dof] {
        &self.dofs
    }

    /// The DOF at a global index.
    pub fn get(&self, index: usize) -> Option<Dof> {
        self.dofs.get(index).copied()
    }

    /// Global index of (node, direction), if that DOF exists.
    pub fn index(&self, node: usize, dir: Direction) -> Option<usize> {
        self.dofs
            .iter()
            .position(|d| d.node == node && d.dir == dir)
    }

    /// Global index of a DOF named like `node4.y` (also `4.y`, `y4`).
    pub fn index_by_name(&self, name: &str) -> Option<usize> {
        let (node, dir) = parse_dof_name(name)?;
        self.index(node, dir)
    }

    /// Name of the DOF at a global index, like `node4.y`.
    pub fn name(&self, index: usize) -> String {
        self.dofs
            .get(index)
            .map(|d| d.to_string())
            .unwrap_or_else(|| format!("dof{index}"))
    }

    /// Numbers of all nodes, in first-appearance order.
    pub fn nodes(&self) -> Vec<usize> {
        let mut out: Vec<usize> = Vec::new();
        for d in &self.dofs {
            if !out.contains(&d.node) {
                out.push(d.node);
            }
        }
        out
    }
}

/// One row of the DOF table that goes with exported matrices (`rotordyn
/// matrices`, the Python package's `Model.matrices()`): global index, name
/// (`node4.y`), node, direction (`x`, `y`, `rx`, `ry`) and node kind.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DofRow {
    /// Global DOF index (row and column of the matrices).
    pub index: usize,
    /// `node4.y`, as probes and observations name it.
    pub name: String,
    /// Node number (from 1).
    pub node: usize,
    /// `x`, `y`, `rx` or `ry`.
    pub direction: String,
    /// Shaft node or pedestal mass.
    pub kind: NodeKind,
}

impl DofMap {
    /// The DOF table, one row per global index in order.
    pub fn table(&self) -> Vec<DofRow> {
        self.dofs()
            .iter()
            .enumerate()
            .map(|(i, d)| DofRow {
                index: i,
                name: d.to_string(),
                node: d.node,
                direction: d.dir.as_str().into(),
                kind: d.kind,
            })
            .collect()
    }
}

/// Parses `node4.y`, `4.y` or `y4` into (4, Y).
pub fn parse_dof_name(name: &str) -> Option<(usize, Direction)> {
    let s = name.trim().to_ascii_lowercase();
    if let Some((n, d)) = s.split_once('.') {
        let n = n.strip_prefix("node").unwrap_or(n);
        return Some((n.parse().ok()?, Direction::parse(d)?));
    }
    for prefix in ["rx", "ry", "x", "y"] {
        if let Some(rest) = s.strip_prefix(prefix) {
            if let Ok(n) = rest.parse() {
                return Some((n, Direction::parse(prefix)?));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        let mut m = DofMap::new();
        for node in 1..=2 {
            for dir in [Direction::X, Direction::Y, Direction::Rx, Direction::Ry] {
                m.push(Dof {
                    node,
                    dir,
                    kind: NodeKind::Shaft,
                });
            }
        }
        m.push(Dof {
            node: 3,
            dir: Direction::Y,
            kind: NodeKind::Pedestal,
        });
        assert_eq!(m.index_by_name("node2.y"), Some(5));
        assert_eq!(m.index_by_name("y3"), Some(8));
        assert_eq!(m.index_by_name("3.x"), None);
        assert_eq!(m.name(7), "node2.ry");
        assert_eq!(m.nodes(), vec![1, 2, 3]);
    }
}
