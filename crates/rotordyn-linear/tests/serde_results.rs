//! Results are plain serde data: every result type survives a JSON round trip
//! unchanged (serde_json writes the shortest representation that parses back to the
//! same f64), and carries DOF names and the linearisation.

mod common;
use common::*;
use rotordyn_linear::*;

fn round_trip<T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug>(
    v: &T,
) -> String {
    let text = serde_json::to_string(v).unwrap();
    let back: T = serde_json::from_str(&text).unwrap();
    assert_eq!(&back, v);
    text
}

#[test]
fn results_round_trip_through_json() {
    let sys = overhung(Overhung {
        c: 30.0,
        ..OVERHUNG
    });
    let text = round_trip(&modal(&sys, 100.0, Linearization::Open).unwrap());
    assert!(text.contains("\"linearization\":\"open\"") && text.contains("node1.ry"));
    round_trip(&campbell(&sys, &[0.0, 50.0, 100.0], 2, Linearization::Closed).unwrap());
    round_trip(&critical_speeds(&sys, (1.0, 500.0), Linearization::Closed, 1).unwrap());
    let mut j = jeffcott(0.05);
    j.gravity = vec![0.0, -98.0665];
    let text =
        round_trip(&unbalance_response(&j, &[100.0, 300.0], &[], Linearization::Closed).unwrap());
    assert!(text.contains("node1.x"));
    round_trip(&static_deflection(&j, Linearization::Closed).unwrap());
}
