//! What is not a regular file where a report has one: never opened, never followed.

use super::*;

#[test]
#[cfg(unix)]
fn a_fifo_or_a_link_in_a_report_is_refused_unopened() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = |p: &Path| {
        let c = std::ffi::CString::new(p.as_os_str().to_string_lossy().as_bytes()).unwrap();
        // SAFETY: a NUL-terminated path that outlives the call.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    };
    // a FIFO at a listed file's name: opening it would block for ever
    let target = dir.path().join("listed");
    report(&target, "x");
    fs::remove_file(target.join("a.txt")).unwrap();
    fifo(&target.join("a.txt"));
    let e = OutDir::create(&target, PROVENANCE).unwrap_err();
    assert!(
        e.message.contains("changed since hevsize wrote it (a.txt)"),
        "{e}"
    );
    // a FIFO or a link as the marker
    let target = dir.path().join("marker");
    report(&target, "x");
    let real_marker = dir.path().join("real-marker");
    fs::rename(target.join(MARKER), &real_marker).unwrap();
    std::os::unix::fs::symlink(&real_marker, target.join(MARKER)).unwrap();
    let e = OutDir::create(&target, PROVENANCE).unwrap_err();
    assert!(e.message.contains("is not a file"), "{e}");
    fs::remove_file(target.join(MARKER)).unwrap();
    fifo(&target.join(MARKER));
    let e = OutDir::create(&target, PROVENANCE).unwrap_err();
    assert!(e.message.contains("is not a file"), "{e}");
    // a FIFO as a leftover's marker
    let leftover = dir.path().join(".listed.partial-1-0");
    fs::create_dir(&leftover).unwrap();
    fifo(&leftover.join(MARKER));
    fs::remove_file(dir.path().join("listed/a.txt")).unwrap();
    let committed = report(&dir.path().join("listed"), "y");
    assert!(
        committed.notes[0].contains("is not a file"),
        "{:?}",
        committed.notes
    );
}

#[test]
fn a_marker_locked_by_another_program_is_waited_for_a_while_then_refused() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out");
    report(&target, "old");
    let holder = File::open(target.join(MARKER)).unwrap();
    holder.lock().unwrap();
    let mut out = OutDir::create(&target, PROVENANCE).unwrap();
    out.write("a.txt", b"new").unwrap();
    let e = out.commit().unwrap_err();
    assert!(e.message.contains("locked by another process"), "{e}");
    assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "old");
    assert_eq!(names(dir.path()), ["out"]);
    // released, the report is replaced
    drop(holder);
    report(&target, "new");
    assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "new");
}
