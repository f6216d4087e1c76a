//! One vehicle over one cycle as one call (`hevsize simulate`): the conventional vehicle or the
//! hybrid under ECMS, with its `s` given, from the spec's policy, or tuned for charge
//! sustenance (the run every sizing method is built on).

use serde::Serialize;

use super::checks::{ParamError, between};
use crate::cycle::Cycle;
use crate::demand::Demand;
use crate::ems::equivalence::SPolicy;
use crate::sim::{Manager, Options, Run, Start, TraceMiss, simulate};
use crate::vehicle::Vehicle;
use crate::wltp::charge_sustaining::{CsCheck, TuneError, balance_fraction, tune_s};

/// The largest equivalence factor `--s`: at 100 the ECMS prices electric energy a hundred times
/// above fuel and never uses the EM; the tuners search far below.
pub const MAX_EQUIVALENCE_FACTOR: f64 = 100.0;

/// What a simulation is asked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulateParams {
    /// The conventional vehicle (no EM, no battery mass) instead of the hybrid under ECMS.
    pub ice_only: bool,
    /// A constant `s` instead of the spec's policy.
    pub s: Option<f64>,
    /// Tune the sustaining `s` for charge sustenance.
    pub tune_cs: bool,
    /// The SoC at the start instead of the spec's.
    pub soc_init: Option<f64>,
    pub allow_misses: bool,
}

impl SimulateParams {
    /// The options that apply to the manager, the SoC in the battery's window, `s` in range.
    pub fn check(&self, vehicle: &Vehicle) -> Result<(), ParamError> {
        let battery = &vehicle.drive.battery;
        if self.ice_only && (self.s.is_some() || self.tune_cs || self.soc_init.is_some()) {
            return Err(ParamError(
                "--s, --tune-cs and --soc-init apply to --ems ecms only".into(),
            ));
        }
        let soc = self.soc_init.unwrap_or(vehicle.drive.soc_initial);
        if !(soc >= battery.soc_min && soc <= battery.soc_max) {
            return Err(ParamError(format!(
                "--soc-init {soc} is outside the battery's SoC window [{}, {}]",
                battery.soc_min, battery.soc_max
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
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s: Option<f64>,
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
    #[serde(skip)]
    pub run: Run,
}

/// Runs `vehicle` over `cycle` as `params` ask (checked with [`SimulateParams::check`]).
pub fn run(
    vehicle: &Vehicle,
    cycle: &Cycle,
    params: &SimulateParams,
) -> Result<Simulation, SimulateError> {
    let drive = &vehicle.drive;
    let ice_only = params.ice_only;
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
    let start = Start {
        soc,
        level: policy.initial_level(soc),
    };
    let run_with = |p: SPolicy, options: Options| {
        let manager = if ice_only {
            Manager::IceOnly
        } else {
            Manager::Ecms(p)
        };
        simulate(vehicle, &demand, phases, manager, start, options)
    };
    let mut evaluations = None;
    if params.tune_cs {
        let quick = Options {
            keep_trace: false,
            ..options
        };
        let tuned = tune_s(
            |s| run_with(policy.with_sustaining_s(s), quick),
            drive.ecms.s_search_min,
            drive.ecms.s_search_max,
            balance_fraction(cycle),
        )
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
        policy = policy.with_sustaining_s(tuned.s);
        evaluations = Some(tuned.evaluations);
    }
    let run = run_with(policy, options)?;
    Ok(Simulation {
        input: SimulateInput {
            ems: if ice_only { "ice-only" } else { "ecms" },
            s_policy: match (ice_only, policy) {
                (true, _) => "none",
                (false, SPolicy::Constant(_)) => "constant",
                (false, SPolicy::Hysteresis(_)) => "soc_hysteresis",
            },
            battery_mass_kg,
        },
        result: SimResult {
            soc_initial: (!ice_only).then_some(soc),
            soc_final: (!ice_only).then_some(run.end.soc),
            s: (!ice_only).then_some(policy.sustaining_s()),
            s_tuner_evaluations: evaluations,
            cycle_energy_kwh: demand.cycle_energy_j() / 3.6e6,
        },
        charge_sustaining: (!ice_only).then(|| CsCheck::of_run(&run, &demand, cycle)),
        run,
    })
}
