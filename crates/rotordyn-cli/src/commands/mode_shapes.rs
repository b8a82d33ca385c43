//! The data of `modal --out`'s mode-shape figure: each mode's signed major
//! semi-axis along the shaft ([`rotordyn_linear::signed_major_axis`]) and the
//! model's bearings and disks.

use rotordyn_fe::RotorSystem;
use rotordyn_linear::{signed_major_axis, ModalResult};
use rotordyn_model::{ItemKind, Model};
use rotordyn_plot::{ModeShapeCurve, ModeShapesData, Station, StationKind};

/// The figure of the `n` lowest modes of `r` (numbered from 0 as `modal` prints them), with the model's bearings and
/// disks marked (item names from the model file, else `bearing1`, `disk2`).
pub fn figure_data(
    name: &str,
    model: &Model,
    sys: &RotorSystem,
    r: &ModalResult,
    n: usize,
) -> ModeShapesData {
    let modes = r
        .modes
        .iter()
        .take(n)
        .map(|m| {
            let pts = signed_major_axis(sys, m);
            ModeShapeCurve {
                label: format!(
                    "mode {}: {} Hz, {}",
                    m.index,
                    rotordyn_model::fmt_fixed(m.wd_hz, 2),
                    m.whirl.as_str()
                ),
                z_m: pts.iter().map(|p| p.0).collect(),
                amplitude: pts.iter().map(|p| p.1).collect(),
            }
        })
        .collect();
    let mesh = model.mesh();
    let stations = model
        .items()
        .into_iter()
        .filter_map(|it| {
            let kind = match it.kind {
                ItemKind::Bearing => StationKind::Bearing,
                ItemKind::Disk => StationKind::Disk,
                _ => return None,
            };
            let z = *mesh.nodes_z.get(it.node? - 1)?;
            Some(Station {
                z_m: z,
                label: it.name.clone().unwrap_or_else(|| it.handle()),
                kind,
            })
        })
        .collect();
    ModeShapesData {
        title: format!(
            "Mode shapes — {name} at {} rpm",
            rotordyn_model::fmt_num(r.speed_rpm)
        ),
        y_label: "signed orbit major semi-axis (normalised)".into(),
        modes,
        stations,
    }
}
