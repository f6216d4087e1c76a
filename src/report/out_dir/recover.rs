//! The staging and leftover names beside the out dir, and the recovery of interrupted runs.

use super::*;

/// A leftover's kind and pid, if `entry` is named like one beside `NAME`.
pub(super) fn parse_leftover(name: &str, entry: &str) -> Option<(Leftover, u32)> {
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
pub(super) fn fresh_path(parent: &Path, name: &str, kind: Leftover) -> PathBuf {
    static SERIAL: AtomicU64 = AtomicU64::new(0);
    loop {
        let n = SERIAL.fetch_add(1, Ordering::Relaxed);
        let path = parent.join(format!(".{name}.{}-{}-{n}", kind.tag(), std::process::id()));
        if fs::symlink_metadata(&path).is_err() {
            return path;
        }
    }
}

pub(super) fn create_staging(parent: &Path, name: &str) -> io::Result<PathBuf> {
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
pub(super) fn run_alive(pid: u32, dir: &Path) -> bool {
    let locked = File::open(dir.join(MARKER)).is_ok_and(|f| f.try_lock().is_err());
    locked || pid_alive(pid)
}

#[cfg(unix)]
pub(super) fn pid_alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return true;
    };
    // SAFETY: signal 0 only checks that the process exists; nothing is sent.
    let found = unsafe { libc::kill(pid, 0) } == 0;
    found || io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
}

#[cfg(not(unix))]
pub(super) fn pid_alive(_pid: u32) -> bool {
    true
}

/// Restores or removes the leftovers of interrupted runs beside `NAME` (see the module doc).
pub(super) fn recover(parent: &Path, name: &str, target: &Path, notes: &mut Vec<String>) {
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
