//! Component tests of the stepping kernels: the Newton, affine and accept
//! kernels specialised for m = 2, 3, 4 nonlinear DOFs against their generic
//! (runtime m) form, bit for bit, for m = 1 … 6, on both propagators.

use crate::elements::elements_from_faults;
use crate::{Integrator, Propagator, Start, TransientSettings};
use rotordyn_fe::{Direction, FaultSpec, RotorSystem};

/// The paper preset (4 elements) with the rub moved or copied to the
/// shaft nodes `rub_nodes` (clearance scaled by `gap` so every copy
/// touches) and the pedestal looseness kept when `looseness`.
fn paper_with(rub_nodes: &[usize], gap: f64, looseness: bool) -> RotorSystem {
    let model = rotordyn_model::presets::get("paper").expect("paper preset");
    let mut sys = rotordyn_fe::assemble(&model).expect("assembles");
    let rub = sys
        .faults
        .iter()
        .find_map(|f| match f {
            FaultSpec::Rub(r) => Some(r.clone()),
            _ => None,
        })
        .expect("the paper preset has a rub");
    sys.faults
        .retain(|f| looseness && matches!(f, FaultSpec::Looseness(_)));
    for &node in rub_nodes {
        let mut r = rub.clone();
        r.node = node;
        r.dof_x = sys.dofs.index(node, Direction::X).expect("x DOF");
        r.dof_y = sys.dofs.index(node, Direction::Y).expect("y DOF");
        r.clearance_m *= gap;
        sys.faults.push(FaultSpec::Rub(r));
    }
    sys
}

/// Everything a run leaves in the integrator, as bits (not the count of
/// one-pass affine grid steps: that path exists for m = 2 … 4 only, and
/// gives the general path's bits).
fn fingerprint(integ: &Integrator<'_>) -> Vec<u64> {
    let mut out: Vec<u64> = integ.x.iter().map(|x| x.to_bits()).collect();
    out.extend(integ.f0.iter().map(|x| x.to_bits()));
    let st = &integ.stats;
    out.extend([
        st.steps,
        st.substeps,
        st.cuts,
        st.events,
        st.newton_iterations,
        st.newton_solves,
        st.crossings,
    ]);
    out.extend(integ.state_time.iter().flatten().map(|x| x.to_bits()));
    out.extend(
        integ
            .extrema
            .iter()
            .flatten()
            .flat_map(|&(a, b)| [a.to_bits(), b.to_bits()]),
    );
    if let Some(e) = integ.energy_balance() {
        out.push(e.work_nonlinear.to_bits());
        out.push(e.dissipated.to_bits());
    }
    out
}

#[test]
fn specialised_kernels_have_the_generic_kernels_bits_for_m_1_to_6() {
    let omega = 4500.0 * std::f64::consts::PI / 30.0;
    // (rub nodes, looseness) → m = 1 … 6 nonlinear DOFs
    let layouts: [(&[usize], bool); 6] = [
        (&[], true),
        (&[4], false),
        (&[4], true),
        (&[4, 3], false),
        (&[4, 3], true),
        (&[4, 3, 2], false),
    ];
    for (m, (nodes, loose)) in layouts.into_iter().enumerate() {
        let m = m + 1;
        let sys = paper_with(nodes, 0.5, loose);
        let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
        for propagator in [Propagator::Modal, Propagator::Physical] {
            let settings = TransientSettings {
                steps_per_period: 256,
                propagator,
                ..Default::default()
            };
            let run = |generic: bool| {
                let mut integ = Integrator::new(&sys, omega, &elements, &settings, &Start::Rest)
                    .expect("set-up");
                assert_eq!(integ.model.nl_dofs.len(), m);
                integ.generic_kernels = generic;
                for _ in 0..12 * 256 {
                    integ.step().expect("steps");
                }
                (
                    fingerprint(&integ),
                    integ.stats.events,
                    integ.stats.newton_solves,
                )
            };
            let (fast, events, solves) = run(false);
            let (generic, ..) = run(true);
            assert!(
                events > 0 && solves > 0,
                "m = {m}, {propagator:?}: the run must cross switching surfaces \
                 ({events} events) and solve Newton systems ({solves})"
            );
            assert!(
                fast == generic,
                "m = {m}, {propagator:?}: specialised and generic kernels differ"
            );
        }
    }
}
