//! The last check of every report file: no NaN or infinity in it. A non-finite number in a
//! report is a bug of the tool (a quantity divided by zero, a map read outside its range), never
//! a result; it is named, with the file and where in it, so that the run can fail instead.

/// Where a report file holds a non-finite number.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}: {quantity} is {value}, not a finite number")]
pub struct NonFinite {
    pub file: String,
    /// The quantity: a dotted TOML key, a CSV column and row, or an SVG attribute.
    pub quantity: String,
    pub value: String,
}

/// Whether every writer of `file` checks its numbers where it formats them, so that its text
/// need not be scanned: the traces ([`super::trace::TRACE_FILES`]).
pub fn checked_where_formatted(file: &str) -> bool {
    super::trace::TRACE_FILES.contains(&file)
}

/// The first non-finite number in a report file, by its extension (`.toml`, `.csv`, `.svg`;
/// other files are not looked into).
pub fn first_non_finite(file: &str, contents: &[u8]) -> Option<NonFinite> {
    // by the extension first: the page (`report.html`, as large as every figure together) and
    // the marker are not looked into, so not scanned either
    let find: fn(&str) -> Option<(String, String)> = match file.rsplit('.').next() {
        Some("toml") => in_toml,
        Some("csv") => in_csv,
        Some("svg") => in_svg,
        _ => return None,
    };
    if !may_hold_non_finite(contents) {
        return None;
    }
    let (quantity, value) = find(&String::from_utf8_lossy(contents))?;
    Some(NonFinite {
        file: file.to_string(),
        quantity,
        value,
    })
}

/// Whether the bytes may hold a number that is not finite: `nan` or `inf` in any case, or an
/// exponent of three digits or more after a mantissa's digit or point (`1e309` parses as
/// infinity; a colour `#e377c2` has no mantissa). Every text that parses to a non-finite f64
/// has one of these, so a file without any is finite without being parsed (most report files,
/// and a large figure in a fraction of the parse's time).
fn may_hold_non_finite(contents: &[u8]) -> bool {
    contents.iter().enumerate().any(|(k, &b)| {
        let starts = |word: &[u8]| {
            contents
                .get(k..k + word.len())
                .is_some_and(|w| w.eq_ignore_ascii_case(word))
        };
        match b | 0x20 {
            b'n' | b'i' => starts(b"nan") || starts(b"inf"),
            b'e' if k > 0 && (contents[k - 1].is_ascii_digit() || contents[k - 1] == b'.') => {
                let rest = &contents[k + 1..];
                let digits = rest
                    .strip_prefix(b"+")
                    .or(rest.strip_prefix(b"-"))
                    .unwrap_or(rest);
                digits.iter().take(3).filter(|d| d.is_ascii_digit()).count() == 3
            }
            _ => false,
        }
    })
}

/// Whether a text is a number that is not finite (`NaN`, `inf`, `-inf`, as Rust and TOML write
/// them).
fn is_non_finite(token: &str) -> bool {
    token.trim().parse::<f64>().is_ok_and(|v| !v.is_finite())
}

fn in_toml(text: &str) -> Option<(String, String)> {
    fn walk(path: &str, value: &toml::Value) -> Option<(String, String)> {
        match value {
            toml::Value::Float(f) if !f.is_finite() => Some((path.to_string(), f.to_string())),
            toml::Value::Table(t) => t.iter().find_map(|(k, v)| {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                walk(&p, v)
            }),
            toml::Value::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, v)| walk(&format!("{path}[{i}]"), v)),
            _ => None,
        }
    }
    let table: toml::Table = text.parse().ok()?;
    walk("", &toml::Value::Table(table))
}

fn in_csv(text: &str) -> Option<(String, String)> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next()?.split(',').collect();
    lines.enumerate().find_map(|(row, line)| {
        line.split(',').enumerate().find_map(|(col, field)| {
            is_non_finite(field).then(|| {
                let column = header.get(col).copied().unwrap_or("?");
                (
                    format!("column `{column}` in data row {}", row + 1),
                    field.trim().to_string(),
                )
            })
        })
    })
}

fn in_svg(text: &str) -> Option<(String, String)> {
    // Attribute values: `name="v1 v2,v3"`.
    let mut rest = text;
    while let Some(eq) = rest.find("=\"") {
        let name = rest[..eq]
            .rsplit(|c: char| c.is_whitespace() || c == '<')
            .next()
            .unwrap_or("?");
        let value_start = eq + 2;
        let Some(len) = rest[value_start..].find('"') else {
            break;
        };
        let value = &rest[value_start..value_start + len];
        if let Some(token) = value
            .split(|c: char| c.is_whitespace() || c == ',')
            .find(|t| is_non_finite(t))
        {
            return Some((format!("attribute `{name}`"), token.to_string()));
        }
        rest = &rest[value_start + len + 1..];
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finite_reports_pass() {
        assert_eq!(
            first_non_finite("summary.toml", b"a = 1.5\n[b]\nc = [1, 2.0]\n"),
            None
        );
        assert_eq!(
            first_non_finite("t.csv", b"x,name\n1.0,inflow\n-2,nano\n"),
            None
        );
        assert_eq!(
            first_non_finite("f.svg", br#"<svg><text x="1.5">inf</text></svg>"#),
            None
        );
        assert_eq!(first_non_finite("notes.txt", b"NaN"), None);
    }

    #[test]
    fn only_texts_with_nan_or_inf_are_looked_into() {
        assert!(!may_hold_non_finite(b"time_s,soc\n1,0.5\n2,1e30\n"));
        // an exponent's letter without a mantissa before it is no number: a colour
        assert!(!may_hold_non_finite(
            br##"<line stroke="#e377c2" x1="1e2"/>"##
        ));
        assert!(may_hold_non_finite(br##"<line stroke="#1e377c"/>"##));
        assert!(may_hold_non_finite(b"x_kw\n1e309\n"));
        for word in ["nan", "NaN", "-inf", "+Infinity", "INF", "x,iNf"] {
            assert!(may_hold_non_finite(word.as_bytes()), "{word}");
        }
        // every spelling f64 parses as non-finite holds one of the two words or a long
        // exponent
        for token in [
            "nan",
            "NAN",
            "inf",
            "-inf",
            "+inf",
            "infinity",
            "-Infinity",
            "1e309",
            "-2E+400",
            ".5e400",
            "7.E+999",
        ] {
            assert!(!token.parse::<f64>().unwrap().is_finite());
            assert!(may_hold_non_finite(token.as_bytes()), "{token}");
        }
    }

    #[test]
    fn toml_names_the_dotted_key() {
        let e = first_non_finite("summary.toml", b"a = 1\n[wltp]\nco2_g_km = nan\n").unwrap();
        assert_eq!(e.quantity, "wltp.co2_g_km");
        assert_eq!(e.value, "NaN");
        let e = first_non_finite("s.toml", b"[[sweep]]\nr = 1\n[[sweep]]\nr = -inf\n").unwrap();
        assert_eq!(e.quantity, "sweep[1].r");
        assert_eq!(
            e.to_string(),
            "s.toml: sweep[1].r is -inf, not a finite number"
        );
    }

    #[test]
    fn csv_names_the_column_and_row() {
        let e = first_non_finite("trace.csv", b"time_s,soc\n1,0.5\n2,NaN\n").unwrap();
        assert_eq!(e.quantity, "column `soc` in data row 2");
        let e = first_non_finite("trace.csv", b"time_s,soc\n1,inf\n").unwrap();
        assert_eq!(e.value, "inf");
        let e = first_non_finite("t.csv", b"x_kw\n1e309\n").unwrap();
        assert_eq!(e.quantity, "column `x_kw` in data row 1");
    }

    #[test]
    fn svg_names_the_attribute() {
        let e = first_non_finite("f.svg", br#"<svg><circle cx="3" cy="NaN"/></svg>"#).unwrap();
        assert_eq!(e.quantity, "attribute `cy`");
        let e = first_non_finite("f.svg", br#"<polyline points="1,2 inf,3"/>"#).unwrap();
        assert_eq!(e.quantity, "attribute `points`");
    }
}
