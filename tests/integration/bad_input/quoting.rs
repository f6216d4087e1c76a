//! What error messages quote of the input: control characters escaped (`\0`, `\u{feff}`,
//! `\x1b`) on stderr and in the JSON error object, at most the one offending line of a file a
//! plan names (cut to 120 characters), and a key given twice named by its dotted path.

use std::fs;
use std::path::Path;

use super::{EXIT_INVALID, hevsize, mutate, shipped, workdir};

/// Runs `hevsize <args>` in `dir` twice, plain and with `--json`: it must fail with exit 2.
/// Returns stderr of the first and the JSON error object of the second.
fn refused(dir: &Path, args: &[&str]) -> (String, serde_json::Value) {
    let plain = hevsize().current_dir(dir).args(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&plain.stderr).into_owned();
    assert_eq!(
        plain.status.code(),
        Some(EXIT_INVALID),
        "{args:?}\n{stderr}"
    );
    let json = hevsize()
        .current_dir(dir)
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    assert_eq!(json.status.code(), Some(EXIT_INVALID), "{args:?} --json");
    let value = serde_json::from_slice(&json.stdout).expect("a JSON error object");
    (stderr, value)
}

/// The characters no message may hold raw: every control character but the line breaks of
/// the rendering, and the invisible byte-order mark.
fn raw_controls(text: &str) -> Vec<char> {
    text.chars()
        .filter(|&c| (c.is_control() && c != '\n') || c == '\u{feff}')
        .collect()
}

fn message(json: &serde_json::Value) -> &str {
    json["message"].as_str().expect("a message")
}

#[test]
fn control_characters_in_every_input_are_escaped_in_messages() {
    let dir = workdir();
    let p = dir.path();
    // A doubled BOM (the reader takes one), and a NUL and an ANSI escape in a header cell.
    fs::write(
        p.join("bom.csv"),
        "\u{feff}\u{feff}time_s,speed_kmh\n0,0\n1,1\n",
    )
    .unwrap();
    fs::write(p.join("cycle.csv"), "time_s,speed_kmh\0\x1b[2J\n0,0\n1,1\n").unwrap();
    fs::write(p.join("ok.toml"), shipped("p2_mhev")).unwrap();
    // An unknown key with a NUL and an escape, quoted in the spec.
    fs::write(
        p.join("key.toml"),
        mutate(
            "[auxiliary]\n",
            "[auxiliary]\n\"a\\u0000\\u001b[31m\" = 1\n",
        ),
    )
    .unwrap();
    // A string value with an escape where a number belongs.
    fs::write(
        p.join("value.toml"),
        mutate("mass_kg = 3000.0", "mass_kg = \"\\u001b[2J\\u0000\""),
    )
    .unwrap();
    // A utility-factor table with a NUL in a cell.
    fs::write(p.join("uf.csv"), "distance_km,utility_factor\n10,0.5\0\n").unwrap();
    let cases: [(&[&str], &str); 5] = [
        (
            &["simulate", "--vehicle", "ok.toml", "--cycle", "bom.csv"],
            "`\\u{feff}time_s`",
        ),
        (
            &["simulate", "--vehicle", "ok.toml", "--cycle", "cycle.csv"],
            "`speed_kmh\\0\\x1b[2J`",
        ),
        (&["validate", "--vehicle", "key.toml"], "a\\0\\x1b[31m"),
        (&["validate", "--vehicle", "value.toml"], "\\u{1b}[2J\\0"),
        (
            &[
                "capacity",
                "--vehicle",
                "ok.toml",
                "--utility-factor",
                "uf.csv",
            ],
            "0.5\\0",
        ),
    ];
    for (args, shown) in cases {
        let (stderr, json) = refused(p, args);
        assert!(
            raw_controls(&stderr).is_empty(),
            "{args:?}: raw controls\n{stderr:?}"
        );
        assert!(
            stderr.contains(shown),
            "{args:?}: `{shown}` not on stderr:\n{stderr}"
        );
        let text = json.to_string();
        let json_message = message(&json);
        assert!(raw_controls(json_message).is_empty(), "{args:?}: {text}");
        assert!(json_message.contains(shown), "{args:?}: {text}");
        if let Some(field) = json["field"].as_str() {
            assert!(raw_controls(field).is_empty(), "{args:?}: {text}");
        }
    }
}

#[test]
fn a_file_a_plan_names_is_quoted_by_its_one_offending_line_at_most_120_characters() {
    let dir = workdir();
    let p = dir.path();
    // Not a spec: the first line fails to parse; the second must never show.
    let secret_line = format!("root:$6${}:19000:0:99999:7:::", "s".repeat(200));
    fs::write(
        p.join("shadow"),
        format!("{secret_line}\ndaemon:SECOND-LINE:19000\nbin:THIRD-LINE\n"),
    )
    .unwrap();
    fs::write(
        p.join("plan.toml"),
        "name = \"p\"\nevaluation = \"simulate\"\nvehicles = [\"shadow\"]\ncycles = [\"wltc_class3b\"]\n\
         [[axes]]\nfield = \"motor.peak_torque_nm\"\nscale = [1.0]\n\
         [[objectives]]\ncolumn = \"fuel_l_100km\"\ngoal = \"minimise\"\n\
         [[objectives]]\ncolumn = \"motor.peak_torque_nm\"\ngoal = \"minimise\"\n",
    )
    .unwrap();
    let (stderr, json) = refused(p, &["sweep", "--plan", "plan.toml", "--out", "out"]);
    assert!(
        !stderr.contains("SECOND-LINE"),
        "a second line shown:\n{stderr}"
    );
    assert!(
        !stderr.contains("THIRD-LINE"),
        "a third line shown:\n{stderr}"
    );
    assert!(!message(&json).contains("SECOND-LINE"));
    // The line shown (after miette's `1 │` gutter) is the offending one, cut to 120
    // characters around the error's column.
    let shown: Vec<&str> = stderr
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("1 │ "))
        .collect();
    assert_eq!(shown.len(), 1, "one line:\n{stderr}");
    assert!(shown[0].contains(":19000:0:99999:7:::"), "{stderr}");
    assert!(
        shown[0].trim_end().chars().count() <= 120,
        "longer than 120 characters: {}",
        shown[0]
    );
    assert!(
        !stderr.contains(&secret_line),
        "the whole line shown:\n{stderr}"
    );
    assert!(!p.join("out").exists());
}

#[test]
fn a_key_or_table_given_twice_is_named_in_the_message_and_the_json_field() {
    let dir = workdir();
    let p = dir.path();
    let key = mutate("soc_min = 0.30", "soc_min = 0.30\nsoc_min = 0.31");
    let table = mutate(
        "[auxiliary]\n",
        "[battery.cell]\ncapacity_ah = 5.0\n[auxiliary]\n",
    );
    fs::write(p.join("key.toml"), &key).unwrap();
    fs::write(p.join("table.toml"), &table).unwrap();
    let plan = fs::read_to_string(crate::repo_root().join("plans/table4.toml"))
        .unwrap()
        .replacen(
            "goal = \"minimise\"",
            "goal = \"minimise\"\ngoal = \"maximise\"",
            1,
        )
        .replace("../vehicles/p2_phev.toml", "ok.toml");
    fs::write(p.join("ok.toml"), shipped("p2_phev")).unwrap();
    fs::write(p.join("plan.toml"), &plan).unwrap();
    fs::write(
        p.join("uf.toml"),
        "norm_distance_km = 800\ncoefficients = [1.0]\nnorm_distance_km = 900\n",
    )
    .unwrap();
    let line_of =
        |text: &str, needle: &str| text[..text.rfind(needle).unwrap()].lines().count() + 1;
    let cases: [(&[&str], &str, usize); 4] = [
        (
            &["validate", "--vehicle", "key.toml"],
            "battery.soc_min",
            line_of(&key, "soc_min = 0.31"),
        ),
        (
            &["validate", "--vehicle", "table.toml"],
            "battery.cell",
            line_of(&table, "[battery.cell]"),
        ),
        (
            &["sweep", "--plan", "plan.toml", "--out", "out"],
            "objectives[0].goal",
            line_of(&plan, "goal = \"maximise\""),
        ),
        (
            &[
                "capacity",
                "--vehicle",
                "ok.toml",
                "--utility-factor",
                "uf.toml",
            ],
            "norm_distance_km",
            3,
        ),
    ];
    for (args, field, line) in cases {
        let (stderr, json) = refused(p, args);
        assert!(stderr.contains(field), "{args:?}: not named\n{stderr}");
        assert!(stderr.contains("given twice"), "{args:?}\n{stderr}");
        assert_eq!(json["field"].as_str(), Some(field), "{args:?}: {json}");
        assert_eq!(json["line"].as_u64(), Some(line as u64), "{args:?}: {json}");
    }
}

#[test]
fn a_line_break_in_a_name_or_a_path_prints_no_line_of_its_own() {
    // A vehicle name and an out dir with a line break in them: the text summary printed them
    // raw, so a line of the summary could be forged ("error: ..."); --json stays valid JSON.
    let dir = workdir();
    let p = dir.path();
    let name_line = shipped("p2_mhev")
        .lines()
        .find(|l| l.starts_with("name = "))
        .expect("the shipped spec names its vehicle")
        .to_string();
    fs::write(
        p.join("nl.toml"),
        mutate(&name_line, "name = \"P2\\nerror: forged line\""),
    )
    .unwrap();
    // `hevsize simulate --ems ice-only --vehicle nl.toml --out <out> <extra>` in the work dir
    let simulate = |out: &str, extra: &[&str]| {
        hevsize()
            .current_dir(p)
            .args([
                "simulate",
                "--ems",
                "ice-only",
                "--vehicle",
                "nl.toml",
                "--out",
                out,
            ])
            .args(extra)
            .output()
            .unwrap()
    };
    let out = "out\nwrote nothing";
    let text = simulate(out, &[]);
    assert!(
        text.status.success(),
        "{}",
        String::from_utf8_lossy(&text.stderr)
    );
    let stdout = String::from_utf8_lossy(&text.stdout);
    assert!(stdout.contains("P2\\nerror: forged line"), "{stdout}");
    assert!(stdout.contains("out\\nwrote nothing"), "{stdout}");
    for line in stdout.lines() {
        assert!(
            !line.starts_with("error:") && !line.starts_with("wrote nothing"),
            "a forged line: {stdout}"
        );
    }
    let json = simulate("json-out", &["--json"]);
    let summary: serde_json::Value = serde_json::from_slice(&json.stdout).expect("valid JSON");
    assert_eq!(summary["input"]["vehicle_name"], "P2\nerror: forged line");
}
