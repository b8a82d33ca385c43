//! The case layer's names where the CLI's callers (and tests) find them:
//! the domain logic is [`rotordyn_study`]'s.

pub use rotordyn_study::{
    accuracy_floor, add_probes, analyse, check_modes, check_run_size, lyapunov_of, run_case,
    settings_from_model, solver_hint, start_state, validity_label, Analysis, CaseIntegrator,
    CaseOutcome, ModelValidity, Observe, SolverFailure, VerdictChecks,
};
