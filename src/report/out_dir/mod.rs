//! The out dir of a report: written aside, swapped into place whole, and never a directory that
//! hevsize did not write, nor a file in it that hevsize did not write.
//!
//! What may be at the out dir `NAME`: nothing (it is created), an empty directory (it is used,
//! and keeps its mode, owner and group), or an earlier report, known by the marker file
//! [`MARKER`] that every report holds and that lists every file of the report with its size and
//! digest (it is replaced). Anything else is refused: a file, a directory of other files, the
//! working directory or one that holds it, a report that holds anything its marker does not list
//! or a listed file changed since (a user's notes, a copy of the spec, a `data/` folder, a mount
//! point), a marker without a list (an older hevsize's, or forged), and a directory made
//! read-only. A symbolic link is written through: the directory it points to is replaced as
//! above, the link stays.
//!
//! A run writes the marker and then its files into a staging directory `.NAME.partial-<pid>-<n>`
//! beside `NAME` (a name of more than 200 bytes is shortened there to its start and a digest),
//! listing each file in the marker before writing it, and holds a lock on that marker while it
//! lives. [`OutDir::commit`] marks the list complete and swaps the staging directory with `NAME`
//! in one atomic step (`renameat2(RENAME_EXCHANGE)` on Linux), so `NAME` always holds a whole
//! report, old or new; the earlier report then sits at the staging name, its marker locked by
//! this run, and is removed. Where the platform or file system cannot exchange, the earlier
//! report is renamed aside to `.NAME.backup-<pid>-<n>` and the new one renamed into place.
//! Concurrent runs into one out dir all succeed: the last swap wins.
//!
//! Removing a directory removes only the files its marker lists (a finished report's only while
//! they are as written), then the marker, then the empty directory: never by recursion, so never
//! across a mount point or through a symbolic link (`remove.rs`).
//!
//! Leftovers of a killed run carry those names. The next run into `NAME` removes those whose
//! marker is not locked (their run is gone, in whatever pid namespace it ran), after restoring a
//! backup when `NAME` is missing. A directory with such a name but no marker is left alone and
//! reported, unless it is empty, or holds only a marker not yet written, and is a minute old (a
//! run killed before it wrote its marker).

mod classify;
mod marker;
mod recover;
mod remove;
mod swap;
#[cfg(test)]
mod tests;

use classify::*;
use marker::*;
use recover::*;
use remove::*;
use swap::*;

use std::fs::{self, File};
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The file that marks a directory as a report hevsize wrote.
pub const MARKER: &str = ".hevsize-report";

/// What every marker starts with, before what wrote it.
const MARKER_HEADER: &str = "# hevsize report: written by hevsize; a later run into this \
directory replaces it whole.\n# hevsize replaces or deletes a directory only if it holds this \
file.\n";
/// A directory is a report only if its marker starts with this.
const MARKER_MAGIC: &[u8] = b"# hevsize report:";

/// Test hook: `HEVSIZE_TEST_ABORT_AFTER=<step>` aborts the process right after that step of a
/// commit, to test what a kill leaves behind: `staged` (the staging directory complete, nothing
/// moved), `aside` (by renames only: the earlier report moved aside, `NAME` missing), `swapped`
/// (the new report in place, the earlier one not yet removed).
const TEST_ABORT_AFTER: &str = "HEVSIZE_TEST_ABORT_AFTER";
/// Test hook: `HEVSIZE_TEST_SWAP_BY_RENAMES=1` swaps by two renames as on platforms without an
/// atomic exchange, so that path is tested on Linux too.
const TEST_SWAP_BY_RENAMES: &str = "HEVSIZE_TEST_SWAP_BY_RENAMES";

/// How often a commit looks again when concurrent runs change the out dir under it.
const MAX_ATTEMPTS: usize = 100;

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write the report in {}: {message}", dir.display())]
pub struct ReportError {
    pub dir: PathBuf,
    pub message: String,
}

/// Why one file of a report was not written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error(transparent)]
    Io(#[from] ReportError),
    /// A NaN or infinity in the file: a bug of the tool, never a result.
    #[error("a report would hold a non-finite number (a bug of hevsize; please report it): {0}")]
    NonFinite(#[from] super::finite::NonFinite),
}

/// A report in place: its files, and notes for the user (leftovers of interrupted runs restored
/// or removed, an earlier report that could not be removed).
#[derive(Debug)]
pub struct Committed {
    pub files: Vec<PathBuf>,
    pub notes: Vec<String>,
}

/// An out dir being written: files go to a staging directory until [`OutDir::commit`].
#[derive(Debug)]
pub struct OutDir {
    /// The out dir as given, for messages and the list of files.
    shown: PathBuf,
    /// Its real path: absolute, a symbolic link followed.
    target: PathBuf,
    staging: PathBuf,
    /// The staging marker, locked while this run lives.
    marker: Option<MarkerWriter>,
    files: Vec<String>,
    notes: Vec<String>,
    committed: bool,
}

/// What is at the out dir's place.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Existing {
    Absent,
    Empty,
    Report,
}

/// The two kinds of leftovers beside `NAME`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Leftover {
    /// `.NAME.partial-<pid>-<n>`: a staging directory, or after a swap the replaced report.
    Staging,
    /// `.NAME.backup-<pid>-<n>`: an earlier report moved aside by a swap by renames.
    Backup,
}

impl Leftover {
    fn tag(self) -> &'static str {
        match self {
            Leftover::Staging => "partial",
            Leftover::Backup => "backup",
        }
    }
}

impl OutDir {
    /// Checks that `target` may take a report, restores or removes leftovers of interrupted
    /// runs beside it, and creates this run's staging directory with the marker, whose text is
    /// [`MARKER_HEADER`] followed by `provenance` (what wrote the report).
    pub fn create(target: &Path, provenance: &str) -> Result<Self, ReportError> {
        let err = |message: String| ReportError {
            dir: target.to_path_buf(),
            message,
        };
        let real = real_target(target).map_err(err)?;
        classify_by_listing(&real).map_err(err)?;
        let (parent, name) = parent_and_name(&real);
        let mut notes = Vec::new();
        recover(&parent, &name, &real, &mut notes);
        let staging = create_staging(&parent, &name).map_err(|e| {
            err(format!(
                "cannot create a staging directory in {}: {e}",
                parent.display()
            ))
        })?;
        let mut out = Self {
            shown: target.to_path_buf(),
            target: real,
            staging,
            marker: None,
            files: Vec::new(),
            notes,
            committed: false,
        };
        let marker = write_marker(&out.staging, provenance)
            .map_err(|e| out.error(format!("cannot write the marker {MARKER}: {e}")))?;
        out.marker = Some(marker);
        Ok(out)
    }

    fn error(&self, message: String) -> ReportError {
        ReportError {
            dir: self.shown.clone(),
            message,
        }
    }

    /// Writes one file of the report, refusing one that holds a NaN or an infinity (its text
    /// scanned, unless its writer checked each number as it formatted it). The file is listed in
    /// the marker first.
    pub fn write(&mut self, name: &str, contents: &[u8]) -> Result<(), WriteError> {
        debug_assert_ne!(name, MARKER, "the marker is written by create");
        debug_assert!(!name.contains('/'), "a report is one directory of files");
        if !super::finite::checked_where_formatted(name)
            && let Some(bad) = super::finite::first_non_finite(name, contents)
        {
            return Err(bad.into());
        }
        let listed = match self.marker.as_mut() {
            Some(marker) => marker.list(name, contents),
            None => Err(io::Error::other("the marker is closed")),
        };
        listed.map_err(|e| self.error(format!("{MARKER}: {e}")))?;
        fs::write(self.staging.join(name), contents)
            .map_err(|e| self.error(format!("{name}: {e}")))?;
        self.files.push(name.to_string());
        Ok(())
    }

    /// Moves the finished report into place, replacing an earlier one whole. An error means the
    /// new report is not in place and the earlier one, if any, is; once the new report is in
    /// place, what goes wrong after (removing the earlier one) is a note, not an error.
    pub fn commit(mut self) -> Result<Committed, ReportError> {
        let completed = match self.marker.as_mut() {
            Some(marker) => marker.complete(),
            None => Err(io::Error::other("the marker is closed")),
        };
        completed.map_err(|e| self.error(format!("{MARKER}: {e}")))?;
        abort_if_asked("staged");
        let mut replaced = None;
        let mut placed = false;
        // The earlier report's marker, locked from before the swap until it is removed, so that
        // no concurrent run takes it for an interrupted run's leftover meanwhile.
        let mut earlier_lock = None;
        for _ in 0..MAX_ATTEMPTS {
            let existing = classify(&self.target).map_err(|m| self.error(m))?;
            let moved = match existing {
                Existing::Absent => rename_noreplace(&self.staging, &self.target).map(|()| None),
                Existing::Empty => keep_mode_and_owner(&self.target, &self.staging)
                    .and_then(|()| self.swap())
                    .map(Some),
                Existing::Report => match wait_for_marker(&self.target) {
                    // it moved while this run waited: look again
                    MarkerLock::Moved => continue,
                    MarkerLock::TimedOut => {
                        return Err(self.error(format!(
                            "its {MARKER} has been locked by another process for {} s, which no \
                             hevsize run putting its report there takes (a program holding a lock \
                             on it, or a run stopped with SIGSTOP); the earlier report is kept",
                            LOCK_PATIENCE.as_secs()
                        )));
                    }
                    MarkerLock::Held(lock) => {
                        earlier_lock = Some(lock);
                        keep_mode_and_owner(&self.target, &self.staging)
                            .and_then(|()| self.swap())
                            .map(Some)
                    }
                },
            };
            match moved {
                Ok(old) => {
                    replaced = old;
                    placed = true;
                    break;
                }
                // A concurrent run created, replaced or moved the out dir: look again.
                Err(e) if is_race(&e) => continue,
                #[cfg(unix)]
                Err(e) if e.raw_os_error() == Some(libc::EBUSY) => {
                    return Err(self.error(format!(
                        "cannot move the report into place ({e}): it is a mount point, which \
                         cannot be renamed; give a directory inside it; an earlier report there \
                         is kept"
                    )));
                }
                Err(e) => {
                    return Err(self.error(format!(
                        "cannot move the report into place ({e}); an earlier report there is kept"
                    )));
                }
            }
        }
        if !placed {
            return Err(self.error(format!(
                "concurrent runs changed it {MAX_ATTEMPTS} times while this one tried to move its \
                 report into place; an earlier report there is kept"
            )));
        }
        self.committed = true;
        abort_if_asked("swapped");
        self.marker = None;
        if let Some(old) = replaced
            && let Err(e) = remove_listed(&old, Listing::Written)
        {
            self.notes.push(format!(
                "the new report is in place, but the directory it replaced could not be removed \
                 whole from {}: {e}",
                old.display()
            ));
        }
        drop(earlier_lock);
        Ok(Committed {
            files: self.files.iter().map(|f| self.shown.join(f)).collect(),
            notes: std::mem::take(&mut self.notes),
        })
    }

    /// Swaps the staging directory with the out dir; returns where the earlier one now is.
    fn swap(&self) -> io::Result<PathBuf> {
        #[cfg(target_os = "linux")]
        if std::env::var_os(TEST_SWAP_BY_RENAMES).is_none_or(|v| v != "1") {
            match linux::rename(&self.staging, &self.target, libc::RENAME_EXCHANGE) {
                Ok(()) => return Ok(self.staging.clone()),
                // The file system cannot exchange: fall back to two renames.
                Err(e) if matches!(e.raw_os_error(), Some(libc::EINVAL | libc::ENOSYS)) => {}
                Err(e) => return Err(e),
            }
        }
        self.swap_by_renames()
    }

    /// The earlier report renamed aside to a backup name, then the new one into place; if that
    /// fails, the earlier one back, or, when a concurrent run's report took the place meanwhile,
    /// the superseded earlier one removed and the race reported to the caller.
    fn swap_by_renames(&self) -> io::Result<PathBuf> {
        let (parent, name) = parent_and_name(&self.target);
        let backup = fresh_path(&parent, &name, Leftover::Backup);
        rename_noreplace(&self.target, &backup)?;
        abort_if_asked("aside");
        match rename_noreplace(&self.staging, &self.target) {
            Ok(()) => Ok(backup),
            Err(e) => match rename_noreplace(&backup, &self.target) {
                Ok(()) => Err(e),
                Err(_) if fs::symlink_metadata(&self.target).is_ok() => {
                    let _ = remove_listed(&backup, Listing::Written);
                    Err(e)
                }
                Err(_) => Err(io::Error::other(format!(
                    "{e}; the earlier report is at {}",
                    backup.display()
                ))),
            },
        }
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        // An uncommitted report is discarded; it is this run's own staging directory.
        if !self.committed {
            self.marker = None;
            let _ = remove_listed(&self.staging, Listing::Staged);
        }
    }
}

/// `HEVSIZE_TEST_ABORT_AFTER` (a test hook, see [`TEST_ABORT_AFTER`]).
fn abort_if_asked(step: &str) {
    if std::env::var_os(TEST_ABORT_AFTER).is_some_and(|s| s == step) {
        std::process::abort();
    }
}
