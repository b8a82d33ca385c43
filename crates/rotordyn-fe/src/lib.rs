//! Finite-element assembly of rotor-bearing systems.

pub mod dofs;
pub mod system;

pub use dofs::{Direction, Dof, DofMap, NodeKind};
pub use system::*;
