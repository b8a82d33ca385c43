//! One module per figure.

pub mod campbell;
pub mod four_panel;
