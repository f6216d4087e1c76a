//! Integration tests of the hevsize binary and library, one module per area.

mod bad_input;
mod capacity;
mod cd_cs_ground;
mod cell_tables;
mod charge_sustaining;
mod converter;
mod csv_units;
mod cycles;
mod deploy_kubernetes;
#[cfg(unix)]
mod deploy_slurm;
mod design;
mod design_spec_tables;
mod doc_links;
mod dp;
mod em_map;
mod engine_starts;
mod figures;
mod flags;
mod float_noise;
mod fuel_map_csv;
mod golden;
mod grid_charge;
mod html_report;
mod import_graph;
mod init;
mod json;
mod layout;
mod layouts_compared;
mod manager_seam;
mod map_figures;
#[cfg(unix)]
mod merge;
mod misses;
mod no_silent_nonsense;
#[cfg(target_os = "linux")]
mod out_dir;
mod out_dir_users_files;
mod pack_verification;
mod power;
mod properties;
mod real_world;
mod real_world_edges;
mod road_load;
mod scale;
mod simulate;
mod soc_window;
mod spec_mutations;
mod sweep;
mod sweep_scale;
mod sweep_text;
mod us_cycles;
mod us_procedures;
mod us_utility_factor;
mod utility_factor;
mod validate;
mod validation_doc;

/// Asserts that two report directories hold the same `files` files, byte for byte, besides the
/// marker `.hevsize-report` that each holds (it names the out dir in the command line).
pub fn assert_same_reports(a: &std::path::Path, b: &std::path::Path, files: usize) {
    const MARKER: &str = ".hevsize-report";
    let names = |d: &std::path::Path| {
        assert!(d.join(MARKER).is_file(), "no marker in {}", d.display());
        let mut n: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .filter(|n| n != MARKER)
            .collect();
        n.sort();
        n
    };
    let (na, nb) = (names(a), names(b));
    assert_eq!(na.len(), files, "{na:?}");
    assert_eq!(na, nb);
    for n in na {
        assert_eq!(
            std::fs::read(a.join(&n)).unwrap(),
            std::fs::read(b.join(&n)).unwrap(),
            "{n:?} differs"
        );
    }
}

/// The repository root, read when the tests run: cargo sets `CARGO_MANIFEST_DIR` for them, so
/// that a checkout moved after its build, its `target/` reused, still finds its files. The
/// path the tests were built in serves only when the variable is absent.
pub fn repo_root() -> std::path::PathBuf {
    std::env::var_os("CARGO_MANIFEST_DIR").map_or_else(
        || env!("CARGO_MANIFEST_DIR").into(),
        std::path::PathBuf::from,
    )
}

/// Runs `hevsize <args> --quiet --out <out>` in the repository (so relative `vehicles/` and
/// `plans/` paths hold); it must succeed.
pub fn run_in_repo(args: &[&str], out: &std::path::Path) {
    assert_cmd::Command::cargo_bin("hevsize")
        .unwrap()
        .current_dir(repo_root())
        .args(args)
        .arg("--quiet")
        .arg("--out")
        .arg(out)
        .assert()
        .success();
}

/// A shipped vehicle file by stem.
pub fn shipped_vehicle(stem: &str) -> std::path::PathBuf {
    repo_root().join(format!("vehicles/{stem}.toml"))
}

/// Runs `hevsize <args> --vehicle <spec> --out <out>`; it must succeed. Returns the parsed
/// `summary.toml`.
pub fn run_summary(args: &[&str], spec: &std::path::Path, out: &std::path::Path) -> toml::Table {
    summary_of(
        assert_cmd::Command::cargo_bin("hevsize")
            .unwrap()
            .args(args),
        spec,
        out,
    )
}

/// Runs `command` with `--vehicle <spec> --out <out>` added; it must succeed. Returns the parsed
/// `summary.toml`.
fn summary_of(
    command: &mut assert_cmd::Command,
    spec: &std::path::Path,
    out: &std::path::Path,
) -> toml::Table {
    command
        .arg("--vehicle")
        .arg(spec)
        .arg("--out")
        .arg(out)
        .assert()
        .success();
    std::fs::read_to_string(out.join("summary.toml"))
        .unwrap()
        .parse()
        .unwrap()
}

/// Runs `hevsize <command> <extra> --vehicle vehicles/<stem>.toml --out <out>` with a thread
/// count; it must succeed. Returns the parsed `summary.toml`.
pub fn run_report(
    command: &str,
    stem: &str,
    out: &std::path::Path,
    extra: &[&str],
    threads: &str,
) -> toml::Table {
    summary_of(
        assert_cmd::Command::cargo_bin("hevsize")
            .unwrap()
            .env("RAYON_NUM_THREADS", threads)
            .arg(command)
            .args(extra),
        &shipped_vehicle(stem),
        out,
    )
}

/// The shipped spec `stem` and a variant with `section` inserted before its `before` line (a
/// blank line ahead of it in the spec, exactly once), written as `a.toml` and `b.toml` in `dir`
/// beside a copy of the vehicles' data (the specs name their data files by relative paths).
pub fn spec_pair(
    dir: &std::path::Path,
    stem: &str,
    section: &str,
    before: &str,
) -> (std::path::PathBuf, std::path::PathBuf) {
    use std::fs;
    fs::create_dir(dir.join("data")).unwrap();
    for e in fs::read_dir(repo_root().join("vehicles/data")).unwrap() {
        let e = e.unwrap();
        fs::copy(e.path(), dir.join("data").join(e.file_name())).unwrap();
    }
    let text = fs::read_to_string(shipped_vehicle(stem)).unwrap();
    let at = format!("\n\n{before}");
    assert_eq!(text.matches(&at).count(), 1, "{stem}: {before}");
    let with = text.replacen(&at, &format!("\n{section}\n{before}"), 1);
    let (a, b) = (dir.join("a.toml"), dir.join("b.toml"));
    fs::write(&a, text).unwrap();
    fs::write(&b, with).unwrap();
    (a, b)
}

/// Runs `hevsize <args> --vehicle <spec> --out <dir>/<name> --quiet`; it must succeed. Returns
/// the out dir.
pub fn run_quietly(
    dir: &std::path::Path,
    spec: &std::path::Path,
    args: &[&str],
    name: &str,
) -> std::path::PathBuf {
    let out = dir.join(name);
    assert_cmd::Command::cargo_bin("hevsize")
        .unwrap()
        .args(args)
        .arg("--vehicle")
        .arg(spec)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .assert()
        .success();
    out
}

/// The non-finite floats of a parsed report, each as `path = value`.
pub fn non_finite_floats(report: &toml::Table) -> Vec<String> {
    fn walk(value: &toml::Value, path: &str, out: &mut Vec<String>) {
        match value {
            toml::Value::Float(f) if !f.is_finite() => out.push(format!("{path} = {f}")),
            toml::Value::Array(a) => {
                for (i, v) in a.iter().enumerate() {
                    walk(v, &format!("{path}[{i}]"), out);
                }
            }
            toml::Value::Table(t) => {
                for (k, v) in t {
                    walk(v, &format!("{path}.{k}"), out);
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(&toml::Value::Table(report.clone()), "", &mut out);
    out
}

/// Half the step of the last digit at which a report writes `value` of the quantity `name`
/// (`hevsize::precision`): the most a written number differs from the computed one.
pub fn rounding(name: &str, value: f64) -> f64 {
    0.5 * hevsize::precision::step(name, value)
}

/// A computed `value` of the quantity `name` as a report writes it.
pub fn written(name: &str, value: f64) -> f64 {
    hevsize::precision::round(name, value)
}

/// Asserts that a report's `phi` is `curve`'s utility factor at the report's `r_cda_km`, both as
/// written: within half a step of the UF's last digit, plus what half a step of the range's last
/// digit moves the curve.
pub fn assert_uf_at(
    curve: &hevsize::wltp::utility_factor::UtilityFactor,
    r_cda_km: f64,
    phi: f64,
    what: &str,
) {
    let h = rounding("r_cda_km", r_cda_km);
    let slope_per_km = (curve.value(r_cda_km + h) - curve.value(r_cda_km - h)).abs() / (2.0 * h);
    let tolerance = rounding("utility_factor_r_cda", phi) + slope_per_km * h + 1e-12;
    let expected = curve.value(r_cda_km);
    assert!(
        (phi - expected).abs() <= tolerance,
        "{what}: UF {phi} at {r_cda_km} km, the curve gives {expected} (within {tolerance})"
    );
}

/// The hybrid under the ECMS with `policy` over `demand` (`phases` phases) from `soc`: the
/// run alone, the controller's end state left.
pub fn ecms_run(
    v: &hevsize::vehicle::Vehicle,
    demand: &hevsize::demand::Demand,
    phases: usize,
    policy: hevsize::control::equivalence::SPolicy,
    soc: f64,
    options: hevsize::sim::Options,
) -> Result<hevsize::sim::Run, hevsize::sim::TraceMiss> {
    use hevsize::ems::ecms::{Ecms, EcmsManager};
    let ecms = EcmsManager::new(Ecms::of(v), policy, soc);
    hevsize::sim::simulate(v, demand, phases, ecms, soc, options).map(|(run, _)| run)
}

/// SAE J2841's city fleet curve by its coefficients (J2841 Table 5 as EPA's OMEGA model carries
/// them), summed power by power, x = miles / 399.9 held at 1: the independent check of the
/// built-in curve.
pub fn city_uf_by_hand(miles: f64) -> f64 {
    let c = [
        14.86, 2.965, -84.05, 153.7, -43.59, -96.94, 14.47, 91.70, -46.36,
    ];
    let x = (miles / 399.9).min(1.0);
    let sum: f64 = c
        .iter()
        .enumerate()
        .map(|(i, ci)| ci * x.powi(i as i32 + 1))
        .sum();
    1.0 - (-sum).exp()
}
