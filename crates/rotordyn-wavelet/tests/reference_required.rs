//! With `ROTORDYN_REQUIRE_REFERENCE` set (as `.ci/run` does), a reference
//! file that cannot be read fails the test instead of skipping it, so a CI
//! run without `../shared` cannot pass by checking nothing; without it the
//! same call skips (returns `None`). One process, so the two cases run in
//! order in one test.

mod common;

#[test]
fn a_missing_reference_fails_when_required_and_skips_otherwise() {
    std::env::remove_var("ROTORDYN_REQUIRE_REFERENCE");
    assert!(common::load("no-such-reference.json").is_none());
    std::env::set_var("ROTORDYN_REQUIRE_REFERENCE", "1");
    let r = std::panic::catch_unwind(|| common::load("no-such-reference.json"));
    assert!(r.is_err(), "a missing reference must fail when required");
    // an existing reference still loads
    assert!(common::load("daubechies.json").is_some());
}
