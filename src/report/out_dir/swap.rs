//! Putting the staged report in place: the atomic exchange, the renames, the removals.

use super::*;

/// Gives the new report the mode, owner and group of the directory it replaces, so that
/// replacing a user's empty directory (as root, say) leaves it theirs. A report that cannot be
/// given them is not put in place.
pub(super) fn keep_mode_and_owner(from: &Path, to: &Path) -> io::Result<()> {
    let meta = fs::metadata(from)?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt as _;
        let ours = fs::metadata(to)?;
        if (ours.uid(), ours.gid()) != (meta.uid(), meta.gid()) {
            std::os::unix::fs::lchown(to, Some(meta.uid()), Some(meta.gid())).map_err(|e| {
                io::Error::new(
                    e.kind(),
                    format!(
                        "cannot give the new report the owner {}:{} of the directory it \
                         replaces: {e}",
                        meta.uid(),
                        meta.gid()
                    ),
                )
            })?;
        }
    }
    fs::set_permissions(to, meta.permissions())
}

/// Whether a failed move is a concurrent run's doing (the out dir appeared, vanished or was
/// replaced between the look and the move).
pub(super) fn is_race(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::NotFound | io::ErrorKind::AlreadyExists | io::ErrorKind::DirectoryNotEmpty
    )
}

/// Renames `from` to `to`, failing with `AlreadyExists` if `to` exists.
pub(super) fn rename_noreplace(from: &Path, to: &Path) -> io::Result<()> {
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
pub(super) mod linux {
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
