use super::*;

mod recover;
mod special_files;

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
    let Err(WriteError::NonFinite(bad)) = out.write("summary.toml", b"[wltp]\nco2_g_km = nan\n")
    else {
        panic!("a NaN in a summary is refused");
    };
    assert_eq!(bad.file, "summary.toml");
    assert_eq!(bad.quantity, "wltp.co2_g_km");
    drop(out);
    assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "first");
    assert_eq!(names(dir.path()), vec!["out".to_string()]);
}

/// A directory with `a.txt` listed in its marker, as a run leaves it: its staging directory
/// (`complete` false) or a finished report (`complete` true). Returns the marker's writer: its
/// lock held while the run "lives".
fn marked_dir(path: &Path, text: &str, complete: bool) -> MarkerWriter {
    fs::create_dir(path).unwrap();
    let mut marker = write_marker(path, PROVENANCE).unwrap();
    marker.list("a.txt", text.as_bytes()).unwrap();
    fs::write(path.join("a.txt"), text).unwrap();
    if complete {
        marker.complete().unwrap();
    }
    marker
}

/// As [`marked_dir`], its run gone (the lock released).
fn dead_marked_dir(path: &Path, text: &str, complete: bool) {
    drop(marked_dir(path, text, complete));
}

#[test]
fn leftover_names() {
    use Leftover::*;
    let parse = |e: &str| parse_leftover("out", e);
    assert_eq!(parse(".out.partial-123-4"), Some(Staging));
    assert_eq!(parse(".out.backup-77-0"), Some(Backup));
    // the names of versions before the marker
    assert_eq!(parse(".out.partial-123"), Some(Staging));
    assert_eq!(parse(".out.partial-123.old"), Some(Staging));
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
    dead_marked_dir(&p.join("report"), "x", true);
    assert_eq!(classify(&p.join("report")), Ok(Existing::Report));
    // a listed file the user deleted: nothing of theirs is lost by replacing the rest
    fs::remove_file(p.join("report/a.txt")).unwrap();
    assert_eq!(classify(&p.join("report")), Ok(Existing::Report));
    fs::create_dir(p.join("user")).unwrap();
    fs::write(p.join("user/notes.txt"), "mine").unwrap();
    let why = classify(&p.join("user")).unwrap_err();
    assert!(why.contains("no .hevsize-report marker"), "{why}");
    // a marker that is not ours: a file of that name without the header
    fs::create_dir(p.join("fake")).unwrap();
    fs::write(p.join("fake").join(MARKER), "something else").unwrap();
    let why = classify(&p.join("fake")).unwrap_err();
    assert!(
        why.contains("does not start as hevsize's markers do"),
        "{why}"
    );
    fs::write(p.join("file"), "x").unwrap();
    assert_eq!(
        classify(&p.join("file")),
        Err("it exists and is not a directory".into())
    );
}

#[test]
fn a_forged_or_listless_marker_makes_nothing_replaceable() {
    let dir = tempfile::tempdir().unwrap();
    // the header alone (forged, or a report of a hevsize before reports listed their files)
    let forged = dir.path().join("forged");
    fs::create_dir(&forged).unwrap();
    fs::write(forged.join(MARKER), format!("{MARKER_HEADER}{PROVENANCE}")).unwrap();
    fs::write(forged.join("notes.txt"), "mine").unwrap();
    let why = classify(&forged).unwrap_err();
    assert!(why.contains("it lists no files"), "{why}");
    // a list that is not ours
    fs::write(
        forged.join(MARKER),
        format!("{MARKER_HEADER}marker_format = 2\n[[file]]\npath = \"../x\"\n"),
    )
    .unwrap();
    let why = classify(&forged).unwrap_err();
    assert!(
        why.contains("list of files is not the one hevsize writes"),
        "{why}"
    );
    // a staging directory's marker: the report was never finished
    dead_marked_dir(&dir.path().join("unfinished"), "x", false);
    let why = classify(&dir.path().join("unfinished")).unwrap_err();
    assert!(why.contains("still being written"), "{why}");
    for d in ["forged", "unfinished"] {
        let e = OutDir::create(&dir.path().join(d), PROVENANCE).unwrap_err();
        assert!(e.message.contains(MARKER), "{e}");
    }
    assert_eq!(
        fs::read_to_string(forged.join("notes.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn a_report_holding_a_users_files_is_refused_and_kept_whole() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out");
    report(&target, "first");
    fs::write(target.join("notes.txt"), "mine").unwrap();
    fs::create_dir(target.join("data")).unwrap();
    fs::write(target.join("data/map.csv"), "1,2").unwrap();
    let e = OutDir::create(&target, PROVENANCE).unwrap_err();
    assert!(
        e.message
            .contains("2 entries that hevsize did not write (data/, notes.txt)")
            || e.message
                .contains("2 entries that hevsize did not write (notes.txt, data/)"),
        "{e}"
    );
    assert!(e.message.contains("give another --out"), "{e}");
    assert_eq!(names(&target), [MARKER, "a.txt", "data", "notes.txt"]);
    assert_eq!(
        fs::read_to_string(target.join("data/map.csv")).unwrap(),
        "1,2"
    );
    assert_eq!(names(dir.path()), ["out"], "no staging directory is left");
    // a listed file changed since: the user's edit would be lost
    fs::remove_file(target.join("notes.txt")).unwrap();
    fs::remove_dir_all(target.join("data")).unwrap();
    fs::write(target.join("a.txt"), "edited").unwrap();
    let e = OutDir::create(&target, PROVENANCE).unwrap_err();
    assert!(
        e.message
            .contains("1 file changed since hevsize wrote it (a.txt)"),
        "{e}"
    );
    // the same size, other bytes: the digest tells, at the look just before the swap (the
    // look before writing checks sizes only, and reads nothing)
    fs::write(target.join("a.txt"), "firsT").unwrap();
    assert_eq!(classify_by_listing(&target), Ok(Existing::Report));
    let mut out = OutDir::create(&target, PROVENANCE).unwrap();
    out.write("a.txt", b"second").unwrap();
    let e = out.commit().unwrap_err();
    assert!(
        e.message
            .contains("1 file changed since hevsize wrote it (a.txt)"),
        "{e}"
    );
    assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "firsT");
    assert_eq!(names(dir.path()), ["out"], "no staging directory is left");
    // put back as written, it is replaced
    fs::write(target.join("a.txt"), "first").unwrap();
    report(&target, "second");
    assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "second");
}

#[test]
fn files_added_while_a_run_works_are_kept() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out");
    report(&target, "first");
    let mut out = OutDir::create(&target, PROVENANCE).unwrap();
    out.write("a.txt", b"second").unwrap();
    // the user drops a file in while the run computes: checked again at the commit
    fs::write(target.join("notes.txt"), "mine").unwrap();
    let e = out.commit().unwrap_err();
    assert!(e.message.contains("notes.txt"), "{e}");
    assert_eq!(
        fs::read_to_string(target.join("notes.txt")).unwrap(),
        "mine"
    );
    assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "first");
    assert_eq!(names(dir.path()), ["out"]);
}

#[test]
fn removal_takes_only_listed_regular_files_of_the_directory() {
    let dir = tempfile::tempdir().unwrap();
    let outside = dir.path().join("outside");
    fs::create_dir(&outside).unwrap();
    fs::write(outside.join("keep.txt"), "outside").unwrap();
    let staged = dir.path().join("staged");
    let mut marker = marked_dir(&staged, "x", false);
    // listed names that are not regular files by the time of removal
    marker.list("link", b"").unwrap();
    std::os::unix::fs::symlink(outside.join("keep.txt"), staged.join("link")).unwrap();
    marker.list("sub", b"").unwrap();
    fs::create_dir(staged.join("sub")).unwrap();
    fs::write(staged.join("sub/inner.txt"), "inner").unwrap();
    drop(marker);
    let e = remove_listed(&staged, Listing::Staged).unwrap_err();
    let e = e.to_string();
    assert!(e.contains("link") && e.contains("sub"), "{e}");
    assert_eq!(names(&staged), ["link", "sub"]);
    assert_eq!(
        fs::read_to_string(staged.join("sub/inner.txt")).unwrap(),
        "inner"
    );
    assert_eq!(
        fs::read_to_string(outside.join("keep.txt")).unwrap(),
        "outside"
    );
    // gone already: no error
    remove_listed(&dir.path().join("gone"), Listing::Written).unwrap();
}

#[test]
fn a_failed_report_leaves_the_earlier_one() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out");
    let first = report(&target, "first");
    assert_eq!(first.files, vec![target.join("a.txt")]);
    assert!(first.notes.is_empty(), "{:?}", first.notes);
    let marker = read_marker(&target).unwrap();
    assert!(marker.complete);
    assert_eq!(
        marker.files,
        [Listed {
            path: "a.txt".into(),
            size_bytes: 5,
            digest: crate::digest::digest_hex(b"first"),
        }]
    );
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
fn an_empty_directory_is_used_and_keeps_its_mode_and_owner() {
    use std::os::unix::fs::{MetadataExt as _, PermissionsExt as _};
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out");
    fs::create_dir(&target).unwrap();
    fs::set_permissions(&target, fs::Permissions::from_mode(0o710)).unwrap();
    // as root, a directory of another user's: it stays theirs
    let root = unsafe { libc::geteuid() } == 0;
    if root {
        std::os::unix::fs::lchown(&target, Some(4242), Some(4343)).unwrap();
    }
    report(&target, "new");
    let meta = fs::metadata(&target).unwrap();
    assert_eq!(meta.permissions().mode() & 0o7777, 0o710);
    if root {
        assert_eq!((meta.uid(), meta.gid()), (4242, 4343));
    }
    assert_eq!(names(&target), [MARKER, "a.txt"]);
    assert_eq!(names(dir.path()), ["out"]);
}

#[test]
#[cfg(unix)]
fn a_read_only_report_or_empty_directory_is_refused() {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out");
    report(&target, "old");
    let empty = dir.path().join("empty");
    fs::create_dir(&empty).unwrap();
    for (d, mode) in [(&target, 0o555), (&target, 0o444), (&empty, 0o555)] {
        fs::set_permissions(d, fs::Permissions::from_mode(mode)).unwrap();
        let e = OutDir::create(d, PROVENANCE).unwrap_err();
        assert!(
            e.message.contains(&format!("read-only (mode {mode:o})")),
            "{e}"
        );
        fs::set_permissions(d, fs::Permissions::from_mode(0o755)).unwrap();
    }
    assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "old");
    assert!(names(&empty).is_empty());
    assert_eq!(names(dir.path()), ["empty", "out"]);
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
        parse_leftover("out", &old.file_name().unwrap().to_string_lossy()),
        Some(Leftover::Backup)
    );
    assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "new");
    assert_eq!(fs::read_to_string(old.join("a.txt")).unwrap(), "old");
    remove_listed(&old, Listing::Written).unwrap();
    drop(out);
    assert_eq!(names(dir.path()), ["out"]);
}

#[test]
fn a_name_of_up_to_255_bytes_takes_a_report() {
    let dir = tempfile::tempdir().unwrap();
    for len in [200, 201, 232, 255] {
        let name = "n".repeat(len);
        let target = dir.path().join(&name);
        report(&target, "old");
        let committed = report(&target, "new");
        assert!(committed.notes.is_empty(), "{len}: {:?}", committed.notes);
        assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "new");
        let staging = fresh_path(dir.path(), &name, Leftover::Staging);
        let staging_name = staging.file_name().unwrap().to_string_lossy().into_owned();
        assert!(staging_name.len() <= 255, "{len}: {}", staging_name.len());
        assert_eq!(
            parse_leftover(&stem(&name), &staging_name),
            Some(Leftover::Staging)
        );
        // another long name of the same start is not taken for this one's
        let other = format!("{}m", &name[..len - 1]);
        assert_eq!(parse_leftover(&stem(&other), &staging_name), None, "{len}");
        fs::remove_dir_all(&target).unwrap();
    }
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
