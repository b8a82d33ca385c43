//! Probe and observation names that follow the physical item, not the mesh.
//!
//! A node number depends on how finely the shaft is subdivided: with the
//! paper preset's 4 elements disk 2 is node 4, with 8 elements it is node 7
//! and node 4 is bare shaft at z = 0.24 m. The names below resolve against
//! the model's items each time the model is meshed, so `disk2.y` is disk 2's
//! vertical displacement at any mesh. Grammar (`<dir>` is `x`, `y` (m),
//! `rx`, `ry` (rad); matching ignores case and spaces):
//!
//! - `<kind><k>.<dir>`: the k-th item of a kind, from 1 in file order, with
//!   kinds `disk`, `mass` (point masses), `bearing` (its shaft node),
//!   `pedestal` (its own node: only the directions it has) and `rub`;
//! - `<kind>.<dir>`: the only item of that kind (`pedestal.y`);
//! - `<name>.<dir>`: an item's `name` (`middle pedestal.y`, `disk 2.y`);
//! - `z=<m>.<dir>`: the shaft node at axial position z (m), which must
//!   coincide with a node (`z=0.48.x`);
//! - `node<N>.<dir>` (also `N.<dir>`, `<dir>N`): the low-level form, a node
//!   of the current mesh. It keeps working as before; when a probe of a
//!   built-in preset written this way no longer sits on the item it sat on
//!   in the preset (the preset remeshed), [`Model::stale_probe_warnings`]
//!   says so and names the physical form.
//!
//! The outputs keep naming DOFs by node (`node7.y`): that is what the
//! solver records, and it is unambiguous for the mesh that was run.

use crate::derived::Mesh;
use crate::schema::{Model, Support};
use crate::validate::parse_probe;

/// Kinds of model items a probe can name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ItemKind {
    /// A rigid disk (`[[disks]]`).
    Disk,
    /// A point mass (`[[point_masses]]`).
    PointMass,
    /// A bearing (`[[bearings]]`): its shaft node.
    Bearing,
    /// A pedestal (`[[pedestals]]`): its own node.
    Pedestal,
    /// A rub contact (`[[faults.rub]]`).
    Rub,
}

impl ItemKind {
    /// The keyword of the kind in probe names: `disk`, `mass`, `bearing`,
    /// `pedestal`, `rub`.
    pub fn keyword(self) -> &'static str {
        match self {
            ItemKind::Disk => "disk",
            ItemKind::PointMass => "mass",
            ItemKind::Bearing => "bearing",
            ItemKind::Pedestal => "pedestal",
            ItemKind::Rub => "rub",
        }
    }

    const ALL: [ItemKind; 5] = [
        ItemKind::Disk,
        ItemKind::PointMass,
        ItemKind::Bearing,
        ItemKind::Pedestal,
        ItemKind::Rub,
    ];
}

/// One item of the model with the node it sits on in the current mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    /// Its kind.
    pub kind: ItemKind,
    /// Index within its kind, from 0 in file order.
    pub index: usize,
    /// Its `name`, if the file gives one.
    pub name: Option<String>,
    /// Node number (shaft node, or the pedestal's own node); None for a
    /// shaft item whose position is not on a node (validation rejects it)
    /// or a rigid pedestal (no DOFs).
    pub node: Option<usize>,
    /// Directions recorded at that node (`x`, `y`, `rx`, `ry` on the shaft).
    pub directions: Vec<&'static str>,
}

impl Item {
    /// The canonical probe item name: `disk2`, `pedestal1`.
    pub fn handle(&self) -> String {
        format!("{}{}", self.kind.keyword(), self.index + 1)
    }

    /// `disk2 ("disk 2", node 7)`, for messages.
    pub fn describe(&self, mesh: &Mesh) -> String {
        let name = self
            .name
            .as_ref()
            .map(|n| format!("\"{n}\", "))
            .unwrap_or_default();
        let at = match (self.node, self.kind) {
            (None, _) => "no DOFs".to_string(),
            (Some(n), ItemKind::Pedestal) => {
                format!("node {n}, {}", self.directions.join("/"))
            }
            (Some(n), _) => match mesh.nodes_z.get(n - 1) {
                Some(z) => format!("node {n} at z = {z} m"),
                None => format!("node {n}"),
            },
        };
        format!("{} ({name}{at})", self.handle())
    }
}

/// A probe name resolved to a DOF of the current mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeDof {
    /// Node number (from 1; pedestal nodes after the shaft nodes).
    pub node: usize,
    /// Direction: `x`, `y`, `rx` or `ry`.
    pub dir: &'static str,
    /// The item named, when the name was physical (not `nodeN`, `z=`).
    pub item: Option<Item>,
}

impl ProbeDof {
    /// The DOF's low-level name, `node7.y`, as the outputs call it.
    pub fn dof_name(&self) -> String {
        format!("node{}.{}", self.node, self.dir)
    }
}

const SHAFT_DIRS: [&str; 4] = ["x", "y", "rx", "ry"];

fn normalise(s: &str) -> String {
    s.chars()
        .filter(|c| !c.is_whitespace())
        .flat_map(char::to_lowercase)
        .collect()
}

fn direction(d: &str) -> Option<&'static str> {
    SHAFT_DIRS.iter().copied().find(|&k| k == d)
}

impl Model {
    /// Every disk, point mass, bearing, pedestal and rub with its node in
    /// the current mesh, kinds in that order, each in file order.
    pub fn items(&self) -> Vec<Item> {
        let mesh = self.mesh();
        let mut out = Vec::new();
        let mut shaft = |kind, index, name: &Option<String>, z, node| {
            out.push(Item {
                kind,
                index,
                name: name.clone(),
                node: self.locate(&mesh, z, node),
                directions: SHAFT_DIRS.to_vec(),
            })
        };
        for (i, d) in self.disks.iter().enumerate() {
            shaft(ItemKind::Disk, i, &d.name, d.z, d.node);
        }
        for (i, p) in self.point_masses.iter().enumerate() {
            shaft(ItemKind::PointMass, i, &p.name, p.z, p.node);
        }
        for (i, b) in self.bearings.iter().enumerate() {
            shaft(ItemKind::Bearing, i, &b.name, b.z, b.node);
        }
        for (i, r) in self.faults.rub.iter().enumerate() {
            shaft(ItemKind::Rub, i, &r.name, r.z, r.node);
        }
        for (i, p) in self.pedestals.iter().enumerate() {
            let rigid = p.support == Support::Rigid;
            let mut dirs: Vec<&'static str> = p
                .directions
                .iter()
                .map(|d| match d {
                    crate::schema::PedestalDirection::X => "x",
                    crate::schema::PedestalDirection::Y => "y",
                })
                .collect();
            dirs.sort_unstable();
            dirs.dedup();
            out.push(Item {
                kind: ItemKind::Pedestal,
                index: i,
                name: Some(p.name.clone()),
                node: (!rigid).then(|| self.pedestal_node(i)),
                directions: if rigid { Vec::new() } else { dirs },
            });
        }
        // keep the documented kind order: rubs after pedestals
        out.sort_by_key(|it| ItemKind::ALL.iter().position(|k| *k == it.kind));
        out
    }

    /// Resolves a probe or observation name (see the module doc) to a DOF
    /// of the current mesh. `Ok(None)` for the low-level `nodeN.dir` form,
    /// which [`crate::validate`] checks against the mesh as before; `Err`
    /// is the rule the name breaks, listing what exists (without the name:
    /// callers say where it came from).
    pub fn probe_dof(&self, name: &str) -> Result<Option<ProbeDof>, String> {
        if parse_probe(name).is_some() {
            return Ok(None);
        }
        let mesh = self.mesh();
        let s = name.trim();
        let Some((target, dir)) = s.rsplit_once('.') else {
            return Err(self.unknown(&mesh, "no direction: end it in .x, .y, .rx or .ry"));
        };
        let Some(dir) = direction(&normalise(dir)) else {
            return Err(self.unknown(&mesh, "the direction must be x, y, rx or ry"));
        };
        let key = normalise(target);
        if let Some(zs) = key.strip_prefix("z=") {
            let z: f64 = zs.parse().map_err(|_| {
                self.unknown(&mesh, "z=<m> needs a number in metres, e.g. z=0.48.y")
            })?;
            return match mesh.node_at(z) {
                Some(node) => Ok(Some(ProbeDof {
                    node,
                    dir,
                    item: None,
                })),
                None => {
                    let near = mesh
                        .nearest_node(z)
                        .map(|(k, zn)| format!("; nearest node {k} at z = {zn} m"))
                        .unwrap_or_default();
                    Err(format!(
                        "z = {z} m is not on a shaft node of this mesh (the shaft is 0..={} m){near}",
                        mesh.length()
                    ))
                }
            };
        }
        let items = self.items();
        let item = find_item(&items, &key)
            .ok_or_else(|| self.unknown(&mesh, &format!("no item `{}`", target.trim())))??;
        if !item.directions.contains(&dir) {
            return Err(format!(
                "{} has no `{dir}` DOF (it has: {})",
                item.describe(&mesh),
                if item.directions.is_empty() {
                    "none, a rigid pedestal does not move".to_string()
                } else {
                    item.directions.join(", ")
                }
            ));
        }
        let node = item
            .node
            .ok_or_else(|| format!("{} is not on a node", item.describe(&mesh)))?;
        Ok(Some(ProbeDof {
            node,
            dir,
            item: Some(item.clone()),
        }))
    }

    /// The DOF name (`node7.y`) a probe or observation name stands for in
    /// the current mesh; a `nodeN.dir` name is returned as written.
    pub fn probe_dof_name(&self, name: &str) -> Result<String, String> {
        Ok(match self.probe_dof(name)? {
            Some(p) => p.dof_name(),
            None => name.to_string(),
        })
    }

    /// What a name can refer to, for error messages.
    fn unknown(&self, mesh: &Mesh, why: &str) -> String {
        let items: Vec<String> = self.items().iter().map(|i| i.describe(mesh)).collect();
        format!(
            "{why}. A probe is <item>.<dir> with <dir> x, y, rx or ry and <item> one of: {}; or z=<m> on a shaft node (0..={} m); or node<N> (shaft nodes 1..={}{})",
            if items.is_empty() {
                "(the model has no disks, masses, bearings, pedestals or rubs)".to_string()
            } else {
                items.join(", ")
            },
            mesh.length(),
            mesh.n_nodes(),
            if self.pedestals.is_empty() {
                String::new()
            } else {
                format!(
                    ", pedestal nodes {}..={}",
                    mesh.n_nodes() + 1,
                    mesh.n_nodes() + self.pedestals.len()
                )
            }
        )
    }

    /// Warnings for `[output] probes` written as `nodeN.dir` that a built-in
    /// preset also uses, when the item that node carried in the preset (by
    /// kind, index and name) sits on another node of this model: the preset
    /// remeshed, the probe now records a different point of the shaft.
    pub fn stale_probe_warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mesh = self.mesh();
        let here = self.items();
        for (i, probe) in self.output.probes.iter().enumerate() {
            let Some((node, dir)) = parse_probe(probe) else {
                continue;
            };
            'presets: for preset_name in crate::presets::names() {
                let Some(preset) = crate::presets::get(preset_name) else {
                    continue;
                };
                if !preset.output.probes.iter().any(|p| p == probe) {
                    continue;
                }
                for was in preset.items().iter().filter(|it| it.node == Some(node)) {
                    let Some(now) = here.iter().find(|it| {
                        it.kind == was.kind && it.index == was.index && it.name == was.name
                    }) else {
                        continue;
                    };
                    if now.node == Some(node) || now.node.is_none() {
                        continue;
                    }
                    let at = mesh
                        .nodes_z
                        .get(node - 1)
                        .map(|z| format!("the shaft at z = {z} m"))
                        .unwrap_or_else(|| format!("node {node}"));
                    out.push(format!(
                        "output.probes[{i}] = \"{probe}\": in preset `{preset_name}` node {node} is {}; in this mesh that item is at node {} and node {node} is {at}: write \"{}.{dir}\" to follow the item",
                        was.handle(),
                        now.node.unwrap_or(0),
                        now.handle(),
                    ));
                    // one warning per probe, from the first preset that has it
                    break 'presets;
                }
            }
        }
        out
    }
}

/// The item a normalised key names: `<kind><k>`, a lone `<kind>`, or a
/// name. `Some(Err)` when the key names two different items.
fn find_item<'a>(items: &'a [Item], key: &str) -> Option<Result<&'a Item, String>> {
    let by_handle = items.iter().find(|it| it.handle() == key);
    let by_kind = ItemKind::ALL
        .iter()
        .find(|k| k.keyword() == key)
        .and_then(|k| {
            let mut of_kind = items.iter().filter(|it| it.kind == *k);
            match (of_kind.next(), of_kind.next()) {
                (Some(only), None) => Some(only),
                _ => None,
            }
        });
    let by_name: Vec<&Item> = items
        .iter()
        .filter(|it| it.name.as_deref().map(normalise).as_deref() == Some(key))
        .collect();
    let first = by_handle.or(by_kind).or(by_name.first().copied())?;
    let clash = by_name
        .iter()
        .chain(by_handle.iter())
        .chain(by_kind.iter())
        .find(|it| (it.kind, it.index) != (first.kind, first.index));
    Some(match clash {
        Some(other) => Err(format!(
            "`{key}` names both {} and {}: use the kind and number (e.g. {})",
            first.handle(),
            other.handle(),
            first.handle()
        )),
        None => Ok(first),
    })
}

impl Model {
    /// The DOFs of the active faults, as `nodeN.dir` names of the current
    /// mesh: x and y of each enabled rub's shaft node, then each enabled
    /// looseness pedestal's own directions. What a model without `[output]
    /// probes` records and observes (the first `.y` of the list).
    pub fn fault_probes(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut items = self.items();
        // rubs first: the default observation is the first `.y`
        items.sort_by_key(|it| it.kind != ItemKind::Rub);
        for it in items {
            let active = match it.kind {
                ItemKind::Rub => self.faults.rub[it.index].enabled,
                ItemKind::Pedestal => matches!(
                    self.pedestals[it.index].support,
                    Support::Looseness { enabled: true, .. }
                ),
                _ => false,
            };
            let Some(node) = it.node.filter(|_| active) else {
                continue;
            };
            let dirs: &[&str] = if it.kind == ItemKind::Rub {
                &["x", "y"]
            } else {
                &it.directions
            };
            for d in dirs {
                let name = format!("node{node}.{d}");
                if !out.contains(&name) {
                    out.push(name);
                }
            }
        }
        out
    }
}
