//! `hevsize cycles`: the built-in drive cycles and their figures.

use serde::Serialize;

use hevsize::cycle::{Cycle, Standard};

use super::{Failure, to_json};
use crate::cli::CyclesArgs;

#[derive(Debug, Serialize)]
struct Listed {
    name: &'static str,
    description: &'static str,
    duration_s: f64,
    distance_km: f64,
    max_speed_kmh: f64,
    /// Distance over duration, stops included.
    mean_speed_kmh: f64,
    phases: Vec<PhaseListed>,
}

#[derive(Debug, Serialize)]
struct PhaseListed {
    name: String,
    start_s: f64,
    end_s: f64,
    distance_km: f64,
}

fn listed(standard: Standard) -> Listed {
    let c: Cycle = standard.cycle();
    let km = c.distance_m() / 1000.0;
    Listed {
        name: standard.name(),
        description: standard.description(),
        duration_s: c.duration_s(),
        distance_km: km,
        max_speed_kmh: c.max_speed_m_s() * 3.6,
        mean_speed_kmh: km / (c.duration_s() / 3600.0),
        phases: c
            .phases
            .iter()
            .enumerate()
            .map(|(k, p)| PhaseListed {
                name: p.name.clone(),
                start_s: c.time_s[p.first_step],
                end_s: c.time_s[p.end_step],
                distance_km: c.phase_distance_m(k) / 1000.0,
            })
            .collect(),
    }
}

pub fn run(args: &CyclesArgs) -> Result<(), Failure> {
    let list: Vec<Listed> = Standard::ALL.into_iter().map(listed).collect();
    if args.json {
        outln!("{}", to_json(&list));
        return Ok(());
    }
    outln!(
        "{:<13} {:>6} {:>8} {:>8} {:>9}  phases (end s, km)",
        "cycle",
        "s",
        "km",
        "max km/h",
        "mean km/h"
    );
    for c in &list {
        let phases: Vec<String> = c
            .phases
            .iter()
            .map(|p| format!("{} ({:.0}, {:.4})", p.name, p.end_s, p.distance_km))
            .collect();
        outln!(
            "{:<13} {:>6.0} {:>8.4} {:>8.1} {:>9.1}  {}",
            c.name,
            c.duration_s,
            c.distance_km,
            c.max_speed_kmh,
            c.mean_speed_kmh,
            phases.join(", ")
        );
    }
    outln!("`wltc` is wltc_class3b, the default; any other cycle is a CSV file (see --help).");
    Ok(())
}
