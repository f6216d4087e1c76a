//! Golden reports: the digests of every file that `capacity`, `power` and `simulate` write for the
//! shipped vehicles, against `tests/golden/report_digests.toml`. A refactor must leave them as
//! they are; a change of the physics or of a report's format changes them on purpose, and then
//! `HEVSIZE_BLESS=1 cargo test --release golden` writes the new digests (say why in the commit).
//!
//! The runs use paths relative to the repository (the summaries name the vehicle file as given),
//! so the digests do not depend on where the checkout lies.

use std::collections::BTreeMap;
use std::path::Path;

use assert_cmd::Command;

/// The runs: a name and the arguments after `hevsize`.
const RUNS: [(&str, &[&str]); 4] = [
    (
        "capacity_phev",
        &["capacity", "--vehicle", "vehicles/p2_phev.toml"],
    ),
    (
        "power_mhev",
        &["power", "--vehicle", "vehicles/p2_mhev.toml"],
    ),
    (
        "simulate_mhev_tuned",
        &[
            "simulate",
            "--vehicle",
            "vehicles/p2_mhev.toml",
            "--tune-cs",
        ],
    ),
    (
        "simulate_phev_ice_only",
        &[
            "simulate",
            "--vehicle",
            "vehicles/p2_phev.toml",
            "--ems",
            "ice-only",
        ],
    ),
];

const DIGESTS: &str = "tests/golden/report_digests.toml";

/// `file name -> FNV-1a 64 digest` of a report, without its marker (which holds the command
/// line and so the out dir).
fn digests(dir: &Path) -> BTreeMap<String, String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_name() != ".hevsize-report")
        .map(|e| {
            let bytes = std::fs::read(e.path()).unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                hevsize::digest::fingerprint(&bytes),
            )
        })
        .collect()
}

#[test]
fn golden_reports_are_unchanged() {
    let root = crate::repo_root();
    let scratch = tempfile::tempdir().unwrap();
    let mut found = toml::Table::new();
    for (name, args) in RUNS {
        let out = scratch.path().join(name);
        Command::cargo_bin("hevsize")
            .unwrap()
            .current_dir(&root)
            .args(args)
            .arg("--out")
            .arg(&out)
            .arg("--quiet")
            .assert()
            .success();
        let table: toml::Table = digests(&out)
            .into_iter()
            .map(|(k, v)| (k, toml::Value::String(v)))
            .collect();
        found.insert(name.to_string(), toml::Value::Table(table));
    }
    let path = root.join(DIGESTS);
    if std::env::var_os("HEVSIZE_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, toml::to_string(&found).unwrap()).unwrap();
        return;
    }
    let expected: toml::Table = std::fs::read_to_string(&path)
        .expect("the golden digests are committed")
        .parse()
        .unwrap();
    for (name, _) in RUNS {
        assert_eq!(
            found.get(name),
            expected.get(name),
            "the {name} report changed; if on purpose, bless it (see this file's doc)"
        );
    }
    assert_eq!(found.len(), expected.len());
}
