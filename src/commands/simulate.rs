//! `hevsize simulate`: one vehicle over one cycle.

use serde::Serialize;

use hevsize::demand::Demand;
use hevsize::ems::equivalence::SPolicy;
use hevsize::report::summary::{PhaseSummary, SpanSummary, phase_summaries};
use hevsize::report::trace::trace_csv;
use hevsize::sim::{Manager, Options, Run, Start, simulate};
use hevsize::wltp::charge_sustaining::{CsCheck, TuneError, balance_fraction, tune_s};
use hevsize::wltp::tuner::sustaining_policy;

use super::flags::{MAX_EQUIVALENCE_FACTOR, between};
use super::{Failure, Header, finish, load, open_out_dir, out_dir, to_toml};
use crate::cli::{EmsChoice, SimulateArgs};

#[derive(Debug, Serialize)]
struct Summary {
    command: &'static str,
    hevsize_version: &'static str,
    input: Input,
    result: SimResult,
    #[serde(skip_serializing_if = "Option::is_none")]
    charge_sustaining: Option<CsCheck>,
    cycle: SpanSummary,
    phases: Vec<PhaseSummary>,
}

#[derive(Debug, Serialize)]
struct Input {
    #[serde(flatten)]
    header: Header,
    ems: &'static str,
    s_policy: &'static str,
    battery_mass_kg: f64,
}

#[derive(Debug, Serialize)]
struct SimResult {
    #[serde(skip_serializing_if = "Option::is_none")]
    soc_initial: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    soc_final: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    s_tuner_evaluations: Option<usize>,
    cycle_energy_kwh: f64,
}

pub fn run(args: &SimulateArgs) -> Result<(), Failure> {
    let loaded = load(&args.common)?;
    let (vehicle, cycle) = (&loaded.vehicle, &loaded.cycle);
    let drive = &vehicle.drive;
    let battery = &drive.battery;
    let ice_only = args.ems == EmsChoice::IceOnly;
    if ice_only && (args.s.is_some() || args.tune_cs || args.soc_init.is_some()) {
        return Err(Failure::Usage(
            "--s, --tune-cs and --soc-init apply to --ems ecms only".into(),
        ));
    }
    let soc = args.soc_init.unwrap_or(drive.soc_initial);
    if !(soc >= battery.soc_min && soc <= battery.soc_max) {
        return Err(Failure::Usage(format!(
            "--soc-init {soc} is outside the battery's SoC window [{}, {}]",
            battery.soc_min, battery.soc_max
        )));
    }
    if let Some(s) = args.s {
        between(
            "s",
            s,
            0.0,
            MAX_EQUIVALENCE_FACTOR,
            "(an equivalence factor)",
        )?;
    }
    let battery_mass_kg = if ice_only { 0.0 } else { battery.mass_kg() };
    let demand = Demand::new(vehicle, cycle, battery_mass_kg);
    let phases = cycle.phases.len();
    let options = Options {
        allow_misses: args.allow_misses,
        keep_trace: true,
    };
    let mut policy = args.s.map(SPolicy::Constant).unwrap_or(drive.ecms.policy);
    let start = Start::new(soc, policy.initial_level(soc));
    let run_with = |p: SPolicy| -> Result<Run, Failure> {
        let manager = if ice_only {
            Manager::IceOnly
        } else {
            Manager::Ecms(p)
        };
        Ok(simulate(vehicle, &demand, phases, manager, start, options)?)
    };
    let mut evaluations = None;
    // Without a fixed --s, a vehicle that does not deplete by hysteresis is tuned for charge
    // sustaining: its spec's s is only a starting value.
    let tune_cs = !ice_only
        && (args.tune_cs || (args.s.is_none() && !matches!(policy, SPolicy::Hysteresis(_))));
    // A charge-sustaining run holds the start SoC: under the adaptive policy when the spec gives
    // its gains (a hysteresis policy keeps its S_mid tuning without).
    if tune_cs && drive.ecms.adaptive_gains.is_some() {
        policy = sustaining_policy(&drive.ecms, soc, policy.sustaining_s());
    }
    let run = if tune_cs {
        let quick = Options {
            keep_trace: false,
            ..options
        };
        let tuned = tune_s(
            |s| {
                simulate(
                    vehicle,
                    &demand,
                    phases,
                    Manager::Ecms(policy.with_sustaining_s(s)),
                    start,
                    quick,
                )
            },
            drive.ecms.s_search_min,
            drive.ecms.s_search_max,
            balance_fraction(cycle),
        )
        .map_err(|e| match (e, policy) {
            (TuneError::NotBracketed { change_at_min_wh: a, change_at_max_wh: b, .. }, SPolicy::Hysteresis(h)) if a == b => {
                Failure::Infeasible(format!(
                    "S_mid has no effect on this run: the SoC stays above soc_max_1 ({}) where S_low acts; tune charge sustenance from the sustaining level, e.g. --soc-init {}",
                    h.soc_max_1, h.soc_max_1
                ))
            }
            (other, _) => other.into(),
        })?;
        policy = policy.with_sustaining_s(tuned.s);
        evaluations = Some(tuned.evaluations);
        run_with(policy)?
    } else {
        run_with(policy)?
    };
    let fuel = &vehicle.engine.fuel;
    let sustaining_s = policy.sustaining_s();
    let summary = Summary {
        command: "simulate",
        hevsize_version: env!("CARGO_PKG_VERSION"),
        input: Input {
            header: loaded.header(
                &args.common,
                tune_cs.then_some("the WLTP charge-sustaining balance criterion of --tune-cs"),
            ),
            ems: if ice_only { "ice-only" } else { "ecms" },
            s_policy: match (ice_only, policy) {
                (true, _) => "none",
                (false, SPolicy::Constant(_)) => "constant",
                (false, SPolicy::Hysteresis(_)) => "soc_hysteresis",
                (false, SPolicy::Adaptive(_)) => "adaptive",
            },
            battery_mass_kg,
        },
        result: SimResult {
            soc_initial: (!ice_only).then_some(soc),
            soc_final: (!ice_only).then_some(run.end.soc),
            s: (!ice_only).then_some(sustaining_s),
            s_tuner_evaluations: evaluations,
            cycle_energy_kwh: demand.cycle_energy_j() / 3.6e6,
        },
        charge_sustaining: (!ice_only).then(|| CsCheck::of_run(&run, &demand, cycle)),
        cycle: SpanSummary::new(&run.totals, fuel),
        phases: phase_summaries(cycle, &run, fuel),
    };
    let label = if ice_only {
        "simulate-ice-only"
    } else {
        "simulate-ecms"
    };
    let dir = out_dir(&args.common, label);
    let mut out = open_out_dir(&dir, "simulate")?;
    out.write("summary.toml", to_toml(&summary).as_bytes())?;
    out.write("trace.csv", &trace_csv(cycle, [run.records.as_slice()]))?;
    let Some(files) = finish(out, &args.common, &summary)? else {
        return Ok(());
    };
    let c = &summary.cycle;
    outln!(
        "hevsize simulate: {} on {} ({})",
        vehicle.name,
        cycle.name,
        summary.input.ems
    );
    if let Some(note) = &summary.input.header.note {
        outln!("  note: {note}");
    }
    outln!(
        "  distance {:.3} km, fuel {:.2} l/100 km, CO2 {:.1} g/km",
        c.distance_km,
        c.fuel_l_100km,
        c.co2_g_km
    );
    if let (Some(s0), Some(s1), Some(s)) = (
        summary.result.soc_initial,
        summary.result.soc_final,
        summary.result.s,
    ) {
        outln!(
            "  SoC {:.4} -> {:.4}, Delta E_REESS {:+.1} Wh, s = {:.4}",
            s0,
            s1,
            c.electric_energy_change_wh,
            s
        );
    }
    if let Some(cs) = &summary.charge_sustaining {
        outln!(
            "  charge sustaining: {:.3} % of fuel energy (limit {:.1} %){}",
            100.0 * cs.change_to_fuel.unwrap_or(0.0),
            100.0 * cs.balance_limit,
            if cs.balanced {
                ", balanced"
            } else {
                ", not balanced"
            }
        );
    }
    for p in &summary.phases {
        outln!(
            "  {:<11} {:>7.3} km {:>6.2} l/100 km {:>6.1} g/km",
            p.name,
            p.totals.distance_km,
            p.totals.fuel_l_100km,
            p.totals.co2_g_km
        );
    }
    if c.trace_misses > 0 {
        outln!("  trace misses: {}", c.trace_misses);
    }
    outln!("  energy balance error {:.2e}", c.energy_balance_error);
    outln!(
        "  wrote {}",
        files
            .iter()
            .map(|f| f.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}
