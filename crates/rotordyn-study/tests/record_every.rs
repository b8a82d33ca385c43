//! `Case::record_every(n)` (`run --decimate N`) records every n-th step and
//! changes nothing else: the integration does not see the recorder, so the
//! recorded samples are bit for bit every n-th sample of the full record,
//! the Poincaré section (the solver's own state at each revolution) and the
//! verdict are the same, and only a divisor of the steps per revolution is
//! accepted (the spectrum needs whole samples per revolution).

use rotordyn_study::{Case, RunOverrides, VerdictChecks};

fn short() -> Case {
    Case::preset("paper")
        .expect("paper")
        .with_overrides(RunOverrides {
            revs: Some(40),
            discard: Some(20),
            steps_per_rev: Some(512),
            ..RunOverrides::default()
        })
        .expect("overrides")
}

#[test]
fn every_nth_step_is_the_full_records_nth_sample() {
    let checks = VerdictChecks::default();
    let full = short().run(&checks).expect("run");
    let n = 8;
    let every = short()
        .record_every(n)
        .expect("divisor")
        .run(&checks)
        .expect("run");
    assert_eq!(every.verdict(), full.verdict());
    assert_eq!(every.outcome.section, full.outcome.section);
    let (tf, te) = (full.time(), every.time());
    assert_eq!(te.len(), tf.len().div_ceil(n));
    for name in full.probe_names() {
        let (a, b) = (full.probe(name).unwrap(), every.probe(name).unwrap());
        let picked: Vec<f64> = a.iter().step_by(n).copied().collect();
        assert_eq!(b, &picked[..], "{name}");
    }
    let picked_t: Vec<f64> = tf.iter().step_by(n).copied().collect();
    assert_eq!(te, &picked_t[..]);
}

#[test]
fn only_a_divisor_of_the_steps_per_revolution_is_accepted() {
    for bad in [0, 3, 1000] {
        let e = short().record_every(bad).unwrap_err();
        assert!(e.to_string().contains("512 steps per revolution"), "{e}");
    }
    // kept through later overrides
    let c = short()
        .record_every(4)
        .unwrap()
        .with_overrides(RunOverrides {
            revs: Some(40),
            discard: Some(20),
            steps_per_rev: Some(512),
            ..RunOverrides::default()
        });
    assert_eq!(c.unwrap().settings().decimation, 4);
}
