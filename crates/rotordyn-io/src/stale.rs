//! Leftovers of killed processes: temporary files and staging folders whose
//! names carry the writing process's id, removed on the next start once that
//! process is gone.
//!
//! Names recognised (all hidden, in the folder they belong to):
//!
//! - `.NAME.tmp-<pid>-<n>`: a file being written by [`crate::atomic`];
//! - `.NAME.<pid>.<n>.tmp.<ext>`: a figure being written by `rotordyn-plot`;
//! - `.NAME.staging-<pid>-<n>`, `.NAME.old-<pid>-<n>`: the folders of a
//!   [`crate::staging::StagedDir`] swap.
//!
//! A process counts as alive when `/proc/<pid>` exists (Linux). Where there
//! is no `/proc`, every process counts as alive and nothing is removed: a
//! leftover then stays, hidden, rather than a live writer losing its file.

use crate::IoError;
use std::fs;
use std::path::Path;

/// True unless the process `pid` is known to have ended.
pub fn process_alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    let proc_root = Path::new("/proc");
    if !proc_root.join("self").exists() {
        return true;
    }
    proc_root.join(pid.to_string()).exists()
}

/// The writer's process id in a temporary file name of [`crate::atomic`]
/// (`.NAME.tmp-<pid>-<n>`) or of `rotordyn-plot` (`.NAME.<pid>.<n>.tmp.<ext>`).
pub fn temporary_file_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?;
    if let Some((_, tail)) = rest.rsplit_once(".tmp-") {
        let (pid, n) = tail.split_once('-')?;
        n.parse::<u64>().ok()?;
        return pid.parse().ok();
    }
    let (head, _ext) = rest.rsplit_once(".tmp.")?;
    let mut parts = head.rsplitn(3, '.');
    let n = parts.next()?;
    let pid = parts.next()?;
    parts.next()?;
    n.parse::<u64>().ok()?;
    pid.parse().ok()
}

/// The process id in a staging-swap folder name `.NAME.<kind>-<pid>-<n>`
/// of the target `name`, with `kind` `staging` or `old`.
pub fn swap_folder_pid(entry: &str, name: &str, kind: &str) -> Option<u32> {
    let tail = entry
        .strip_prefix('.')?
        .strip_prefix(name)?
        .strip_prefix('.')?
        .strip_prefix(kind)?
        .strip_prefix('-')?;
    let (pid, n) = tail.split_once('-')?;
    n.parse::<u64>().ok()?;
    pid.parse().ok()
}

/// Removes the temporary files of ended processes directly in `dir`
/// (not below it); returns how many were removed. A missing `dir` is not an
/// error.
pub fn remove_stale_temporaries(dir: &Path) -> Result<usize, IoError> {
    let entries = match fs::read_dir(dir) {
        Ok(rd) => rd,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(source) => {
            return Err(IoError::Os {
                path: dir.to_path_buf(),
                source,
            })
        }
    };
    let mut removed = 0;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = temporary_file_pid(&name) else {
            continue;
        };
        if process_alive(pid) || !e.file_type().is_ok_and(|t| t.is_file()) {
            continue;
        }
        if fs::remove_file(e.path()).is_ok() {
            removed += 1;
        }
    }
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_of_both_writers_give_their_pid() {
        assert_eq!(temporary_file_pid(".summary.json.tmp-123-0"), Some(123));
        assert_eq!(temporary_file_pid(".figure-node4.77.3.tmp.svg"), Some(77));
        assert_eq!(temporary_file_pid("summary.json"), None);
        assert_eq!(temporary_file_pid(".summary.json.tmp-x-0"), None);
        assert_eq!(temporary_file_pid("figure.77.3.tmp.svg"), None);
        assert_eq!(
            swap_folder_pid(".run.staging-42-7", "run", "staging"),
            Some(42)
        );
        assert_eq!(swap_folder_pid(".run.old-42-7", "run", "old"), Some(42));
        assert_eq!(swap_folder_pid(".run.old-42-7", "run", "staging"), None);
        assert_eq!(
            swap_folder_pid(".rung.staging-42-7", "run", "staging"),
            None
        );
    }

    #[test]
    fn own_process_is_alive_and_an_ended_one_is_not() {
        assert!(process_alive(std::process::id()));
        if Path::new("/proc/self").exists() {
            let mut child = std::process::Command::new("true").spawn().unwrap();
            let pid = child.id();
            child.wait().unwrap();
            assert!(!process_alive(pid), "pid {pid} reaped but alive");
        }
    }

    #[test]
    fn removes_only_temporaries_of_ended_processes() {
        let dir = std::env::temp_dir().join(format!("rotordyn-io-stale-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let me = std::process::id();
        for name in [
            format!(".a.parquet.tmp-{dead}-0"),
            format!(".fig.{dead}.1.tmp.png"),
            format!(".b.json.tmp-{me}-0"),
            "journal.jsonl".to_string(),
        ] {
            fs::write(dir.join(name), b"x").unwrap();
        }
        let n = remove_stale_temporaries(&dir).unwrap();
        let mut left: Vec<String> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        if Path::new("/proc/self").exists() {
            assert_eq!(n, 2);
            assert_eq!(
                left,
                vec![format!(".b.json.tmp-{me}-0"), "journal.jsonl".into()]
            );
        }
        fs::remove_dir_all(&dir).unwrap();
    }
}
