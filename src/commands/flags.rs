//! Range checks of the command-line numbers, made once before any work starts, and the bounds
//! that keep a command's work finite.
//!
//! Every number a flag takes has a physical range (a road vehicle's EM, a plug-in battery, a
//! CO2 figure), and every grid or list a bounded size, so that a typo cannot start hours of
//! work or a panic deep in a pipeline.

use hevsize::spec::show;

use super::Failure;

/// The most cells of the `power` recovery map (power steps times base-speed steps). The default
/// grid has 60 x 56 = 3360; eq. 13 costs one pass over the braking points per cell.
pub const MAX_RECOVERY_MAP_CELLS: f64 = 250_000.0;

/// The most points of a list flag (`--validate-kw`, `--sweep`): each is a whole simulation.
pub const MAX_LIST_POINTS: usize = 100;

/// An EM's largest maximum power, kW: well above any light-duty traction machine.
pub const MAX_EM_POWER_KW: f64 = 1000.0;

/// An EM's largest speed, rpm: high-speed traction machines reach about 20 000 rpm.
pub const MAX_EM_SPEED_RPM: f64 = 30_000.0;

/// The largest weighted CO2 a target may name, g/km: about three times a large van's.
pub const MAX_CO2_G_KM: f64 = 1000.0;

/// The largest equivalence factor `--s`: at 100 the ECMS prices electric energy a hundred times
/// above fuel and never uses the EM; the tuners search far below.
pub const MAX_EQUIVALENCE_FACTOR: f64 = 100.0;

/// The refusal of a flag's value.
pub fn refuse(flag: &str, v: f64, valid: &str) -> Failure {
    Failure::Usage(format!("--{flag} {}: must be {valid}", show(v)))
}

/// `v` must lie in `(0, max]`, in `unit`.
pub fn positive_up_to(flag: &str, v: f64, max: f64, unit: &str) -> Result<(), Failure> {
    if v.is_finite() && v > 0.0 && v <= max {
        Ok(())
    } else {
        Err(refuse(flag, v, &format!("in (0, {}] {unit}", show(max))))
    }
}

/// `v` must lie in `[min, max]`, in `unit`.
pub fn between(flag: &str, v: f64, min: f64, max: f64, unit: &str) -> Result<(), Failure> {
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
) -> Result<(), Failure> {
    if values.len() > MAX_LIST_POINTS {
        return Err(Failure::Usage(format!(
            "--{flag}: {} values, at most {MAX_LIST_POINTS} (each is a simulation of its own)",
            values.len()
        )));
    }
    values
        .iter()
        .try_for_each(|&v| between(flag, v, min, max, unit))
}

/// How many values `grid` gives from `min` to `max` in steps of `step` (as a float, so that a
/// tiny step cannot overflow the count).
pub fn grid_len(min: f64, max: f64, step: f64) -> f64 {
    ((max - min) / step + 1e-9).floor() + 1.0
}

/// Values from `min` to `max` (inclusive, within rounding) in steps of `step`.
pub fn grid(min: f64, max: f64, step: f64) -> Vec<f64> {
    let n = grid_len(min, max, step) as usize;
    (0..n).map(|k| min + k as f64 * step).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_counts_its_ends() {
        // 1..60 by 1: 60 values; 500..6000 by 100: 56 values (the default recovery map)
        assert_eq!(grid_len(1.0, 60.0, 1.0), 60.0);
        assert_eq!(grid(500.0, 6000.0, 100.0).len(), 56);
        assert_eq!(grid(500.0, 6000.0, 100.0).last(), Some(&6000.0));
        // a step of 1e-6 kW over 60 kW is 6e7 values: counted, not allocated
        assert!(grid_len(1e-6, 60.0, 1e-6) > MAX_RECOVERY_MAP_CELLS);
    }

    #[test]
    fn ranges_refuse_their_edges_and_non_finite_values() {
        assert!(positive_up_to("x", 0.0, 10.0, "kW").is_err());
        assert!(positive_up_to("x", 10.0, 10.0, "kW").is_ok());
        assert!(positive_up_to("x", f64::INFINITY, 10.0, "kW").is_err());
        assert!(between("x", 0.4, 0.5, 500.0, "kWh").is_err());
        let Err(Failure::Usage(m)) = between("max-kwh", 0.4, 0.5, 500.0, "kWh") else {
            panic!("refused as usage");
        };
        assert_eq!(m, "--max-kwh 0.4: must be in [0.5, 500] kWh");
        assert!(list_between("sweep", &[1.0; MAX_LIST_POINTS + 1], 0.5, 500.0, "kWh").is_err());
    }
}
