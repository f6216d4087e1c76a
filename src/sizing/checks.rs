//! Range checks of a pipeline's parameters, made once when its params are built, before any
//! work starts. The messages name the command-line flags, the user's words for the parameters.

use crate::spec::show;

/// A parameter out of its range (exit 2, invalid input).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ParamError(pub String);

/// The most points of a list parameter (`--validate-kw`, `--sweep`): each is a whole simulation.
pub const MAX_LIST_POINTS: usize = 100;

/// The largest weighted CO2 a target may name, g/km: about three times a large van's.
pub const MAX_CO2_G_KM: f64 = 1000.0;

/// The refusal of a flag's value.
pub fn refuse(flag: &str, v: f64, valid: &str) -> ParamError {
    ParamError(format!("--{flag} {}: must be {valid}", show(v)))
}

/// `v` must lie in `(0, max]`, in `unit`.
pub fn positive_up_to(flag: &str, v: f64, max: f64, unit: &str) -> Result<(), ParamError> {
    if v.is_finite() && v > 0.0 && v <= max {
        Ok(())
    } else {
        Err(refuse(flag, v, &format!("in (0, {}] {unit}", show(max))))
    }
}

/// `v` must lie in `[min, max]`, in `unit`.
pub fn between(flag: &str, v: f64, min: f64, max: f64, unit: &str) -> Result<(), ParamError> {
    if v.is_finite() && v >= min && v <= max {
        Ok(())
    } else {
        Err(refuse(
            flag,
            v,
            &format!("in [{}, {}] {unit}", show(min), show(max)),
        ))
    }
}

/// A list flag: at most [`MAX_LIST_POINTS`] values, each in `[min, max]`.
pub fn list_between(
    flag: &str,
    values: &[f64],
    min: f64,
    max: f64,
    unit: &str,
) -> Result<(), ParamError> {
    if values.len() > MAX_LIST_POINTS {
        return Err(ParamError(format!(
            "--{flag}: {} values, at most {MAX_LIST_POINTS} (each is a simulation of its own)",
            values.len()
        )));
    }
    values
        .iter()
        .try_for_each(|&v| between(flag, v, min, max, unit))
}
