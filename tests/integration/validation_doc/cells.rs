//! Reading the summaries, and the table cells the document is written in.

pub(super) fn value<'a>(t: &'a toml::Table, path: &str) -> &'a toml::Value {
    let mut parts = path.split('.');
    let mut v = &t[parts.next().unwrap()];
    for p in parts {
        v = &v[p];
    }
    v
}

pub(super) fn num_of(v: &toml::Value) -> f64 {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .unwrap_or_else(|| panic!("not a number: {v:?}"))
}

pub(super) fn n(t: &toml::Table, path: &str) -> f64 {
    num_of(value(t, path))
}

/// A number with `d` decimals.
pub(super) fn f(x: f64, d: usize) -> String {
    format!("{x:.d$}")
}

/// The relative difference to the paper, in %.
pub(super) fn pct(ours: f64, paper: f64) -> String {
    let d = 100.0 * (ours / paper - 1.0);
    if d.abs() < 0.05 {
        "0.0 %".into()
    } else {
        format!("{d:+.1} %")
    }
}

/// The difference to a band: within, or the distance to its nearer edge in % of that edge.
pub(super) fn band(ours: f64, lo: f64, hi: f64) -> String {
    if ours > hi {
        format!("{} over the top", pct(ours, hi))
    } else if ours < lo {
        format!("{} under the bottom", pct(ours, lo))
    } else {
        "within".into()
    }
}

pub(super) fn row(cells: &[&str]) -> String {
    format!("| {} |\n", cells.join(" | "))
}

pub(super) const HEAD: &str =
    "| quantity | paper | ours | difference | reason |\n|---|---|---|---|---|\n";

/// The sweep row of `capacity` at `kwh`.
pub(super) fn sweep_row(t: &toml::Table, kwh: f64) -> &toml::Table {
    t["sweep"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_table().unwrap())
        .find(|r| num_of(&r["capacity_kwh"]) == kwh)
        .unwrap()
}
