//! One ROSS bearing (or seal) → one rotordyn [`Bearing`] to ground.
//!
//! The coefficients keep their names, signs and units (K = [[kxx, kxy],
//! [kyx, kyy]], f = −K q − C q̇ in both programs). A column that does not
//! vary is one value; varying ones become lists over `speeds_rpm` =
//! 60·ω/(2π), with a warning on how ROSS's interpolation differs from
//! rotordyn's linear one with held ends. Added mass and `n_link` are refused.

use super::{rpm, Ctx};
use crate::error::RossError;
use crate::read::RossBearing;
use rotordyn_model::{Bearing, Coefficient};

/// Converts bearing `b` on rotordyn node `node`.
pub(crate) fn convert(
    cx: &mut Ctx<'_>,
    b: &RossBearing,
    node: usize,
) -> Result<Bearing, RossError> {
    if let Some(link) = b.n_link {
        return Err(cx.unsupported(
            &b.table,
            "n_link",
            link,
            "the bearing connects to another node (a support structure), not to ground; \
             rotordyn pedestals are not generated from ROSS support nodes",
        ));
    }
    let n_freq = b.frequency.as_ref().map(|f| f.len());
    let coef = |name: &str| -> Result<Vec<f64>, RossError> {
        let v = b
            .coefficients
            .get(name)
            .cloned()
            .unwrap_or_else(|| vec![0.0]);
        match n_freq {
            Some(n) if v.len() != n && v.len() != 1 => Err(RossError::Field {
                path: cx.path.to_string(),
                element: format!("\"{}\"", b.table),
                field: name.to_string(),
                message: format!("has {} values for {n} frequencies", v.len()),
            }),
            None if v.len() != 1 => Err(RossError::Field {
                path: cx.path.to_string(),
                element: format!("\"{}\"", b.table),
                field: name.to_string(),
                message: format!("has {} values but the bearing has no frequency", v.len()),
            }),
            _ => Ok(v),
        }
    };
    for name in ["mxx", "mxy", "myx", "myy"] {
        if let Some(x) = coef(name)?.into_iter().find(|x| *x != 0.0) {
            return Err(cx.unsupported(
                &b.table,
                name,
                x,
                "bearing added-mass coefficients: rotordyn's bearings have stiffness and damping only",
            ));
        }
    }
    let mut out = Bearing {
        name: b.tag.clone(),
        node: Some(node),
        ..Default::default()
    };
    let mut tabulated = false;
    for name in ["kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"] {
        let v = coef(name)?;
        let c = if v.iter().all(|x| *x == v[0]) {
            let cross = name.as_bytes()[1] != name.as_bytes()[2];
            if v[0] == 0.0 && cross {
                None
            } else {
                Some(Coefficient::Value(v[0]))
            }
        } else {
            tabulated = true;
            Some(Coefficient::Table(v))
        };
        let slot = match name {
            "kxx" => &mut out.kxx,
            "kxy" => &mut out.kxy,
            "kyx" => &mut out.kyx,
            "kyy" => &mut out.kyy,
            "cxx" => &mut out.cxx,
            "cxy" => &mut out.cxy,
            "cyx" => &mut out.cyx,
            _ => &mut out.cyy,
        };
        *slot = c;
    }
    if tabulated {
        let f = b
            .frequency
            .as_ref()
            .expect("a table needs frequencies (checked above)");
        for j in 0..f.len() {
            if f[j] < 0.0 || (j > 0 && f[j] <= f[j - 1]) {
                return Err(RossError::Field {
                    path: cx.path.to_string(),
                    element: format!("\"{}\"", b.table),
                    field: format!("frequency[{j}]"),
                    message: format!(
                        "= {}: frequencies must be >= 0 and strictly increasing (rad/s)",
                        f[j]
                    ),
                });
            }
        }
        let speeds: Vec<f64> = f.iter().map(|&w| rpm(w)).collect();
        let how = match f.len() {
            2 => "a straight line through its 2 points",
            3 => "a parabola through its 3 points",
            _ => "a cubic smoothing spline (scipy UnivariateSpline, smoothing s = number of points) that need not pass through the points",
        };
        cx.warn(
            &b.table,
            "frequency",
            format!(
                "speed-dependent coefficients: ROSS interpolates with {how} and extrapolates \
                 outside [{}, {}] rpm; rotordyn interpolates linearly and holds the end values: \
                 the same at the {} table speeds{}, not between or outside them",
                speeds[0],
                speeds[speeds.len() - 1],
                speeds.len(),
                if f.len() >= 4 {
                    " (to ROSS's smoothing residual)"
                } else {
                    ""
                }
            ),
        );
        out.speeds_rpm = Some(speeds);
    }
    if !b.extra_fields.is_empty() {
        cx.warn(
            &b.table,
            &b.extra_fields.join(", "),
            format!(
                "{} fields not converted: the saved coefficients are used, as ROSS itself does \
                 after Rotor.load",
                b.class
            ),
        );
    }
    Ok(out)
}
