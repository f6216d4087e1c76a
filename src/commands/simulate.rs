//! `hevsize simulate`: one vehicle over one cycle.

use serde::Serialize;

use hevsize::cycle::Cycle;
use hevsize::demand::Demand;
use hevsize::ems::dp::{self, DEFAULT_BAND_WH, DpSettings, MIN_SOC_POINTS};
use hevsize::ems::equivalence::SPolicy;
use hevsize::report::plot::{Chart, PALETTE};
use hevsize::report::summary::{PhaseSummary, SpanSummary, phase_summaries};
use hevsize::report::trace::trace_csv;
use hevsize::sim::{Manager, Options, Run, Start, StepRecord, simulate};
use hevsize::vehicle::Vehicle;
use hevsize::wltp::charge_sustaining::{CsCheck, TuneError, balance_fraction, tune_s};
use hevsize::wltp::tuner::{charge_sustaining_run, sustaining_policy};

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
    #[serde(skip_serializing_if = "Option::is_none")]
    dp: Option<DpReport>,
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

/// The DP's figures beside the replay's (`--ems dp`).
#[derive(Debug, Serialize)]
struct DpReport {
    soc_points: usize,
    /// The SoC band the grid spans (the window, or a part of it about the start SoC).
    band_soc_min: f64,
    band_soc_max: f64,
    /// How often the band was doubled because the trajectory reached its edge.
    band_widenings: usize,
    soc_grid_spacing: f64,
    trajectory_soc_min: f64,
    trajectory_soc_max: f64,
    /// The least end SoC the DP was given: the start SoC.
    end_soc_min: f64,
    /// The replay's fuel, g (the figure the summary's totals hold).
    fuel_g: f64,
    /// The DP's own estimate (its cost-to-go at the start SoC), g.
    predicted_fuel_g: f64,
    /// predicted_fuel_g / fuel_g - 1: the interpolation's effect.
    prediction_difference: f64,
    /// The DP's fuel when it may end as low as the tuned ECMS ends (its `fuel_g` where the
    /// ECMS ends at or above the start SoC), g.
    #[serde(skip_serializing_if = "Option::is_none")]
    fuel_at_ecms_end_soc_g: Option<f64>,
    /// The tuned charge-sustaining ECMS's fuel / fuel_at_ecms_end_soc_g - 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    ecms_gap: Option<f64>,
    /// Why the ECMS reference did not run (its tuner found no sustaining s).
    #[serde(skip_serializing_if = "Option::is_none")]
    ecms_error: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ecms: Option<EcmsReference>,
}

/// The tuned charge-sustaining ECMS on the same vehicle, cycle and start SoC.
#[derive(Debug, Serialize)]
struct EcmsReference {
    s_policy: &'static str,
    s: f64,
    s_tuner_evaluations: usize,
    fuel_g: f64,
    fuel_l_100km: f64,
    soc_final: f64,
    charge_sustaining: CsCheck,
}

/// The largest SoC grid of `--soc-points` (the DP keeps a cost-to-go per step and point).
const MAX_SOC_POINTS: usize = 4001;

/// `--ems dp`: the DP's policy replayed through the plant, and the tuned ECMS beside it (with
/// its trace, for the SoC figure).
fn dp_run(
    vehicle: &Vehicle,
    demand: &Demand,
    cycle: &Cycle,
    start: Start,
    options: Options,
    soc_points: usize,
) -> Result<(Run, DpReport, Option<Run>), Failure> {
    let phases = cycle.phases.len();
    let solve = |end_soc_min: f64| {
        let settings = DpSettings {
            soc_points,
            band_wh: DEFAULT_BAND_WH,
            end_soc_min,
        };
        dp::solve(vehicle, demand, start.soc, settings)
            .map_err(|e| Failure::Infeasible(e.to_string()))
    };
    let solution = solve(start.soc)?;
    let run = simulate(
        vehicle,
        demand,
        phases,
        Manager::Replay(&solution.splits),
        start,
        options,
    )?;
    let check = CsCheck::of_run(&run, demand, cycle);
    if !check.balanced {
        return Err(Failure::Infeasible(format!(
            "the DP's policy does not sustain charge: it ends at SoC {:.4} from {:.4}, a battery energy change of {:.1} Wh, above the {:.1} % of the fuel energy the balance criterion allows",
            run.end.soc,
            start.soc,
            check.ress_energy_change_wh,
            100.0 * check.balance_limit
        )));
    }
    let fuel_g = run.totals.fuel_g;
    // The reference: the tuned charge-sustaining ECMS from the same SoC, as `power` validates.
    let (ecms, ecms_error, ecms_run) =
        match charge_sustaining_run(vehicle, cycle, demand, start.soc, true) {
            Ok(t) => {
                let ecms_run = t.run;
                let fuel = &vehicle.engine.fuel;
                let reference = EcmsReference {
                    s_policy: policy_name(&sustaining_policy(&vehicle.drive.ecms, start.soc, t.s)),
                    s: t.s,
                    s_tuner_evaluations: t.evaluations,
                    fuel_g: ecms_run.totals.fuel_g,
                    fuel_l_100km: SpanSummary::new(&ecms_run.totals, fuel).fuel_l_100km,
                    soc_final: ecms_run.end.soc,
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
        Some(e) if e.soc_final < start.soc => Some(solve(e.soc_final)?.fuel_g),
        Some(_) => Some(fuel_g),
        None => None,
    };
    let report = DpReport {
        soc_points,
        band_soc_min: solution.band.0,
        band_soc_max: solution.band.1,
        band_widenings: solution.widenings,
        soc_grid_spacing: solution.soc_spacing,
        trajectory_soc_min: solution.soc_range.0,
        trajectory_soc_max: solution.soc_range.1,
        end_soc_min: start.soc,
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
    Ok((run, report, ecms_run))
}

/// The name of an s policy in the summary.
fn policy_name(policy: &SPolicy) -> &'static str {
    match policy {
        SPolicy::Constant(_) => "constant",
        SPolicy::Hysteresis(_) => "soc_hysteresis",
        SPolicy::Adaptive(_) => "adaptive",
    }
}

/// The SoC over the cycle: the DP's replay and the tuned ECMS.
fn soc_figure(dp: &[StepRecord], ecms: Option<&[StepRecord]>) -> String {
    let series = |r: &[StepRecord]| -> Vec<(f64, f64)> {
        r.iter().map(|p| (p.time_s, 100.0 * p.soc)).collect()
    };
    let lines: Vec<Vec<(f64, f64)>> = std::iter::once(dp).chain(ecms).map(series).collect();
    let (lo, hi) = lines
        .iter()
        .flatten()
        .fold((100.0f64, 0.0f64), |(lo, hi), &(_, s)| {
            (lo.min(s), hi.max(s))
        });
    let t_max = dp.last().map_or(1.0, |p| p.time_s);
    let mut chart = Chart::new(
        "Battery SoC: the DP optimum and the tuned charge-sustaining ECMS",
        "time (s)",
        "SoC (%)",
        (0.0, t_max),
        ((lo - 1.0).floor(), (hi + 1.0).ceil()),
    );
    for (k, (line, label)) in lines.iter().zip(["DP", "ECMS, tuned"]).enumerate() {
        chart.line(line, PALETTE[k], label);
    }
    chart.render()
}

pub fn run(args: &SimulateArgs) -> Result<(), Failure> {
    let loaded = load(&args.common)?;
    let (vehicle, cycle) = (&loaded.vehicle, &loaded.cycle);
    let drive = &vehicle.drive;
    let battery = &drive.battery;
    let ice_only = args.ems == EmsChoice::IceOnly;
    let dp = args.ems == EmsChoice::Dp;
    if ice_only && (args.s.is_some() || args.tune_cs || args.soc_init.is_some()) {
        return Err(Failure::Usage(
            "--s, --tune-cs and --soc-init apply to --ems ecms only".into(),
        ));
    }
    if dp && (args.s.is_some() || args.tune_cs || args.allow_misses) {
        return Err(Failure::Usage(
            "--s, --tune-cs and --allow-misses do not apply to --ems dp (the DP chooses every split, ending at the start SoC; its ECMS reference is tuned for charge sustaining)".into(),
        ));
    }
    if !dp && args.soc_points.is_some() {
        return Err(Failure::Usage(
            "--soc-points applies to --ems dp only".into(),
        ));
    }
    let soc_points = args.soc_points.unwrap_or(401);
    between(
        "soc-points",
        soc_points as f64,
        MIN_SOC_POINTS as f64,
        MAX_SOC_POINTS as f64,
        "(SoC grid points)",
    )?;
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
        && !dp
        && (args.tune_cs || (args.s.is_none() && !matches!(policy, SPolicy::Hysteresis(_))));
    // A charge-sustaining run holds the start SoC: under the adaptive policy when the spec gives
    // its gains (a hysteresis policy keeps its S_mid tuning without).
    if tune_cs && drive.ecms.adaptive_gains.is_some() {
        policy = sustaining_policy(&drive.ecms, soc, policy.sustaining_s());
    }
    let mut dp_report = None;
    let mut ecms_reference_run = None;
    let run = if dp {
        let (run, report, ecms_run) = dp_run(vehicle, &demand, cycle, start, options, soc_points)?;
        dp_report = Some(report);
        ecms_reference_run = ecms_run;
        run
    } else if tune_cs {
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
            ems: match args.ems {
                EmsChoice::IceOnly => "ice-only",
                EmsChoice::Ecms => "ecms",
                EmsChoice::Dp => "dp",
            },
            s_policy: if ice_only || dp {
                "none"
            } else {
                policy_name(&policy)
            },
            battery_mass_kg,
        },
        result: SimResult {
            soc_initial: (!ice_only).then_some(soc),
            soc_final: (!ice_only).then_some(run.end.soc),
            s: (!ice_only && !dp).then_some(sustaining_s),
            s_tuner_evaluations: evaluations,
            cycle_energy_kwh: demand.cycle_energy_j() / 3.6e6,
        },
        charge_sustaining: (!ice_only).then(|| CsCheck::of_run(&run, &demand, cycle)),
        dp: dp_report,
        cycle: SpanSummary::new(&run.totals, fuel),
        phases: phase_summaries(cycle, &run, fuel),
    };
    let label = match args.ems {
        EmsChoice::IceOnly => "simulate-ice-only",
        EmsChoice::Ecms => "simulate-ecms",
        EmsChoice::Dp => "simulate-dp",
    };
    let dir = out_dir(&args.common, label);
    let mut out = open_out_dir(&dir, "simulate")?;
    out.write("summary.toml", to_toml(&summary).as_bytes())?;
    out.write("trace.csv", &trace_csv(cycle, [run.records.as_slice()]))?;
    if dp {
        let ecms_records = ecms_reference_run.as_ref().map(|r| r.records.as_slice());
        out.write("soc.svg", soc_figure(&run.records, ecms_records).as_bytes())?;
    }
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
    if let (Some(s0), Some(s1)) = (summary.result.soc_initial, summary.result.soc_final) {
        match summary.result.s {
            Some(s) => outln!(
                "  SoC {:.4} -> {:.4}, Delta E_REESS {:+.1} Wh, s = {:.4}",
                s0,
                s1,
                c.electric_energy_change_wh,
                s
            ),
            None => outln!(
                "  SoC {:.4} -> {:.4}, Delta E_REESS {:+.1} Wh",
                s0,
                s1,
                c.electric_energy_change_wh
            ),
        }
    }
    if let Some(d) = &summary.dp {
        outln!(
            "  DP on {} SoC points: replay {:.1} g, predicted {:.1} g ({:+.3} %)",
            d.soc_points,
            d.fuel_g,
            d.predicted_fuel_g,
            100.0 * d.prediction_difference
        );
        match (&d.ecms, d.ecms_gap, &d.ecms_error) {
            (Some(e), Some(gap), _) => outln!(
                "  tuned ECMS ({}, s = {:.4}): {:.1} g, {:.2} l/100 km, SoC -> {:.4}: {:+.2} % above the DP",
                e.s_policy,
                e.s,
                e.fuel_g,
                e.fuel_l_100km,
                e.soc_final,
                100.0 * gap
            ),
            (_, _, Some(err)) => outln!("  no ECMS reference: {err}"),
            _ => {}
        }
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
