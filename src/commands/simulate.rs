//! `hevsize simulate`: one vehicle over one cycle: the flags checked into params, the library's
//! run, the report written and summarised.

use serde::Serialize;

use hevsize::report::simulate::{files, text};
use hevsize::report::summary::{PhaseSummary, SpanSummary, phase_summaries};
use hevsize::sizing::dp::DpRunError;
use hevsize::sizing::simulate::{
    SimulateError, SimulateInput, SimulateParams, Simulation, run as run_simulation,
};

use super::{Failure, Header, load_in, out_dir, publish};
use crate::cli::{EmsChoice, SimulateArgs};

/// The report's `summary.toml`, and with `--json` what stdout gets.
#[derive(Debug, Serialize)]
struct SimulateSummary<'a> {
    command: &'static str,
    hevsize_version: &'static str,
    input: SimulateInputEcho<'a>,
    #[serde(flatten)]
    simulation: &'a Simulation,
    cycle: SpanSummary,
    phases: Vec<PhaseSummary>,
}

/// The summary's `input` table: the files read and the parameters the run used.
#[derive(Debug, Serialize)]
struct SimulateInputEcho<'a> {
    #[serde(flatten)]
    header: Header,
    #[serde(flatten)]
    params: &'a SimulateInput,
}

impl From<SimulateError> for Failure {
    fn from(e: SimulateError) -> Self {
        match e {
            SimulateError::Miss(m) | SimulateError::Dp(DpRunError::Miss(m)) => Failure::Miss(m),
            SimulateError::Tune(t) => t.into(),
            other => Failure::Infeasible(other.to_string()),
        }
    }
}

pub fn run(args: &SimulateArgs) -> Result<(), Failure> {
    let loaded = load_in(&args.common, args.layout.kind())?;
    let (vehicle, cycle) = (&loaded.vehicle, &loaded.cycle);
    let params = SimulateParams {
        ice_only: args.ems == EmsChoice::IceOnly,
        dp: args.ems == EmsChoice::Dp,
        s: args.s,
        tune_cs: args.tune_cs,
        soc_init: args.soc_init,
        allow_misses: args.allow_misses,
        soc_points: args.soc_points,
        dp_whole_band: args.dp_whole_band,
    };
    params.check(vehicle, cycle)?;
    let simulation = run_simulation(vehicle, cycle, &params)?;
    let fuel = &vehicle.engine.fuel;
    let procedure = "the WLTP charge-sustaining balance criterion of --tune-cs";
    let summary = SimulateSummary {
        command: "simulate",
        hevsize_version: env!("CARGO_PKG_VERSION"),
        input: SimulateInputEcho {
            header: loaded.header(&args.common, simulation.tuned.then_some(procedure)),
            params: &simulation.input,
        },
        simulation: &simulation,
        cycle: SpanSummary::new(&simulation.run.totals, fuel),
        phases: phase_summaries(cycle, &simulation.run, fuel),
    };
    let label = match args.ems {
        EmsChoice::IceOnly => "simulate-ice-only",
        EmsChoice::Ecms => "simulate-ecms",
        EmsChoice::Dp => "simulate-dp",
    };
    let dir = out_dir(&args.common, &loaded.label(label));
    let note = summary.input.header.note.as_deref();
    let names = (vehicle.name.as_str(), cycle.name.as_str(), note);
    let lines = text(&simulation, &summary.cycle, &summary.phases, names);
    let files = files(&simulation, cycle, vehicle);
    let Some(written) = publish(&dir, "simulate", &args.common, &summary, files, &lines)? else {
        return Ok(());
    };
    let written: Vec<_> = written.iter().map(|f| f.display().to_string()).collect();
    outln!("  wrote {}", written.join(", "));
    Ok(())
}
