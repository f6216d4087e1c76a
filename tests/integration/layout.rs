//! The source layout (issue 10): small rooms, commands that parse, call and render, and an
//! import graph without loops.

use std::collections::{BTreeMap, BTreeSet};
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

/// The library module a source file is (`sim/plant.rs` is `sim::plant`), or `None` for the
/// crate root and the binary's files.
fn module_of(path: &str) -> Option<String> {
    let binary =
        ["main.rs", "cli.rs", "stdout.rs"].contains(&path) || path.starts_with("commands/");
    if binary || path == "lib.rs" {
        return None;
    }
    let path = path.strip_suffix(".rs").unwrap();
    let path = path.strip_suffix("/mod").unwrap_or(path);
    Some(path.replace('/', "::"))
}

#[test]
fn the_library_imports_have_no_loop() {
    let modules: BTreeMap<String, String> = all_sources()
        .into_iter()
        .filter_map(|(path, text)| module_of(&path).map(|m| (m, text)))
        .collect();
    // `crate::a::b::C` names the longest module path that exists; a module's use of its own
    // ancestors (as `super::` does) is no edge.
    let mut edges: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
    for (module, text) in &modules {
        let code = text.split("#[cfg(test)]\nmod tests {").next().unwrap();
        for (at, _) in code.match_indices("crate::") {
            let path: String = code[at + 7..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            let parts: Vec<&str> = path.split("::").filter(|p| !p.is_empty()).collect();
            let target = (1..=parts.len())
                .rev()
                .map(|n| parts[..n].join("::"))
                .find(|m| modules.contains_key(m));
            let Some(target) = target else { continue };
            let ancestor = module == &target || module.starts_with(&format!("{target}::"));
            if !ancestor {
                let (k, _) = modules.get_key_value(&target).unwrap();
                edges.entry(module).or_default().insert(k);
            }
        }
    }
    assert!(edges.len() > 20, "{edges:?}");
    // Depth-first search: a module met again while it is on the path closes a loop.
    fn visit<'a>(
        m: &'a str,
        edges: &BTreeMap<&'a str, BTreeSet<&'a str>>,
        path: &mut Vec<&'a str>,
        done: &mut BTreeSet<&'a str>,
    ) {
        if let Some(at) = path.iter().position(|p| *p == m) {
            panic!("an import loop: {:?}", &path[at..]);
        }
        if !done.insert(m) {
            return;
        }
        path.push(m);
        for next in edges.get(m).into_iter().flatten() {
            visit(next, edges, path, done);
        }
        path.pop();
    }
    let mut done = BTreeSet::new();
    for m in edges.keys() {
        visit(m, &edges, &mut Vec::new(), &mut done);
    }
}
