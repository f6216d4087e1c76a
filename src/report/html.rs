//! `report.html`: one self-contained page of a report, to open in a browser. It holds the
//! inputs, the text summary, the summary's values as tables with their units, every figure
//! inline with a caption, the warnings and notes, and links to the data files beside it. No
//! script, no font or style from elsewhere: plain HTML with its CSS and SVG inline.

use std::fmt::Write;

use super::units::unit_of;

/// The page's file name.
pub const REPORT_HTML: &str = "report.html";

const STYLE: &str = "body{font-family:sans-serif;max-width:1100px;margin:1.5em auto;padding:0 1em;color:#222}\
h1{font-size:1.4em}h2{font-size:1.15em;margin-top:1.6em;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:.5em 0;font-size:.9em}td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}\
th{background:#f2f2f2}td.k,th.k{text-align:left}pre{background:#f7f7f7;padding:.6em;overflow-x:auto;font-size:.85em}\
figure{margin:1em 0}figcaption{font-size:.9em;color:#444}.warning{color:#a00}div.wide{overflow-x:auto}";

/// What the page shows: its heading, the summary as written (TOML), the text summary's lines
/// and the report's other files by name (figures inline, the rest linked).
pub struct Page<'a> {
    pub heading: &'a str,
    pub summary_toml: &'a str,
    pub text: &'a [String],
    pub files: &'a [(&'a str, Vec<u8>)],
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A key with its unit: `fuel_l_100km` -> `fuel (l/100 km)`; a key without a unit suffix takes
/// its table's (`losses_kwh.engine` is in kWh).
fn label(key: &str, table_unit: Option<&'static str>) -> (String, &'static str) {
    match unit_of(key) {
        Some((stem, unit)) => (stem.to_string(), unit),
        None => (key.to_string(), table_unit.unwrap_or("")),
    }
}

fn cell(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => esc(s),
        toml::Value::Array(a) if a.iter().all(|x| !x.is_table()) => {
            a.iter().map(cell).collect::<Vec<_>>().join(", ")
        }
        other => esc(&other.to_string()),
    }
}

/// Rows of (key, value) of a table, nested tables flattened with dotted keys; arrays of
/// tables are left for [`array_table`].
fn flat(prefix: &str, t: &toml::Table, unit: Option<&'static str>, out: &mut Vec<[String; 3]>) {
    for (k, v) in t {
        let (name, u) = label(k, unit);
        let key = if prefix.is_empty() {
            name
        } else {
            format!("{prefix}.{name}")
        };
        match v {
            toml::Value::Table(inner) => flat(&key, inner, unit_of(k).map(|x| x.1), out),
            toml::Value::Array(a) if a.iter().any(toml::Value::is_table) => {}
            _ => out.push([esc(&key), cell(v), esc(u)]),
        }
    }
}

fn key_value_table(rows: &[[String; 3]]) -> String {
    let mut s = String::from(
        "<table><tr><th class=\"k\">quantity</th><th>value</th><th class=\"k\">unit</th></tr>\n",
    );
    for [k, v, u] in rows {
        let _ = writeln!(
            s,
            "<tr><td class=\"k\">{k}</td><td>{v}</td><td class=\"k\">{u}</td></tr>"
        );
    }
    s.push_str("</table>\n");
    s
}

/// An array of tables as one table: a column per scalar key, a units row under the header.
fn array_table(rows: &[toml::Value]) -> String {
    let mut keys: Vec<&str> = Vec::new();
    for r in rows.iter().filter_map(toml::Value::as_table) {
        for (k, v) in r {
            if !v.is_table() && !keys.contains(&k.as_str()) {
                keys.push(k);
            }
        }
    }
    let mut s = String::from("<div class=\"wide\"><table><tr>");
    for k in &keys {
        let _ = write!(s, "<th>{}</th>", esc(&label(k, None).0));
    }
    s.push_str("</tr>\n<tr>");
    for k in &keys {
        let _ = write!(s, "<th>{}</th>", esc(label(k, None).1));
    }
    s.push_str("</tr>\n");
    for r in rows.iter().filter_map(toml::Value::as_table) {
        s.push_str("<tr>");
        for k in &keys {
            let _ = write!(s, "<td>{}</td>", r.get(*k).map(cell).unwrap_or_default());
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</table></div>\n");
    s
}

/// Every text under a `warning(s)` or `note(s)` key, anywhere in the summary, with its path.
fn flagged(prefix: &str, v: &toml::Value, out: &mut Vec<(String, String)>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                let path = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                match (k.as_str(), x) {
                    ("warning" | "warnings" | "note" | "notes", toml::Value::String(s)) => {
                        out.push((path, s.clone()))
                    }
                    ("warning" | "warnings" | "note" | "notes", toml::Value::Array(a)) => out
                        .extend(
                            a.iter()
                                .filter_map(|s| s.as_str())
                                .map(|s| (path.clone(), s.into())),
                        ),
                    _ => flagged(&path, x, out),
                }
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                flagged(&format!("{prefix}[{i}]"), x, out);
            }
        }
        _ => {}
    }
}

/// The texts of an SVG's `<text class="{class}">` elements.
fn svg_texts(svg: &str, class: &str) -> Vec<String> {
    let open = format!("<text class=\"{class}\"");
    svg.match_indices(&open)
        .filter_map(|(at, _)| {
            let rest = &svg[at..];
            Some(rest[rest.find('>')? + 1..rest.find("</text>")?].to_string())
        })
        .collect()
}

/// A figure inline, its ids prefixed so that the clip paths of several figures stay apart,
/// written onto `out` in one pass over the SVG.
fn figure(out: &mut String, k: usize, name: &str, svg: &str) {
    let _ = writeln!(out, "<figure id=\"{}\">", esc(name));
    prefix_ids(out, svg, &format!("f{k}-"));
    // the figure's title and what it shows, then its further panels' titles
    let titles = svg_texts(svg, "title");
    let caption: Vec<String> = titles
        .iter()
        .take(1)
        .chain(&svg_texts(svg, "subtitle"))
        .chain(titles.iter().skip(1))
        .cloned()
        .collect();
    let _ = writeln!(
        out,
        "<figcaption>Figure {}: {} (<a href=\"{n}\">{n}</a>)</figcaption></figure>",
        k + 1,
        caption.join("; "),
        n = esc(name)
    );
}

/// `svg` onto `out` with `prefix` after every ` id="` and `url(#`: the two patterns share no
/// character, so neither an insertion nor an overlap makes or hides a match, and one pass gives
/// what replacing one pattern after the other gives.
fn prefix_ids(out: &mut String, svg: &str, prefix: &str) {
    const PATTERNS: [&str; 2] = [" id=\"", "url(#"];
    let next = |from: usize, p: &str| svg[from..].find(p).map_or(usize::MAX, |at| from + at);
    let mut found = PATTERNS.map(|p| next(0, p));
    let mut copied = 0;
    loop {
        let (which, &at) = found
            .iter()
            .enumerate()
            .min_by_key(|&(_, at)| *at)
            .expect("two patterns");
        if at == usize::MAX {
            break;
        }
        let end = at + PATTERNS[which].len();
        out.push_str(&svg[copied..end]);
        out.push_str(prefix);
        copied = end;
        found[which] = next(end, PATTERNS[which]);
    }
    out.push_str(&svg[copied..]);
}

/// The page, as bytes.
pub fn page(p: &Page) -> Vec<u8> {
    let summary: toml::Table = p.summary_toml.parse().unwrap_or_default();
    // the page holds every figure and a few kB of tables: sized once, not grown by copies
    let figure_bytes: usize = p.files.iter().map(|(_, bytes)| bytes.len()).sum();
    let mut s = String::with_capacity(figure_bytes + 8 * p.summary_toml.len() + 16_384);
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{h}</title><style>{STYLE}</style></head><body>\n<h1>{h}</h1>\n",
        h = esc(p.heading)
    );
    let mut flags = Vec::new();
    flagged("", &toml::Value::Table(summary.clone()), &mut flags);
    if !flags.is_empty() {
        s.push_str("<h2>Warnings and notes</h2>\n<ul>\n");
        for (path, text) in &flags {
            let class = if path.contains("warning") {
                " class=\"warning\""
            } else {
                ""
            };
            let _ = writeln!(
                s,
                "<li{class}><code>{}</code>: {}</li>",
                esc(path),
                esc(text)
            );
        }
        s.push_str("</ul>\n");
    }
    if let Some(toml::Value::Table(input)) = summary.get("input") {
        let mut rows = Vec::new();
        flat("", input, None, &mut rows);
        s.push_str("<h2>Inputs</h2>\n");
        s.push_str(&key_value_table(&rows));
    }
    s.push_str("<h2>Summary</h2>\n<pre>");
    s.push_str(&esc(&p.text.join("\n")));
    s.push_str("</pre>\n");
    let mut scalars = Vec::new();
    for (k, v) in summary.iter().filter(|(k, _)| k.as_str() != "input") {
        match v {
            toml::Value::Table(t) => {
                let mut rows = Vec::new();
                flat("", t, unit_of(k).map(|x| x.1), &mut rows);
                let _ = writeln!(s, "<h2>{}</h2>", esc(k));
                s.push_str(&key_value_table(&rows));
                for (inner, x) in t {
                    if let toml::Value::Array(a) = x
                        && a.iter().any(toml::Value::is_table)
                    {
                        let _ = writeln!(s, "<h3>{}.{}</h3>", esc(k), esc(inner));
                        s.push_str(&array_table(a));
                    }
                }
            }
            toml::Value::Array(a) if a.iter().any(toml::Value::is_table) => {
                let _ = writeln!(s, "<h2>{}</h2>", esc(k));
                s.push_str(&array_table(a));
            }
            _ if matches!(k.as_str(), "warnings" | "notes") => {}
            _ => scalars.push([esc(k), cell(v), String::new()]),
        }
    }
    if !scalars.is_empty() {
        s.push_str("<h2>About the run</h2>\n");
        s.push_str(&key_value_table(&scalars));
    }
    let figures: Vec<&(&str, Vec<u8>)> = p
        .files
        .iter()
        .filter(|(n, _)| n.ends_with(".svg"))
        .collect();
    if !figures.is_empty() {
        s.push_str("<h2>Figures</h2>\n");
        for (k, (name, bytes)) in figures.iter().enumerate() {
            // an SVG hevsize drew is UTF-8: checked on the fast path, mended only if not
            let svg = std::str::from_utf8(bytes)
                .map_or_else(|_| String::from_utf8_lossy(bytes), Into::into);
            figure(&mut s, k, name, &svg);
        }
    }
    s.push_str("<h2>Files</h2>\n<ul>\n");
    for (name, bytes) in p.files.iter().filter(|(n, _)| !n.ends_with(".svg")) {
        let _ = writeln!(
            s,
            "<li><a href=\"{n}\">{n}</a> ({} bytes)</li>",
            bytes.len(),
            n = esc(name)
        );
    }
    s.push_str("</ul>\n</body></html>\n");
    s.into_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_prefixed_in_one_pass_as_by_two_replaces() {
        let svg = r##"<svg id="a"><clipPath id="c0"><rect/></clipPath><g clip-path="url(#c0)"><path d="M0 0" id="p"/></g><use href="url(#p)"/></svg>"##;
        let mut one = String::new();
        prefix_ids(&mut one, svg, "f3-");
        let two = svg
            .replace(" id=\"", " id=\"f3-")
            .replace("url(#", "url(#f3-");
        assert_eq!(one, two);
        assert!(one.contains(r#"<clipPath id="f3-c0">"#) && one.contains("url(#f3-c0)"));
        // no pattern, and a pattern at the very end
        for text in ["<svg/>", "", "a url(#", " id=\""] {
            let mut out = String::new();
            prefix_ids(&mut out, text, "f0-");
            assert_eq!(
                out,
                text.replace(" id=\"", " id=\"f0-")
                    .replace("url(#", "url(#f0-")
            );
        }
    }
}
