//! A design's values set against the requirements: one row each, with its margin, whether it
//! is met and whether it binds (the least margin of those met).

use serde::Serialize;

use super::evaluate::DesignResult;
use super::requirements::Limits;
use super::thermal::ThermalRating;

/// One requirement at a design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RequirementRow {
    pub name: &'static str,
    pub value: f64,
    pub limit: f64,
    /// How far the value is inside the limit, as a fraction of the limit (of the step, for a
    /// limit smaller than its step; negative: not met); for `em_never_derated` the least
    /// buffer left.
    pub margin: f64,
    pub met: bool,
    pub binding: bool,
    /// The requirement's step (the one the summary relaxes it by, [`relaxed`]).
    #[serde(skip)]
    pub step: f64,
}

/// Whether a requirement is a floor or a cap.
#[derive(Clone, Copy)]
enum Kind {
    Min,
    Max,
}

fn row(name: &'static str, value: f64, limit: f64, kind: Kind, step: f64) -> RequirementRow {
    // A limit at or near zero (an EAER floor of 0 km, a fuel saving of 0) would make any
    // value's margin enormous: below one step the margin counts in steps.
    let scale = limit.abs().max(step).max(1e-9);
    let margin = match kind {
        Kind::Min => (value - limit) / scale,
        Kind::Max => (limit - value) / scale,
    };
    RequirementRow {
        name,
        value,
        limit,
        margin,
        met: margin >= 0.0,
        binding: false,
        step,
    }
}

/// The requirements given, at `r`, the binding one marked.
pub fn rows(r: &DesignResult, l: &Limits) -> Vec<RequirementRow> {
    let mut rows = Vec::new();
    if let Some(cap) = l.co2_weighted_g_km_max {
        rows.push(row(
            "co2_weighted_g_km_max",
            r.co2_weighted_g_km,
            cap,
            Kind::Max,
            1.0,
        ));
    }
    if let Some(floor) = l.eaer_km_min {
        rows.push(row("eaer_km_min", r.eaer_km, floor, Kind::Min, 1.0));
    }
    if let Some(floor) = l.electric_top_speed_kmh_min {
        rows.push(row(
            "electric_top_speed_kmh_min",
            r.ev.top_speed_kmh,
            floor,
            Kind::Min,
            1.0,
        ));
    }
    if let Some(cap) = l.electric_0_50_kmh_s_max {
        // A vehicle that cannot reach 50 km/h electrically takes the longest time there is.
        let t = r.ev.time_0_50_kmh_s.unwrap_or(f64::MAX);
        rows.push(row("electric_0_50_kmh_s_max", t, cap, Kind::Max, 0.1));
    }
    if let Some(floor) = l.gradeability_30_kmh_percent_min {
        let g = r.ev.gradeability_30_kmh_percent;
        rows.push(row(
            "gradeability_30_kmh_percent_min",
            g,
            floor,
            Kind::Min,
            1.0,
        ));
    }
    if let Some(s) = &l.battery_soh {
        rows.push(row("battery_soh_min", r.soh, s.min, Kind::Min, 0.01));
    }
    if let Some(pw) = &r.power {
        if let Some(floor) = l.fuel_saving_min {
            rows.push(row(
                "fuel_saving_min",
                pw.fuel_saving,
                floor,
                Kind::Min,
                0.01,
            ));
        }
        if let Some(floor) = l.braking_recovery_min {
            rows.push(row(
                "braking_recovery_min",
                pw.braking_recovery,
                floor,
                Kind::Min,
                0.01,
            ));
        }
        if let Some(cap) = l.peak_current_a_max {
            let peak = pw.traction_current_a.max(pw.braking_current_a.abs());
            rows.push(row("peak_current_a_max", peak, cap, Kind::Max, 10.0));
        }
        if l.c_rates_within_limits {
            // The larger of the two shares of the spec's limits: at most 1.
            let share = (pw.discharge_c_rate / pw.discharge_c_rate_limit)
                .max(pw.charge_c_rate / pw.charge_c_rate_limit);
            rows.push(row("c_rates_within_limits", share, 1.0, Kind::Max, 0.0));
        }
    }
    if l.em_never_derated {
        let runs = thermal_runs(r);
        let left = runs
            .iter()
            .map(|(_, t)| t.min_remaining_fraction)
            .fold(1.0, f64::min);
        let derated = runs.iter().any(|(_, t)| t.derated);
        rows.push(RequirementRow {
            name: "em_never_derated",
            value: left,
            limit: 0.0,
            margin: left,
            met: !derated,
            binding: false,
            step: 0.0,
        });
    }
    if let Some(k) = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.met)
        .min_by(|a, b| a.1.margin.total_cmp(&b.1.margin))
        .map(|(k, _)| k)
    {
        rows[k].binding = true;
    }
    rows
}

/// The runs the EM is rated over, by name: the CD+CS test's cycles (or the charge-sustaining
/// run), the full-load launch, and the gradeability requirement's climb when it is given.
pub fn thermal_runs(r: &DesignResult) -> Vec<(&'static str, &ThermalRating)> {
    let mut runs = vec![
        ("test", &r.thermal_test),
        ("full_load_launch", &r.thermal_launch),
    ];
    if let Some(c) = &r.thermal_climb {
        runs.push(("gradeability_climb", c));
    }
    runs
}

/// Whether `r` meets every requirement given.
pub fn meets(r: &DesignResult, l: &Limits) -> bool {
    rows(r, l).iter().all(|row| row.met)
}

/// The requirements the pack serves (weighted CO2, EAER, state of health): met from some
/// number of strings on, as more strings run further electrically and age each cell less.
const BATTERY_SERVED: [&str; 4] = [
    "co2_weighted_g_km_max",
    "eaer_km_min",
    "battery_soh_min",
    "c_rates_within_limits",
];

/// Whether `r` meets the requirements the pack serves.
pub fn meets_battery_served(r: &DesignResult, l: &Limits) -> bool {
    rows(r, l)
        .iter()
        .filter(|row| BATTERY_SERVED.contains(&row.name))
        .all(|row| row.met)
}

/// `l` with the requirement of `row` relaxed by the row's step (a cap raised, a floor
/// lowered); `None` for one that has no step.
pub fn relaxed(l: &Limits, row: &RequirementRow) -> Option<Limits> {
    let (mut out, step) = (l.clone(), row.step);
    let up = |v: Option<f64>| v.map(|v| v + step);
    let down = |v: Option<f64>| v.map(|v| v - step);
    match row.name {
        "co2_weighted_g_km_max" => out.co2_weighted_g_km_max = up(l.co2_weighted_g_km_max),
        "eaer_km_min" => out.eaer_km_min = down(l.eaer_km_min),
        "electric_top_speed_kmh_min" => {
            out.electric_top_speed_kmh_min = down(l.electric_top_speed_kmh_min)
        }
        "electric_0_50_kmh_s_max" => out.electric_0_50_kmh_s_max = up(l.electric_0_50_kmh_s_max),
        "gradeability_30_kmh_percent_min" => {
            out.gradeability_30_kmh_percent_min = down(l.gradeability_30_kmh_percent_min)
        }
        "battery_soh_min" => {
            if let Some(s) = &mut out.battery_soh {
                s.min -= step;
            }
        }
        "fuel_saving_min" => out.fuel_saving_min = down(l.fuel_saving_min),
        "braking_recovery_min" => out.braking_recovery_min = down(l.braking_recovery_min),
        "peak_current_a_max" => out.peak_current_a_max = up(l.peak_current_a_max),
        _ => return None,
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn margins_are_fractions_of_the_limit_or_of_the_step_below_it() {
        // 60 km against a 50 km floor: (60 - 50) / 50
        assert_eq!(row("eaer_km_min", 60.0, 50.0, Kind::Min, 1.0).margin, 0.2);
        // 4.5 s against a 6 s cap: (6 - 4.5) / 6
        assert_eq!(row("t", 4.5, 6.0, Kind::Max, 0.1).margin, 0.25);
        // a floor of 0 km: 12 km is 12 steps of 1 km inside it (not 1.2e10)
        let r = row("eaer_km_min", 12.0, 0.0, Kind::Min, 1.0);
        assert_eq!(r.margin, 12.0);
        assert!(r.met);
        // short of a cap: negative, not met
        let r = row("t", 7.5, 6.0, Kind::Max, 0.1);
        assert_eq!(r.margin, -0.25);
        assert!(!r.met);
    }
}
