//! Ranges of the physical inputs of a model file, by unit, and the text of
//! a value in a validation message. The ranges are stated for users in
//! `docs/model-file.md`, "Ranges".

/// Largest accepted spin speed (rpm), in the model file and on the command
/// line: 1e6 rpm is far above any rotor's burst speed.
pub const MAX_SPEED_RPM: f64 = 1e6;

/// Ranges of the physical inputs, by unit: (smallest nonzero magnitude,
/// largest magnitude). Every model number with that unit must lie in it
/// (zero too where the field allows zero). The bounds are generous for
/// rotors (from a 1 mm test rig shaft to a turbine-generator train), and
/// keep every assembled matrix entry, frequency and time step finite in
/// double precision; outside them results overflow or lose their meaning.
/// Stated in `docs/model-file.md`, "Ranges".
pub const RANGES: &[(&str, f64, f64)] = &[
    ("m", 1e-12, 1e4),
    ("Pa", 1e3, 1e16),
    ("kg/m^3", 1e-3, 1e6),
    ("kg", 1e-9, 1e9),
    ("kg*m", 1e-12, 1e3),
    ("kg*m^2", 1e-15, 1e9),
    ("N/m", 1e-6, 1e14),
    ("N*s/m", 1e-9, 1e12),
    ("m/s", 1e-12, 1e3),
    ("m/s^2", 1e-6, 1e5),
    ("rpm", 0.0, MAX_SPEED_RPM),
    ("deg", 0.0, 1e6),
    ("-", 1e-16, 1e3),
];

/// The range of `unit` in [`RANGES`], if it has one.
pub fn range_of(unit: &str) -> Option<(f64, f64)> {
    RANGES
        .iter()
        .find(|(u, _, _)| *u == unit)
        .map(|&(_, lo, hi)| (lo, hi))
}

/// The text of a value in a message (numbers in shortest round-trip form).
pub(crate) trait ValueText {
    fn text(&self) -> String;
}

impl ValueText for f64 {
    fn text(&self) -> String {
        crate::fmt_num(*self)
    }
}

impl ValueText for &f64 {
    fn text(&self) -> String {
        crate::fmt_num(**self)
    }
}

impl ValueText for usize {
    fn text(&self) -> String {
        self.to_string()
    }
}

impl ValueText for &str {
    fn text(&self) -> String {
        (*self).to_string()
    }
}

impl ValueText for String {
    fn text(&self) -> String {
        self.clone()
    }
}

impl ValueText for &String {
    fn text(&self) -> String {
        (*self).clone()
    }
}
