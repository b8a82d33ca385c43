//! Output folders replaced as one unit.
//!
//! A command that writes a folder of results (`rotordyn run`, `rotordyn
//! paper`) writes every file into a fresh staging folder beside the target,
//! on the same filesystem, then swaps it in:
//!
//! 1. [`StagedDir::begin`] removes what killed writers of the same target
//!    left (see [`crate::stale`]), refuses a target that is not a folder of
//!    the same command (a user's own data is never replaced), and creates
//!    `.NAME.staging-<pid>-<n>`;
//! 2. the command writes into [`StagedDir::path`];
//! 3. [`StagedDir::commit`] writes the marker file [`MARKER`] last, renames
//!    the old target to `.NAME.old-<pid>-<n>`, the staging folder to the
//!    target, and removes the old folder.
//!
//! So the target holds the files of one run only: a re-run with other flags
//! leaves no file of the earlier run, and a run killed before the swap leaves
//! the earlier folder untouched. A kill between the two renames (a window of
//! two system calls) leaves no target but the complete old folder; the next
//! [`StagedDir::begin`] of the same target puts it back. A [`StagedDir`]
//! dropped without commit (an error) removes its staging folder.

use crate::stale::{process_alive, swap_folder_pid};
use crate::IoError;
use serde::{Deserialize, Serialize};
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Name of the marker file that identifies a folder written by rotordyn.
pub const MARKER: &str = "rotordyn-output.json";

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Content of [`MARKER`]: which program and command wrote the folder (no
/// time stamp, so the same run gives the same bytes).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Marker {
    /// Program and version, e.g. `rotordyn 0.1.0`.
    pub program: String,
    /// The command that wrote the folder, e.g. `run`, `paper`.
    pub command: String,
}

/// A staging folder that replaces `target` on [`StagedDir::commit`].
#[derive(Debug)]
pub struct StagedDir {
    target: PathBuf,
    staging: PathBuf,
    marker: Marker,
    committed: bool,
}

fn os(path: &Path) -> impl FnOnce(std::io::Error) -> IoError + '_ {
    move |source| IoError::Os {
        path: path.to_path_buf(),
        source,
    }
}

fn refused(path: &Path, reason: impl Into<String>) -> IoError {
    IoError::Refused {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

/// Parent folder and file name of `target` (`.` for a bare name).
fn split(target: &Path) -> Result<(PathBuf, String), IoError> {
    let name = target
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|n| n != "." && n != "..")
        .ok_or_else(|| {
            refused(
                target,
                "not usable as an output folder (give a folder name)",
            )
        })?;
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((parent, name))
}

/// Reads the marker of `dir`, if it has a readable one.
pub fn read_marker(dir: &Path) -> Option<Marker> {
    let text = fs::read_to_string(dir.join(MARKER)).ok()?;
    serde_json::from_str(&text).ok()
}

/// Removes (or, for a lost target, restores) the swap folders of ended
/// processes for `name` in `parent`.
fn clean_swap_leftovers(parent: &Path, name: &str, target: &Path) -> Result<(), IoError> {
    let mut olds = Vec::new();
    let mut stagings = Vec::new();
    for e in fs::read_dir(parent).map_err(os(parent))?.flatten() {
        let entry = e.file_name().to_string_lossy().into_owned();
        if let Some(pid) = swap_folder_pid(&entry, name, "old") {
            if !process_alive(pid) {
                olds.push(e.path());
            }
        } else if let Some(pid) = swap_folder_pid(&entry, name, "staging") {
            if !process_alive(pid) {
                stagings.push(e.path());
            }
        }
    }
    olds.sort();
    for old in olds {
        if !target.exists() {
            // killed between the two renames of a swap: the old folder is
            // the complete earlier result
            fs::rename(&old, target).map_err(os(target))?;
        } else {
            fs::remove_dir_all(&old).map_err(os(&old))?;
        }
    }
    for s in stagings {
        fs::remove_dir_all(&s).map_err(os(&s))?;
    }
    Ok(())
}

/// Checks that `target` may be replaced by the output of `command`: absent,
/// an empty folder, or a folder whose marker names the same command.
fn check_target(target: &Path, command: &str) -> Result<(), IoError> {
    let meta = match fs::symlink_metadata(target) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(os(target)(e)),
    };
    if !meta.is_dir() {
        return Err(refused(
            target,
            "exists and is not a folder; choose another --out",
        ));
    }
    let empty = fs::read_dir(target).map_err(os(target))?.next().is_none();
    if empty {
        return Ok(());
    }
    match read_marker(target) {
        Some(m) if m.command == command => Ok(()),
        Some(m) => Err(refused(
            target,
            format!(
                "holds the output of `rotordyn {}`, which `rotordyn {command}` would replace; choose another --out",
                m.command
            ),
        )),
        None => Err(refused(
            target,
            format!(
                "is a folder that rotordyn did not write (no {MARKER}); its files would be replaced: choose another --out, or empty or delete it first"
            ),
        )),
    }
}

impl StagedDir {
    /// Prepares the replacement of `target` by the output of `command`
    /// (`marker.command`): cleans the swap folders of ended processes,
    /// checks the target, creates the staging folder.
    pub fn begin(target: &Path, marker: Marker) -> Result<StagedDir, IoError> {
        let (parent, name) = split(target)?;
        fs::create_dir_all(&parent).map_err(os(&parent))?;
        clean_swap_leftovers(&parent, &name, target)?;
        check_target(target, &marker.command)?;
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let staging = parent.join(format!(".{name}.staging-{}-{n}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging).map_err(os(&staging))?;
        }
        fs::create_dir(&staging).map_err(os(&staging))?;
        Ok(StagedDir {
            target: target.to_path_buf(),
            staging,
            marker,
            committed: false,
        })
    }

    /// The folder to write into.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The folder the results will have once committed.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes the marker, then swaps the staging folder in for the target.
    pub fn commit(mut self) -> Result<(), IoError> {
        crate::write_json(&self.staging.join(MARKER), &self.marker)?;
        // the target may have been made meanwhile by someone else
        check_target(&self.target, &self.marker.command)?;
        let (parent, name) = split(&self.target)?;
        let old = self.target.exists().then(|| {
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            parent.join(format!(".{name}.old-{}-{n}", std::process::id()))
        });
        if let Some(old) = &old {
            fs::rename(&self.target, old).map_err(os(&self.target))?;
        }
        if let Err(e) = fs::rename(&self.staging, &self.target) {
            if let Some(old) = &old {
                let _ = fs::rename(old, &self.target);
            }
            return Err(os(&self.target)(e));
        }
        self.committed = true;
        if let Some(old) = &old {
            // a failure leaves a hidden folder that the next start removes
            let _ = fs::remove_dir_all(old);
        }
        if let Ok(d) = fs::File::open(&parent) {
            let _ = d.sync_all();
        }
        Ok(())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn marker(command: &str) -> Marker {
        Marker {
            program: "rotordyn test".into(),
            command: command.into(),
        }
    }

    fn scratch(tag: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("rotordyn-io-staging-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    fn dead_pid() -> u32 {
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        child.wait().unwrap();
        pid
    }

    #[test]
    fn rerun_replaces_the_whole_folder() {
        let root = scratch("rerun");
        let out = root.join("out");
        let s = StagedDir::begin(&out, marker("run")).unwrap();
        crate::write_atomic(&s.path().join("a.csv"), b"1\n").unwrap();
        crate::write_atomic(&s.path().join("b.csv"), b"2\n").unwrap();
        assert!(!out.exists(), "nothing visible before the commit");
        s.commit().unwrap();
        assert_eq!(names(&out), vec!["a.csv", "b.csv", MARKER]);
        let s = StagedDir::begin(&out, marker("run")).unwrap();
        crate::write_atomic(&s.path().join("a.csv"), b"3\n").unwrap();
        s.commit().unwrap();
        assert_eq!(names(&out), vec!["a.csv", MARKER]);
        assert_eq!(fs::read(out.join("a.csv")).unwrap(), b"3\n");
        assert_eq!(names(&root), vec!["out"], "no staging or old folder left");
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn dropped_without_commit_keeps_the_old_folder() {
        let root = scratch("drop");
        let out = root.join("out");
        let s = StagedDir::begin(&out, marker("run")).unwrap();
        crate::write_atomic(&s.path().join("a.csv"), b"1\n").unwrap();
        s.commit().unwrap();
        let s = StagedDir::begin(&out, marker("run")).unwrap();
        crate::write_atomic(&s.path().join("other.csv"), b"2\n").unwrap();
        drop(s);
        assert_eq!(names(&out), vec!["a.csv", MARKER]);
        assert_eq!(names(&root), vec!["out"]);
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn refuses_foreign_folders_and_files() {
        let root = scratch("refuse");
        let mine = root.join("mine");
        fs::create_dir_all(&mine).unwrap();
        fs::write(mine.join("thesis.tex"), b"x").unwrap();
        let e = StagedDir::begin(&mine, marker("run")).unwrap_err();
        assert!(matches!(e, IoError::Refused { .. }), "{e}");
        assert!(e.to_string().contains(MARKER), "{e}");
        assert!(mine.join("thesis.tex").exists());
        let file = root.join("file");
        fs::write(&file, b"x").unwrap();
        assert!(StagedDir::begin(&file, marker("run")).is_err());
        // a folder of another command
        let rep = root.join("rep");
        StagedDir::begin(&rep, marker("paper"))
            .unwrap()
            .commit()
            .unwrap();
        let e = StagedDir::begin(&rep, marker("run")).unwrap_err();
        assert!(e.to_string().contains("rotordyn paper"), "{e}");
        // an empty folder is fine
        let empty = root.join("empty");
        fs::create_dir_all(&empty).unwrap();
        StagedDir::begin(&empty, marker("run"))
            .unwrap()
            .commit()
            .unwrap();
        assert_eq!(names(&empty), vec![MARKER]);
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn leftovers_of_ended_processes_are_cleaned_or_restored() {
        if !Path::new("/proc/self").exists() {
            return;
        }
        let root = scratch("stale");
        let out = root.join("out");
        StagedDir::begin(&out, marker("run"))
            .unwrap()
            .commit()
            .unwrap();
        let dead = dead_pid();
        // a killed writer's staging folder beside the target
        let staging = root.join(format!(".out.staging-{dead}-0"));
        fs::create_dir_all(&staging).unwrap();
        fs::write(staging.join("half.parquet"), b"x").unwrap();
        // a killed writer between its two renames: old folder, no target
        fs::rename(&out, root.join(format!(".out.old-{dead}-1"))).unwrap();
        let s = StagedDir::begin(&out, marker("run")).unwrap();
        assert_eq!(names(&out), vec![MARKER], "old folder restored");
        assert!(!staging.exists());
        drop(s);
        assert_eq!(names(&root), vec!["out"]);
        fs::remove_dir_all(&root).unwrap();
    }
}
