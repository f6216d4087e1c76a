//! Bad flags and files: values out of range, flags that do not go together, a missing spec,
//! an out dir that cannot be written.

use std::fs;

use super::{EXIT_INVALID, Failed, assert_says, entries, hevsize, run_failing};

fn mhev_run_failing(extra: &[&str]) -> Failed {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = crate::shipped_vehicle("p2_mhev");
    let mut args = vec!["simulate", "--vehicle", vehicle.to_str().unwrap()];
    args.extend_from_slice(extra);
    run_failing(dir.path(), &args)
}

#[test]
fn soc_init_outside_the_window() {
    let failed = mhev_run_failing(&["--soc-init", "1.5"]);
    assert_eq!(failed.code, EXIT_INVALID, "{}", failed.stderr);
    assert_says(&failed.stderr, "--soc-init 1.5 is outside");
}

#[test]
fn negative_s() {
    // Separated from its flag or attached to it, `-1` reaches the program's own range check.
    for args in [&["--s", "-1"][..], &["--s=-1"][..]] {
        let failed = mhev_run_failing(args);
        assert_eq!(failed.code, EXIT_INVALID, "{}", failed.stderr);
        assert_says(
            &failed.stderr,
            "--s -1: must be in [0, 100] (an equivalence factor)",
        );
    }
}

#[test]
fn ice_only_with_ecms_flags() {
    let failed = mhev_run_failing(&["--ems", "ice-only", "--tune-cs"]);
    assert_eq!(failed.code, EXIT_INVALID, "{}", failed.stderr);
    assert_says(&failed.stderr, "apply to --ems ecms only");
}

#[test]
fn missing_spec_file() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("no_such_vehicle.toml");
    let failed = run_failing(
        dir.path(),
        &["simulate", "--vehicle", spec.to_str().unwrap()],
    );
    assert_eq!(failed.code, EXIT_INVALID, "{}", failed.stderr);
    assert!(
        failed.stderr.contains("no_such_vehicle.toml"),
        "{}",
        failed.stderr
    );
    assert_says(&failed.stderr, "cannot read the spec file");
}

#[test]
fn out_dir_that_is_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    fs::write(&out, "not a directory").unwrap();
    let output = hevsize()
        .args(["simulate", "--ems", "ice-only", "--vehicle"])
        .arg(crate::shipped_vehicle("p2_mhev"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(EXIT_INVALID), "{stderr}");
    assert_eq!(fs::read_to_string(&out).unwrap(), "not a directory");
}

#[test]
fn out_dir_under_a_regular_file() {
    let dir = tempfile::tempdir().unwrap();
    let blocker = dir.path().join("blocker");
    fs::write(&blocker, "a regular file").unwrap();
    let out = blocker.join("out");
    let before = entries(dir.path());
    let output = hevsize()
        .args(["simulate", "--ems", "ice-only", "--vehicle"])
        .arg(crate::shipped_vehicle("p2_mhev"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(EXIT_INVALID), "{stderr}");
    assert!(
        stderr.contains("blocker"),
        "the path is not named:\n{stderr}"
    );
    assert_says(&stderr, "cannot write the report");
    assert_eq!(fs::read_to_string(&blocker).unwrap(), "a regular file");
    assert_eq!(entries(dir.path()), before);
}

#[test]
fn negative_co2_target() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = crate::shipped_vehicle("p2_phev");
    let failed = run_failing(
        dir.path(),
        &[
            "capacity",
            "--vehicle",
            vehicle.to_str().unwrap(),
            "--target-co2=-5",
        ],
    );
    assert_eq!(failed.code, EXIT_INVALID, "{}", failed.stderr);
    assert_says(&failed.stderr, "--target-co2 -5: must be in [1, 1000] g/km");
}
