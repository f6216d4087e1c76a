//! `--ems dp` as one call: the DP's least-fuel charge-sustaining policy ([`crate::ems::dp`])
//! replayed through the plant, beside the tuned charge-sustaining ECMS from the same SoC (the
//! run `power` validates with), and the gap between the two.

use serde::Serialize;

use crate::cycle::Cycle;
use crate::demand::Demand;
use crate::ems::dp::{DEFAULT_BAND_WH, Dp, DpError, DpSettings};
use crate::ems::replay::ReplayManager;
use crate::sim::{Options, Run, TraceMiss, simulate};
use crate::vehicle::Vehicle;
use crate::wltp::charge_sustaining::{CsCheck, TuneError};
use crate::wltp::sustain::{charge_sustaining_run, sustaining_policy};

/// The SoC grid points of `--soc-points` unless given.
pub const DEFAULT_SOC_POINTS: usize = 401;

/// The largest SoC grid of `--soc-points` (the DP keeps a cost-to-go per step and point).
pub const MAX_SOC_POINTS: usize = 4001;

/// Why the DP run stopped.
#[derive(Debug, thiserror::Error)]
pub enum DpRunError {
    #[error(transparent)]
    Miss(#[from] TraceMiss),
    /// The DP found no policy, or its policy does not sustain charge.
    #[error("{0}")]
    Infeasible(String),
}

/// The DP's figures beside the replay's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DpReport {
    pub soc_points: usize,
    /// Whether every pass covered its whole SoC band (`--dp-whole-band`), not a tube.
    pub whole_band: bool,
    /// The SoC band the grid spans (the window, or a part of it about the start SoC).
    pub band_soc_min: f64,
    pub band_soc_max: f64,
    /// How often the band was doubled because the trajectory reached its edge.
    pub band_widenings: usize,
    pub soc_grid_spacing: f64,
    /// The half-width of the tube about the medium pass's trajectory that the fine grid
    /// covered, SoC, and how often it was doubled because the trajectory came near its edge.
    pub tube_soc_half_width: f64,
    pub tube_widenings: usize,
    pub trajectory_soc_min: f64,
    pub trajectory_soc_max: f64,
    /// The least end SoC the DP was given: the start SoC.
    pub end_soc_min: f64,
    /// The replay's fuel, g (the figure the summary's totals hold).
    pub fuel_g: f64,
    /// The DP's own estimate (its cost-to-go at the start SoC), g.
    pub predicted_fuel_g: f64,
    /// predicted_fuel_g / fuel_g - 1: the interpolation's effect.
    pub prediction_difference: f64,
    /// The DP's fuel when it may end as low as the tuned ECMS ends (its `fuel_g` where the
    /// ECMS ends at or above the start SoC), g.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fuel_at_ecms_end_soc_g: Option<f64>,
    /// The tuned charge-sustaining ECMS's fuel / fuel_at_ecms_end_soc_g - 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ecms_gap: Option<f64>,
    /// Why the ECMS reference did not run (its tuner found no sustaining s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ecms_error: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ecms: Option<EcmsReference>,
}

/// The tuned charge-sustaining ECMS on the same vehicle, cycle and start SoC.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EcmsReference {
    pub s_policy: &'static str,
    pub s: f64,
    pub s_tuner_evaluations: usize,
    pub fuel_g: f64,
    pub fuel_l_100km: f64,
    pub soc_final: f64,
    pub charge_sustaining: CsCheck,
}

/// The DP's run (its policy replayed through the plant), its report, and the tuned ECMS's run
/// (trace kept, for the SoC figure) where its tuner found a sustaining `s`.
#[derive(Debug, Clone, PartialEq)]
pub struct DpRun {
    pub run: Run,
    pub report: DpReport,
    pub ecms_run: Option<Run>,
}

/// Solves the DP on `soc_points` SoC points from `soc`, replays it and runs the reference.
pub fn run(
    vehicle: &Vehicle,
    demand: &Demand,
    cycle: &Cycle,
    soc: f64,
    options: Options,
    (soc_points, whole_band): (usize, bool),
) -> Result<DpRun, DpRunError> {
    let phases = cycle.phases.len();
    let settings = |end_soc_min: f64| DpSettings {
        soc_points,
        band_wh: DEFAULT_BAND_WH,
        end_soc_min,
    };
    let infeasible = |e: DpError| DpRunError::Infeasible(e.to_string());
    let dp = Dp::new(vehicle, demand);
    // The DP beside its reference, the tuned charge-sustaining ECMS from the same SoC (as
    // `power` validates): independent runs, on two threads.
    let (solved, tuned) = rayon::join(
        || {
            if whole_band {
                dp.solve_whole_band(soc, settings(soc))
            } else {
                dp.solve(soc, settings(soc))
            }
        },
        || charge_sustaining_run(vehicle, cycle, demand, soc, true),
    );
    let solution = solved.map_err(infeasible)?;
    let replay = ReplayManager {
        splits: &solution.splits,
    };
    let (run, _) = simulate(vehicle, demand, phases, replay, soc, options)?;
    let check = CsCheck::of_run(&run, demand, cycle);
    if !check.balanced {
        return Err(DpRunError::Infeasible(format!(
            "the DP's policy does not sustain charge: it ends at SoC {:.4} from {:.4}, a battery energy change of {:.1} Wh, above the {:.1} % of the fuel energy the balance criterion allows",
            run.soc_end,
            soc,
            check.ress_energy_change_wh,
            100.0 * check.balance_limit
        )));
    }
    let fuel_g = run.totals.fuel_g;
    let (ecms, ecms_error, ecms_run) = match tuned {
        Ok(t) => {
            let ecms_run = t.run;
            let fuel = &vehicle.engine.fuel;
            let policy = sustaining_policy(&vehicle.drive.ecms, soc, t.s);
            let reference = EcmsReference {
                s_policy: policy.name(),
                s: t.s,
                s_tuner_evaluations: t.evaluations,
                fuel_g: ecms_run.totals.fuel_g,
                fuel_l_100km: fuel
                    .l_per_100km(ecms_run.totals.fuel_g, ecms_run.totals.distance_m / 1e3),
                soc_final: ecms_run.soc_end,
                charge_sustaining: CsCheck::of_run(&ecms_run, demand, cycle),
            };
            (Some(reference), None, Some(ecms_run))
        }
        Err(TuneError::Miss(m)) => return Err(m.into()),
        Err(e) => (None, Some(e.to_string()), None),
    };
    // The gap at equal footing: where the ECMS ends below the start SoC (within the balance
    // allowance), against the DP allowed to end as low.
    let fuel_at_ecms_end_g = match &ecms {
        Some(e) if e.soc_final < soc => Some(
            if whole_band {
                dp.solve_whole_band(soc, settings(e.soc_final))
            } else {
                dp.solve_near(soc, settings(e.soc_final), &solution)
            }
            .map_err(infeasible)?
            .fuel_g,
        ),
        Some(_) => Some(fuel_g),
        None => None,
    };
    let report = DpReport {
        soc_points,
        whole_band,
        band_soc_min: solution.band.0,
        band_soc_max: solution.band.1,
        band_widenings: solution.widenings,
        soc_grid_spacing: solution.soc_spacing,
        tube_soc_half_width: solution.tube_half_width,
        tube_widenings: solution.tube_widenings,
        trajectory_soc_min: solution.soc_range.0,
        trajectory_soc_max: solution.soc_range.1,
        end_soc_min: soc,
        fuel_g,
        predicted_fuel_g: solution.predicted_fuel_g,
        prediction_difference: solution.predicted_fuel_g / fuel_g - 1.0,
        fuel_at_ecms_end_soc_g: fuel_at_ecms_end_g,
        ecms_gap: ecms
            .as_ref()
            .zip(fuel_at_ecms_end_g)
            .map(|(e, f)| e.fuel_g / f - 1.0),
        ecms_error,
        ecms,
    };
    Ok(DpRun {
        run,
        report,
        ecms_run,
    })
}
