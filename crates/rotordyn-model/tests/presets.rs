//! Presets parse, round-trip through `to_toml_string`, and overrides work.

use rotordyn_model::{apply_overrides, presets, Model, ModelError, Support};

#[test]
fn every_preset_parses_and_round_trips() {
    assert_eq!(presets::names(), vec!["paper", "paper-ross"]);
    for name in presets::names() {
        let text = presets::toml(name).unwrap();
        let m = Model::from_toml_str(text, name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(presets::get(name).as_ref(), Some(&m));
        let canon = m.to_toml_string().unwrap();
        let back = Model::from_toml_str(&canon, "canonical")
            .unwrap_or_else(|e| panic!("{name}: {e}\n{canon}"));
        assert_eq!(back, m, "{name} round trip");
        // canonical text is a fixed point, so the hash is stable
        assert_eq!(back.to_toml_string().unwrap(), canon);
        assert_eq!(back.model_hash().unwrap(), m.model_hash().unwrap());
        assert_eq!(m.model_hash().unwrap().len(), 64);
    }
    assert!(presets::get("nope").is_none());
}

/// MODEL.md §1–§2: the paper preset's stated and chosen values.
#[test]
fn paper_preset_values() {
    let m = presets::get("paper").unwrap();
    assert_eq!(m.n_shaft_nodes(), 5);
    assert_eq!(m.pedestal_node(0), 6);
    assert_eq!(m.operating.speed_rpm, 4500.0);
    assert!(!m.gravity.enabled);
    assert_eq!(m.materials[0].e, 2.11e11);
    let p = &m.pedestals[0];
    assert_eq!((p.mass, p.c_f), (1.1, 2e3));
    match &p.support {
        Support::Looseness {
            gap, kf2, kf3, kf1, ..
        } => {
            assert_eq!((*gap, *kf2, *kf3, *kf1), (10e-6, 8e5, 1e9, None));
        }
        other => panic!("{other:?}"),
    }
    let r = &m.faults.rub[0];
    assert_eq!(
        (r.clearance, r.k_r, r.friction_coefficient),
        (210e-6, Some(5e6), 0.3)
    );
    assert_eq!(m.rub_contact_radius(0, 4), Some(0.04));
    let mesh = m.mesh();
    assert_eq!(mesh.node_at(0.48), Some(4));
}

#[test]
fn overrides_set_values_and_aliases() {
    let text = presets::toml("paper").unwrap();
    let m = apply_overrides(
        text,
        "paper.toml",
        &[
            ("speed", 6000.0),
            ("rub.k_r", 8e7),
            ("looseness.kf2", 1e5),
            ("integrator.steps_per_rev", 2048.0),
        ],
    )
    .unwrap();
    assert_eq!(m.operating.speed_rpm, 6000.0);
    assert_eq!(m.faults.rub[0].k_r, Some(8e7));
    assert!(matches!(m.pedestals[0].support, Support::Looseness { kf2, .. } if kf2 == 1e5));
    assert_eq!(m.integrator.steps_per_rev, 2048);
    // literal paths
    let m = apply_overrides(
        text,
        "paper.toml",
        &[("bearings[1].k", 3e5), ("faults.rub[0].clearance", 1e-4)],
    )
    .unwrap();
    assert!(matches!(m.bearings[1].k, Some(rotordyn_model::Coefficient::Value(v)) if v == 3e5));
    assert_eq!(m.faults.rub[0].clearance, 1e-4);
}

#[test]
fn overrides_reject_bad_paths_and_values() {
    let text = presets::toml("paper").unwrap();
    let e = apply_overrides(text, "paper.toml", &[("operating.sped_rpm", 1.0)]).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, ModelError::Override { .. }), "{msg}");
    assert!(
        msg.contains("operating.speed_rpm"),
        "suggestion missing: {msg}"
    );
    let e = apply_overrides(text, "paper.toml", &[("integrator.steps_per_rev", 10.5)]).unwrap_err();
    assert!(e.to_string().contains("integer"), "{e}");
    let e = apply_overrides(text, "paper.toml", &[("k", 1.0)]).unwrap_err();
    assert!(e.to_string().contains("ambiguous"), "{e}");
    let e = apply_overrides(text, "paper.toml", &[("title", 1.0)]).unwrap_err();
    assert!(e.to_string().contains("not a numeric field"), "{e}");
    // an override producing an invalid model is caught by validation, with
    // the original file's line
    let e = apply_overrides(text, "paper.toml", &[("rub.clearance", -1.0)]).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with("paper.toml:") && msg.contains("faults.rub[0].clearance = -1"),
        "{msg}"
    );
}

/// The annotated example of `docs/model-file.md` is a valid model equal to
/// the `paper` preset up to the title.
#[test]
fn documented_example_parses() {
    let p = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/model-file.md");
    let Ok(doc) = std::fs::read_to_string(&p) else {
        println!("SKIP: {} absent", p.display());
        return;
    };
    let start = doc.find("## Annotated example").expect("example section");
    let block = &doc[start..];
    let body = block
        .split("```toml\n")
        .nth(1)
        .unwrap()
        .split("```")
        .next()
        .unwrap();
    let mut m = Model::from_toml_str(body, "model-file.md").unwrap();
    let mut paper = presets::get("paper").unwrap();
    // differences by design: title, comments, the example relies on the
    // shaft's material and on the integrator's default gamma/beta, and lists
    // the middle bearing last
    paper.title = m.title.clone();
    paper.integrator.gamma = None;
    paper.integrator.beta = None;
    for d in &mut paper.disks {
        d.material = None;
    }
    for b in [&mut m.bearings, &mut paper.bearings] {
        b.sort_by(|x, y| x.z.partial_cmp(&y.z).unwrap());
    }
    assert_eq!(m, paper);
}
