//! An exclusive lock on an output folder: a lock file created with
//! `O_EXCL` holding the owner's process id, removed on drop. A lock whose
//! owner has ended (killed with SIGKILL, so it could not remove the file) is
//! taken over; a live owner's lock is refused with its process id.

use crate::stale::process_alive;
use crate::IoError;
use std::fs::{self, OpenOptions};
use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};

/// Name of the lock file in a locked folder.
pub const LOCK_FILE: &str = ".rotordyn.lock";

/// The lock held on a folder; released on drop.
#[derive(Debug)]
pub struct FolderLock {
    path: PathBuf,
}

fn os(path: &Path) -> impl FnOnce(std::io::Error) -> IoError + '_ {
    move |source| IoError::Os {
        path: path.to_path_buf(),
        source,
    }
}

impl FolderLock {
    /// Takes the lock on `dir` (created if missing) for this process.
    pub fn acquire(dir: &Path) -> Result<FolderLock, IoError> {
        fs::create_dir_all(dir).map_err(os(dir))?;
        let path = dir.join(LOCK_FILE);
        // two tries: the second after removing a dead owner's lock
        for _ in 0..2 {
            match OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(mut f) => {
                    writeln!(f, "{}", std::process::id()).map_err(os(&path))?;
                    f.sync_all().map_err(os(&path))?;
                    return Ok(FolderLock { path });
                }
                Err(e) if e.kind() == ErrorKind::AlreadyExists => {
                    let owner = fs::read_to_string(&path)
                        .ok()
                        .and_then(|t| t.trim().parse::<u32>().ok());
                    match owner {
                        Some(pid) if process_alive(pid) => {
                            return Err(IoError::Refused {
                                path: dir.to_path_buf(),
                                reason: format!(
                                    "in use by another rotordyn (process {pid}, lock file {LOCK_FILE}); wait for it to end, or use another --out"
                                ),
                            })
                        }
                        // ended owner, or a lock file cut before its pid
                        _ => {
                            let _ = fs::remove_file(&path);
                        }
                    }
                }
                Err(e) => return Err(os(&path)(e)),
            }
        }
        Err(IoError::Refused {
            path: dir.to_path_buf(),
            reason: format!("cannot take the lock {LOCK_FILE}: another process takes it too"),
        })
    }
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_holder_is_refused_and_a_dead_owner_is_taken_over() {
        let dir = std::env::temp_dir().join(format!("rotordyn-io-lock-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        let lock = FolderLock::acquire(&dir).unwrap();
        let e = FolderLock::acquire(&dir).unwrap_err();
        assert!(
            e.to_string().contains(&std::process::id().to_string()),
            "{e}"
        );
        drop(lock);
        assert!(!dir.join(LOCK_FILE).exists());
        if Path::new("/proc/self").exists() {
            let mut child = std::process::Command::new("true").spawn().unwrap();
            let dead = child.id();
            child.wait().unwrap();
            fs::write(dir.join(LOCK_FILE), format!("{dead}\n")).unwrap();
            let again = FolderLock::acquire(&dir).unwrap();
            let owner = fs::read_to_string(dir.join(LOCK_FILE)).unwrap();
            assert_eq!(owner.trim(), std::process::id().to_string());
            drop(again);
        }
        fs::remove_dir_all(&dir).unwrap();
    }
}
