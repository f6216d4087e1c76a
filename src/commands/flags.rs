//! The bounds of the flags that have no pipeline params of their own yet (`simulate`); the
//! pipelines' range checks live in the library ([`hevsize::sizing::checks`]).

use hevsize::sizing::checks;

use super::Failure;

/// The largest equivalence factor `--s`: at 100 the ECMS prices electric energy a hundred times
/// above fuel and never uses the EM; the tuners search far below.
pub const MAX_EQUIVALENCE_FACTOR: f64 = 100.0;

/// `v` must lie in `[min, max]`, in `unit` ([`checks::between`]).
pub fn between(flag: &str, v: f64, min: f64, max: f64, unit: &str) -> Result<(), Failure> {
    Ok(checks::between(flag, v, min, max, unit)?)
}
