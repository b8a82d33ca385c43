//! Order table: amplitude and phase at chosen orders k/m of the running speed.
//!
//! For the order o = k/m the nominal frequency is f_o = o·f_rev and its bin position
//! b = f_o N / f_s. Two cases:
//!
//! - **Coherent** (b an integer to 1e-9, i.e. the record holds an integer number of
//!   periods of the order): the exact bin is read, A = 2|X_b|/Σw, φ = arg X_b.
//! - **Non-coherent**: the largest bin within ±r of b is found (r = max(2·main lobe,
//!   ¼ of the order spacing 1/m in bins)); the windowed DTFT
//!   X(ν) = Σ w\[n\] x\[n\] e^{−2πiνn/N} is then maximised over ν ∈ [k−1, k+1] by golden
//!   section (to 1e-7 bin), giving the tone's frequency, A = 2|X(ν)|/Σw and φ = arg X(ν),
//!   free of scalloping loss. If the largest bin sits on the edge of the search range
//!   there is no peak: the DTFT at the nominal frequency is reported and flagged.

use super::{amplitude_spectrum, Spectrum, Window};
use crate::error::{check_positive, Result, SignalError};
use serde::{Deserialize, Serialize};

/// An order k/m of the running speed (k, m ≥ 1): 1X = 1/1, ½X = 1/2, 3/2X = 3/2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Order {
    /// Numerator k.
    pub num: u32,
    /// Denominator m.
    pub den: u32,
}

impl Order {
    /// The order k/m (integer orders: `Order::new(2, 1)` is 2X).
    pub const fn new(num: u32, den: u32) -> Self {
        Self { num, den }
    }

    /// Value k/m as a float.
    pub fn value(&self) -> f64 {
        self.num as f64 / self.den.max(1) as f64
    }

    /// Label such as "1X", "2X", "1/2X", "3/2X".
    pub fn label(&self) -> String {
        if self.den == 1 {
            format!("{}X", self.num)
        } else {
            format!("{}/{}X", self.num, self.den)
        }
    }
}

/// The standard diagnostic orders: 1X, 2X, 3X, ½X, ⅓X, ¼X.
pub fn standard_orders() -> Vec<Order> {
    vec![
        Order::new(1, 1),
        Order::new(2, 1),
        Order::new(3, 1),
        Order::new(1, 2),
        Order::new(1, 3),
        Order::new(1, 4),
    ]
}

/// How an order line was read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OrderMethod {
    /// Coherent record: exact bin.
    ExactBin,
    /// Windowed peak, interpolated by DTFT maximisation.
    WindowedPeak,
    /// No peak near the order: DTFT at the nominal frequency.
    NoPeak,
}

/// Amplitude and phase of one order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrderLine {
    /// The order.
    pub order: Order,
    /// Its label ("1/2X").
    pub label: String,
    /// Nominal frequency o·f_rev, Hz.
    pub nominal_hz: f64,
    /// Frequency where the line was read, Hz (= nominal for exact bins).
    pub freq_hz: f64,
    /// Peak amplitude in signal units.
    pub amplitude: f64,
    /// Phase of A cos(2πft + φ), rad, t = 0 at the first sample.
    pub phase_rad: f64,
    /// How it was read.
    pub method: OrderMethod,
}

/// Order table of one record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrderTable {
    /// One line per requested order, in request order.
    pub lines: Vec<OrderLine>,
    /// Window used.
    pub window: Window,
    /// Number of revolutions in the record, N f_rev / f_s.
    pub revolutions: f64,
}

impl OrderTable {
    /// The line of `order`, if it was requested.
    pub fn get(&self, order: Order) -> Option<&OrderLine> {
        self.lines.iter().find(|l| l.order == order)
    }
}

/// Windowed DTFT X(ν) = Σ w\[n\] x\[n\] e^{−2πiνn/N} at fractional bin ν; the rotation is
/// re-synchronised from exact sin/cos every 128 samples to bound round-off.
fn windowed_dtft(x: &[f64], w: &[f64], nu: f64) -> (f64, f64) {
    let n = x.len() as f64;
    let dth = -std::f64::consts::TAU * nu / n;
    let (ds, dc) = dth.sin_cos();
    let (mut re, mut im) = (0.0, 0.0);
    let (mut c, mut s) = (1.0, 0.0);
    for (i, (&xi, &wi)) in x.iter().zip(w).enumerate() {
        if i % 128 == 0 {
            let (si, ci) = (dth * i as f64).sin_cos();
            c = ci;
            s = si;
        }
        let v = xi * wi;
        re += v * c;
        im += v * s;
        let c2 = c * dc - s * ds;
        s = s * dc + c * ds;
        c = c2;
    }
    (re, im)
}

/// Amplitude and phase of every order in `orders` for the record `x` sampled at
/// `fs_hz` with running speed `rev_hz`. See the module doc for the two read modes.
/// Orders above the Nyquist frequency are reported with amplitude 0 and method NoPeak.
pub fn order_table(
    x: &[f64],
    fs_hz: f64,
    rev_hz: f64,
    orders: &[Order],
    window: Window,
) -> Result<OrderTable> {
    // (amplitude_spectrum checks fs_hz and rev_hz)
    let spec = amplitude_spectrum(x, fs_hz, rev_hz, window)?;
    order_table_of_spectrum(x, &spec, fs_hz, rev_hz, orders, window)
}

/// [`order_table`] for a record whose spectrum `spec` (same `x`, `fs_hz`,
/// `rev_hz` and `window`, from [`amplitude_spectrum`]) is already computed:
/// saves the FFT. Errors as [`order_table`], and a length mismatch when
/// `spec` has not N/2 + 1 bins.
pub fn order_table_of_spectrum(
    x: &[f64],
    spec: &Spectrum,
    fs_hz: f64,
    rev_hz: f64,
    orders: &[Order],
    window: Window,
) -> Result<OrderTable> {
    check_positive("fs_hz", fs_hz)?;
    check_positive("rev_hz", rev_hz)?;
    let n = x.len();
    if spec.amplitude.len() != n / 2 + 1 {
        return Err(SignalError::LengthMismatch {
            what: "spectrum bins vs record length N/2+1",
            a: spec.amplitude.len(),
            b: n / 2 + 1,
        });
    }
    // the window samples are needed only off the exact bins
    let mut w: Vec<f64> = Vec::new();
    let mut w_sum = 0.0;
    let nb = spec.amplitude.len();
    let bin_hz = spec.bin_hz;
    let mut lines = Vec::with_capacity(orders.len());
    for &order in orders {
        if order.num == 0 || order.den == 0 {
            return Err(SignalError::InvalidArgument {
                name: "order",
                value: order.value(),
                allowed: "k/m with k, m ≥ 1",
            });
        }
        let nominal_hz = order.value() * rev_hz;
        let b = nominal_hz / bin_hz;
        let label = order.label();
        let scale = |k: f64| {
            if k == 0.0 || (n % 2 == 0 && k == (n / 2) as f64) {
                1.0
            } else {
                2.0
            }
        };
        if b > (nb - 1) as f64 + 1e-9 {
            lines.push(OrderLine {
                order,
                label,
                nominal_hz,
                freq_hz: nominal_hz,
                amplitude: 0.0,
                phase_rad: 0.0,
                method: OrderMethod::NoPeak,
            });
            continue;
        }
        let br = b.round();
        if (b - br).abs() <= 1e-9 * b.max(1.0) {
            let k = br as usize;
            lines.push(OrderLine {
                order,
                label,
                nominal_hz,
                freq_hz: nominal_hz,
                amplitude: spec.amplitude[k],
                phase_rad: spec.phase_rad[k],
                method: OrderMethod::ExactBin,
            });
            continue;
        }
        let spacing_bins = rev_hz / order.den as f64 / bin_hz;
        let r = ((2 * window.main_lobe_half_width()) as f64).max(0.25 * spacing_bins);
        let lo = ((b - r).floor().max(1.0)) as usize;
        let hi = ((b + r).ceil() as usize).min(nb - 1);
        let mut kmax = lo;
        for k in lo..=hi {
            if spec.amplitude[k] > spec.amplitude[kmax] {
                kmax = k;
            }
        }
        if w.is_empty() {
            w = window.coefficients_of_length(n);
            w_sum = w.iter().sum();
        }
        let at_edge = (kmax == lo && lo > 1) || (kmax == hi && hi < nb - 1) || hi <= lo;
        let (nu, method) = if at_edge {
            (b, OrderMethod::NoPeak)
        } else {
            let f = |nu: f64| {
                let (re, im) = windowed_dtft(x, &w, nu);
                re * re + im * im
            };
            let (mut a, mut c) = (kmax as f64 - 1.0, kmax as f64 + 1.0);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            let mut x1 = c - g * (c - a);
            let mut x2 = a + g * (c - a);
            let (mut f1, mut f2) = (f(x1), f(x2));
            while c - a > 1e-7 {
                if f1 < f2 {
                    a = x1;
                    x1 = x2;
                    f1 = f2;
                    x2 = a + g * (c - a);
                    f2 = f(x2);
                } else {
                    c = x2;
                    x2 = x1;
                    f2 = f1;
                    x1 = c - g * (c - a);
                    f1 = f(x1);
                }
            }
            (0.5 * (a + c), OrderMethod::WindowedPeak)
        };
        let (re, im) = windowed_dtft(x, &w, nu);
        lines.push(OrderLine {
            order,
            label,
            nominal_hz,
            freq_hz: nu * bin_hz,
            amplitude: scale(nu) * (re * re + im * im).sqrt() / w_sum,
            phase_rad: im.atan2(re),
            method,
        });
    }
    Ok(OrderTable {
        lines,
        window,
        revolutions: n as f64 * rev_hz / fs_hz,
    })
}
