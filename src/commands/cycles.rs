//! `hevsize cycles`: the built-in drive cycles and their figures.

use serde::Serialize;

use hevsize::cycle::{Cycle, Standard};

use super::{Failure, to_json};
use crate::cli::CyclesArgs;

/// A cycle's figures, as `cycles` lists them and `validate --cycle` prints them.
#[derive(Debug, Serialize)]
pub struct CycleInfo {
    pub name: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub description: Option<&'static str>,
    pub duration_s: f64,
    pub distance_km: f64,
    pub max_speed_kmh: f64,
    /// Distance over duration, stops included.
    pub mean_speed_kmh: f64,
    pub phases: Vec<PhaseInfo>,
}

#[derive(Debug, Serialize)]
pub struct PhaseInfo {
    pub name: String,
    pub start_s: f64,
    pub end_s: f64,
    pub distance_km: f64,
}

impl CycleInfo {
    pub fn of(c: &Cycle) -> Self {
        let km = c.distance_m() / 1000.0;
        CycleInfo {
            name: c.name.clone(),
            description: None,
            duration_s: c.duration_s(),
            distance_km: km,
            max_speed_kmh: c.max_speed_m_s() * 3.6,
            mean_speed_kmh: km / (c.duration_s() / 3600.0),
            phases: c
                .phases
                .iter()
                .enumerate()
                .map(|(k, p)| PhaseInfo {
                    name: p.name.clone(),
                    start_s: c.time_s[p.first_step],
                    end_s: c.time_s[p.end_step],
                    distance_km: c.phase_distance_m(k) / 1000.0,
                })
                .collect(),
        }
    }
}

fn listed(standard: Standard) -> CycleInfo {
    CycleInfo {
        name: standard.name().to_string(),
        description: Some(standard.description()),
        ..CycleInfo::of(&standard.cycle())
    }
}

pub fn run(args: &CyclesArgs) -> Result<(), Failure> {
    let list: Vec<CycleInfo> = Standard::ALL.into_iter().map(listed).collect();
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
