//! One vehicle over one cycle as one call (`hevsize simulate`): the conventional vehicle, the
//! hybrid under ECMS, with its `s` given, from the spec's policy, or tuned for charge
//! sustenance (the run every sizing method is built on), or the hybrid under the DP's policy
//! ([`super::dp`]).

use serde::Serialize;

use super::checks::{ParamError, between};
use super::dp::{self, DEFAULT_SOC_POINTS, DpReport, DpRun, DpRunError, MAX_SOC_POINTS};
use crate::control::equivalence::SPolicy;
use crate::cycle::Cycle;
use crate::demand::Demand;
use crate::ems::dp::{BYTES_PER_NODE, MAX_TABLE_BYTES, MIN_SOC_POINTS, table_bytes};
use crate::ems::ecms::{Ecms, EcmsManager};
use crate::quote::format_number;
use crate::sim::{Options, Run, TraceMiss, simulate, simulate_conventional};
use crate::vehicle::Vehicle;
use crate::wltp::charge_sustaining::{CsCheck, TuneError, balance_fraction};
use crate::wltp::sustain::sustain;
use crate::wltp::sustain::sustaining_policy;

/// The largest equivalence factor `--s`: at 100 the ECMS prices electric energy a hundred times
/// above fuel and never uses the EM; the tuners search far below.
pub const MAX_EQUIVALENCE_FACTOR: f64 = 100.0;

/// What a simulation is asked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulateParams {
    /// The conventional vehicle (no EM, no battery mass) instead of the hybrid under ECMS.
    pub ice_only: bool,
    /// The hybrid under the DP's policy instead of the ECMS.
    pub dp: bool,
    /// A constant `s` instead of the spec's policy.
    pub s: Option<f64>,
    /// Tune the sustaining `s` for charge sustenance (the default without `s` for a policy
    /// that does not deplete by hysteresis).
    pub tune_cs: bool,
    /// The SoC at the start instead of the spec's.
    pub soc_init: Option<f64>,
    pub allow_misses: bool,
    /// The DP's SoC grid points instead of [`DEFAULT_SOC_POINTS`].
    pub soc_points: Option<usize>,
    /// The DP on its whole SoC bands, without tubes (`ems::dp`).
    pub dp_whole_band: bool,
}

/// The DP's cost-to-go table of `steps` steps on `soc_points` points within
/// [`MAX_TABLE_BYTES`], refused before anything is allocated.
fn dp_fits(steps: usize, soc_points: usize) -> Result<(), ParamError> {
    let bytes = table_bytes(steps, soc_points);
    if bytes <= MAX_TABLE_BYTES as f64 {
        return Ok(());
    }
    let nodes = MAX_TABLE_BYTES / BYTES_PER_NODE;
    let mib = |b: f64| b / f64::from(1u32 << 20);
    Err(ParamError(format!(
        "--ems dp on a cycle of {steps} steps with --soc-points {soc_points} needs a cost-to-go table of {bytes:.0} bytes ({steps} steps x {soc_points} points x {BYTES_PER_NODE} bytes, {:.1} MiB), above the DP's limit of {MAX_TABLE_BYTES} bytes ({:.0} MiB): give at most --soc-points {} on this cycle, or a cycle of at most {} steps at {soc_points} points",
        mib(bytes),
        mib(MAX_TABLE_BYTES as f64),
        nodes / steps.max(1),
        nodes / soc_points,
    )))
}

impl SimulateParams {
    /// The options that apply to the manager, the SoC in the battery's window, `s` in range.
    pub fn check(&self, vehicle: &Vehicle, cycle: &Cycle) -> Result<(), ParamError> {
        let battery = &vehicle.drive.battery;
        if self.ice_only && (self.s.is_some() || self.tune_cs || self.soc_init.is_some()) {
            return Err(ParamError(
                "--s, --tune-cs and --soc-init apply to --ems ecms only".into(),
            ));
        }
        if self.dp && (self.s.is_some() || self.tune_cs || self.allow_misses) {
            return Err(ParamError(
                "--s, --tune-cs and --allow-misses do not apply to --ems dp (the DP chooses every split, ending at the start SoC; its ECMS reference is tuned for charge sustaining)".into(),
            ));
        }
        if !self.dp && self.soc_points.is_some() {
            return Err(ParamError("--soc-points applies to --ems dp only".into()));
        }
        if !self.dp && self.dp_whole_band {
            return Err(ParamError(
                "--dp-whole-band applies to --ems dp only".into(),
            ));
        }
        let soc_points = self.soc_points.unwrap_or(DEFAULT_SOC_POINTS) as f64;
        let (min, max) = (MIN_SOC_POINTS as f64, MAX_SOC_POINTS as f64);
        between("soc-points", soc_points, min, max, "(SoC grid points)")?;
        if self.dp {
            dp_fits(cycle.steps(), soc_points as usize)?;
        }
        let soc = self.soc_init.unwrap_or(vehicle.drive.soc_initial);
        if !(soc >= battery.soc_min && soc <= battery.soc_max) {
            return Err(ParamError(format!(
                "--soc-init {} is outside the battery's SoC window [{}, {}]",
                format_number(soc),
                format_number(battery.soc_min),
                format_number(battery.soc_max)
            )));
        }
        if let Some(s) = self.s {
            let what = "(an equivalence factor)";
            between("s", s, 0.0, MAX_EQUIVALENCE_FACTOR, what)?;
        }
        Ok(())
    }
}

/// Why a simulation stopped.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    #[error(transparent)]
    Miss(#[from] TraceMiss),
    #[error(transparent)]
    Tune(#[from] TuneError),
    #[error(transparent)]
    Dp(#[from] DpRunError),
    #[error(
        "S_mid has no effect on this run: the SoC stays above soc_max_1 ({soc_max_1}) where S_low acts; tune charge sustenance from the sustaining level, e.g. --soc-init {soc_max_1}"
    )]
    SMidHasNoEffect { soc_max_1: f64 },
}

/// The simulation's inputs as it ran.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulateInput {
    pub ems: &'static str,
    pub s_policy: &'static str,
    pub battery_mass_kg: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimResult {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub soc_initial: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub soc_final: Option<f64>,
    /// The equivalence factor every step ran at, when the run held one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s: Option<f64>,
    /// The lowest and the highest equivalence factor the steps ran at, when it varied.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s_range: Option<[f64; 2]>,
    /// The policy's sustaining factor (the tuned one with `--tune-cs`): S_mid of a
    /// hysteresis policy, which a run that never reaches its band does not use.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s_sustaining: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s_tuner_evaluations: Option<usize>,
    pub cycle_energy_kwh: f64,
}

/// What a simulation found; the run (with its trace) is not serialized.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Simulation {
    /// Serialized by the caller, with what it knows of the input files.
    #[serde(skip)]
    pub input: SimulateInput,
    pub result: SimResult,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub charge_sustaining: Option<CsCheck>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dp: Option<DpReport>,
    /// Whether `s` was tuned for charge sustenance (asked, or the default).
    #[serde(skip)]
    pub tuned: bool,
    #[serde(skip)]
    pub run: Run,
    /// The DP's ECMS reference run, trace kept (`--ems dp`, where its tuner found an `s`).
    #[serde(skip)]
    pub ecms_reference: Option<Run>,
}

/// Runs `vehicle` over `cycle` as `params` ask (checked with [`SimulateParams::check`]).
pub fn run(
    vehicle: &Vehicle,
    cycle: &Cycle,
    params: &SimulateParams,
) -> Result<Simulation, SimulateError> {
    let drive = &vehicle.drive;
    let (ice_only, dp) = (params.ice_only, params.dp);
    let soc = params.soc_init.unwrap_or(drive.soc_initial);
    let battery_mass_kg = if ice_only {
        0.0
    } else {
        drive.battery.mass_kg()
    };
    let demand = Demand::new(vehicle, cycle, battery_mass_kg);
    let phases = cycle.phases.len();
    let options = Options {
        allow_misses: params.allow_misses,
        keep_trace: true,
    };
    let mut policy = params.s.map(SPolicy::Constant).unwrap_or(drive.ecms.policy);
    // Every run starts in the level of the spec's policy at `soc`, also under the sustaining
    // policy that may replace it below.
    let start_level = policy.initial_level(soc);
    let run_with = |p: SPolicy, options: Options| {
        if ice_only {
            return simulate_conventional(vehicle, &demand, phases, soc, options);
        }
        let mut ecms = EcmsManager::new(Ecms::of(vehicle), p, soc);
        ecms.level = start_level;
        simulate(vehicle, &demand, phases, ecms, soc, options).map(|(run, _)| run)
    };
    let mut evaluations = None;
    // Without a fixed `s`, a vehicle that does not deplete by hysteresis is tuned for charge
    // sustaining: its spec's s is only a starting value.
    let tune_cs = !ice_only
        && !dp
        && (params.tune_cs || (params.s.is_none() && !matches!(policy, SPolicy::Hysteresis(_))));
    // A charge-sustaining run holds the start SoC: under the adaptive policy when the spec gives
    // its gains (a hysteresis policy keeps its S_mid tuning without).
    if tune_cs && drive.ecms.adaptive_gains.is_some() {
        policy = sustaining_policy(&drive.ecms, soc, policy.sustaining_s());
    }
    if dp {
        let soc_points = params.soc_points.unwrap_or(DEFAULT_SOC_POINTS);
        let DpRun {
            run,
            report,
            ecms_run,
        } = dp::run(
            vehicle,
            &demand,
            cycle,
            soc,
            options,
            (soc_points, params.dp_whole_band),
        )?;
        return Ok(Simulation {
            input: SimulateInput {
                ems: "dp",
                s_policy: "none",
                battery_mass_kg,
            },
            result: SimResult {
                soc_initial: Some(soc),
                soc_final: Some(run.soc_end),
                s: None,
                s_range: None,
                s_sustaining: None,
                s_tuner_evaluations: None,
                cycle_energy_kwh: demand.cycle_energy_j() / 3.6e6,
            },
            charge_sustaining: Some(CsCheck::of_run(&run, &demand, cycle)),
            dp: Some(report),
            tuned: false,
            run,
            ecms_reference: ecms_run,
        });
    }
    // The tuner's best run is the run of the tuned manager (it starts as a fresh one at the
    // start level), so its passes keep their traces and that run is the report's.
    let mut tuned_run = None;
    if tune_cs {
        let mut start = EcmsManager::new(Ecms::of(vehicle), policy, soc);
        start.level = start_level;
        let tuned = sustain(&start, balance_fraction(cycle), |ecms| {
            simulate(vehicle, &demand, phases, ecms, soc, options).map(|(run, _)| run)
        })
        .map_err(|e| match (e, policy) {
            (
                TuneError::NotBracketed {
                    change_at_min_wh: a,
                    change_at_max_wh: b,
                    ..
                },
                SPolicy::Hysteresis(h),
            ) if a == b => SimulateError::SMidHasNoEffect {
                soc_max_1: h.soc_max_1,
            },
            (other, _) => other.into(),
        })?;
        policy = tuned.manager.policy;
        evaluations = Some(tuned.evaluations);
        tuned_run = Some(tuned.run);
    }
    let run = match tuned_run {
        Some(run) => run,
        None => run_with(policy, options)?,
    };
    Ok(Simulation {
        input: SimulateInput {
            ems: if ice_only { "ice-only" } else { "ecms" },
            s_policy: if ice_only { "none" } else { policy.name() },
            battery_mass_kg,
        },
        result: SimResult {
            soc_initial: (!ice_only).then_some(soc),
            soc_final: (!ice_only).then_some(run.soc_end),
            s: run.s_range.filter(|(lo, hi)| lo == hi).map(|(lo, _)| lo),
            s_range: run
                .s_range
                .filter(|(lo, hi)| lo != hi)
                .map(|(lo, hi)| [lo, hi]),
            s_sustaining: (!ice_only).then_some(policy.sustaining_s()),
            s_tuner_evaluations: evaluations,
            cycle_energy_kwh: demand.cycle_energy_j() / 3.6e6,
        },
        charge_sustaining: (!ice_only).then(|| CsCheck::of_run(&run, &demand, cycle)),
        dp: None,
        tuned: tune_cs,
        run,
        ecms_reference: None,
    })
}
