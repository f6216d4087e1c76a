//! Reports: summaries (TOML and JSON), CSV tables and the out dir that holds them
//! ([`out_dir`]: written aside, swapped into place whole, never a directory hevsize did not
//! write).

pub mod capacity;
pub mod csv;
pub mod cycle_info;
pub mod energy_flow;
pub mod finite;
pub mod maps;
pub mod out_dir;
pub mod plot;
pub mod power;
pub mod precision;
pub mod render;
pub mod simulate;
pub mod summary;
pub mod sweep;
pub mod toml_text;
pub mod trace;
pub mod validate;

pub use out_dir::{Committed, MARKER, OutDir, ReportError, WriteError};

/// FNV-1a, 64 bit ([`crate::digest`]): a stable fingerprint of an input file for the summaries.
pub fn fingerprint(bytes: &[u8]) -> String {
    format!("fnv1a64:{}", crate::digest::fnv1a64_hex(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_known_values() {
        // published FNV-1a 64 test vectors
        assert_eq!(fingerprint(b""), "fnv1a64:cbf29ce484222325");
        assert_eq!(fingerprint(b"a"), "fnv1a64:af63dc4c8601ec8c");
    }
}
