//! An output folder written as one set.
//!
//! A run writes every file into a temporary sibling of `--out`
//! (`.NAME.tmp-XXXX`) and swaps it in only at the end, so the folder always
//! holds one complete run: never a mix of two runs, never half a run after a
//! crash, a full disk or a failing config, and never files of an earlier run
//! with more stages. A lock file beside it (`.NAME.lock`, an OS advisory lock
//! released when the process ends) turns a second concurrent run into a clear
//! error, and the target is checked before any work is done. Every set holds
//! [`MANIFEST`], naming the run and its files; an existing non-empty folder
//! without one is never replaced (it is not ours).

use super::CliError;
use serde::Serialize;
use std::fs::File;
use std::path::{Path, PathBuf};

/// Name of the manifest file in every output set.
pub const MANIFEST: &str = "flatwalk-run.json";

/// A staged output folder; dropped without [`Staged::commit`] it is removed.
pub struct Staged {
    target: PathBuf,
    parent: PathBuf,
    name: String,
    tmp: Option<tempfile::TempDir>,
    _lock: File,
}

/// What [`MANIFEST`] records.
#[derive(Serialize)]
struct Manifest<'a> {
    tool: &'static str,
    version: &'static str,
    command: &'a str,
    files: Vec<String>,
}

fn failed(what: impl std::fmt::Display) -> CliError {
    CliError::Failed(what.to_string())
}

impl Staged {
    /// Check `out`, take its lock and open a temporary sibling to write into.
    pub fn begin(out: &Path) -> Result<Self, CliError> {
        // Refused before anything is created beside it; checked again under the lock.
        if out.exists() {
            check_replaceable(out)?;
        }
        let Lock {
            target,
            parent,
            name,
            file,
        } = Lock::take(out)?;
        if target.exists() {
            check_replaceable(&target)?;
        }
        // Holding the lock, leftovers of killed runs are safe to remove.
        remove_leftovers(&parent, &name);
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{name}.tmp-"))
            .tempdir_in(&parent)
            .map_err(|e| failed(format!("--out {}: cannot write here: {e}", out.display())))?;
        Ok(Self {
            target,
            parent,
            name,
            tmp: Some(tmp),
            _lock: file,
        })
    }

    /// Where to write the files of this run.
    pub fn path(&self) -> &Path {
        self.tmp.as_ref().map(|t| t.path()).unwrap_or(&self.target)
    }

    /// The folder the set will have once committed.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Write the manifest and swap the set in place of any earlier one.
    pub fn commit(mut self, command: &str) -> Result<(), CliError> {
        let tmp = self.tmp.take().expect("commit once");
        let mut files: Vec<String> = std::fs::read_dir(tmp.path())
            .map_err(|e| failed(format!("listing {}: {e}", tmp.path().display())))?
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .collect();
        files.sort();
        let manifest = Manifest {
            tool: "flatwalk",
            version: env!("CARGO_PKG_VERSION"),
            command,
            files,
        };
        let json = serde_json::to_string_pretty(&manifest).map_err(failed)?;
        std::fs::write(tmp.path().join(MANIFEST), json + "\n")
            .map_err(|e| failed(format!("writing the manifest: {e}")))?;
        let staged = tmp.keep();
        let old = self
            .parent
            .join(format!(".{}.old-{}", self.name, std::process::id()));
        let had_old = self.target.exists();
        if had_old {
            std::fs::rename(&self.target, &old)
                .map_err(|e| failed(format!("replacing {}: {e}", self.target.display())))?;
        }
        if let Err(e) = std::fs::rename(&staged, &self.target) {
            if had_old {
                let _ = std::fs::rename(&old, &self.target);
            }
            let _ = std::fs::remove_dir_all(&staged);
            return Err(failed(format!(
                "moving the new set to {}: {e}",
                self.target.display()
            )));
        }
        if had_old {
            let _ = std::fs::remove_dir_all(&old);
        }
        Ok(())
    }
}

/// The lock of an output folder (`.NAME.lock` beside it, an OS advisory
/// lock held until dropped or the process ends): taken by every command that
/// writes the folder — `plan --out` and `sweep merge --out` (through
/// [`Staged`]) and `sweep --out` (which writes its points in place, to be
/// resumable) — so two of them never write one folder at once.
pub struct Lock {
    /// The folder, absolute.
    pub target: PathBuf,
    /// Its parent folder (created if missing).
    pub parent: PathBuf,
    /// Its name.
    pub name: String,
    file: File,
}

impl Lock {
    /// Take the lock of `out`, or say which run holds it.
    pub fn take(out: &Path) -> Result<Self, CliError> {
        let target = std::path::absolute(out)
            .map_err(|e| failed(format!("--out {}: {e}", out.display())))?;
        let name = target
            .file_name()
            .and_then(|n| n.to_str())
            .filter(|n| !n.is_empty() && *n != "." && *n != "..")
            .ok_or_else(|| {
                failed(format!(
                    "--out {}: give a folder name (UTF-8, not `.` or `..`)",
                    out.display()
                ))
            })?
            .to_string();
        let parent = target
            .parent()
            .ok_or_else(|| failed(format!("--out {}: has no parent folder", out.display())))?
            .to_path_buf();
        std::fs::create_dir_all(&parent).map_err(|e| {
            failed(format!(
                "--out {}: creating {}: {e}",
                out.display(),
                parent.display()
            ))
        })?;
        if target.exists() && !target.is_dir() {
            return Err(failed(format!(
                "--out {}: exists and is not a folder",
                target.display()
            )));
        }
        let lock_path = parent.join(format!(".{name}.lock"));
        let file = File::options()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(|e| failed(format!("--out {}: cannot write here: {e}", out.display())))?;
        file.try_lock().map_err(|e| match e {
            std::fs::TryLockError::WouldBlock => failed(format!(
                "--out {}: another flatwalk run is writing this folder (lock {}); wait for it or choose another --out",
                out.display(),
                lock_path.display()
            )),
            std::fs::TryLockError::Error(e) => failed(format!("--out {}: lock: {e}", out.display())),
        })?;
        Ok(Self {
            target,
            parent,
            name,
            file,
        })
    }
}

/// An existing `--out` must be a folder that is empty or an earlier set.
fn check_replaceable(target: &Path) -> Result<(), CliError> {
    if !target.is_dir() {
        return Err(failed(format!(
            "--out {}: exists and is not a folder",
            target.display()
        )));
    }
    let mut entries = std::fs::read_dir(target)
        .map_err(|e| failed(format!("--out {}: {e}", target.display())))?;
    let empty = entries.next().is_none();
    if !empty && !target.join(MANIFEST).is_file() {
        return Err(failed(format!(
            "--out {}: refusing to replace a non-empty folder that has no {MANIFEST} (it is not a flatwalk output folder)",
            target.display()
        )));
    }
    Ok(())
}

fn remove_leftovers(parent: &Path, name: &str) {
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    let tmp = format!(".{name}.tmp-");
    let old = format!(".{name}.old-");
    for e in entries.flatten() {
        let file_name = e.file_name();
        let Some(n) = file_name.to_str() else {
            continue;
        };
        if (n.starts_with(&tmp) || n.starts_with(&old)) && e.path().is_dir() {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}
