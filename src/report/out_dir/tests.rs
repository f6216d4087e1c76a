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
