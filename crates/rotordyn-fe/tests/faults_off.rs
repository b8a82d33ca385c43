//! Switching faults off in the model file (issue 17, item 4): per-fault
//! `enabled = false`, `Model::without_faults`, and the rigid pedestal support.
//!
//! References: the `paper-ross` preset is the same rotor written without
//! pedestal and faults (ROSS's model, whose middle bearing is tied to ground),
//! so the `paper` preset with a rigid pedestal and its rub off must assemble
//! to exactly its matrices (bit for bit: the same entries summed in the same
//! order); with the looseness off, the pedestal rests on kf3, i.e. K equals
//! the faulted system's `closed` linearisation K₀ + kf3·e eᵀ.

use rotordyn_fe::*;
use rotordyn_model::{presets, Model};

fn text(name: &str) -> String {
    presets::toml(name).unwrap().to_string()
}

fn system(t: &str) -> RotorSystem {
    let m = Model::from_toml_str(t, "variant").unwrap();
    assemble(&m).unwrap()
}

fn assert_same(a: &faer::Mat<f64>, b: &faer::Mat<f64>, what: &str) {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()), "{what}");
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            assert_eq!(a[(i, j)], b[(i, j)], "{what}[{i},{j}]");
        }
    }
}

#[test]
fn rigid_pedestal_without_rub_is_the_ross_model() {
    let paper = text("paper");
    let rigid = paper
        .replace("law = \"looseness\"", "law = \"rigid\"")
        .replace(
            "pieces = \"two-piece\"\nform = \"continuous\"\ngap = 10e-6\nkf2 = 8e5\nkf3 = 1e9\n",
            "",
        )
        .replace("v_reg = 0.01\n", "v_reg = 0.01\nenabled = false\n")
        .replace("\"node6.y\"", "\"node3.y\"");
    assert_ne!(rigid, paper);
    let a = system(&rigid);
    let b = system(&text("paper-ross"));
    assert!(a.faults.is_empty(), "{:?}", a.faults);
    assert_eq!(a.n_dofs(), 20);
    assert!(a.dofs.index_by_name("node6.y").is_none());
    assert_eq!(a.nodes.len(), 5);
    for (x, y, w) in [
        (&a.m, &b.m, "M"),
        (&a.k, &b.k, "K"),
        (&a.c, &b.c, "C"),
        (&a.g, &b.g, "G"),
    ] {
        assert_same(x, y, w);
    }
    // The middle bearing's record acts to ground.
    let mid = a
        .bearings
        .iter()
        .find(|r| r.name == "middle bearing")
        .unwrap();
    assert_eq!(mid.outer, (None, None));
}

#[test]
fn looseness_off_rests_on_kf3() {
    let paper = text("paper");
    let faulty = system(&paper);
    let off = system(&paper.replace("kf3 = 1e9\n", "kf3 = 1e9\nenabled = false\n"));
    assert_eq!(off.faults.len(), 1, "only the rub is left");
    assert!(matches!(off.faults[0], FaultSpec::Rub(_)));
    assert_same(
        &off.k,
        &faulty.k_linearized(0.0, Linearization::Closed),
        "K",
    );
    assert_same(&off.m, &faulty.m, "M");
    assert_same(&off.c, &faulty.c, "C");
}

#[test]
fn rub_off_and_without_faults() {
    let paper = text("paper");
    let model = Model::from_toml_str(&paper, "paper").unwrap();
    let faulty = assemble(&model).unwrap();
    let none = model.without_faults();
    assert_ne!(none.model_hash().unwrap(), model.model_hash().unwrap());
    // Round trip: the switches survive serialisation.
    let again = Model::from_toml_str(&none.to_toml_string().unwrap(), "again").unwrap();
    assert_eq!(again, none);
    let s = assemble(&none).unwrap();
    assert!(s.faults.is_empty());
    assert_eq!(s.n_dofs(), faulty.n_dofs());
    assert_same(&s.k, &faulty.k_linearized(0.0, Linearization::Closed), "K");
    // Rub off alone: the rub is gone, nothing else changes.
    let rub_off = system(&paper.replace("v_reg = 0.01\n", "v_reg = 0.01\nenabled = false\n"));
    assert_eq!(rub_off.faults.len(), 1);
    assert!(matches!(rub_off.faults[0], FaultSpec::Looseness(_)));
    assert_same(&rub_off.k, &faulty.k, "K");
    // Models that do not use the keys serialise as before (no `enabled` line).
    assert!(!model.to_toml_string().unwrap().contains("enabled = true"));
}

/// A probe on a rigid pedestal's node is a model error naming the field.
#[test]
fn probe_on_rigid_pedestal_is_refused() {
    let t = text("paper")
        .replace("law = \"looseness\"", "law = \"rigid\"")
        .replace(
            "pieces = \"two-piece\"\nform = \"continuous\"\ngap = 10e-6\nkf2 = 8e5\nkf3 = 1e9\n",
            "",
        );
    let e = Model::from_toml_str(&t, "rigid.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("output.probes[3]") && e.contains("rigid pedestal"),
        "{e}"
    );
}
