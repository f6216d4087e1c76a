//! Bad specs, cycles and flags through the binary: each exits 2 (invalid input) or 3
//! (infeasible), names the file, line and field on stderr, and writes no report.
//!
//! Every bad spec is a shipped spec with one textual replacement; the expected line is computed
//! from the mutated text, never hard-coded.

use std::fs;
use std::path::{Path, PathBuf};

use assert_cmd::Command;
use tempfile::TempDir;

const EXIT_INVALID: i32 = 2;
const EXIT_INFEASIBLE: i32 = 3;

fn manifest_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn shipped_path(stem: &str) -> PathBuf {
    manifest_dir().join("vehicles").join(format!("{stem}.toml"))
}

fn shipped(stem: &str) -> String {
    fs::read_to_string(shipped_path(stem)).expect("the shipped spec reads")
}

fn hevsize() -> Command {
    Command::cargo_bin("hevsize").expect("the hevsize binary is built")
}

/// `base` with its only occurrence of `from` replaced by `to`.
fn mutate_text(base: &str, from: &str, to: &str) -> String {
    let n = base.matches(from).count();
    assert_eq!(
        n, 1,
        "`{from}` must occur exactly once in the base spec, found {n}"
    );
    base.replacen(from, to, 1)
}

/// `vehicles/p2_mhev.toml` with its only occurrence of `from` replaced by `to`.
fn mutate(from: &str, to: &str) -> String {
    mutate_text(&shipped("p2_mhev"), from, to)
}

/// 1-based line of byte `offset` in `text`.
fn line_at(text: &str, offset: usize) -> usize {
    text[..offset].matches('\n').count() + 1
}

/// 1-based line of the only occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let n = text.matches(needle).count();
    assert_eq!(n, 1, "`{needle}` must occur exactly once, found {n}");
    line_at(text, text.find(needle).unwrap())
}

/// Text with all whitespace and miette's gutter removed, so that phrases can be searched for
/// however the message was wrapped.
fn squash(s: &str) -> String {
    s.chars()
        .filter(|c| !c.is_whitespace() && !matches!(c, '│' | '·'))
        .collect()
}

/// Asserts that `stderr` holds `file:LINE:COL` for the given line.
fn assert_location(stderr: &str, file: &str, line: usize) {
    let needle = format!("{file}:{line}:");
    let found = stderr.match_indices(&needle).any(|(i, _)| {
        stderr[i + needle.len()..]
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_digit())
    });
    assert!(found, "stderr does not hold `{needle}<column>`:\n{stderr}");
}

/// Asserts that `stderr` holds `phrase`, whatever the line wrapping.
fn assert_says(stderr: &str, phrase: &str) {
    assert!(
        squash(stderr).contains(&squash(phrase)),
        "stderr does not say `{phrase}`:\n{stderr}"
    );
}

/// A scratch directory with the fuel map CSV where the shipped specs expect it.
fn workdir() -> TempDir {
    let dir = tempfile::tempdir().unwrap();
    fs::create_dir(dir.path().join("data")).unwrap();
    fs::copy(
        manifest_dir().join("vehicles/data/engine_om611_fuel_gps.csv"),
        dir.path().join("data/engine_om611_fuel_gps.csv"),
    )
    .unwrap();
    dir
}

/// What a failed run left.
struct Failed {
    code: i32,
    stderr: String,
}

/// Runs `hevsize <args> --out <dir>/out` in `dir`'s context and checks that it failed without
/// leaving a report (neither the out dir nor a staging directory beside it).
fn run_failing(dir: &Path, args: &[&str]) -> Failed {
    let out = dir.join("out");
    let before = entries(dir);
    let output = hevsize()
        .args(args)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(
        !output.status.success(),
        "expected a failure: {args:?}\nstdout:\n{}\nstderr:\n{stderr}",
        String::from_utf8_lossy(&output.stdout)
    );
    assert!(
        !out.exists(),
        "a failed run created the out dir {}",
        out.display()
    );
    assert_eq!(
        entries(dir),
        before,
        "a failed run left files beside the out dir"
    );
    let code = output.status.code().expect("exited, not killed");
    Failed { code, stderr }
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Where a spec error must point.
enum At {
    /// At this substring of the replacement text.
    InReplacement(&'static str),
    /// At the only occurrence of this text in the mutated spec.
    Text(&'static str),
}

/// One bad spec: a shipped spec with `from` replaced by `to`.
struct SpecCase {
    /// Stem of the shipped spec.
    base: &'static str,
    from: &'static str,
    to: &'static str,
    at: At,
    /// The field as stderr must name it (the dotted path where the program knows it).
    field: &'static str,
    /// A phrase of the message.
    says: &'static str,
    /// More replacements, made after `from` -> `to` (their point is found with [`At::Text`]).
    also: Vec<(&'static str, &'static str)>,
}

impl SpecCase {
    /// A mutation of `p2_mhev.toml` that must point at its replacement text.
    fn new(from: &'static str, to: &'static str, field: &'static str, says: &'static str) -> Self {
        SpecCase {
            base: "p2_mhev",
            from,
            to,
            at: At::InReplacement(to),
            field,
            says,
            also: Vec::new(),
        }
    }

    fn also(self, also: Vec<(&'static str, &'static str)>) -> Self {
        SpecCase { also, ..self }
    }

    fn at(self, at: At) -> Self {
        SpecCase { at, ..self }
    }

    /// The same mutation of `p2_phev.toml`.
    fn phev(self) -> Self {
        SpecCase {
            base: "p2_phev",
            ..self
        }
    }
}

/// Runs a bad spec through `simulate` and checks exit 2, `bad.toml:LINE:COL`, the field and
/// the message; then the same through `validate`.
fn spec_case(case: SpecCase) {
    spec_case_with_files(case, &[]);
}

/// As [`spec_case`], with more files (name relative to the spec's directory, text) beside the
/// spec.
fn spec_case_with_files(case: SpecCase, files: &[(&str, &str)]) {
    let base = shipped(case.base);
    let text = case.also.iter().fold(
        mutate_text(&base, case.from, case.to),
        |text, (from, to)| mutate_text(&text, from, to),
    );
    let line = match case.at {
        At::InReplacement(part) => {
            let within = case
                .to
                .find(part)
                .expect("the point is inside the replacement");
            line_at(&text, base.find(case.from).unwrap() + within)
        }
        At::Text(t) => line_of(&text, t),
    };
    let dir = workdir();
    for (name, contents) in files {
        fs::write(dir.path().join(name), contents).unwrap();
    }
    let spec = dir.path().join("bad.toml");
    fs::write(&spec, &text).unwrap();
    let spec_arg = spec.to_str().unwrap();

    let failed = run_failing(dir.path(), &["simulate", "--vehicle", spec_arg]);
    let context = format!("{} -> {}", case.from, case.to);
    assert_eq!(
        failed.code, EXIT_INVALID,
        "{context}: exit code\n{}",
        failed.stderr
    );
    assert_location(&failed.stderr, "bad.toml", line);
    assert!(
        failed.stderr.contains(case.field),
        "{context}: stderr does not name `{}`:\n{}",
        case.field,
        failed.stderr
    );
    assert_says(&failed.stderr, case.says);

    let validate = hevsize()
        .args(["validate", "--vehicle", spec_arg])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&validate.stderr);
    assert_eq!(
        validate.status.code(),
        Some(EXIT_INVALID),
        "{context}: validate\n{stderr}"
    );
    assert_location(&stderr, "bad.toml", line);
}

// ---- specs --------------------------------------------------------------------------------

#[test]
fn mutate_replaces_exactly_one_occurrence() {
    let text = mutate("soc_min = 0.30", "soc_min = 0.31");
    assert!(text.contains("soc_min = 0.31") && !text.contains("soc_min = 0.30"));
    assert_eq!(text.len(), shipped("p2_mhev").len());
    let twice = std::panic::catch_unwind(|| mutate("charge_resistance", "x"));
    assert!(twice.is_err(), "a substring found twice must be refused");
    let never = std::panic::catch_unwind(|| mutate("no such text", "x"));
    assert!(never.is_err(), "a substring not found must be refused");
}

#[test]
fn the_unmutated_spec_runs_from_the_scratch_directory() {
    // The baseline of every case below: the copy with its fuel map is a valid spec.
    let dir = workdir();
    let spec = dir.path().join("bad.toml");
    fs::write(&spec, shipped("p2_mhev")).unwrap();
    hevsize()
        .args(["validate", "--vehicle", spec.to_str().unwrap()])
        .assert()
        .success();
}

#[test]
fn malformed_toml() {
    spec_case(
        SpecCase::new(
            "wheel_radius_m = 0.35",
            "wheel_radius_m 0.35",
            "wheel_radius_m",
            "expected `=`",
        )
        .at(At::InReplacement("0.35")),
    );
}

#[test]
fn string_for_a_number() {
    // A type error is reported by the TOML reader: the key shows in the quoted source line.
    spec_case(SpecCase::new(
        "mass_kg = 3000.0",
        "mass_kg = \"3000\"",
        "mass_kg",
        "invalid type: string",
    ));
}

#[test]
fn unknown_field() {
    spec_case(SpecCase::new(
        "rolling_resistance = 0.013",
        "rolling_resistnce = 0.013",
        "rolling_resistnce",
        "unknown field `rolling_resistnce`",
    ));
}

#[test]
fn missing_field() {
    spec_case(
        SpecCase::new(
            "soc_max = 0.80                   # assumed, as soc_min\n",
            "",
            "soc_max",
            "missing field `soc_max`",
        )
        .at(At::Text("[battery]")),
    );
}

#[test]
fn negative_mass() {
    spec_case(SpecCase::new(
        "mass_kg = 3000.0",
        "mass_kg = -3000.0",
        "body.mass_kg",
        "must be in [50, 100000]",
    ));
}

#[test]
fn zero_wheel_radius() {
    spec_case(SpecCase::new(
        "wheel_radius_m = 0.35",
        "wheel_radius_m = 0.0",
        "body.wheel_radius_m",
        "must be in [0.1, 2]",
    ));
}

#[test]
fn gear_ratios_not_decreasing() {
    spec_case(
        SpecCase::new(
            "gear_ratios = [4.55, 2.96, 2.07,",
            "gear_ratios = [4.55, 2.07, 2.96,",
            "transmission.gear_ratios[2]",
            "is not below the gear before it",
        )
        .at(At::InReplacement("2.96")),
    );
}

#[test]
fn gear_efficiency_count_mismatch() {
    spec_case(
        SpecCase::new(
            "0.985, 0.975, 0.975]",
            "0.985, 0.975]",
            "transmission.gear_efficiencies",
            "7 efficiencies for 8 gears",
        )
        .at(At::Text("gear_efficiencies =")),
    );
}

#[test]
fn efficiency_above_one() {
    spec_case(
        SpecCase::new(
            "0.975, 0.975, 0.985, 0.975",
            "0.975, 0.975, 1.05, 0.975",
            "transmission.gear_efficiencies[5]",
            "1.05 is out of range: must be in [0.5, 1]",
        )
        .at(At::InReplacement("1.05")),
    );
}

#[test]
fn efficiency_of_zero() {
    spec_case(SpecCase::new(
        "final_drive_efficiency = 0.98",
        "final_drive_efficiency = 0.0",
        "transmission.final_drive_efficiency",
        "0 is out of range: must be in [0.5, 1]",
    ));
}

#[test]
fn soc_max_below_soc_min() {
    spec_case(SpecCase::new(
        "soc_max = 0.80",
        "soc_max = 0.20",
        "battery.soc_max",
        "0.2 is out of range",
    ));
}

#[test]
fn soc_initial_outside_the_window() {
    spec_case(SpecCase::new(
        "soc_initial = 0.55",
        "soc_initial = 0.90",
        "battery.soc_initial",
        "inside the SoC window [0.3, 0.8]",
    ));
}

#[test]
fn hysteresis_soc_min_2_below_soc_min_1() {
    spec_case(
        SpecCase::new(
            "soc_min_2 = 0.22",
            "soc_min_2 = 0.19",
            "ecms.hysteresis.soc_min_2",
            "above soc_min_1 (0.2)",
        )
        .phev(),
    );
}

#[test]
fn hysteresis_soc_max_1_below_soc_min_2() {
    spec_case(
        SpecCase::new(
            "soc_max_1 = 0.25",
            "soc_max_1 = 0.21",
            "ecms.hysteresis.soc_max_1",
            "at least soc_min_2 (0.22)",
        )
        .phev(),
    );
}

#[test]
fn hysteresis_soc_max_2_below_soc_max_1() {
    spec_case(
        SpecCase::new(
            "soc_max_2 = 0.27",
            "soc_max_2 = 0.24",
            "ecms.hysteresis.soc_max_2",
            "above soc_max_1 (0.25)",
        )
        .phev(),
    );
}

#[test]
fn hysteresis_s_mid_below_s_low() {
    spec_case(
        SpecCase::new(
            "s_mid = 2.5",
            "s_mid = 0.2",
            "ecms.hysteresis.s_mid",
            ">= s_low (0.3)",
        )
        .phev(),
    );
}

#[test]
fn unknown_s_policy() {
    spec_case(SpecCase::new(
        "s_policy = \"constant\"",
        "s_policy = \"greedy\"",
        "ecms.s_policy",
        "unknown policy `greedy`",
    ));
}

#[test]
fn one_torque_grid_point() {
    spec_case(SpecCase::new(
        "torque_grid_points = 41",
        "torque_grid_points = 1",
        "ecms.torque_grid_points",
        "1 is out of range: must be a whole number in [3, 2001]",
    ));
}

#[test]
fn continuous_torque_above_peak() {
    spec_case(SpecCase::new(
        "continuous_torque_nm = 55.0",
        "continuous_torque_nm = 200.0",
        "motor.continuous_torque_nm",
        "at most the peak torque (147 N m)",
    ));
}

#[test]
fn battery_too_weak_for_its_motor() {
    // 13 cells of 500 mOhm in series over 10 in parallel: 650 mOhm at 48 V gives under 1 kW.
    spec_case(SpecCase::new(
        "discharge_resistance_mohm = 7.692",
        "discharge_resistance_mohm = 500.0",
        "battery.cell.discharge_resistance_mohm",
        "V^2/4R",
    ));
}

#[test]
fn newer_schema_version() {
    spec_case(SpecCase::new(
        "schema_version = 1",
        "schema_version = 99",
        "schema_version",
        "schema version 99 is not one this hevsize reads",
    ));
}

#[test]
fn fuel_map_csv_missing() {
    spec_case(SpecCase::new(
        "csv = \"data/engine_om611_fuel_gps.csv\"",
        "csv = \"data/no_such_map.csv\"",
        "engine.fuel_map.csv",
        "no_such_map.csv",
    ));
}

#[test]
fn full_load_torque_count_mismatch() {
    spec_case(SpecCase::new(
        "torque_nm = [75.00, 238.83,",
        "torque_nm = [238.83,",
        "engine.full_load.torque_nm",
        "12 torques for 13 speeds",
    ));
}

#[test]
fn pack_given_both_ways() {
    spec_case(
        SpecCase::new(
            "cells_in_series = 13",
            "cells_in_series = 13\npack_voltage_v = 48.0",
            "battery",
            "give either `cells_in_series` and `cells_in_parallel`",
        )
        .at(At::Text("[battery]")),
    );
}

// ---- cycles -------------------------------------------------------------------------------

/// Runs the MHEV over a bad cycle file: exit 2, and `cycle.csv:LINE:` on stderr when `line` is
/// given.
fn cycle_case(csv: &str, line: Option<usize>, says: &str) {
    let dir = tempfile::tempdir().unwrap();
    let cycle = dir.path().join("cycle.csv");
    fs::write(&cycle, csv).unwrap();
    let failed = run_failing(
        dir.path(),
        &[
            "simulate",
            "--vehicle",
            shipped_path("p2_mhev").to_str().unwrap(),
            "--cycle",
            cycle.to_str().unwrap(),
        ],
    );
    assert_eq!(failed.code, EXIT_INVALID, "{csv:?}\n{}", failed.stderr);
    assert!(
        failed.stderr.contains("cycle.csv"),
        "the file is not named:\n{}",
        failed.stderr
    );
    if let Some(line) = line {
        assert!(
            failed.stderr.contains(&format!("cycle.csv:{line}:")),
            "{csv:?}: stderr does not hold `cycle.csv:{line}:`\n{}",
            failed.stderr
        );
    }
    assert_says(&failed.stderr, says);
}

#[test]
fn cycle_empty_file() {
    cycle_case("", None, "empty");
}

#[test]
fn cycle_time_not_increasing() {
    let csv = "# a comment line counts\ntime_s,speed_kmh\n0,0\n1,5\n2,7\n2,8\n3,0\n";
    cycle_case(csv, Some(line_of(csv, "2,8")), "does not increase");
}

#[test]
fn cycle_negative_speed() {
    let csv = "time_s,speed_kmh\n0,0\n1,3\n2,-5\n3,0\n";
    cycle_case(csv, Some(line_of(csv, "2,-5")), "negative speed");
}

#[test]
fn cycle_nan_speed() {
    let csv = "time_s,speed_kmh\n0,0\n1,3\n2,NaN\n3,0\n";
    cycle_case(csv, Some(line_of(csv, "2,NaN")), "not a finite number");
}

#[test]
fn cycle_unknown_column() {
    let csv = "time_s,speed_kmh,rpm\n0,0,800\n1,3,900\n";
    cycle_case(
        csv,
        Some(line_of(csv, "time_s,speed_kmh,rpm")),
        "unknown column `rpm`",
    );
}

#[test]
fn cycle_unknown_built_in_name() {
    let dir = tempfile::tempdir().unwrap();
    let failed = run_failing(
        dir.path(),
        &[
            "simulate",
            "--vehicle",
            shipped_path("p2_mhev").to_str().unwrap(),
            "--cycle",
            "wltc_class9",
        ],
    );
    assert_eq!(failed.code, EXIT_INVALID, "{}", failed.stderr);
    assert!(failed.stderr.contains("wltc_class9"), "{}", failed.stderr);
    assert_says(&failed.stderr, "no built-in cycle of that name");
}

// ---- flags and files ----------------------------------------------------------------------

fn mhev_run_failing(extra: &[&str]) -> Failed {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = shipped_path("p2_mhev");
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
        .arg(shipped_path("p2_mhev"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(EXIT_INVALID), "{stderr}");
    assert_eq!(fs::read_to_string(&out).unwrap(), "not a directory");
}

// ---- infeasible ---------------------------------------------------------------------------

/// 0 to 150 km/h in 5 s: 8.3 m/s2, beyond any road vehicle.
const DRAG_RACE: &str = "time_s,speed_kmh\n0,0\n1,30\n2,60\n3,90\n4,120\n5,150\n6,150\n";

/// The time in `trace miss at t = <time> s`.
fn miss_time(stderr: &str) -> f64 {
    let needle = "trace miss at t = ";
    let at = stderr
        .find(needle)
        .unwrap_or_else(|| panic!("no `{needle}` on stderr:\n{stderr}"));
    let rest = &stderr[at + needle.len()..];
    let end = rest.find(' ').unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|_| panic!("no time after `{needle}`:\n{stderr}"))
}

#[test]
fn acceleration_no_powertrain_can_meet() {
    let dir = tempfile::tempdir().unwrap();
    let cycle = dir.path().join("drag_race.csv");
    fs::write(&cycle, DRAG_RACE).unwrap();
    for ems in ["ice-only", "ecms"] {
        let failed = run_failing(
            dir.path(),
            &[
                "simulate",
                "--vehicle",
                shipped_path("p2_mhev").to_str().unwrap(),
                "--cycle",
                cycle.to_str().unwrap(),
                "--ems",
                ems,
            ],
        );
        assert_eq!(failed.code, EXIT_INFEASIBLE, "{ems}: {}", failed.stderr);
        // The very first second already asks 8.3 m/s2: the miss is in the first step (0..1 s).
        let t = miss_time(&failed.stderr);
        assert!((0.0..=1.0).contains(&t), "{ems}: miss at {t} s");
    }
}

#[test]
fn a_failed_run_leaves_the_earlier_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let cycle = dir.path().join("drag_race.csv");
    fs::write(&cycle, DRAG_RACE).unwrap();
    let vehicle = shipped_path("p2_mhev");
    hevsize()
        .args(["simulate", "--ems", "ice-only", "--vehicle"])
        .arg(&vehicle)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let summary = fs::read(out.join("summary.toml")).unwrap();
    let trace = fs::read(out.join("trace.csv")).unwrap();
    let output = hevsize()
        .args(["simulate", "--ems", "ice-only", "--vehicle"])
        .arg(&vehicle)
        .arg("--cycle")
        .arg(&cycle)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(EXIT_INFEASIBLE));
    assert_eq!(fs::read(out.join("summary.toml")).unwrap(), summary);
    assert_eq!(fs::read(out.join("trace.csv")).unwrap(), trace);
    assert_eq!(entries(dir.path()), ["drag_race.csv", "out"]);
}

// ---- more specs: capacities, body, machine, maps ------------------------------------------

#[test]
fn zero_cell_capacity() {
    spec_case(SpecCase::new(
        "capacity_ah = 5.0",
        "capacity_ah = 0.0",
        "battery.cell.capacity_ah",
        "0 is out of range: must be in [0.1, 2000]",
    ));
}

#[test]
fn zero_pack_capacity() {
    spec_case(
        SpecCase::new(
            "pack_capacity_kwh = 25.0",
            "pack_capacity_kwh = 0.0",
            "battery.pack_capacity_kwh",
            "0 is out of range: must be in [0.05, 2000]",
        )
        .phev(),
    );
}

#[test]
fn negative_frontal_area() {
    spec_case(SpecCase::new(
        "frontal_area_m2 = 4.6",
        "frontal_area_m2 = -4.6",
        "body.frontal_area_m2",
        "-4.6 is out of range: must be in [0.3, 20]",
    ));
}

/// Both road-load forms' names, as every road-load form error gives them.
const ROAD_LOAD_FORMS: &str = "give exactly one road-load form: either `drag_coefficient`, `frontal_area_m2` and `rolling_resistance` (with `air_density_kg_m3`), or a `[body.road_load]` table with `f0_n`, `f1_n_per_kmh`, `f2_n_per_kmh2` and `test_mass_kg`";

/// The shipped body's coefficients (as `validate` prints them, rounded) before `[transmission]`.
const ROAD_LOAD_TABLE: &str = "\n[body.road_load]\nf0_n = 382.59\nf1_n_per_kmh = 0.0\nf2_n_per_kmh2 = 0.0673\ntest_mass_kg = 3000.0\n\n[transmission]\n";

/// The rest of the shipped body's c_d, A and k_r form, after `drag_coefficient` is removed.
const REST_OF_DRAG_AND_ROLLING: [(&str, &str); 2] = [
    ("frontal_area_m2 = 4.6", ""),
    ("rolling_resistance = 0.013", ""),
];

#[test]
fn both_road_load_forms() {
    for says in [
        "both forms are given (`body.drag_coefficient` and `[body.road_load]`)",
        ROAD_LOAD_FORMS,
    ] {
        spec_case(
            SpecCase::new(
                "\n[transmission]\n",
                ROAD_LOAD_TABLE,
                "body.road_load",
                says,
            )
            .at(At::Text("[body.road_load]")),
        );
    }
}

#[test]
fn neither_road_load_form() {
    for says in ["no road load", ROAD_LOAD_FORMS] {
        spec_case(
            SpecCase::new("drag_coefficient = 0.316", "", "body", says)
                .at(At::Text("[body]"))
                .also(REST_OF_DRAG_AND_ROLLING.to_vec()),
        );
    }
}

#[test]
fn part_of_the_drag_and_rolling_form() {
    spec_case(
        SpecCase::new(
            "frontal_area_m2 = 4.6",
            "",
            "body.frontal_area_m2",
            ROAD_LOAD_FORMS,
        )
        .at(At::Text("[body]")),
    );
}

#[test]
fn drag_and_rolling_form_without_air_density() {
    spec_case(
        SpecCase::new(
            "air_density_kg_m3 = 1.2",
            "",
            "body.air_density_kg_m3",
            "missing: the drag_coefficient form needs the air density",
        )
        .at(At::Text("[body]")),
    );
}

#[test]
fn air_density_with_road_load_coefficients() {
    let mut more = REST_OF_DRAG_AND_ROLLING.to_vec();
    more.push(("\n[transmission]\n", ROAD_LOAD_TABLE));
    spec_case(
        SpecCase::new(
            "drag_coefficient = 0.316",
            "",
            "body.air_density_kg_m3",
            "1.2 is not used with `[body.road_load]`",
        )
        .at(At::Text("air_density_kg_m3 = 1.2"))
        .also(more),
    );
}

#[test]
fn road_load_coefficients_out_of_range() {
    for (from, to, field, says) in [
        (
            "f2_n_per_kmh2 = 0.0673",
            "f2_n_per_kmh2 = 0.0",
            "body.road_load.f2_n_per_kmh2",
            "0 is out of range: must be in (0, 1]",
        ),
        (
            "f0_n = 382.59",
            "f0_n = -382.59",
            "body.road_load.f0_n",
            "-382.59 is out of range: must be in (0, 100000]",
        ),
        (
            "test_mass_kg = 3000.0",
            "test_mass_kg = 0.0",
            "body.road_load.test_mass_kg",
            "0 is out of range: must be in [50, 100000]",
        ),
        // f0 - f1^2 / 4 f2 < 0: the road load would be negative around 300 km/h.
        (
            "f1_n_per_kmh = 0.0",
            "f1_n_per_kmh = -40.0",
            "body.road_load.f1_n_per_kmh",
            "above -2 sqrt(f0 f2) = -10.1486, so that the road load stays positive",
        ),
    ] {
        let mut more = REST_OF_DRAG_AND_ROLLING.to_vec();
        more.extend([
            ("air_density_kg_m3 = 1.2", ""),
            ("\n[transmission]\n", ROAD_LOAD_TABLE),
            (from, to),
        ]);
        spec_case(
            SpecCase::new("drag_coefficient = 0.316", "", field, says)
                .at(At::Text(to))
                .also(more),
        );
    }
}

#[test]
fn negative_rolling_resistance() {
    spec_case(SpecCase::new(
        "rolling_resistance = 0.013",
        "rolling_resistance = -0.013",
        "body.rolling_resistance",
        "-0.013 is out of range: must be in [0, 0.1]",
    ));
}

#[test]
fn motor_max_speed_below_base_speed() {
    spec_case(SpecCase::new(
        "max_speed_rpm = 6000.0",
        "max_speed_rpm = 1000.0",
        "motor.max_speed_rpm",
        "above the base speed (1500 rpm)",
    ));
}

#[test]
fn full_load_speed_axis_not_increasing() {
    spec_case(
        SpecCase::new(
            "speed_rpm = [1250.0, 1500.2, 1750.4,",
            "speed_rpm = [1250.0, 1750.4, 1500.2,",
            "engine.full_load.speed_rpm[2]",
            "must be strictly increasing",
        )
        .at(At::InReplacement("1500.2")),
    );
}

#[test]
fn positive_motoring_torque() {
    spec_case(
        SpecCase::new(
            "torque_nm = [-20.5,",
            "torque_nm = [20.5,",
            "engine.motoring.torque_nm[0]",
            "20.5 is out of range: must be in [-2000, 0) (a drag torque",
        )
        .at(At::InReplacement("20.5")),
    );
}

/// The shipped fuel map line, to be replaced by an inline map.
const FUEL_MAP_CSV_LINE: &str = "csv = \"data/engine_om611_fuel_gps.csv\"";

/// A small inline fuel map over the shipped map's ranges; `{speeds}`, `{torques}` and `{rows}`
/// are filled in by the cases.
fn inline_map(speeds: &str, torques: &str, rows: &[&str]) -> String {
    let mut map = format!("speed_rpm = {speeds}\ntorque_nm = {torques}\nfuel_g_s = [\n");
    for row in rows {
        map.push_str(&format!("  {row},\n"));
    }
    map.push(']');
    map
}

const MAP_SPEEDS: &str = "[1250.0, 2500.0, 4250.4]";
const MAP_TORQUES: &str = "[10.0, 150.0, 300.0]";
const MAP_ROWS: [&str; 3] = [
    "[0.30, 1.50, 2.80]",
    "[0.60, 3.00, 5.60]",
    "[1.20, 5.00, 9.00]",
];

/// A mutation that leaks a `String` for the `'static` replacement text of a case.
fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

#[test]
fn the_small_inline_map_is_valid() {
    // The baseline of the map cases below: the inline map itself is accepted.
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("inline.toml");
    fs::write(
        &spec,
        mutate(
            FUEL_MAP_CSV_LINE,
            &inline_map(MAP_SPEEDS, MAP_TORQUES, &MAP_ROWS),
        ),
    )
    .unwrap();
    hevsize()
        .args(["validate", "--vehicle", spec.to_str().unwrap()])
        .assert()
        .success();
}

#[test]
fn fuel_map_ragged_row() {
    let to = leak(inline_map(
        MAP_SPEEDS,
        MAP_TORQUES,
        &[MAP_ROWS[0], "[0.60, 3.00]", MAP_ROWS[2]],
    ));
    spec_case(
        SpecCase::new(
            FUEL_MAP_CSV_LINE,
            to,
            "engine.fuel_map.fuel_g_s[1]",
            "row 1 has 2 values for 3 torques",
        )
        .at(At::InReplacement("[0.60, 3.00]")),
    );
}

#[test]
fn fuel_map_row_count_mismatch() {
    let to = leak(inline_map(MAP_SPEEDS, MAP_TORQUES, &MAP_ROWS[..2]));
    spec_case(
        SpecCase::new(
            FUEL_MAP_CSV_LINE,
            to,
            "engine.fuel_map.fuel_g_s",
            "2 rows for 3 speeds: give one row per speed",
        )
        .at(At::InReplacement("fuel_g_s")),
    );
}

#[test]
fn fuel_map_speed_axis_not_increasing() {
    let to = leak(inline_map(
        "[1250.0, 2500.0, 2000.0]",
        MAP_TORQUES,
        &MAP_ROWS,
    ));
    spec_case(
        SpecCase::new(
            FUEL_MAP_CSV_LINE,
            to,
            "engine.fuel_map.speed_rpm[2]",
            "must be strictly increasing",
        )
        .at(At::InReplacement("2000.0")),
    );
}

#[test]
fn fuel_map_torque_axis_not_increasing() {
    let to = leak(inline_map(MAP_SPEEDS, "[10.0, 300.0, 150.0]", &MAP_ROWS));
    spec_case(
        SpecCase::new(
            FUEL_MAP_CSV_LINE,
            to,
            "engine.fuel_map.torque_nm[2]",
            "must be strictly increasing",
        )
        .at(At::InReplacement("150.0")),
    );
}

// ---- infeasible specs and targets ---------------------------------------------------------

/// Runs `hevsize <args> --out <dir>/out` over an earlier report (a sentinel file in the out
/// dir) and checks that the run failed and left that report and the directory as they were.
fn run_failing_over_report(dir: &Path, args: &[&str]) -> Failed {
    let out = dir.join("out");
    fs::create_dir(&out).unwrap();
    fs::write(out.join("summary.toml"), "earlier = true\n").unwrap();
    let before = entries(dir);
    let output = hevsize()
        .args(args)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(
        !output.status.success(),
        "expected a failure: {args:?}\nstderr:\n{stderr}"
    );
    assert_eq!(
        entries(dir),
        before,
        "a failed run left files beside the out dir"
    );
    assert_eq!(
        entries(&out),
        ["summary.toml"],
        "the earlier report changed"
    );
    assert_eq!(
        fs::read_to_string(out.join("summary.toml")).unwrap(),
        "earlier = true\n"
    );
    Failed {
        code: output.status.code().expect("exited, not killed"),
        stderr,
    }
}

#[test]
fn gears_that_cannot_follow_the_cycle() {
    // Two tiny ratios on a direct axle: 0.3 at 50 km/h turns the gearbox input at 114 rpm,
    // so the converter slips at its lock-up speed and the engine would need 15 times the
    // wheel torque. The spec is valid; the cycle is infeasible.
    let text = mutate_text(
        &mutate_text(
            &mutate(
                "gear_ratios = [4.55, 2.96, 2.07, 1.69, 1.27, 1.0, 0.85, 0.65]",
                "gear_ratios = [0.3, 0.2]",
            ),
            "gear_efficiencies = [0.97, 0.97, 0.97, 0.975, 0.975, 0.985, 0.975, 0.975]",
            "gear_efficiencies = [0.97, 0.97]",
        ),
        "final_drive_ratio = 3.62",
        "final_drive_ratio = 1.0",
    );
    let dir = workdir();
    let spec = dir.path().join("tiny_gears.toml");
    fs::write(&spec, &text).unwrap();
    let spec_arg = spec.to_str().unwrap();
    hevsize()
        .args(["validate", "--vehicle", spec_arg])
        .assert()
        .success();
    for ems in ["ice-only", "ecms"] {
        let failed = run_failing_over_report(
            dir.path(),
            &["simulate", "--vehicle", spec_arg, "--ems", ems],
        );
        assert_eq!(failed.code, EXIT_INFEASIBLE, "{ems}: {}", failed.stderr);
        assert_says(&failed.stderr, "trace miss at t =");
        fs::remove_dir_all(dir.path().join("out")).unwrap();
    }
}

fn power_failing(extra: &[&str]) -> Failed {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = shipped_path("p2_mhev");
    let mut args = vec!["power", "--vehicle", vehicle.to_str().unwrap()];
    args.extend_from_slice(extra);
    run_failing(dir.path(), &args)
}

#[test]
fn recovery_target_above_100_percent() {
    let failed = power_failing(&["--target-recovery", "1.5"]);
    assert_eq!(failed.code, EXIT_INVALID, "{}", failed.stderr);
    assert_says(
        &failed.stderr,
        "--target-recovery 1.5: must be a share in (0, 1]",
    );
}

#[test]
fn recovery_target_no_em_on_the_grid_reaches() {
    let failed = power_failing(&["--target-recovery", "0.999", "--power-max-kw", "3"]);
    assert_eq!(failed.code, EXIT_INFEASIBLE, "{}", failed.stderr);
    assert_says(
        &failed.stderr,
        "no EM on the grid (up to 3 kW) recovers 99.9 % of the braking energy",
    );
}

#[test]
fn recovery_target_unreachable_leaves_the_earlier_report() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = shipped_path("p2_mhev");
    let failed = run_failing_over_report(
        dir.path(),
        &[
            "power",
            "--vehicle",
            vehicle.to_str().unwrap(),
            "--target-recovery",
            "0.999",
            "--power-max-kw",
            "3",
        ],
    );
    assert_eq!(failed.code, EXIT_INFEASIBLE, "{}", failed.stderr);
}

// ---- more cycles and files ----------------------------------------------------------------

#[test]
fn cycle_header_only() {
    cycle_case(
        "time_s,speed_kmh\n",
        None,
        "a cycle needs at least 2 samples, found 0",
    );
}

/// Runs the MHEV over `--cycle <cycle>` and expects exit 2 naming `name` and saying `says`.
fn cycle_path_case(dir: &Path, cycle: &Path, name: &str, says: &str) {
    let failed = run_failing(
        dir,
        &[
            "simulate",
            "--vehicle",
            shipped_path("p2_mhev").to_str().unwrap(),
            "--cycle",
            cycle.to_str().unwrap(),
        ],
    );
    assert_eq!(failed.code, EXIT_INVALID, "{}", failed.stderr);
    assert!(
        failed.stderr.contains(name),
        "{name} not named:\n{}",
        failed.stderr
    );
    assert_says(&failed.stderr, says);
}

#[test]
fn cycle_file_that_is_a_directory() {
    let dir = tempfile::tempdir().unwrap();
    let cycle = dir.path().join("cycle_dir");
    fs::create_dir(&cycle).unwrap();
    cycle_path_case(
        dir.path(),
        &cycle,
        "cycle_dir",
        "cannot read the cycle file",
    );
    // and with a CSV extension, so that it is not taken for a built-in name
    let cycle = dir.path().join("cycle_dir.csv");
    fs::create_dir(&cycle).unwrap();
    cycle_path_case(
        dir.path(),
        &cycle,
        "cycle_dir.csv",
        "cannot read the cycle file",
    );
}

#[test]
fn cycle_file_missing() {
    let dir = tempfile::tempdir().unwrap();
    let cycle = dir.path().join("no_such_cycle.csv");
    cycle_path_case(
        dir.path(),
        &cycle,
        "no_such_cycle.csv",
        "cannot read the cycle file",
    );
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
        .arg(shipped_path("p2_mhev"))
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
fn co2_target_no_capacity_reaches() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = shipped_path("p2_phev");
    let failed = run_failing_over_report(
        dir.path(),
        &[
            "capacity",
            "--vehicle",
            vehicle.to_str().unwrap(),
            "--target-co2",
            "1",
            "--max-kwh",
            "10",
        ],
    );
    assert_eq!(failed.code, EXIT_INFEASIBLE, "{}", failed.stderr);
    assert_says(
        &failed.stderr,
        "a weighted CO2 of 1 g/km is out of reach: the largest allowed capacity, 10 kWh",
    );
}

#[test]
fn negative_co2_target() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = shipped_path("p2_phev");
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
    assert_says(&failed.stderr, "--target-co2 -5: must be in (0, 1000] g/km");
}

#[test]
fn discharge_limit_below_the_auxiliary_draw() {
    // 0.1 C of 50 Ah is 5 A, about 200 W: not even the auxiliaries can be carried.
    spec_case(SpecCase::new(
        "max_discharge_c_rate = 15.0",
        "max_discharge_c_rate = 0.1",
        "battery.max_discharge_c_rate",
        "the auxiliaries and the idling EM draw",
    ));
}
