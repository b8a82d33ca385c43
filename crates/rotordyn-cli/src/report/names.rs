//! Physical names of the report's observation points, from the model's
//! items (`rotordyn_model::probe_names`), so the tables say `disk2.y` and
//! "middle pedestal" instead of mesh node numbers that change when the
//! shaft is remeshed.

use rotordyn_model::{Item, ItemKind, Model};

/// Kinds in the order a node is named by: what it visibly carries first.
const PRIORITY: [ItemKind; 5] = [
    ItemKind::Disk,
    ItemKind::Pedestal,
    ItemKind::PointMass,
    ItemKind::Bearing,
    ItemKind::Rub,
];

/// The item that names `node`: a disk, pedestal, point mass, bearing or
/// rub there, in that order of preference.
fn item_at(model: &Model, node: usize) -> Option<Item> {
    let items = model.items();
    PRIORITY.iter().find_map(|k| {
        items
            .iter()
            .find(|it| it.kind == *k && it.node == Some(node))
            .cloned()
    })
}

/// The item handle of the probe grammar: the kind alone when the model has
/// one item of that kind (`pedestal`), else kind and number (`disk2`).
fn handle(model: &Model, it: &Item) -> String {
    let n = model.items().iter().filter(|o| o.kind == it.kind).count();
    if n == 1 {
        it.kind.keyword().to_string()
    } else {
        it.handle()
    }
}

/// The physical probe name of DOF `dir` at `node`: `disk2.y`, `pedestal.y`;
/// `z=0.24.y` on bare shaft; `node<N>.<dir>` where nothing else applies.
pub fn probe_name(model: &Model, node: usize, dir: &str) -> String {
    if let Some(it) = item_at(model, node) {
        return format!("{}.{dir}", handle(model, &it));
    }
    match model.mesh().nodes_z.get(node.wrapping_sub(1)) {
        Some(z) => format!("z={}.{dir}", rotordyn_model::fmt_num(*z)),
        None => format!("node{node}.{dir}"),
    }
}

/// The item at `node` by its model-file name ("disk 2", "middle pedestal"),
/// else its probe handle; `z = … m` on bare shaft.
pub fn item_name(model: &Model, node: usize) -> String {
    if let Some(it) = item_at(model, node) {
        return it.name.clone().unwrap_or_else(|| handle(model, &it));
    }
    match model.mesh().nodes_z.get(node.wrapping_sub(1)) {
        Some(z) => format!("z = {} m", rotordyn_model::fmt_num(*z)),
        None => format!("node {node}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The paper preset (4 elements): disks at nodes 2 and 4, bearings at 1, 3,
    // 5, the pedestal node 6; the names resolve back to the same DOFs through
    // the model crate's own probe grammar (an independent reading).
    #[test]
    fn paper_nodes_by_name() {
        let m = rotordyn_model::presets::get("paper").unwrap();
        assert_eq!(probe_name(&m, 4, "y"), "disk2.y");
        assert_eq!(probe_name(&m, 6, "y"), "pedestal.y");
        assert_eq!(item_name(&m, 6), "middle pedestal");
        assert_eq!(item_name(&m, 2), "disk 1");
        assert_eq!(probe_name(&m, 3, "x"), "bearing2.x");
        for (node, dir) in [(4, "y"), (6, "y"), (2, "x"), (3, "x")] {
            let back = m.probe_dof_name(&probe_name(&m, node, dir)).unwrap();
            assert_eq!(back, format!("node{node}.{dir}"));
        }
    }
}
