//! An output folder written as one set.
//!
//! A run writes every file into a temporary sibling of `--out`
//! (`.NAME.tmp-XXXX`) and swaps it in only at the end, so the folder always
//! holds one complete run: never a mix of two runs, never half a run after a
//! crash, a full disk or a failing config, and never files of an earlier run
//! with more stages. A lock file beside it (`.NAME.lock`, an OS advisory lock
//! released when the process ends) turns a second concurrent run into a clear
//! error, and the target is checked before any work is done. Every set holds
//! [`MANIFEST`], naming the run and its files; an existing folder is replaced
//! only when it is empty or holds nothing but the files its manifest lists
//! (anything else in it is a user's, and the run is refused naming it). A
//! target that cannot be swapped in (a mount point) is refused before the
//! work. Files are written `0644` and the folder `0755`, so a shared output
//! folder is readable by others; the lock file is removed when the run ends.

use super::CliError;
use serde::Serialize;
use std::fs::File;
use std::path::{Path, PathBuf};

/// Name of the manifest file in every output set.
pub const MANIFEST: &str = "flatwalk-run.json";

/// A staged output folder; dropped without [`Staged::commit`] it is removed.
pub struct Staged {
    lock: Lock,
    tmp: Option<tempfile::TempDir>,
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
        let lock = Lock::take(out)?;
        if lock.target.exists() {
            check_replaceable(&lock.target)?;
            check_swappable(&lock.target, &lock.parent)?;
        }
        // Holding the lock, leftovers of killed runs are safe to remove.
        remove_leftovers(&lock.parent, &lock.name);
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{}.tmp-", lock.name))
            .tempdir_in(&lock.parent)
            .map_err(|e| failed(format!("--out {}: cannot write here: {e}", out.display())))?;
        Ok(Self {
            lock,
            tmp: Some(tmp),
        })
    }

    /// Where to write the files of this run.
    pub fn path(&self) -> &Path {
        self.tmp
            .as_ref()
            .map(|t| t.path())
            .unwrap_or(&self.lock.target)
    }

    /// The folder the set will have once committed.
    pub fn target(&self) -> &Path {
        &self.lock.target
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
        set_mode(tmp.path(), 0o755);
        let staged = tmp.keep();
        let old = self
            .lock
            .parent
            .join(format!(".{}.old-{}", self.lock.name, std::process::id()));
        let had_old = self.lock.target.exists();
        if had_old && let Err(e) = std::fs::rename(&self.lock.target, &old) {
            let _ = std::fs::remove_dir_all(&staged);
            return Err(failed(format!(
                "replacing {}: {e}",
                self.lock.target.display()
            )));
        }
        if let Err(e) = std::fs::rename(&staged, &self.lock.target) {
            if had_old {
                let _ = std::fs::rename(&old, &self.lock.target);
            }
            let _ = std::fs::remove_dir_all(&staged);
            return Err(failed(format!(
                "moving the new set to {}: {e}",
                self.lock.target.display()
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
    _file: File,
    path: PathBuf,
}

impl Drop for Lock {
    /// Remove the lock file while still holding the lock: a run that opened
    /// it meanwhile finds, once it gets the lock, that the path no longer
    /// names its file, and starts over ([`Lock::take`]).
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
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
        // The nearest existing ancestor must be a folder (`--out /dev/full/x`).
        if let Some(file) = parent.ancestors().find(|a| a.exists())
            && !file.is_dir()
        {
            return Err(failed(format!(
                "--out {}: {} is not a folder, so nothing can be created in it",
                out.display(),
                file.display()
            )));
        }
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
        // A lock file removed by the run that held it (see `Drop`) is
        // opened afresh; a few rounds cover any interleaving of runs.
        for _ in 0..8 {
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
                std::fs::TryLockError::Error(e) => {
                    failed(format!("--out {}: lock: {e}", out.display()))
                }
            })?;
            if same_file(&file, &lock_path) {
                return Ok(Self {
                    target,
                    parent,
                    name,
                    _file: file,
                    path: lock_path,
                });
            }
        }
        Err(failed(format!(
            "--out {}: the lock {} keeps changing under this run; is another run starting?",
            out.display(),
            lock_path.display()
        )))
    }
}

/// Whether `path` still names the file `file` is open on (same device and inode).
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

/// Set a file's permission bits (best effort: a file system without them keeps its own).
pub fn set_mode(path: &Path, mode: u32) {
    use std::os::unix::fs::PermissionsExt;
    let _ = std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode));
}

/// The new set is renamed into place: `target` must be on its parent's file
/// system and not a mount point (a rename cannot replace either).
fn check_swappable(target: &Path, parent: &Path) -> Result<(), CliError> {
    use std::os::unix::fs::MetadataExt;
    let (Ok(t), Ok(p)) = (std::fs::metadata(target), std::fs::metadata(parent)) else {
        return Ok(());
    };
    if t.dev() != p.dev() {
        return Err(failed(format!(
            "--out {}: is a mount point (another file system than {}); flatwalk writes a new set \
             beside the folder and renames it into place, which cannot replace a mount point: \
             give a folder inside it, e.g. --out {}",
            target.display(),
            parent.display(),
            target.join("plan-out").display()
        )));
    }
    Ok(())
}

/// The file names an output folder's manifest lists, or why it has none.
fn manifest_files(target: &Path) -> Result<Vec<String>, String> {
    let text = std::fs::read_to_string(target.join(MANIFEST)).map_err(|e| e.to_string())?;
    let doc: serde_json::Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    if doc.get("tool").and_then(|t| t.as_str()) != Some("flatwalk") {
        return Err("it does not name flatwalk as its tool".into());
    }
    doc.get("files")
        .and_then(|f| f.as_array())
        .and_then(|f| f.iter().map(|n| n.as_str().map(str::to_string)).collect())
        .ok_or_else(|| "its `files` is not a list of names".into())
}

/// An existing `--out` must be a folder that is empty or an earlier set:
/// nothing in it but its [`MANIFEST`] and the files that manifest lists.
pub fn check_replaceable(target: &Path) -> Result<(), CliError> {
    if !target.is_dir() {
        return Err(failed(format!(
            "--out {}: exists and is not a folder",
            target.display()
        )));
    }
    let mut names: Vec<String> = std::fs::read_dir(target)
        .map_err(|e| failed(format!("--out {}: {e}", target.display())))?
        .map(|e| {
            e.map(|e| e.file_name().to_string_lossy().into_owned())
                .map_err(|e| failed(format!("--out {}: {e}", target.display())))
        })
        .collect::<Result<_, _>>()?;
    if names.is_empty() {
        return Ok(());
    }
    names.sort();
    let listed = manifest_files(target).map_err(|why| {
        failed(format!(
            "--out {}: refusing to replace a non-empty folder without a readable {MANIFEST} \
             ({why}): it is not a flatwalk output folder",
            target.display()
        ))
    })?;
    let foreign: Vec<&String> = names
        .iter()
        .filter(|n| n.as_str() != MANIFEST && !listed.contains(n))
        .collect();
    if let Some(first) = foreign.first() {
        let more = match foreign.len() {
            1 => String::new(),
            k => format!(" and {} more", k - 1),
        };
        return Err(failed(format!(
            "--out {}: holds `{first}`{more}, which flatwalk did not write (not in its \
             {MANIFEST}); refusing to replace the folder: move the file or choose another --out",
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
