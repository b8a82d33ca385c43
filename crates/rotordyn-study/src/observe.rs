//! Where a case is observed: the DOF whose waveform, spectrum and Poincaré
//! section are analysed, and the horizontal DOF of its orbit.

use crate::error::{Error, Result};
use rotordyn_fe::RotorSystem;
use serde::{Deserialize, Serialize};

/// Where a case is observed: the Poincaré/spectrum DOF and the orbit pair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Observe {
    /// DOF whose waveform, spectrum and Poincaré section are analysed (e.g. `node4.y`).
    pub dof: String,
    /// Horizontal DOF of the orbit (x-axis), e.g. `node4.x`, or `node3.x` for node 6.
    pub orbit_x: String,
}

impl Observe {
    /// The paper's observation at a node: node 6 (pedestal, y only) is
    /// observed as (x3, y6), a shaft node N as (xN, yN).
    pub fn node(sys: &RotorSystem, node: usize) -> Result<Observe> {
        let y = format!("node{node}.y");
        if sys.dofs.index_by_name(&y).is_none() {
            return Err(Error::input(format!(
                "observation node {node} has no y DOF (nodes: {:?})",
                sys.dofs.nodes()
            )));
        }
        let own_x = format!("node{node}.x");
        let orbit_x = if sys.dofs.index_by_name(&own_x).is_some() {
            own_x
        } else {
            // A pedestal: pair it with the x of the bearing's shaft node above it.
            let bearing_node = sys
                .bearings
                .iter()
                .find(|b| {
                    b.outer
                        .1
                        .is_some_and(|i| sys.dofs.get(i).map(|d| d.node) == Some(node))
                })
                .map(|b| b.node)
                .ok_or_else(|| {
                    Error::input(format!(
                        "node {node}: no x DOF and no bearing above it to pair for the orbit"
                    ))
                })?;
            format!("node{bearing_node}.x")
        };
        Ok(Observe { dof: y, orbit_x })
    }

    /// Parses `node4`, `node4.y`, `4` or `node6`.
    pub fn parse(sys: &RotorSystem, text: &str) -> Result<Observe> {
        let t = text.trim().to_ascii_lowercase();
        let base = t.strip_prefix("node").unwrap_or(&t);
        if let Ok(n) = base.parse::<usize>() {
            return Observe::node(sys, n);
        }
        let idx = sys.dofs.index_by_name(&t).ok_or_else(|| {
            Error::input(format!(
                "--observe `{text}`: no such DOF (e.g. node4.y, node6.y, or a node like node4)"
            ))
        })?;
        let dof = sys
            .dofs
            .get(idx)
            .ok_or_else(|| Error::input(format!("--observe `{text}`: no such DOF")))?;
        let mut o = Observe::node(sys, dof.node)?;
        o.dof = dof.to_string();
        Ok(o)
    }
}
