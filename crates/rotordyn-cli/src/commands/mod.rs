//! One module per subcommand (linear analyses share one).

pub mod analyze;
pub mod bands;
pub mod common;
pub mod continue_cmd;
pub mod figures;
pub mod linear;
pub mod matrices;
pub mod mode_shapes;
pub mod paper;
pub mod preset;
pub mod ross;
pub mod run;
pub mod signal_file;
pub mod sweep;
