//! A report tree as TOML text, in time linear in its size.
//!
//! TOML writes a table's values before its sub-tables. The `toml` crate's serialiser keeps a
//! struct's field order by inserting each value that follows a sub-table back into the text
//! written so far, which costs the length of that text per insertion: a summary of thousands
//! of phases, each with its `losses_kwh` table before two more values, took minutes. Putting
//! every table's values before its sub-tables first gives the same text without insertions.

/// Whether `value` is written as a TOML section (`[table]` or `[[array]]`) rather than inline
/// after its key.
fn is_section(value: &toml::Value) -> bool {
    match value {
        toml::Value::Table(_) => true,
        toml::Value::Array(items) => !items.is_empty() && items.iter().all(toml::Value::is_table),
        _ => false,
    }
}

/// Reorders every table of `value`, recursively, so that its values come before its sections,
/// each group in its original order (the order TOML writes them in anyway).
pub fn values_before_sections(value: &mut toml::Value) {
    match value {
        toml::Value::Table(table) => {
            let entries: Vec<(String, toml::Value)> = std::mem::take(table).into_iter().collect();
            let (values, sections): (Vec<_>, Vec<_>) =
                entries.into_iter().partition(|(_, v)| !is_section(v));
            for (key, mut v) in values.into_iter().chain(sections) {
                values_before_sections(&mut v);
                table.insert(key, v);
            }
        }
        toml::Value::Array(items) => items.iter_mut().for_each(values_before_sections),
        _ => {}
    }
}

/// `value` as TOML text: the same text as `toml::to_string` gives, in linear time.
pub fn to_text(mut value: toml::Value) -> String {
    values_before_sections(&mut value);
    toml::to_string(&value).expect("summaries are tables of numbers, strings and arrays")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `n` array elements, each with a sub-table before a value (the shape of a summary's
    /// phases).
    fn phases(n: usize) -> toml::Value {
        let text: String = (0..n)
            .map(|i| format!("[[phases]]\nname = \"p{i}\"\n[phases.losses_kwh]\nengine = {i}.5\n"))
            .collect();
        let mut tree: toml::Value = toml::from_str(&text).unwrap();
        for (i, p) in tree["phases"]
            .as_array_mut()
            .unwrap()
            .iter_mut()
            .enumerate()
        {
            // a value after the sub-table, as `SpanSummary` has them
            p.as_table_mut()
                .unwrap()
                .insert("trace_misses".into(), toml::Value::Integer(i as i64));
        }
        tree
    }

    #[test]
    fn every_table_has_its_values_before_its_sections() {
        let mut tree = phases(3);
        values_before_sections(&mut tree);
        for p in tree["phases"].as_array().unwrap() {
            let keys: Vec<&str> = p.as_table().unwrap().keys().map(String::as_str).collect();
            assert_eq!(keys, ["name", "trace_misses", "losses_kwh"]);
        }
    }

    #[test]
    fn the_text_is_what_toml_writes_unordered() {
        for tree in [
            phases(5),
            toml::from_str("a = []\n[b]\nc = [{ d = 1 }]\n").unwrap(),
        ] {
            assert_eq!(to_text(tree.clone()), toml::to_string(&tree).unwrap());
        }
        let text = to_text(phases(2));
        assert!(
            text.contains("name = \"p1\"\ntrace_misses = 1\n\n[phases.losses_kwh]\nengine = 1.5\n"),
            "{text}"
        );
    }
}
