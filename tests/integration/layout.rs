//! The source layout: small rooms, and commands that parse, call and render (the import graph
//! without loops is `import_graph.rs`).

use std::fs;
use std::path::Path;

use super::repo_root;

/// Every `.rs` file under `dir`, with its path relative to `src/`.
fn sources(dir: &Path, rel: &str, out: &mut Vec<(String, String)>) {
    let mut entries: Vec<_> = fs::read_dir(dir).unwrap().map(|e| e.unwrap()).collect();
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let name = e.file_name().into_string().unwrap();
        let rel = if rel.is_empty() {
            name.clone()
        } else {
            format!("{rel}/{name}")
        };
        if e.file_type().unwrap().is_dir() {
            sources(&e.path(), &rel, out);
        } else if name.ends_with(".rs") {
            out.push((rel, fs::read_to_string(e.path()).unwrap()));
        }
    }
}

fn all_sources() -> Vec<(String, String)> {
    let mut out = Vec::new();
    sources(&repo_root().join("src"), "", &mut out);
    assert!(out.len() > 40, "found only {} source files", out.len());
    out
}

#[test]
fn every_source_file_is_under_450_lines() {
    let sizes: Vec<(usize, String)> = all_sources()
        .into_iter()
        .map(|(path, text)| (text.lines().count(), path))
        .collect();
    let (largest, path) = sizes.iter().max().unwrap();
    assert!(*largest < 450, "src/{path} has {largest} lines");
    let over: Vec<_> = sizes.iter().filter(|(n, _)| *n >= 450).collect();
    assert!(over.is_empty(), "{over:?}");
}

#[test]
fn commands_import_sizing_and_report_not_physics() {
    let commands: Vec<_> = all_sources()
        .into_iter()
        .filter(|(path, _)| path.starts_with("commands/"))
        .collect();
    assert!(commands.len() >= 5, "{commands:?}");
    for (path, text) in commands {
        for physics in ["powertrain", "sim", "ems", "demand"] {
            let import = format!("hevsize::{physics}");
            let found = text
                .lines()
                .any(|l| l.contains(&format!("{import}::")) || l.contains(&format!("{import};")));
            assert!(!found, "src/{path} imports {import}");
        }
        let lines = text.lines().count();
        assert!(lines < 200, "src/{path} has {lines} lines");
    }
}
