//! Finite-element assembly of rotor-bearing systems.
//!
//! [`assemble()`] turns a validated [`rotordyn_model::Model`] into a
//! [`RotorSystem`]: global M, C, K, G (faer `Mat<f64>`, DOF order per shaft
//! node `[x, y, rx, ry]` = ROSS `[x, y, α, β]`, pedestal DOFs after all shaft
//! DOFs), unbalance and gravity loads, tabulated bearings and the nonlinear
//! elements (`faults`). Equation of motion (SI, Ω in rad/s):
//!
//! ```text
//! M q̈ + (C(Ω) + Ω G) q̇ + K(Ω) q = F_unbalance(t) + F_gravity + F_nonlinear(q, q̇)
//! ```
//!
//! # Usage
//!
//! ```
//! let model = rotordyn_model::presets::get("paper").unwrap();
//! let sys = rotordyn_fe::assemble(&model).unwrap();
//! assert_eq!(sys.n_dofs(), 21); // 5 shaft nodes × 4 + pedestal y6
//! assert_eq!(sys.dofs.index_by_name("node6.y"), Some(20));
//! let k = sys.k_linearized(model.omega_rad_s(), rotordyn_fe::linearization_of(&model));
//! assert_eq!(k[(20, 20)], 2e5 + 1e9); // bearing + closed looseness tangent kf3
//! ```

#![warn(missing_docs)]
pub mod assemble;
pub mod dofs;
pub mod element;
pub mod error;
pub mod speed;
pub mod system;

pub use assemble::assemble;
pub use dofs::{Direction, Dof, DofMap, DofRow, NodeKind};
pub use error::FeError;
pub use speed::linearization_of;
pub use system::*;
