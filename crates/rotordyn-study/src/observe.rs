//! Where a case is observed: the DOF whose waveform, spectrum and Poincaré
//! section are analysed, and the horizontal DOF of its orbit.

use crate::error::{Error, Result};
use rotordyn_fe::RotorSystem;
use rotordyn_model::Model;
use serde::{Deserialize, Serialize};

/// Where a case is observed: the Poincaré/spectrum DOF and the orbit pair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Observe {
    /// DOF whose waveform, spectrum and Poincaré section are analysed (e.g. `node4.y`).
    pub dof: String,
    /// Horizontal DOF of the orbit (x-axis), e.g. `node4.x`, or `node3.x` for node 6.
    pub orbit_x: String,
    /// The physical name the observation was asked for (`disk2.y`,
    /// `pedestal`; see `rotordyn_model::probe_names`), absent for a node
    /// name: `dof` is what it stands for in the current mesh.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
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
        Ok(Observe {
            dof: y,
            orbit_x,
            label: None,
        })
    }

    /// The observation as a person reads it: `disk2.y (node7.y)` for a
    /// physical name, else the DOF (`node4.y`).
    pub fn shown(&self) -> String {
        match &self.label {
            Some(l) => format!("{l} ({})", self.dof),
            None => self.dof.clone(),
        }
    }

    /// Parses a physical name of the model (`disk2`, `disk2.x`, `pedestal`,
    /// `middle pedestal.y`, `z=0.48`; `rotordyn_model::probe_names`), or a
    /// node form as [`Observe::parse`]. Without a direction the item is
    /// observed as a node: its y, and the x of the orbit.
    pub fn parse_in(model: &Model, sys: &RotorSystem, text: &str) -> Result<Observe> {
        let t = text.trim();
        let bare = t.to_ascii_lowercase();
        let bare = bare.strip_prefix("node").unwrap_or(&bare);
        if rotordyn_model::parse_probe(t).is_some() || bare.parse::<usize>().is_ok() {
            return Observe::parse(sys, t);
        }
        let has_dir = t.rsplit_once('.').is_some_and(|(_, d)| {
            matches!(
                d.trim().to_ascii_lowercase().as_str(),
                "x" | "y" | "rx" | "ry"
            )
        });
        let named = if has_dir {
            t.to_string()
        } else {
            format!("{t}.y")
        };
        let p = model
            .probe_dof(&named)
            .map_err(|why| Error::input(format!("--observe `{text}`: {why}")))?
            .ok_or_else(|| Error::input(format!("--observe `{text}`: no such DOF")))?;
        let mut o = Observe::node(sys, p.node)?;
        o.dof = p.dof_name();
        o.label = Some(t.to_string());
        Ok(o)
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

/// The observation of a model without `[output] probes`: its first active
/// fault ([`Model::fault_probes`]: a rub's shaft node, else a loose
/// pedestal, paired with the x of the bearing above it), or node 1 when it
/// has no active fault.
pub fn default_observation(model: &Model, sys: &RotorSystem) -> Result<Observe> {
    match model.fault_probes().iter().find(|p| p.ends_with(".y")) {
        Some(p) => Observe::parse(sys, p),
        None => Observe::node(sys, 1),
    }
}
