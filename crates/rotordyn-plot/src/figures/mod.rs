//! One module per figure.

pub mod band_bars;
pub mod bifurcation;
pub mod bode;
pub mod campbell;
pub mod four_panel;
pub mod mode_shapes;
pub mod motion;
pub mod motion_map;
pub mod rotor_drawing;
pub mod waterfall;
pub mod xy_lines;
