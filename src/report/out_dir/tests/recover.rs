//! Leftovers of interrupted runs: which are removed, restored or left alone.

use super::*;

#[test]
fn leftovers_of_dead_runs_are_removed_and_unmarked_ones_kept() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out");
    report(&target, "old");
    // pid 1 is alive here, as the pid of a run in another pid namespace is: the lock tells
    dead_marked_dir(&dir.path().join(".out.partial-1-0"), "staged", false);
    dead_marked_dir(&dir.path().join(".out.backup-1-1"), "backup", true);
    // killed between creating the marker and writing it: a 0-byte marker, a minute old; one
    // just made may be a live run's in the instant before it locks it, and is kept
    let minute_ago = std::time::SystemTime::now() - std::time::Duration::from_secs(61);
    let torn = dir.path().join(".out.partial-1-2");
    fs::create_dir(&torn).unwrap();
    fs::write(torn.join(MARKER), "").unwrap();
    File::options()
        .write(true)
        .open(torn.join(MARKER))
        .unwrap()
        .set_modified(minute_ago)
        .unwrap();
    let just_made = dir.path().join(".out.partial-1-7");
    fs::create_dir(&just_made).unwrap();
    fs::write(just_made.join(MARKER), "").unwrap();
    // a user's directory of such a name, without the marker
    let user = dir.path().join(".out.partial-1-3");
    fs::create_dir(&user).unwrap();
    fs::write(user.join("notes.txt"), "mine").unwrap();
    // a dead run's staging directory that a user put a file in: the file stays
    let mixed = dir.path().join(".out.partial-1-4");
    dead_marked_dir(&mixed, "staged", false);
    fs::write(mixed.join("mine.txt"), "mine").unwrap();
    // a live run's marked leftover (its marker locked) is not touched, whatever its pid
    let live = dir.path().join(".out.partial-1-5");
    let _alive = marked_dir(&live, "live", false);
    // an empty one of a run killed before its marker: kept while it may be a live run's
    let fresh = dir.path().join(".out.partial-1-6");
    fs::create_dir(&fresh).unwrap();
    let committed = report(&target, "new");
    assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "new");
    let mut expected = vec![
        "out".to_string(),
        ".out.partial-1-3".to_string(),
        ".out.partial-1-4".to_string(),
        ".out.partial-1-5".to_string(),
        ".out.partial-1-6".to_string(),
        ".out.partial-1-7".to_string(),
    ];
    expected.sort();
    assert_eq!(names(dir.path()), expected);
    assert_eq!(fs::read_to_string(user.join("notes.txt")).unwrap(), "mine");
    assert_eq!(names(&mixed), ["mine.txt"]);
    assert_eq!(names(&live), [MARKER, "a.txt"]);
    let notes = committed.notes.join("\n");
    assert!(
        notes.contains(&format!("left {} alone", user.display())),
        "{notes}"
    );
    assert!(
        notes.contains(&format!(
            "could not remove all of {}, left by an interrupted run: it holds what hevsize did \
             not write (mine.txt)",
            mixed.display()
        )),
        "{notes}"
    );
    assert_eq!(
        committed
            .notes
            .iter()
            .filter(|n| n.starts_with("removed"))
            .count(),
        3,
        "{notes}"
    );
    // once a minute old, the empty one is a dead run's
    fs::File::open(&fresh)
        .unwrap()
        .set_modified(minute_ago)
        .unwrap();
    let committed = report(&target, "newer");
    assert!(!fresh.exists(), "{:?}", committed.notes);
}

#[test]
fn a_backup_is_restored_when_the_report_is_missing() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out");
    let backup = dir.path().join(".out.backup-1-3");
    dead_marked_dir(&backup, "earlier", true);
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
fn a_marker_cut_off_by_a_kill_while_it_was_appended_to_is_removed_with_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out");
    report(&target, "old");
    // a whole file listed and written, then a kill in the middle of the next entry, and one in
    // the middle of the trailer
    for (n, tail) in [(0, "\n[[file]]\npath = "), (1, "\n[complete]\nfiles = ")] {
        let leftover = dir.path().join(format!(".out.partial-1-{n}"));
        dead_marked_dir(&leftover, "staged", false);
        let mut marker = File::options()
            .append(true)
            .open(leftover.join(MARKER))
            .unwrap();
        marker.write_all(tail.as_bytes()).unwrap();
        assert!(read_marker(&leftover).is_err(), "cut off: not whole");
    }
    let committed = report(&target, "new");
    assert_eq!(names(dir.path()), ["out"], "{:?}", committed.notes);
    // a marker of garbage beside a user's file is not a cut-off one: left alone
    let garbage = dir.path().join(".out.partial-1-2");
    fs::create_dir(&garbage).unwrap();
    fs::write(garbage.join(MARKER), "# hevsize report: [[[").unwrap();
    fs::write(garbage.join("mine.txt"), "mine").unwrap();
    let committed = report(&target, "newer");
    assert!(
        committed.notes[0].contains("not one hevsize wrote"),
        "{:?}",
        committed.notes
    );
    assert_eq!(
        fs::read_to_string(garbage.join("mine.txt")).unwrap(),
        "mine"
    );
}
