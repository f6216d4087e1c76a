//! The one CSV helper: serializable rows to CSV bytes, a header from the field names, every
//! number written by the precision policy ([`crate::precision`]).

use serde::Serialize;

use crate::precision::rounded;

/// Rows as CSV bytes; every row must have the same fields (no `None`).
pub fn csv_of<T: Serialize>(rows: &[T]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for (i, row) in rows.iter().enumerate() {
        let toml::Value::Table(fields) = rounded(row) else {
            panic!("a report row is a struct");
        };
        if i == 0 {
            w.write_record(fields.keys()).expect("in-memory CSV");
        }
        w.write_record(fields.values().map(field))
            .expect("every row has the header's fields");
    }
    w.into_inner().expect("in-memory CSV")
}

/// A field of a row as CSV text: numbers in their shortest form, text as it is.
fn field(value: &toml::Value) -> String {
    match value {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(f) => f.to_string(),
        other => other.to_string(),
    }
}
