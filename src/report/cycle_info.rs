//! A cycle's figures, as `hevsize cycles` lists them and `hevsize validate --cycle` prints them.

use serde::Serialize;

use crate::cycle::Cycle;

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
