//! `[battery.cell.tables]`: resistance tables equal to the constants give today's run to the
//! byte on both shipped vehicles; the shipped example (vehicles/p2_phev_cell_tables.toml) is
//! p2_phev.toml with tables, and its resistance rising towards empty shortens the
//! charge-depleting range.

use std::fs;

#[test]
fn resistance_tables_equal_to_the_constants_give_the_same_bytes() {
    // the shipped cells' constants: 7.692 mOhm both ways, on a SoC axis over the window
    let tables = "[battery.cell.tables]\nsoc = [0.0, 0.25, 0.6, 1.0]\n\
                  discharge_resistance_mohm = [7.692, 7.692, 7.692, 7.692]\n\
                  charge_resistance_mohm = [7.692, 7.692, 7.692, 7.692]\n";
    for (stem, args) in [
        ("p2_mhev", &["simulate", "--tune-cs"][..]),
        ("p2_phev", &["capacity"][..]),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = crate::spec_pair(dir.path(), stem, tables, "[auxiliary]");
        // the tables are read (not ignored): validate names them
        let shown = assert_cmd::Command::cargo_bin("hevsize")
            .unwrap()
            .args(["validate", "--vehicle"])
            .arg(&b)
            .output()
            .unwrap();
        let shown = String::from_utf8_lossy(&shown.stdout);
        assert!(
            shown.contains("cell tables over SoC 0 to 1 (4 points): the discharge resistance"),
            "{shown}"
        );
        let (ra, rb) = (
            crate::run_quietly(dir.path(), &a, args, "a"),
            crate::run_quietly(dir.path(), &b, args, "b"),
        );
        let mut names: Vec<_> = fs::read_dir(&ra)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .filter(|n| n != ".hevsize-report" && n != "report.html")
            .collect();
        names.sort();
        assert!(names.len() >= 4, "{names:?}");
        // the summary names its spec file and the hash of its text; all else is the same
        let same = |bytes: Vec<u8>| -> String {
            String::from_utf8(bytes)
                .unwrap()
                .lines()
                .filter(|l| !l.starts_with("spec_fingerprint = "))
                .collect::<Vec<_>>()
                .join("\n")
                .replace("b.toml", "a.toml")
        };
        for n in &names {
            let (x, y) = (fs::read(ra.join(n)).unwrap(), fs::read(rb.join(n)).unwrap());
            assert!(same(x) == same(y), "{stem}: {n} differs");
        }
    }
}

#[test]
fn the_shipped_example_is_p2_phev_with_tables_and_its_resistance_costs_range() {
    let base = fs::read_to_string(crate::shipped_vehicle("p2_phev")).unwrap();
    let example = fs::read_to_string(crate::shipped_vehicle("p2_phev_cell_tables")).unwrap();
    // the same spec but for the header, the name and the tables with their comment
    let start = example.find("# P2 plug-in hybrid of the paper").unwrap();
    let tables = example
        .find("\n# Illustrative, not a measured cell")
        .unwrap();
    let aux = example.find("\n[auxiliary]").unwrap();
    let stripped = format!("{}\n{}", &example[start..tables], &example[aux..]).replace(
        "name = \"P2 PHEV 350 V, tabulated cell (example)\"",
        "name = \"P2 PHEV 350 V (paper Tables 2, 3, 5)\"",
    );
    assert_eq!(stripped, base);
    // its OCV is eq. 6 of the constants (V0 4.1 V, beta 0.9) at each SoC to the mV
    let spec: toml::Table = example.parse().unwrap();
    let t = &spec["battery"]["cell"]["tables"];
    let socs = t["soc"].as_array().unwrap();
    let ocv = t["ocv_v"].as_array().unwrap();
    for (s, v) in socs.iter().zip(ocv) {
        let (s, v) = (s.as_float().unwrap(), v.as_float().unwrap());
        assert!(
            (4.1 * s / (1.0 - 0.9 * (1.0 - s)) - v).abs() <= 5e-4,
            "{s}: {v}"
        );
    }

    let dir = tempfile::tempdir().unwrap();
    let r_cda = |stem: &str| {
        let summary = crate::run_summary(
            &["capacity"],
            &crate::shipped_vehicle(stem),
            &dir.path().join(stem),
        );
        summary["wltp"]["r_cda_km"].as_float().unwrap()
    };
    let (constant, tabulated) = (r_cda("p2_phev"), r_cda("p2_phev_cell_tables"));
    // the resistance 5 to 60 % higher below half charge: more of the pack's energy is lost as
    // heat on the way down, about 0.2 % of the range (56.01 to 55.91 km when measured)
    assert!(tabulated < constant, "{tabulated} {constant}");
    assert!(tabulated > 0.99 * constant, "{tabulated} {constant}");
}
