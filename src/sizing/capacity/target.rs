//! The capacity for a CO2 target (paper eq. 4 and 5): the one-shot estimate from a tentative
//! capacity's test, the verification runs repeating eq. 5 until within 1 g/km, and the pack of
//! whole strings that meets the target.

use serde::Serialize;

use super::{CapacityError, CapacityRow, Tests, battery_for_capacity};
use crate::powertrain::battery::Battery;
use crate::wltp::cd_cs::CdCsTest;
use crate::wltp::ovc::{target_capacity_kwh, target_utility_factor};
use crate::wltp::utility_factor::UtilityFactor;

/// The one-shot estimate of eq. 4 and 5 from a tentative capacity's result.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    pub capacity_tentative_kwh: f64,
    pub co2_result_g_km: f64,
    pub utility_factor_result: f64,
    pub r_cda_result_km: f64,
    pub utility_factor_target: f64,
    pub r_cda_target_km: f64,
    pub capacity_target_kwh: f64,
}

/// One verification run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Iteration {
    pub capacity_kwh: f64,
    pub co2_weighted_g_km: f64,
    pub r_cda_km: f64,
    pub utility_factor_r_cda: f64,
}

/// The capacity sized for a CO2 target.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetSizing {
    pub estimate: Estimate,
    pub iterations: Vec<Iteration>,
    pub row: CapacityRow,
    pub test: CdCsTest,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TargetError {
    #[error(transparent)]
    Capacity(#[from] CapacityError),
    #[error(
        "a weighted CO2 of {target_g_km} g/km is out of reach: the largest allowed capacity, {max_kwh} kWh, gives {best_g_km:.1} g/km at best"
    )]
    Unreachable {
        target_g_km: f64,
        max_kwh: f64,
        best_g_km: f64,
    },
    #[error(
        "a weighted CO2 of {target_g_km} g/km needs no plug-in battery: eq. 4 gives phi_Tar <= 0 for any target at or above M_Res / (1 - phi_Res) = {limit_g_km:.1} g/km (charge sustaining: {co2_cs_g_km:.1} g/km); choose a lower target"
    )]
    AboveChargeSustaining {
        target_g_km: f64,
        limit_g_km: f64,
        co2_cs_g_km: f64,
    },
    #[error(
        "the CD+CS test of a {capacity_kwh:.2} kWh battery gives no charge-depleting range (R_CDA = {r_cda_km:.2} km by eq. 3, at {co2_weighted_g_km:.2} g/km weighted): the battery does not deplete over the test, from battery.soc_initial to its charge-sustaining level, so eq. 5 has no range to scale; a plug-in starts full (soc_initial near soc_max), and a hybrid without a charge inlet is sized with `hevsize power`"
    )]
    NoDepletion {
        capacity_kwh: f64,
        r_cda_km: f64,
        co2_weighted_g_km: f64,
    },
    #[error(
        "the capacity for {target_g_km} g/km did not settle within 1 g/km in {iterations} iterations (last {last_kwh:.2} kWh at {last_g_km:.2} g/km)"
    )]
    NoConvergence {
        target_g_km: f64,
        iterations: usize,
        last_kwh: f64,
        last_g_km: f64,
    },
}

/// Eq. 4 then the inverse of the curve `uf` then eq. 5: `(phi_Tar, R_CDA,Tar, E_Tar)` for a
/// result, with E_Tar kept within `[MIN_CAPACITY_KWH, max_kwh]`.
fn next_capacity(
    uf: &UtilityFactor,
    capacity_kwh: f64,
    row: &CapacityRow,
    target_g_km: f64,
    max_kwh: f64,
) -> Result<(f64, f64, f64), TargetError> {
    if row.r_cda_km <= 0.0 {
        return Err(TargetError::NoDepletion {
            capacity_kwh,
            r_cda_km: row.r_cda_km,
            co2_weighted_g_km: row.co2_weighted_g_km,
        });
    }
    let phi_tar =
        target_utility_factor(row.utility_factor_r_cda, row.co2_weighted_g_km, target_g_km);
    if phi_tar <= 0.0 {
        return Err(TargetError::AboveChargeSustaining {
            target_g_km,
            limit_g_km: row.co2_weighted_g_km / (1.0 - row.utility_factor_r_cda),
            co2_cs_g_km: row.co2_cs_g_km,
        });
    }
    // Beyond the UF curve's end (d_n): the largest capacity, checked by the caller.
    let Some(r_tar) = uf.distance_for_km(phi_tar) else {
        return Ok((phi_tar, uf.max_distance_km(), max_kwh));
    };
    let e_tar =
        target_capacity_kwh(r_tar, row.r_cda_km, capacity_kwh).clamp(MIN_CAPACITY_KWH, max_kwh);
    Ok((phi_tar, r_tar, e_tar))
}

/// The smallest capacity the target sizing tries (and the sweep takes), kWh.
pub const MIN_CAPACITY_KWH: f64 = 0.5;

/// The largest capacity the pipeline takes, kWh: a plug-in pack of five tonnes or so.
pub const MAX_CAPACITY_KWH: f64 = 500.0;

const MAX_ITERATIONS: usize = 12;

/// The one-shot estimate of eq. 4 and 5 under the curve `uf` from the test of
/// `tentative_kwh`, with that test's row.
pub fn estimate(
    tests: &mut Tests,
    uf: &UtilityFactor,
    tentative_kwh: f64,
    target_g_km: f64,
    max_kwh: f64,
) -> Result<(Estimate, CapacityRow), TargetError> {
    let first = tests.row(tentative_kwh, uf)?;
    let (phi_tar, r_tar, e_tar) = next_capacity(uf, tentative_kwh, &first, target_g_km, max_kwh)?;
    let estimate = Estimate {
        capacity_tentative_kwh: tentative_kwh,
        co2_result_g_km: first.co2_weighted_g_km,
        utility_factor_result: first.utility_factor_r_cda,
        r_cda_result_km: first.r_cda_km,
        utility_factor_target: phi_tar,
        r_cda_target_km: r_tar,
        capacity_target_kwh: e_tar,
    };
    Ok((estimate, first))
}

/// Sizes the capacity for `target_g_km` under the curve `uf` from `tentative_kwh`, never above
/// `max_kwh`, on the tests of `tests`.
pub fn size_for_target(
    tests: &mut Tests,
    uf: &UtilityFactor,
    tentative_kwh: f64,
    target_g_km: f64,
    max_kwh: f64,
) -> Result<TargetSizing, TargetError> {
    let (estimate, first) = estimate(tests, uf, tentative_kwh, target_g_km, max_kwh)?;
    let e_tar = estimate.capacity_target_kwh;
    let unreachable = |best_g_km: f64| TargetError::Unreachable {
        target_g_km,
        max_kwh,
        best_g_km,
    };
    let iteration = |row: &CapacityRow| Iteration {
        capacity_kwh: row.capacity_kwh,
        co2_weighted_g_km: row.co2_weighted_g_km,
        r_cda_km: row.r_cda_km,
        utility_factor_r_cda: row.utility_factor_r_cda,
    };
    let mut iterations = vec![iteration(&first)];
    if (first.co2_weighted_g_km - target_g_km).abs() <= 1.0 {
        return verify_pack(
            tests,
            uf,
            tentative_kwh,
            target_g_km,
            max_kwh,
            estimate,
            iterations,
        );
    }
    let mut e = e_tar;
    for _ in 0..MAX_ITERATIONS {
        let row = tests.row(e, uf)?;
        iterations.push(iteration(&row));
        if (row.co2_weighted_g_km - target_g_km).abs() <= 1.0 {
            return verify_pack(tests, uf, e, target_g_km, max_kwh, estimate, iterations);
        }
        if e >= max_kwh && row.co2_weighted_g_km > target_g_km {
            return Err(unreachable(row.co2_weighted_g_km));
        }
        e = next_capacity(uf, e, &row, target_g_km, max_kwh)?.2;
    }
    let last = iterations.last().expect("at least one iteration");
    Err(TargetError::NoConvergence {
        target_g_km,
        iterations: iterations.len(),
        last_kwh: last.capacity_kwh,
        last_g_km: last.co2_weighted_g_km,
    })
}

/// The capacity of the pack of whole parallel strings of `base`'s cells that holds at least
/// `capacity_kwh` at `base`'s pack voltage (as [`crate::sizing::pack::design_pack`] builds it).
pub fn whole_strings_kwh(base: &Battery, capacity_kwh: f64) -> f64 {
    let strings = battery_for_capacity(base, capacity_kwh).cells_in_parallel;
    let whole = (strings - 1e-9).ceil().max(1.0);
    base.with_parallel(whole).nominal_energy_wh() / 1e3
}

/// The pack for a capacity that meets the target within 1 g/km: the whole-string pack that holds
/// `capacity_kwh`, run through the test itself, with strings added while its weighted CO2 is
/// above the target (the pack must meet it), never above `max_kwh`. Its run is the last
/// iteration, and its row and test are the sizing's: the summary reports the pack it designs.
fn verify_pack(
    tests: &mut Tests,
    uf: &UtilityFactor,
    capacity_kwh: f64,
    target_g_km: f64,
    max_kwh: f64,
    estimate: Estimate,
    mut iterations: Vec<Iteration>,
) -> Result<TargetSizing, TargetError> {
    let base = tests.vehicle.drive.battery.clone();
    let string_kwh = base.with_parallel(1.0).nominal_energy_wh() / 1e3;
    let mut e = whole_strings_kwh(&base, capacity_kwh);
    loop {
        let row = tests.row(e, uf)?;
        iterations.push(Iteration {
            capacity_kwh: row.capacity_kwh,
            co2_weighted_g_km: row.co2_weighted_g_km,
            r_cda_km: row.r_cda_km,
            utility_factor_r_cda: row.utility_factor_r_cda,
        });
        if row.co2_weighted_g_km <= target_g_km {
            return Ok(TargetSizing {
                estimate,
                iterations,
                test: tests.test(e, uf)?,
                row,
            });
        }
        if e + string_kwh > max_kwh || iterations.len() > 2 * MAX_ITERATIONS {
            return Err(TargetError::Unreachable {
                target_g_km,
                max_kwh,
                best_g_km: row.co2_weighted_g_km,
            });
        }
        e = whole_strings_kwh(&base, e + string_kwh);
    }
}
