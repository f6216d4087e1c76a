//! The out dir of a report: written aside, swapped into place whole, and never a directory that
//! hevsize did not write.
//!
//! What may be at the out dir `NAME`: nothing (it is created), an empty directory (it is used),
//! or an earlier report, known by the marker file [`MARKER`] that every report holds (it is
//! replaced). Anything else is refused: a file, a directory of other files, the working
//! directory or one that holds it. A symbolic link is written through: the directory it points
//! to is replaced as above, the link stays.
//!
//! A run writes the marker and then its files into a staging directory `.NAME.partial-<pid>-<n>`
//! beside `NAME` and holds a lock on that marker while it lives. [`OutDir::commit`] swaps the
//! staging directory with `NAME` in one atomic step (`renameat2(RENAME_EXCHANGE)` on Linux), so
//! `NAME` always holds a whole report, old or new; the earlier report then sits at the staging
//! name and is removed. Where the platform or file system cannot exchange, the earlier report is
//! renamed aside to `.NAME.backup-<pid>-<n>` and the new one renamed into place. Concurrent runs
//! into one out dir all succeed: the last swap wins.
//!
//! Leftovers of a killed run carry those names. The next run into `NAME` removes those that hold
//! the marker and whose run is gone (no process of that pid, marker not locked), after restoring
//! a backup when `NAME` is missing. A directory with such a name but no marker is left alone and
//! reported.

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
    lock: Option<File>,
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
        classify(&real).map_err(err)?;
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
            lock: None,
            files: Vec::new(),
            notes,
            committed: false,
        };
        let lock = write_marker(&out.staging, provenance)
            .map_err(|e| out.error(format!("cannot write the marker {MARKER}: {e}")))?;
        out.lock = Some(lock);
        Ok(out)
    }

    fn error(&self, message: String) -> ReportError {
        ReportError {
            dir: self.shown.clone(),
            message,
        }
    }

    /// Writes one file of the report, refusing one that holds a NaN or an infinity.
    pub fn write(&mut self, name: &str, contents: &[u8]) -> Result<(), WriteError> {
        debug_assert_ne!(name, MARKER, "the marker is written by create");
        if let Some(bad) = super::finite::first_non_finite(name, contents) {
            return Err(bad.into());
        }
        fs::write(self.staging.join(name), contents)
            .map_err(|e| self.error(format!("{name}: {e}")))?;
        self.files.push(name.to_string());
        Ok(())
    }

    /// Moves the finished report into place, replacing an earlier one whole. An error means the
    /// new report is not in place and the earlier one, if any, is; once the new report is in
    /// place, what goes wrong after (removing the earlier one) is a note, not an error.
    pub fn commit(mut self) -> Result<Committed, ReportError> {
        abort_if_asked("staged");
        let mut replaced = None;
        let mut placed = false;
        for _ in 0..MAX_ATTEMPTS {
            let existing = classify(&self.target).map_err(|m| self.error(m))?;
            let moved = match existing {
                Existing::Absent => rename_noreplace(&self.staging, &self.target).map(|()| None),
                Existing::Empty | Existing::Report => keep_mode(&self.target, &self.staging)
                    .and_then(|()| self.swap())
                    .map(Some),
            };
            match moved {
                Ok(old) => {
                    replaced = old;
                    placed = true;
                    break;
                }
                // A concurrent run created, replaced or moved the out dir: look again.
                Err(e) if is_race(&e) => continue,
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
        self.lock = None;
        if let Some(old) = replaced
            && let Err(e) = remove_replaced(&old)
        {
            self.notes.push(format!(
                "the new report is in place, but the directory it replaced could not be removed \
                 from {}: {e}",
                old.display()
            ));
        }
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
                    let _ = remove_replaced(&backup);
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
            self.lock = None;
            let _ = remove_ours(&self.staging);
        }
    }
}

/// `HEVSIZE_TEST_ABORT_AFTER` (a test hook, see [`TEST_ABORT_AFTER`]).
fn abort_if_asked(step: &str) {
    if std::env::var_os(TEST_ABORT_AFTER).is_some_and(|s| s == step) {
        std::process::abort();
    }
}

/// The out dir's real path: a symbolic link followed, else the parent created and made
/// absolute; refused if it is the working directory or holds it.
fn real_target(target: &Path) -> Result<PathBuf, String> {
    let real = match fs::symlink_metadata(target) {
        Ok(m) if m.file_type().is_symlink() => fs::canonicalize(target).map_err(|e| {
            let to = fs::read_link(target).map_or_else(|_| "?".into(), |p| p.display().to_string());
            format!(
                "it is a symbolic link to {to}, which cannot be followed ({e}); give a new \
                 directory, an empty one, an earlier hevsize report or a link to one"
            )
        })?,
        Ok(_) => fs::canonicalize(target).map_err(|e| format!("cannot resolve its path: {e}"))?,
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            let name = target
                .file_name()
                .ok_or_else(|| "the path does not name a directory".to_string())?;
            let parent = match target.parent() {
                Some(p) if !p.as_os_str().is_empty() => p,
                _ => Path::new("."),
            };
            fs::create_dir_all(parent)
                .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
            fs::canonicalize(parent)
                .map_err(|e| format!("cannot resolve {}: {e}", parent.display()))?
                .join(name)
        }
        Err(e) => return Err(format!("cannot inspect it: {e}")),
    };
    if real.parent().is_none() {
        return Err("it is the root directory".into());
    }
    if let Ok(cwd) = std::env::current_dir().and_then(fs::canonicalize)
        && cwd.starts_with(&real)
    {
        return Err(
            "it is the working directory or holds it, which a report never replaces; give a \
             new directory, an empty one or an earlier hevsize report"
                .into(),
        );
    }
    Ok(real)
}

/// The parent directory and the file name of a real path (see [`real_target`]).
fn parent_and_name(real: &Path) -> (PathBuf, String) {
    let parent = real.parent().unwrap_or(Path::new("/")).to_path_buf();
    let name = real
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    (parent, name)
}

/// What is at the out dir's place, or why a report may not go there.
fn classify(dir: &Path) -> Result<Existing, String> {
    let meta = match fs::symlink_metadata(dir) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Existing::Absent),
        Err(e) => return Err(format!("cannot inspect it: {e}")),
    };
    if !meta.is_dir() {
        return Err("it exists and is not a directory".into());
    }
    // One listing sees one directory whole, and a report holds the marker from its staging on,
    // so a listing without the marker is not a report, whatever concurrent runs do meanwhile.
    let entries = match fs::read_dir(dir) {
        Ok(entries) => entries,
        // moved away by a concurrent run since
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Existing::Absent),
        Err(e) => return Err(format!("cannot list it: {e}")),
    };
    let (mut empty, mut listed_marker) = (true, false);
    for entry in entries {
        let entry = entry.map_err(|e| format!("cannot list it: {e}"))?;
        empty = false;
        if entry.file_name() == MARKER {
            listed_marker = true;
            break;
        }
    }
    if empty {
        return Ok(Existing::Empty);
    }
    if listed_marker && has_marker(dir) {
        return Ok(Existing::Report);
    }
    if listed_marker && fs::symlink_metadata(dir.join(MARKER)).is_err() {
        // The report was moved away by a concurrent run between the listing and the look at its
        // marker: what is at the place now is looked at again by whoever acts on it, since
        // every move onto an absent out dir refuses to replace anything.
        return Ok(Existing::Absent);
    }
    Err(format!(
        "it holds files but no {MARKER} marker, so it is not a report hevsize wrote, and hevsize \
         replaces only its own reports; give a new directory, an empty one or an earlier hevsize \
         report"
    ))
}

/// Whether `dir` holds the marker: a regular file that starts with [`MARKER_MAGIC`].
fn has_marker(dir: &Path) -> bool {
    let path = dir.join(MARKER);
    if !fs::symlink_metadata(&path).is_ok_and(|m| m.is_file()) {
        return false;
    }
    let mut head = [0u8; MARKER_MAGIC.len()];
    File::open(&path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok()
        && head == MARKER_MAGIC
}

/// Writes the marker into a new staging directory and returns it locked.
fn write_marker(staging: &Path, provenance: &str) -> io::Result<File> {
    let mut file = File::create_new(staging.join(MARKER))?;
    file.lock()?;
    file.write_all(MARKER_HEADER.as_bytes())?;
    file.write_all(provenance.as_bytes())?;
    Ok(file)
}

/// A leftover's kind and pid, if `entry` is named like one beside `NAME`.
fn parse_leftover(name: &str, entry: &str) -> Option<(Leftover, u32)> {
    let rest = entry
        .strip_prefix('.')?
        .strip_prefix(name)?
        .strip_prefix('.')?;
    let (kind, rest) = [Leftover::Staging, Leftover::Backup]
        .into_iter()
        .find_map(|k| Some((k, rest.strip_prefix(k.tag())?.strip_prefix('-')?)))?;
    let digits = rest.split(|c: char| !c.is_ascii_digit()).next()?;
    let pid: u32 = digits.parse().ok()?;
    // `-<n>` today; no suffix or `.old` from versions before the marker.
    let suffix = &rest[digits.len()..];
    let serial = suffix.strip_prefix('-');
    let known = suffix.is_empty()
        || suffix == ".old"
        || serial.is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()));
    (pid > 0 && known).then_some((kind, pid))
}

/// A name beside `NAME` for this process that nothing has yet.
fn fresh_path(parent: &Path, name: &str, kind: Leftover) -> PathBuf {
    static SERIAL: AtomicU64 = AtomicU64::new(0);
    loop {
        let n = SERIAL.fetch_add(1, Ordering::Relaxed);
        let path = parent.join(format!(".{name}.{}-{}-{n}", kind.tag(), std::process::id()));
        if fs::symlink_metadata(&path).is_err() {
            return path;
        }
    }
}

fn create_staging(parent: &Path, name: &str) -> io::Result<PathBuf> {
    loop {
        let path = fresh_path(parent, name, Leftover::Staging);
        match fs::create_dir(&path) {
            Ok(()) => return Ok(path),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

/// Whether the run that left `dir` may still be working on it: a process of its pid exists, or
/// the marker is locked (a run in another pid namespace).
fn run_alive(pid: u32, dir: &Path) -> bool {
    let locked = File::open(dir.join(MARKER)).is_ok_and(|f| f.try_lock().is_err());
    locked || pid_alive(pid)
}

#[cfg(unix)]
fn pid_alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return true;
    };
    // SAFETY: signal 0 only checks that the process exists; nothing is sent.
    let found = unsafe { libc::kill(pid, 0) } == 0;
    found || io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
}

#[cfg(not(unix))]
fn pid_alive(_pid: u32) -> bool {
    true
}

/// Restores or removes the leftovers of interrupted runs beside `NAME` (see the module doc).
fn recover(parent: &Path, name: &str, target: &Path, notes: &mut Vec<String>) {
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    let mut dead = Vec::new();
    for entry in entries.flatten() {
        let Some((kind, pid)) = entry
            .file_name()
            .to_str()
            .and_then(|s| parse_leftover(name, s))
        else {
            continue;
        };
        let path = entry.path();
        if !fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir()) {
            continue;
        }
        if !has_marker(&path) {
            // A live run's staging directory has no marker for a moment after its creation, and
            // a finished run's is gone by now: neither is worth a note.
            if !pid_alive(pid) && fs::symlink_metadata(&path).is_ok() {
                notes.push(format!(
                    "left {} alone: it is named like a leftover of an interrupted hevsize run \
                     but holds no {MARKER} marker",
                    path.display()
                ));
            }
            continue;
        }
        if !run_alive(pid, &path) {
            let modified = fs::metadata(&path).and_then(|m| m.modified()).ok();
            dead.push((kind, modified, path));
        }
    }
    if classify(target) == Ok(Existing::Absent) {
        let newest = dead
            .iter()
            .enumerate()
            .filter(|(_, (kind, _, _))| *kind == Leftover::Backup)
            .max_by_key(|(_, (_, modified, _))| *modified)
            .map(|(i, _)| i);
        if let Some(i) = newest
            && rename_noreplace(&dead[i].2, target).is_ok()
        {
            let (_, _, backup) = dead.remove(i);
            notes.push(format!(
                "restored the earlier report {} from {}, where an interrupted run had moved it",
                target.display(),
                backup.display()
            ));
        }
    }
    for (_, _, path) in dead {
        // Claimed by a rename first, so that two runs never remove the same directory.
        let claimed = fresh_path(parent, name, Leftover::Staging);
        if rename_noreplace(&path, &claimed).is_err() {
            continue;
        }
        match remove_ours(&claimed) {
            Ok(()) => notes.push(format!(
                "removed {}, left by an interrupted run",
                path.display()
            )),
            Err(e) => notes.push(format!(
                "could not remove {}, left by an interrupted run: {e}",
                claimed.display()
            )),
        }
    }
}

/// Gives a replaced directory the earlier one's permissions.
fn keep_mode(from: &Path, to: &Path) -> io::Result<()> {
    fs::set_permissions(to, fs::metadata(from)?.permissions())
}

/// Removes what a swap displaced: a report (by its marker), else only an empty directory.
fn remove_replaced(dir: &Path) -> io::Result<()> {
    if has_marker(dir) {
        remove_ours(dir)
    } else {
        fs::remove_dir(dir)
    }
}

/// Removes a directory hevsize wrote, made writable first (a report keeps a read-only mode).
fn remove_ours(dir: &Path) -> io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        let mut permissions = fs::symlink_metadata(dir)?.permissions();
        permissions.set_mode(permissions.mode() | 0o700);
        fs::set_permissions(dir, permissions)?;
    }
    fs::remove_dir_all(dir)
}

/// Whether a failed move is a concurrent run's doing (the out dir appeared, vanished or was
/// replaced between the look and the move).
fn is_race(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::NotFound | io::ErrorKind::AlreadyExists | io::ErrorKind::DirectoryNotEmpty
    )
}

/// Renames `from` to `to`, failing with `AlreadyExists` if `to` exists.
fn rename_noreplace(from: &Path, to: &Path) -> io::Result<()> {
    #[cfg(target_os = "linux")]
    match linux::rename(from, to, libc::RENAME_NOREPLACE) {
        Err(e) if matches!(e.raw_os_error(), Some(libc::EINVAL | libc::ENOSYS)) => {}
        other => return other,
    }
    if fs::symlink_metadata(to).is_ok() {
        return Err(io::ErrorKind::AlreadyExists.into());
    }
    fs::rename(from, to)
}

#[cfg(target_os = "linux")]
mod linux {
    use std::ffi::CString;
    use std::io;
    use std::os::unix::ffi::OsStrExt as _;
    use std::path::Path;

    /// `renameat2(2)` with `flags` (`RENAME_EXCHANGE` or `RENAME_NOREPLACE`).
    pub fn rename(from: &Path, to: &Path, flags: libc::c_uint) -> io::Result<()> {
        let c = |p: &Path| CString::new(p.as_os_str().as_bytes()).map_err(io::Error::other);
        let (from, to) = (c(from)?, c(to)?);
        // SAFETY: both paths are NUL-terminated strings that outlive the call.
        let r = unsafe {
            libc::renameat2(
                libc::AT_FDCWD,
                from.as_ptr(),
                libc::AT_FDCWD,
                to.as_ptr(),
                flags,
            )
        };
        if r == 0 {
            Ok(())
        } else {
            Err(io::Error::last_os_error())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PROVENANCE: &str = "command = \"test\"\n";

    fn names(dir: &Path) -> Vec<String> {
        let mut n: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        n.sort();
        n
    }

    /// A report of one file `a.txt` holding `text`, committed into `target`.
    fn report(target: &Path, text: &str) -> Committed {
        let mut out = OutDir::create(target, PROVENANCE).unwrap();
        out.write("a.txt", text.as_bytes()).unwrap();
        out.commit().unwrap()
    }

    #[test]
    fn a_file_with_a_non_finite_number_is_refused_and_the_earlier_report_kept() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        report(&target, "first");
        let mut out = OutDir::create(&target, PROVENANCE).unwrap();
        out.write("trace.csv", b"time_s,soc\n1,0.5\n").unwrap();
        let Err(WriteError::NonFinite(bad)) =
            out.write("summary.toml", b"[wltp]\nco2_g_km = nan\n")
        else {
            panic!("a NaN in a summary is refused");
        };
        assert_eq!(bad.file, "summary.toml");
        assert_eq!(bad.quantity, "wltp.co2_g_km");
        drop(out);
        assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "first");
        assert_eq!(names(dir.path()), vec!["out".to_string()]);
    }

    /// A pid that no process has: that of a child that has exited.
    fn dead_pid() -> u32 {
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        child.wait().unwrap();
        pid
    }

    /// A marked directory with `a.txt`, as a leftover of an interrupted run would be.
    fn marked_dir(path: &Path, text: &str) {
        fs::create_dir(path).unwrap();
        fs::write(path.join(MARKER), format!("{MARKER_HEADER}{PROVENANCE}")).unwrap();
        fs::write(path.join("a.txt"), text).unwrap();
    }

    #[test]
    fn leftover_names() {
        use Leftover::*;
        let parse = |e: &str| parse_leftover("out", e);
        assert_eq!(parse(".out.partial-123-4"), Some((Staging, 123)));
        assert_eq!(parse(".out.backup-77-0"), Some((Backup, 77)));
        // the names of versions before the marker
        assert_eq!(parse(".out.partial-123"), Some((Staging, 123)));
        assert_eq!(parse(".out.partial-123.old"), Some((Staging, 123)));
        for not_ours in [
            "out",
            ".out.partial-",
            ".out.partial-0-1",
            ".out.partial-x-1",
            ".out.partial-12-",
            ".out.partial-12-3x",
            ".out.backup-12.old.more",
            ".outer.partial-12-3",
            ".out.other-12-3",
            "out.partial-12-3",
        ] {
            assert_eq!(parse(not_ours), None, "{not_ours}");
        }
    }

    #[test]
    fn what_may_be_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path();
        assert_eq!(classify(&p.join("absent")), Ok(Existing::Absent));
        fs::create_dir(p.join("empty")).unwrap();
        assert_eq!(classify(&p.join("empty")), Ok(Existing::Empty));
        marked_dir(&p.join("report"), "x");
        assert_eq!(classify(&p.join("report")), Ok(Existing::Report));
        fs::create_dir(p.join("user")).unwrap();
        fs::write(p.join("user/notes.txt"), "mine").unwrap();
        let why = classify(&p.join("user")).unwrap_err();
        assert!(why.contains("no .hevsize-report marker"), "{why}");
        // a marker that is not ours: a file of that name without the header
        fs::create_dir(p.join("fake")).unwrap();
        fs::write(p.join("fake").join(MARKER), "something else").unwrap();
        assert!(classify(&p.join("fake")).is_err());
        fs::write(p.join("file"), "x").unwrap();
        assert_eq!(
            classify(&p.join("file")),
            Err("it exists and is not a directory".into())
        );
    }

    #[test]
    fn a_failed_report_leaves_the_earlier_one() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        let first = report(&target, "first");
        assert_eq!(first.files, vec![target.join("a.txt")]);
        assert!(first.notes.is_empty(), "{:?}", first.notes);
        assert!(has_marker(&target));
        {
            let mut second = OutDir::create(&target, PROVENANCE).unwrap();
            second.write("a.txt", b"second").unwrap();
            // dropped without commit: the run failed
        }
        assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "first");
        assert_eq!(names(dir.path()), ["out"]);
        let mut third = OutDir::create(&target, PROVENANCE).unwrap();
        third.write("b.txt", b"third").unwrap();
        third.commit().unwrap();
        assert_eq!(names(&target), [MARKER, "b.txt"]);
        assert_eq!(names(dir.path()), ["out"]);
    }

    #[test]
    fn a_directory_of_other_files_is_refused_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("mine");
        fs::create_dir(&target).unwrap();
        fs::write(target.join("notes.txt"), "mine").unwrap();
        let e = OutDir::create(&target, PROVENANCE).unwrap_err();
        assert_eq!(e.dir, target);
        assert!(e.message.contains("not a report hevsize wrote"), "{e}");
        assert_eq!(names(&target), ["notes.txt"]);
        assert_eq!(names(dir.path()), ["mine"]);
    }

    #[test]
    #[cfg(unix)]
    fn an_empty_directory_is_used_and_keeps_its_mode() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        fs::create_dir(&target).unwrap();
        fs::set_permissions(&target, fs::Permissions::from_mode(0o710)).unwrap();
        report(&target, "new");
        let mode = fs::metadata(&target).unwrap().permissions().mode() & 0o7777;
        assert_eq!(mode, 0o710);
        assert_eq!(names(&target), [MARKER, "a.txt"]);
        assert_eq!(names(dir.path()), ["out"]);
    }

    #[test]
    #[cfg(unix)]
    fn leftovers_of_dead_runs_are_removed_and_unmarked_ones_kept() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        report(&target, "old");
        let pid = dead_pid();
        marked_dir(&dir.path().join(format!(".out.partial-{pid}-0")), "staged");
        marked_dir(&dir.path().join(format!(".out.backup-{pid}-1")), "backup");
        // a user's directory of such a name, without the marker
        let user = dir.path().join(format!(".out.partial-{pid}-2"));
        fs::create_dir(&user).unwrap();
        fs::write(user.join("notes.txt"), "mine").unwrap();
        // a live run's (this process's) marked leftover is not touched either
        let live = dir
            .path()
            .join(format!(".out.partial-{}-999999", std::process::id()));
        marked_dir(&live, "live");
        let committed = report(&target, "new");
        assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "new");
        let mut expected = vec![
            "out".to_string(),
            format!(".out.partial-{pid}-2"),
            format!(".out.partial-{}-999999", std::process::id()),
        ];
        expected.sort();
        assert_eq!(names(dir.path()), expected);
        assert_eq!(fs::read_to_string(user.join("notes.txt")).unwrap(), "mine");
        let notes = committed.notes.join("\n");
        assert!(
            notes.contains(&format!("left {} alone", user.display())),
            "{notes}"
        );
        assert_eq!(
            committed
                .notes
                .iter()
                .filter(|n| n.starts_with("removed"))
                .count(),
            2,
            "{notes}"
        );
    }

    #[test]
    #[cfg(unix)]
    fn a_backup_is_restored_when_the_report_is_missing() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        let pid = dead_pid();
        let backup = dir.path().join(format!(".out.backup-{pid}-3"));
        marked_dir(&backup, "earlier");
        let out = OutDir::create(&target, PROVENANCE).unwrap();
        // restored before anything else, so a failure of this run leaves the earlier report
        assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "earlier");
        assert!(
            out.notes[0].starts_with("restored the earlier report"),
            "{:?}",
            out.notes
        );
        drop(out);
        assert_eq!(names(dir.path()), ["out"]);
    }

    #[test]
    fn swap_by_renames_replaces_the_report_whole() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        report(&target, "old");
        let mut out = OutDir::create(&target, PROVENANCE).unwrap();
        out.write("a.txt", b"new").unwrap();
        let old = out.swap_by_renames().unwrap();
        out.committed = true;
        assert_eq!(
            parse_leftover("out", &old.file_name().unwrap().to_string_lossy()).map(|l| l.0),
            Some(Leftover::Backup)
        );
        assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "new");
        assert_eq!(fs::read_to_string(old.join("a.txt")).unwrap(), "old");
        remove_replaced(&old).unwrap();
        drop(out);
        assert_eq!(names(dir.path()), ["out"]);
    }

    #[test]
    #[cfg(unix)]
    fn a_read_only_report_is_replaced_and_keeps_its_mode() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        report(&target, "old");
        fs::set_permissions(&target, fs::Permissions::from_mode(0o555)).unwrap();
        let committed = report(&target, "new");
        assert!(committed.notes.is_empty(), "{:?}", committed.notes);
        assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "new");
        let mode = fs::metadata(&target).unwrap().permissions().mode() & 0o7777;
        assert_eq!(mode, 0o555);
        assert_eq!(names(dir.path()), ["out"]);
        fs::set_permissions(&target, fs::Permissions::from_mode(0o755)).unwrap();
    }

    #[test]
    #[cfg(unix)]
    fn a_symlink_is_written_through() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real");
        report(&real, "old");
        let link = dir.path().join("link");
        std::os::unix::fs::symlink("real", &link).unwrap();
        let committed = report(&link, "new");
        assert_eq!(committed.files, vec![link.join("a.txt")]);
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(fs::read_to_string(real.join("a.txt")).unwrap(), "new");
        assert_eq!(names(dir.path()), ["link", "real"]);
        let dangling = dir.path().join("dangling");
        std::os::unix::fs::symlink("nowhere", &dangling).unwrap();
        let e = OutDir::create(&dangling, PROVENANCE).unwrap_err();
        assert!(e.message.contains("symbolic link to nowhere"), "{e}");
        assert!(
            fs::symlink_metadata(&dangling)
                .unwrap()
                .file_type()
                .is_symlink()
        );
    }
}
