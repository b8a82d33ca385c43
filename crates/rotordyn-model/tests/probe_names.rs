//! Probe names that follow the physical item (issue 19): the paper preset
//! remeshed from 4 to 8 elements. The reference positions are the preset
//! text's own `z` values, and the node positions are computed here from
//! the section lengths and element counts (equal elements per section),
//! independently of the crate's mesh.

use rotordyn_model::{presets, Model};

fn paper(elements: usize, probes: &[&str]) -> Result<Model, String> {
    let text = presets::toml("paper")
        .unwrap()
        .replace("elements = 4", &format!("elements = {elements}"));
    let list: Vec<String> = probes.iter().map(|p| format!("\"{p}\"")).collect();
    let text = text.replace(
        "probes = [\"node4.x\", \"node4.y\", \"node3.x\", \"node6.y\"]",
        &format!("probes = [{}]", list.join(", ")),
    );
    Model::from_toml_str(&text, "paper.toml").map_err(|e| e.to_string())
}

/// Node positions from the section lengths: section s of length L_s and
/// n_s elements puts its nodes at z_s + L_s·i/n_s.
fn node_z(model: &Model) -> Vec<f64> {
    let mut z = vec![0.0];
    let mut start = 0.0;
    for s in &model.shaft.sections {
        for i in 1..=s.elements {
            z.push(start + s.length * i as f64 / s.elements as f64);
        }
        start += s.length;
    }
    z
}

/// The physical names resolve to the node at the item's `z` (as written in
/// the preset) at both meshes; the pedestal to the node after the shaft's.
#[test]
fn physical_names_give_the_same_physical_dofs_at_any_mesh() {
    // (name, z of the item in the preset text, direction)
    let cases = [
        ("disk1.y", 0.16, "y"),
        ("disk2.x", 0.48, "x"),
        ("disk 2.y", 0.48, "y"),
        ("bearing2.x", 0.32, "x"),
        ("middle bearing.x", 0.32, "x"),
        ("rub1.y", 0.48, "y"),
        ("rub.ry", 0.48, "ry"),
        ("z=0.48.x", 0.48, "x"),
        ("bearing3.y", 0.64, "y"),
    ];
    let names: Vec<&str> = cases.iter().map(|c| c.0).collect();
    for elements in [4, 8, 16] {
        let model = paper(elements, &names).expect("the names validate");
        let zs = node_z(&model);
        assert_eq!(zs.len(), elements + 1);
        for (name, z_item, dir) in cases {
            let p = model.probe_dof(name).unwrap().expect("a physical name");
            assert_eq!(p.dir, dir, "{name}");
            let z_node = zs[p.node - 1];
            assert!(
                (z_node - z_item).abs() < 1e-12,
                "{name} at {elements} elements: node {} at z = {z_node}, item at {z_item}",
                p.node
            );
        }
        // the pedestal: its own node, after the last shaft node
        for name in ["pedestal.y", "pedestal1.y", "middle pedestal.y"] {
            let p = model.probe_dof(name).unwrap().unwrap();
            assert_eq!((p.node, p.dir), (elements + 2, "y"), "{name}");
        }
    }
    // disk 2 is node 4 at the preset's mesh and node 7 at 8 elements
    assert_eq!(
        paper(4, &[]).unwrap().probe_dof_name("disk2.y").unwrap(),
        "node4.y"
    );
    assert_eq!(
        paper(8, &[]).unwrap().probe_dof_name("disk2.y").unwrap(),
        "node7.y"
    );
    assert_eq!(
        paper(8, &[]).unwrap().probe_dof_name("node4.y").unwrap(),
        "node4.y"
    );
}

/// The preset's own `nodeN` probes raise no warning at its mesh; remeshed,
/// each one that left its item does, naming the item and its new node.
#[test]
fn stale_node_probes_of_a_remeshed_preset_are_warned_about() {
    let preset = presets::get("paper").unwrap();
    assert!(preset.stale_probe_warnings().is_empty());
    let probes = ["node4.x", "node4.y", "node3.x", "node6.y"];
    let remeshed = paper(8, &probes).unwrap();
    let w = remeshed.stale_probe_warnings();
    assert_eq!(w.len(), 4, "{w:#?}");
    assert!(w[1].contains("\"node4.y\"") && w[1].contains("disk2") && w[1].contains("node 7"));
    assert!(w[1].contains("z = 0.24 m"), "{}", w[1]);
    assert!(
        w[3].contains("\"node6.y\"") && w[3].contains("pedestal1.y") && w[3].contains("node 10")
    );
    // at 16 elements node 4 is z = 0.12 m: still stale
    let w16 = paper(16, &probes).unwrap().stale_probe_warnings();
    assert!(
        w16[0].contains("z = 0.12 m") && w16[0].contains("node 13"),
        "{}",
        w16[0]
    );
    // physical names are never stale; neither is a node probe the presets do not use
    assert!(paper(8, &["disk2.y", "pedestal.y", "node7.y"])
        .unwrap()
        .stale_probe_warnings()
        .is_empty());
}

/// Unknown names, directions an item lacks and positions off the mesh are
/// errors naming the field and what exists.
#[test]
fn unknown_names_list_what_exists() {
    let e = paper(8, &["disc2.y"]).unwrap_err();
    assert!(
        e.contains("paper.toml:") && e.contains("output.probes[0] = \"disc2.y\""),
        "{e}"
    );
    for item in [
        "disk1 (\"disk 1\", node 3 at z = 0.16 m)",
        "disk2 (\"disk 2\", node 7 at z = 0.48 m)",
        "bearing2 (\"middle bearing\", node 5",
        "pedestal1 (\"middle pedestal\", node 10, y)",
        "rub1 (\"disk 2 / casing\", node 7",
        "shaft nodes 1..=9",
    ] {
        assert!(e.contains(item), "missing {item}: {e}");
    }
    let e = paper(4, &["pedestal.x"]).unwrap_err();
    assert!(e.contains("has no `x` DOF (it has: y)"), "{e}");
    let e = paper(4, &["z=0.2.y"]).unwrap_err();
    assert!(
        e.contains("not on a shaft node") && e.contains("nearest node 2 at z = 0.16"),
        "{e}"
    );
    let e = paper(4, &["disk2.z"]).unwrap_err();
    assert!(e.contains("x, y, rx or ry"), "{e}");
    // the node form keeps its own message
    let e = paper(4, &["node9.y"]).unwrap_err();
    assert!(e.contains("no such DOF"), "{e}");
}

/// Without probes a model records its active faults' DOFs: the rub's node
/// (x, y) and the loose pedestal's y; with the faults off, none.
#[test]
fn fault_probes_are_the_rub_node_and_the_loose_pedestal() {
    let m = paper(8, &[]).unwrap();
    assert!(m.output.probes.is_empty());
    assert_eq!(m.fault_probes(), ["node7.x", "node7.y", "node10.y"]);
    assert!(m.without_faults().fault_probes().is_empty());
}
