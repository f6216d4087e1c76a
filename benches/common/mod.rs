//! What the benches share.

use std::path::PathBuf;

/// The repository root, read when the bench runs: cargo sets `CARGO_MANIFEST_DIR` for it, so
/// that a checkout moved after its build, its `target/` reused, still finds its files. The
/// path the bench was built in serves only when the variable is absent.
pub fn repo_root() -> PathBuf {
    std::env::var_os("CARGO_MANIFEST_DIR")
        .map_or_else(|| env!("CARGO_MANIFEST_DIR").into(), PathBuf::from)
}
