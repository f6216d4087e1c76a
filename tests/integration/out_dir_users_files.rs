//! A report directory holds only what hevsize wrote: a user's files put into a report (notes, a
//! copy of the spec, a data folder, an `init` output, a mounted file system) are never deleted,
//! a forged marker makes nothing deletable, a read-only report or directory is not replaced, a
//! name of up to 255 bytes takes a report, and a failed `init` leaves nothing behind.

use std::fs;
use std::os::unix::fs::PermissionsExt as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::out_dir::{
    EXIT_INVALID, MARKER, assert_success, assert_whole_report, hevsize, names, run, simulate,
    stderr,
};
use crate::shipped_vehicle;

/// Every file under `dir` with its bytes, sorted by path.
fn tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files = Vec::new();
    for e in fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        if fs::symlink_metadata(&path).unwrap().is_dir() {
            files.extend(tree(&path));
        } else {
            files.push((path.clone(), fs::read(&path).unwrap()));
        }
    }
    files.sort();
    files
}

/// Asserts that a run into `out` is refused with exit 2, names `entries` and leaves every file
/// in `out` as it was.
fn assert_refused_and_kept(out: &Path, mut run_it: Command, entries: &[&str], what: &str) {
    let before = tree(out);
    let o = run(&mut run_it);
    assert_eq!(
        o.status.code(),
        Some(EXIT_INVALID),
        "{what}: {}",
        stderr(&o)
    );
    let e = stderr(&o);
    assert!(e.contains(&out.display().to_string()), "{what}: {e}");
    for entry in entries {
        assert!(e.contains(entry), "{what}: {entry} not named: {e}");
    }
    assert!(e.contains("give another --out"), "{what}: {e}");
    assert_eq!(tree(out), before, "{what}: the report changed");
    let parent = out.parent().unwrap();
    assert!(
        names(parent).iter().all(|n| !n.contains(".partial-")),
        "{what}: a staging directory was left: {:?}",
        names(parent)
    );
}

#[test]
fn a_users_files_in_a_report_are_never_deleted() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    assert_success(&run(&mut simulate("ice-only", &out)), "first");
    // a notes file
    fs::write(out.join("notes.txt"), "what I saw").unwrap();
    assert_refused_and_kept(
        &out,
        simulate("ecms", &out),
        &["notes.txt", "did not write"],
        "notes",
    );
    fs::remove_file(out.join("notes.txt")).unwrap();
    // a copy of the spec, and the run reads that very copy
    let spec = out.join("mine.toml");
    let data = crate::repo_root().join("vehicles/data/");
    let text = fs::read_to_string(shipped_vehicle("p2_mhev")).unwrap();
    fs::write(
        &spec,
        text.replace("\"data/", &format!("\"{}", data.display())),
    )
    .unwrap();
    let mut reading_it = hevsize();
    reading_it
        .args(["simulate", "--ems", "ice-only", "--vehicle"])
        .arg(&spec)
        .arg("--out")
        .arg(&out);
    assert_refused_and_kept(&out, reading_it, &["mine.toml"], "the spec it reads");
    fs::remove_file(&spec).unwrap();
    // a data folder
    fs::create_dir(out.join("data")).unwrap();
    fs::write(out.join("data/map.csv"), "speed_rpm\n1000\n").unwrap();
    assert_refused_and_kept(&out, simulate("ecms", &out), &["data/"], "a data folder");
    fs::remove_dir_all(out.join("data")).unwrap();
    // an init output: a spec and its data/ beside it
    let init = hevsize()
        .args(["init", "--out"])
        .arg(out.join("van.toml"))
        .output()
        .unwrap();
    assert_success(&init, "init into the report");
    assert_refused_and_kept(
        &out,
        simulate("ecms", &out),
        &["van.toml", "data/"],
        "an init output",
    );
    fs::remove_file(out.join("van.toml")).unwrap();
    fs::remove_dir_all(out.join("data")).unwrap();
    // a report file the user edited
    let mut trace = fs::read_to_string(out.join("trace.csv")).unwrap();
    trace.push_str("# checked by hand\n");
    fs::write(out.join("trace.csv"), &trace).unwrap();
    assert_refused_and_kept(
        &out,
        simulate("ecms", &out),
        &["trace.csv", "changed since hevsize wrote it"],
        "an edited file",
    );
    // a report file the user deleted is no loss: the rest is replaced
    fs::remove_file(out.join("trace.csv")).unwrap();
    assert_success(&run(&mut simulate("ecms", &out)), "after a deletion");
    assert_eq!(assert_whole_report(&out, "after a deletion"), "ecms");
    assert_eq!(names(dir.path()), ["out"]);
}

#[test]
fn a_forged_or_older_marker_makes_nothing_deletable() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("mine");
    fs::create_dir(&out).unwrap();
    fs::write(out.join("notes.txt"), "mine").unwrap();
    // the header of a marker, as an older hevsize wrote it or a user copied it
    fs::write(
        out.join(MARKER),
        "# hevsize report: written by hevsize; a later run into this directory replaces it \
         whole.\ncommand = \"simulate\"\n",
    )
    .unwrap();
    assert_refused_and_kept(
        &out,
        simulate("ice-only", &out),
        &["lists no files"],
        "a header-only marker",
    );
    // a real report's marker copied beside the user's files
    let report = dir.path().join("report");
    assert_success(&run(&mut simulate("ice-only", &report)), "a report");
    fs::copy(report.join(MARKER), out.join(MARKER)).unwrap();
    assert_refused_and_kept(
        &out,
        simulate("ice-only", &out),
        &["notes.txt"],
        "a copied marker",
    );
}

#[test]
fn a_read_only_report_or_empty_directory_is_not_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    assert_success(&run(&mut simulate("ice-only", &out)), "first");
    let empty = dir.path().join("empty");
    fs::create_dir(&empty).unwrap();
    for d in [&out, &empty] {
        fs::set_permissions(d, fs::Permissions::from_mode(0o555)).unwrap();
        assert_refused_and_kept(
            d,
            simulate("ecms", d),
            &["read-only (mode 555)", "chmod u+w"],
            "read-only",
        );
        fs::set_permissions(d, fs::Permissions::from_mode(0o755)).unwrap();
    }
    assert_eq!(assert_whole_report(&out, "kept"), "ice-only");
    assert!(names(&empty).is_empty());
}

#[test]
fn an_out_dir_name_of_255_bytes_takes_a_report() {
    let dir = tempfile::tempdir().unwrap();
    for len in [232, 255] {
        let out = dir.path().join("r".repeat(len));
        assert_success(&run(&mut simulate("ice-only", &out)), &format!("{len}"));
        assert_success(&run(&mut simulate("ecms", &out)), &format!("{len} again"));
        assert_eq!(assert_whole_report(&out, &format!("{len}")), "ecms");
    }
    assert_eq!(names(dir.path()).len(), 2);
}

/// A tmpfs of `size_kib` mounted at `at` (created), unmounted on drop; `None` where this user
/// may not mount (not root).
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(at: &Path, size_kib: u32) -> Option<Self> {
        let uid = Command::new("id").arg("-u").output().unwrap();
        if String::from_utf8_lossy(&uid.stdout).trim() != "0" {
            eprintln!("skipped: mounting a tmpfs needs root");
            return None;
        }
        fs::create_dir_all(at).unwrap();
        let status = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size_kib}k"), "tmpfs"])
            .arg(at)
            .status()
            .unwrap();
        assert!(status.success(), "root mounts a tmpfs at {}", at.display());
        Some(Self(at.to_path_buf()))
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_file_system_mounted_in_a_report_or_a_leftover_is_never_emptied() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    assert_success(&run(&mut simulate("ice-only", &out)), "first");
    let Some(mount) = Tmpfs::mount(&out.join("scratch"), 1024) else {
        return;
    };
    fs::write(mount.0.join("results.csv"), "on another device").unwrap();
    assert_refused_and_kept(
        &out,
        simulate("ecms", &out),
        &["scratch/"],
        "a mount in the report",
    );
    drop(mount);
    fs::remove_dir(out.join("scratch")).unwrap();
    // a run killed with its staging directory complete, and a file system mounted in that
    let mut killed = simulate("ecms", &out);
    killed.env("HEVSIZE_TEST_ABORT_AFTER", "staged");
    assert_eq!(run(&mut killed).status.code(), None, "killed");
    let staging = names(dir.path())
        .into_iter()
        .find(|n| n.starts_with(".out.partial-"))
        .map(|n| dir.path().join(n))
        .expect("the killed run's staging directory");
    let mount = Tmpfs::mount(&staging.join("scratch"), 1024).unwrap();
    fs::write(mount.0.join("results.csv"), "on another device").unwrap();
    let o = run(&mut simulate("ecms", &out));
    assert_success(&o, "beside the leftover");
    assert!(
        stderr(&o).contains(&format!("could not remove all of {}", staging.display())),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        fs::read_to_string(mount.0.join("results.csv")).unwrap(),
        "on another device"
    );
    assert_eq!(names(&staging), ["scratch"]);
}

#[test]
fn a_mount_point_as_the_out_dir_is_refused_with_a_way_out() {
    let dir = tempfile::tempdir().unwrap();
    let Some(volume) = Tmpfs::mount(&dir.path().join("volume"), 4096) else {
        return;
    };
    // a container's volume mounted where the report goes: renaming it is impossible
    let o = run(&mut simulate("ice-only", &volume.0));
    assert_eq!(o.status.code(), Some(EXIT_INVALID), "{}", stderr(&o));
    assert!(stderr(&o).contains("mount point"), "{}", stderr(&o));
    let inside = volume.0.join("report");
    assert!(
        stderr(&o).contains(&inside.display().to_string()),
        "{}",
        stderr(&o)
    );
    assert!(names(&volume.0).is_empty());
    assert_eq!(names(dir.path()), ["volume"]);
    // the way out it names works
    assert_success(
        &run(&mut simulate("ice-only", &inside)),
        "inside the volume",
    );
    assert_success(&run(&mut simulate("ecms", &inside)), "again");
    assert_eq!(assert_whole_report(&inside, "inside the volume"), "ecms");
}

#[test]
fn init_on_a_full_disk_leaves_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    // 8 KiB: room for the data files, not for the spec
    let Some(full) = Tmpfs::mount(&dir.path().join("full"), 8) else {
        return;
    };
    // beside the spec, and in directories init has to make (which it takes back too)
    for out in [full.0.join("van.toml"), full.0.join("sub/deeper/van.toml")] {
        let o = hevsize()
            .args(["init", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(EXIT_INVALID), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("No space left on device"),
            "{}",
            stderr(&o)
        );
        assert!(names(&full.0).is_empty(), "{:?}", tree(&full.0));
    }
}

#[test]
fn a_read_only_report_file_or_parent_and_a_bind_mount_are_refused_up_front() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    assert_success(&run(&mut simulate("ice-only", &out)), "first");
    // a report file the user made read-only: kept
    fs::set_permissions(out.join("summary.toml"), fs::Permissions::from_mode(0o444)).unwrap();
    assert_refused_and_kept(
        &out,
        simulate("ecms", &out),
        &["made read-only since (summary.toml)"],
        "a read-only file",
    );
    fs::set_permissions(out.join("summary.toml"), fs::Permissions::from_mode(0o644)).unwrap();
    // a read-only directory to make the out dir in (root too)
    let locked = dir.path().join("locked");
    fs::create_dir(&locked).unwrap();
    fs::set_permissions(&locked, fs::Permissions::from_mode(0o555)).unwrap();
    let o = run(&mut simulate("ice-only", &locked.join("sub/out")));
    assert_eq!(o.status.code(), Some(EXIT_INVALID), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!(
            "cannot create a staging directory in {}: it is read-only (mode 555)",
            locked.display()
        )),
        "{}",
        stderr(&o)
    );
    fs::set_permissions(&locked, fs::Permissions::from_mode(0o755)).unwrap();
    assert!(names(&locked).is_empty());
    // a bind mount of a directory of the same file system, refused before the run
    let Some(_root) = Tmpfs::mount(&dir.path().join("unused"), 4) else {
        return;
    };
    let (source, bound) = (dir.path().join("source"), dir.path().join("bound"));
    fs::create_dir(&source).unwrap();
    fs::create_dir(&bound).unwrap();
    let mounted = Command::new("mount")
        .arg("--bind")
        .arg(&source)
        .arg(&bound)
        .status()
        .unwrap();
    assert!(mounted.success());
    let o = run(&mut simulate("ice-only", &bound));
    let _ = Command::new("umount").arg(&bound).status();
    assert_eq!(o.status.code(), Some(EXIT_INVALID), "{}", stderr(&o));
    assert!(stderr(&o).contains("a bind mount"), "{}", stderr(&o));
    assert!(
        !stderr(&o).contains("Device or resource busy"),
        "{}",
        stderr(&o)
    );
    assert!(names(&source).is_empty());
}
