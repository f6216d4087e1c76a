//! The one CSV helper: serializable rows to CSV bytes, a header from the field names.

use serde::Serialize;

/// Rows as CSV bytes.
pub fn csv_of<T: Serialize>(rows: &[T]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).expect("in-memory CSV");
    }
    w.into_inner().expect("in-memory CSV")
}
