//! What is at the out dir: the real target behind links, and whether it may be written.

use super::*;

/// The out dir's real path: a symbolic link followed, else the parent created and made
/// absolute; refused if it is the working directory or holds it.
pub(super) fn real_target(target: &Path) -> Result<PathBuf, String> {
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
            let existing = parent
                .ancestors()
                .find(|a| a.is_dir())
                .unwrap_or(Path::new("."));
            honours_write_bit(existing).map_err(|why| {
                format!(
                    "cannot create a staging directory in {}: {why}",
                    existing.display()
                )
            })?;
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
    // The staging directory is made beside it.
    let parent = real.parent().unwrap_or(Path::new("/"));
    honours_write_bit(parent).map_err(|why| {
        format!(
            "cannot create a staging directory in {}: {why}",
            parent.display()
        )
    })?;
    Ok(real)
}

/// The parent directory and the file name of a real path (see [`real_target`]).
pub(super) fn parent_and_name(real: &Path) -> (PathBuf, String) {
    let parent = real.parent().unwrap_or(Path::new("/")).to_path_buf();
    let name = real
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    (parent, name)
}

/// What is at the out dir's place, or why a report may not go there: an empty directory or a
/// report is used only if it may be written (its mode and the user's rights), and a report only
/// if it holds nothing but the files its marker lists, as they were written. A look during which
/// a concurrent run moved another directory into the place is taken again, so that no verdict
/// mixes two directories.
pub(super) fn classify(dir: &Path) -> Result<Existing, String> {
    classify_by(dir, Look::Digests)
}

/// As [`classify`], with a report's listed files checked by their size only, not read: the
/// look before a run writes its report, which only fails early; the look just before the swap
/// ([`classify`]) reads and digests them, so a file changed meanwhile is still found.
pub(super) fn classify_by_listing(dir: &Path) -> Result<Existing, String> {
    classify_by(dir, Look::Sizes)
}

/// How a report's listed files are checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Look {
    /// Type, device and size.
    Sizes,
    /// Type, device, size and digest: as they were written.
    Digests,
}

fn classify_by(dir: &Path, look: Look) -> Result<Existing, String> {
    for _ in 0..MAX_ATTEMPTS {
        let before = identity_at(dir);
        let verdict = classify_once(dir, look);
        if identity_at(dir) == before {
            return verdict;
        }
    }
    Err(format!(
        "concurrent runs replaced it {MAX_ATTEMPTS} times while this one looked at it"
    ))
}

/// The device and inode of what is at `dir` (`None` if nothing is), which a rename into the
/// place changes.
fn identity_at(dir: &Path) -> Option<(u64, u64)> {
    fs::symlink_metadata(dir)
        .ok()
        .map(|meta| crate::input::identity(&meta))
}

fn classify_once(dir: &Path, look: Look) -> Result<Existing, String> {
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
    let entries = match names_in(dir) {
        Ok(entries) => entries,
        // moved away by a concurrent run since
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Existing::Absent),
        Err(e) => return Err(format!("cannot list it: {e}")),
    };
    not_a_mount_point(dir, &meta)?;
    if entries.is_empty() {
        honours_write_bit(dir)?;
        return Ok(Existing::Empty);
    }
    if !entries.iter().any(|e| e == MARKER) {
        return Err(format!(
            "it holds files but no {MARKER} marker, so it is not a report hevsize wrote, and \
             hevsize replaces only its own reports; give a new directory, an empty one or an \
             earlier hevsize report"
        ));
    }
    let marker = match read_marker(dir) {
        Ok(marker) => marker,
        // The report was moved away by a concurrent run between the listing and the look at its
        // marker: what is at the place now is looked at again by whoever acts on it, since
        // every move onto an absent out dir refuses to replace anything.
        Err(MarkerFault::Missing) if fs::symlink_metadata(dir.join(MARKER)).is_err() => {
            return Ok(Existing::Absent);
        }
        Err(MarkerFault::Missing) => {
            return Err(format!(
                "its {MARKER} is not a file, so it is not a report hevsize wrote; give a new \
                 directory, an empty one or an earlier hevsize report"
            ));
        }
        Err(MarkerFault::Unreadable(why)) => {
            return Err(format!(
                "its {MARKER} marker cannot say which files hevsize wrote there: {why}; so \
                 hevsize replaces nothing in it. Move what you keep out of it and remove it \
                 yourself, or give another --out"
            ));
        }
    };
    if !marker.complete {
        return Err(format!(
            "its {MARKER} marker is that of a report still being written, or of one whose run \
             was interrupted, not of a finished report; give a new directory, an empty one or \
             a finished hevsize report"
        ));
    }
    foreign_or_changed(dir, &meta, &entries, &marker, look)?;
    honours_write_bit(dir)?;
    Ok(Existing::Report)
}

/// Refuses a mount point (a file system of its own, as a container's volume is, or a bind
/// mount): a report is swapped in by renaming, which a mount point refuses.
fn not_a_mount_point(dir: &Path, meta: &fs::Metadata) -> Result<(), String> {
    if !is_mount_point(dir, meta) {
        return Ok(());
    }
    Err(format!(
        "it is a mount point (a file system of its own, or a bind mount), and a report is put \
         in place by renaming, which a mount point cannot be; give a directory inside it, such \
         as {}",
        dir.join("report").display()
    ))
}

/// Whether `dir` is the root of a mount: as the kernel tells it (statx's mount-root attribute,
/// which a bind mount of a directory of the same file system has too), else by a device other
/// than its parent's.
fn is_mount_point(dir: &Path, meta: &fs::Metadata) -> bool {
    #[cfg(target_os = "linux")]
    if let Some(root) = statx_mount_root(dir) {
        return root;
    }
    let parent = dir.parent().unwrap_or(Path::new("/"));
    fs::symlink_metadata(parent).is_ok_and(|up| device(&up) != device(meta))
}

/// statx(2)'s `STATX_ATTR_MOUNT_ROOT` of `dir`, where the kernel reports it (Linux 5.8 on).
#[cfg(target_os = "linux")]
fn statx_mount_root(dir: &Path) -> Option<bool> {
    use std::os::unix::ffi::OsStrExt as _;
    let path = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
    // SAFETY: a zeroed statx is a valid buffer for the call to fill.
    let mut buf: libc::statx = unsafe { std::mem::zeroed() };
    // SAFETY: a NUL-terminated path and a buffer that outlive the call.
    let r = unsafe {
        libc::statx(
            libc::AT_FDCWD,
            path.as_ptr(),
            libc::AT_SYMLINK_NOFOLLOW,
            0,
            &mut buf,
        )
    };
    let bit = libc::STATX_ATTR_MOUNT_ROOT as u64;
    (r == 0 && buf.stx_attributes_mask & bit != 0).then_some(buf.stx_attributes & bit != 0)
}

/// The names in `dir`.
fn names_in(dir: &Path) -> io::Result<Vec<String>> {
    fs::read_dir(dir)?
        .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect()
}

/// Refuses a report that holds an entry its marker does not list, or a listed file that is not
/// as it was written: replacing the report would delete them.
fn foreign_or_changed(
    dir: &Path,
    meta: &fs::Metadata,
    entries: &[String],
    marker: &Marker,
    look: Look,
) -> Result<(), String> {
    let dev = device(meta);
    let mut foreign = Vec::new();
    let mut changed = Vec::new();
    let mut read_only = Vec::new();
    for name in entries.iter().filter(|e| *e != MARKER) {
        let path = dir.join(name);
        let kept = match marker.files.iter().find(|f| f.path == *name) {
            None => &mut foreign,
            Some(file) if look == Look::Sizes && !listed_size(&path, file, dev) => &mut changed,
            Some(file) if look == Look::Digests && !unchanged(&path, file, dev) => &mut changed,
            Some(_) if made_read_only(&path) => &mut read_only,
            Some(_) => continue,
        };
        kept.push(shown_entry(dir, name));
    }
    if foreign.is_empty() && changed.is_empty() && read_only.is_empty() {
        return Ok(());
    }
    let mut what = Vec::new();
    if !foreign.is_empty() {
        what.push(format!(
            "{} that hevsize did not write ({})",
            count(foreign.len(), "entry", "entries"),
            names_list(&foreign)
        ));
    }
    if !changed.is_empty() {
        what.push(format!(
            "{} changed since hevsize wrote {} ({})",
            count(changed.len(), "file", "files"),
            if changed.len() == 1 { "it" } else { "them" },
            names_list(&changed)
        ));
    }
    if !read_only.is_empty() {
        what.push(format!(
            "{} made read-only since ({})",
            count(read_only.len(), "file", "files"),
            names_list(&read_only)
        ));
    }
    Err(format!(
        "it is a hevsize report, but it holds {}, which replacing it would delete, so hevsize \
         leaves it as it is. Move what you keep out of it (or delete it) and run again, or \
         give another --out",
        what.join(" and ")
    ))
}

/// Whether a file's mode lacks the owner's write bit: a user's way of keeping it.
fn made_read_only(path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        fs::symlink_metadata(path).is_ok_and(|m| m.permissions().mode() & 0o200 == 0)
    }
    #[cfg(not(unix))]
    fs::symlink_metadata(path).is_ok_and(|m| m.permissions().readonly())
}

/// An entry's name as a message shows it: escaped, a directory with a trailing `/`.
fn shown_entry(dir: &Path, name: &str) -> String {
    let is_dir = fs::symlink_metadata(dir.join(name)).is_ok_and(|m| m.is_dir());
    format!("{}{}", name.escape_debug(), if is_dir { "/" } else { "" })
}

fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// At most ten names, then how many more.
fn names_list(names: &[String]) -> String {
    const SHOWN: usize = 10;
    let mut list = names
        .iter()
        .take(SHOWN)
        .cloned()
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > SHOWN {
        list.push_str(&format!(" and {} more", names.len() - SHOWN));
    }
    list
}

/// Refuses a directory that its mode makes read-only (whoever runs hevsize, root too) or that
/// the user may not write to: hevsize honours a `chmod a-w`.
fn honours_write_bit(dir: &Path) -> Result<(), String> {
    let meta = fs::metadata(dir).map_err(|e| format!("cannot inspect it: {e}"))?;
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt as _;
        use std::os::unix::fs::PermissionsExt as _;
        let mode = meta.permissions().mode() & 0o7777;
        if mode & 0o200 == 0 {
            return Err(format!(
                "it is read-only (mode {mode:o}), and hevsize does not write where that is made \
                 read-only; make it writable (chmod u+w) or give another --out"
            ));
        }
        let path = std::ffi::CString::new(dir.as_os_str().as_bytes())
            .map_err(|_| "its path holds a NUL byte".to_string())?;
        // SAFETY: a NUL-terminated path that outlives the call.
        if unsafe { libc::access(path.as_ptr(), libc::W_OK) } != 0 {
            return Err(format!(
                "you may not write to it ({}); give another --out",
                io::Error::last_os_error()
            ));
        }
    }
    #[cfg(not(unix))]
    if meta.permissions().readonly() {
        return Err("it is read-only; make it writable or give another --out".into());
    }
    Ok(())
}
