//! Observations by physical name (issue 19), against the paper preset's
//! text: disk 2 at z = 0.48 m, the middle bearing at z = 0.32 m on the
//! pedestal, rub at disk 2, one section of 0.64 m — so with n equal
//! elements an item at z is node z·n/0.64 + 1 and the pedestal node n + 2.

use rotordyn_study::Case;

fn paper(elements: usize, drop_probes: bool) -> String {
    let text = rotordyn_model::presets::toml("paper")
        .unwrap()
        .replace("elements = 4", &format!("elements = {elements}"));
    if drop_probes {
        text.replace(
            "probes = [\"node4.x\", \"node4.y\", \"node3.x\", \"node6.y\"]",
            "probes = []",
        )
    } else {
        text
    }
}

fn node(z: f64, elements: usize) -> usize {
    (z * elements as f64 / 0.64).round() as usize + 1
}

#[test]
fn items_are_observed_where_they_are_in_the_mesh() {
    for n in [4, 8] {
        let case = Case::from_toml(&paper(n, false), "paper.toml").unwrap();
        let disk = node(0.48, n);
        let o = case.clone().observe("disk2").unwrap();
        let o = o.observation();
        assert_eq!(o.dof, format!("node{disk}.y"));
        assert_eq!(o.orbit_x, format!("node{disk}.x"));
        assert_eq!(o.shown(), format!("disk2 (node{disk}.y)"));
        let p = case.clone().observe("pedestal.y").unwrap();
        assert_eq!(p.observation().dof, format!("node{}.y", n + 2));
        assert_eq!(p.observation().orbit_x, format!("node{}.x", node(0.32, n)));
        let z = case.clone().observe("z=0.16.x").unwrap();
        assert_eq!(z.observation().dof, format!("node{}.x", node(0.16, n)));
        let e = case.observe("disk3").unwrap_err().to_string();
        assert!(
            e.contains("--observe `disk3`") && e.contains("disk2 (\"disk 2\""),
            "{e}"
        );
    }
}

/// Without probes the run observes and records the rub's node (disk 2),
/// not node 1 (the left bearing), at any mesh.
#[test]
fn without_probes_the_fault_is_observed() {
    for n in [4, 8] {
        let case = Case::from_toml(&paper(n, true), "paper.toml").unwrap();
        let disk = node(0.48, n);
        assert_eq!(case.observation().dof, format!("node{disk}.y"));
        let dofs: Vec<String> = case
            .settings()
            .probes
            .iter()
            .map(|p| case.system().dofs.name(p.dof))
            .collect();
        for want in [
            format!("node{disk}.x"),
            format!("node{disk}.y"),
            format!("node{}.y", n + 2),
        ] {
            assert!(dofs.contains(&want), "{want} not in {dofs:?}");
        }
    }
}

/// The remeshed preset's stale `nodeN` probes reach the pre-flight
/// warnings (and so the run's stderr and summary).
#[test]
fn the_remeshed_preset_warns_before_the_run() {
    let stale = |n| {
        Case::from_toml(&paper(n, false), "paper.toml")
            .unwrap()
            .preflight()
            .into_iter()
            .filter(|w| w.code == "stale-probe")
            .count()
    };
    assert_eq!(stale(4), 0);
    assert_eq!(stale(8), 4);
}
