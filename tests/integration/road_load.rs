//! The two body forms agree: each shipped body, converted by `validate` into `[body.road_load]`
//! coefficients, gives the same fuel, range and sizing as its c_d, A and k_r.

use std::path::Path;

use assert_cmd::Command;

/// The `[body.road_load]` table that `hevsize validate` prints for a spec.
fn printed_coefficients(spec: &Path) -> String {
    let out = Command::cargo_bin("hevsize")
        .unwrap()
        .arg("validate")
        .arg("--vehicle")
        .arg(spec)
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    let line = stdout
        .lines()
        .find_map(|l| l.trim().strip_prefix("[body.road_load] "))
        .unwrap_or_else(|| panic!("validate prints no coefficients:\n{stdout}"));
    format!("[body.road_load]\n{}\n", line.replace(", ", "\n"))
}

/// The same coefficients measured at another test mass: f0 in proportion (eq. 11's rolling term
/// is M k_r g), f1 and f2 as they are.
fn at_test_mass(table: &str, test_mass_kg: f64) -> String {
    let value = |key: &str| -> f64 {
        let line = table.lines().find(|l| l.starts_with(key)).unwrap();
        line.split(" = ").nth(1).unwrap().parse().unwrap()
    };
    let f0_n = value("f0_n") * test_mass_kg / value("test_mass_kg");
    table
        .lines()
        .map(|l| match l.split(" = ").next().unwrap() {
            "f0_n" => format!("f0_n = {f0_n}\n"),
            "test_mass_kg" => format!("test_mass_kg = {test_mass_kg}\n"),
            _ => format!("{l}\n"),
        })
        .collect()
}

/// The shipped spec `stem` with its body in the coefficient form (at `test_mass_kg` if given),
/// written into `dir`.
fn coefficient_form(stem: &str, dir: &Path, test_mass_kg: Option<f64>) -> std::path::PathBuf {
    let shipped = crate::shipped_vehicle(stem);
    let printed = printed_coefficients(&shipped);
    let table = test_mass_kg.map_or(printed.clone(), |m| at_test_mass(&printed, m));
    let text = std::fs::read_to_string(&shipped).unwrap();
    let form: [&str; 4] = [
        "drag_coefficient",
        "frontal_area_m2",
        "rolling_resistance",
        "air_density_kg_m3",
    ];
    let csv = shipped
        .parent()
        .unwrap()
        .join("data/engine_om611_fuel_gps.csv");
    let converted: String = text
        .lines()
        .filter(|l| !form.iter().any(|k| l.starts_with(&format!("{k} ="))))
        .map(|l| match l {
            "[transmission]" => format!("{table}\n[transmission]\n"),
            l if l.starts_with("csv = ") => format!("csv = {:?}\n", csv.to_str().unwrap()),
            l => format!("{l}\n"),
        })
        .collect();
    assert_eq!(converted.matches("[body.road_load]").count(), 1);
    let path = dir.join(format!("{stem}_{}.toml", test_mass_kg.unwrap_or(0.0)));
    std::fs::write(&path, converted).unwrap();
    path
}

/// Every number of `a` within 1e-9 relative of `b`'s (the energy balance residues both below
/// 1e-12), every other value equal, but for the input's file name and fingerprint; returns how
/// many numbers were compared.
fn assert_same_numbers(a: &toml::Value, b: &toml::Value, path: &str) -> usize {
    use toml::Value::{Array, Float, Integer, Table};
    match (a, b) {
        (Table(x), Table(y)) => {
            let keys = |t: &toml::Table| t.keys().cloned().collect::<Vec<_>>();
            assert_eq!(keys(x), keys(y), "{path}");
            x.iter()
                .filter(|(k, _)| !matches!(k.as_str(), "vehicle_file" | "spec_fingerprint"))
                .map(|(k, v)| assert_same_numbers(v, &y[k], &format!("{path}.{k}")))
                .sum()
        }
        (Array(x), Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            x.iter()
                .zip(y)
                .enumerate()
                .map(|(i, (u, w))| assert_same_numbers(u, w, &format!("{path}[{i}]")))
                .sum()
        }
        // The energy balance residues are rounding, about 1e-15 in either form.
        (Float(x), Float(y)) if path.ends_with("energy_balance_error") => {
            assert!(x.abs().max(y.abs()) < 1e-12, "{path}: {x} vs {y}");
            1
        }
        (Float(x), Float(y)) => {
            assert!(
                (x - y).abs() <= 1e-9 * x.abs().max(y.abs()),
                "{path}: {x} vs {y}"
            );
            1
        }
        (Integer(x), Integer(y)) => {
            assert_eq!(x, y, "{path}");
            1
        }
        _ => {
            assert_eq!(a, b, "{path}");
            0
        }
    }
}

/// The summary tables of `capacity` that do not pass through the CD+CS test: the ICE-only run,
/// the EM from its locus and the electric performance with the battery's mass.
const CAPACITY_BEFORE_CD_CS: [&str; 4] = ["ice_only", "em_requirement", "em", "ev_performance"];

/// A spec stem, the test mass of its coefficients (`None`: as printed), a command and the
/// summary tables compared (all if empty).
type Case = (
    &'static str,
    Option<f64>,
    &'static [&'static str],
    &'static [&'static str],
);

#[test]
fn shipped_bodies_as_coefficients_give_the_same_results() {
    let dir = tempfile::tempdir().unwrap();
    let phev_battery_kg = 25e3 / 113.0;
    let mhev_battery_kg = 13.0 * 10.0 * 5.0 * 3.7 / 113.0;
    // As `validate` prints them (at the vehicle's 3000 kg) the coefficients are those the c_d,
    // A, k_r body is run on, and every result agrees. At the mass with the spec's battery (as a
    // type-approval document gives them) f0 is rescaled, which moves the road load by an ulp:
    // enough to move the plug-in's CD+CS results (the ECMS is bang-bang and its S_mid tuner
    // jumps; VALIDATION.md), so there only what precedes the CD+CS test is compared.
    let at_3000: Option<f64> = None;
    let cases: [Case; 8] = [
        ("p2_phev", at_3000, &["simulate", "--ems", "ice-only"], &[]),
        ("p2_phev", at_3000, &["capacity"], &[]),
        ("p2_mhev", at_3000, &["simulate", "--tune-cs"], &[]),
        ("p2_mhev", at_3000, &["power"], &[]),
        (
            "p2_phev",
            Some(3000.0 + phev_battery_kg),
            &["simulate", "--ems", "ice-only"],
            &[],
        ),
        (
            "p2_phev",
            Some(3000.0 + phev_battery_kg),
            &["capacity"],
            &CAPACITY_BEFORE_CD_CS,
        ),
        (
            "p2_mhev",
            Some(3000.0 + mhev_battery_kg),
            &["simulate", "--tune-cs"],
            &[],
        ),
        ("p2_mhev", Some(3000.0 + mhev_battery_kg), &["power"], &[]),
    ];
    // The shipped runs, once per command.
    let mut shipped = std::collections::HashMap::new();
    for (k, (stem, test_mass_kg, args, tables)) in cases.into_iter().enumerate() {
        let converted = coefficient_form(stem, dir.path(), test_mass_kg);
        let a = shipped
            .entry((stem, args))
            .or_insert_with(|| {
                let out = dir.path().join(format!("{k}_a"));
                crate::run_summary(args, &crate::shipped_vehicle(stem), &out)
            })
            .clone();
        let b = crate::run_summary(args, &converted, &dir.path().join(format!("{k}_b")));
        let keep = |t: toml::Table| -> toml::Value {
            toml::Value::Table(
                t.into_iter()
                    .filter(|(key, _)| tables.is_empty() || tables.contains(&key.as_str()))
                    .collect(),
            )
        };
        let what = format!("{stem} at {test_mass_kg:?} kg {args:?}");
        let n = assert_same_numbers(&keep(a), &keep(b), &what);
        assert!(n >= 15, "{what}: only {n} numbers compared");
    }
}
