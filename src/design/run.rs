//! `hevsize design` as one call: the search, the chosen design's requirement rows, the cost of
//! relaxing the binding requirement by one step, the cost-CO2 Pareto front of the designs
//! evaluated, the certificate when asked, and the chosen design's thermal and ageing curves.

use serde::Serialize;

use super::ageing::state_of_health;
use super::check::{RequirementRow, relaxed, rows};
use super::cost::Cost;
use super::evaluate::{DesignResult, design_vehicle, evaluate};
use super::requirements::{Limits, Requirements};
use super::search::{Certificate, Evaluator, objective_value, search};
use crate::cycle::Cycle;
use crate::sizing::pack::{PackDesign, design_pack};
use crate::vehicle::Vehicle;

/// The chosen design, as the summary's `design` table gives it.
#[derive(Debug, Clone, Serialize)]
pub struct ChosenDesign {
    pub em_max_power_kw: f64,
    pub em_base_speed_rpm: f64,
    pub em_peak_torque_nm: f64,
    pub battery_capacity_kwh: f64,
    pub battery_mass_kg: f64,
    pub pack: PackDesign,
}

/// What relaxing the binding requirement by one step saves.
#[derive(Debug, Clone, Serialize)]
pub struct Relaxation {
    pub requirement: String,
    pub relaxed_limit: f64,
    pub objective: f64,
    /// The best objective with the requirement relaxed; absent when nothing met them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relaxed_objective: Option<f64>,
}

/// A point of the cost-CO2 front.
#[derive(Debug, Clone, Serialize)]
pub struct ParetoPoint {
    pub em_max_power_kw: f64,
    pub em_base_speed_rpm: f64,
    pub battery_parallel_strings: u32,
    pub battery_capacity_kwh: f64,
    pub co2_weighted_g_km: f64,
    /// The components' cost and the cost of ownership.
    pub cost_usd: f64,
    pub tco_usd: f64,
    pub battery_mass_kg: f64,
    /// The objective minimised (one of the three), for the figure.
    #[serde(skip)]
    pub objective: f64,
}

/// Everything the design command reports.
#[derive(Debug, Clone)]
pub struct DesignReport {
    pub chosen: ChosenDesign,
    pub result: DesignResult,
    pub cost: Cost,
    pub requirements: Vec<RequirementRow>,
    /// Every requirement with a step, relaxed by it.
    pub relaxations: Vec<Relaxation>,
    pub certificate: Option<Certificate>,
    pub evaluations: usize,
    /// The designs that meet every requirement but the CO2 cap, least objective for their CO2.
    pub pareto: Vec<ParetoPoint>,
    /// Every design evaluated: (objective, CO2) for the Pareto figure.
    pub evaluated: Vec<(f64, f64)>,
    /// The chosen design's buffer left over the CD+CS test, (time s, fraction).
    pub thermal_curve: Vec<(f64, f64)>,
    /// Its state of health against km (the years in proportion), (km, SoH).
    pub soh_curve: Vec<(f64, f64)>,
}

/// Why no design was chosen.
#[derive(Debug, thiserror::Error)]
pub enum NoDesign {
    #[error(
        "no design in the design space meets every requirement ({evaluations} evaluated); the nearest, {nearest}"
    )]
    Unmet { evaluations: usize, nearest: String },
    /// A requirement of one kind of hybrid asked of the other.
    #[error("{0}")]
    NotApplicable(String),
    #[error("the conventional baseline: {0}")]
    Baseline(String),
}

/// The requirements that only a plug-in's CD+CS test gives, and those only the power method's
/// charge-sustaining run gives.
const PLUG_IN_ONLY: [&str; 1] = ["eaer_km_min"];
const CHARGE_SUSTAINING_ONLY: [&str; 4] = [
    "fuel_saving_min",
    "braking_recovery_min",
    "peak_current_a_max",
    "c_rates_within_limits",
];

/// Refuses a requirement that the vehicle's kind of test does not give.
fn applicable(vehicle: &Vehicle, l: &Limits) -> Result<(), NoDesign> {
    let given = l.given();
    let plug_in = vehicle.drive.grid_chargeable != Some(false);
    let (wrong, kind) = if plug_in {
        (
            &CHARGE_SUSTAINING_ONLY[..],
            "a plug-in (sized by the WLTP CD+CS test)",
        )
    } else {
        (
            &PLUG_IN_ONLY[..],
            "a hybrid without a charge inlet (battery.grid_chargeable = false, sized by a charge-sustaining run)",
        )
    };
    match given.iter().find(|g| wrong.contains(g)) {
        Some(name) => Err(NoDesign::NotApplicable(format!(
            "requirements.{name} does not apply to {kind}: remove it, or design the other kind of vehicle"
        ))),
        None => Ok(()),
    }
}

/// Runs the design search; `progress` hears each stage.
pub fn run(
    vehicle: &Vehicle,
    cycle: &Cycle,
    req: &Requirements,
    certify: bool,
    progress: &dyn Fn(&str),
) -> Result<DesignReport, NoDesign> {
    applicable(vehicle, &req.limits)?;
    let mut ev = Evaluator::new(vehicle, cycle, req).map_err(NoDesign::Baseline)?;
    progress("design: coarse grid of EMs, bisection on the strings, refinement");
    let found = search(&mut ev, &req.limits);
    let Some(best) = found.best.clone() else {
        return Err(NoDesign::Unmet {
            evaluations: ev.evaluations(),
            nearest: nearest(&ev, &req.limits),
        });
    };
    let objective = objective_value(req.objective, &best);
    let mut requirements = rows(&best, &req.limits);
    // Each requirement relaxed by its step, on the same evaluations.
    progress("design: each requirement relaxed by one step");
    let relaxations: Vec<Relaxation> = requirements
        .iter()
        .filter_map(|row| {
            let limits = relaxed(&req.limits, row)?;
            let again = search(&mut ev, &limits);
            Some(Relaxation {
                requirement: row.name.to_string(),
                relaxed_limit: relaxed_limit(&limits, row.name),
                objective,
                relaxed_objective: again.best.map(|r| objective_value(req.objective, &r)),
            })
        })
        .collect();
    // The binding requirement is the one whose relaxation saves the most; where none saves,
    // the one of least margin (as `rows` marks it).
    let saving = |x: &Relaxation| x.relaxed_objective.map_or(0.0, |o| objective - o);
    if let Some(top) = relaxations
        .iter()
        .filter(|x| saving(x) > 0.0)
        .max_by(|a, b| saving(a).total_cmp(&saving(b)))
    {
        for row in &mut requirements {
            row.binding = row.name == top.requirement;
        }
    }
    let evaluations = ev.evaluations();
    let certificate = if certify {
        progress("design: the exhaustive grid (--certify)");
        super::search::certify(&mut ev, &found)
    } else {
        None
    };
    let (pareto, evaluated) = pareto(&ev, req);
    // The chosen design once more, for its curves (the search keeps none).
    let again =
        evaluate(vehicle, cycle, req, ev.ice(), &best.point).expect("the chosen design ran");
    let thermal_curve = again.thermal_test.remaining;
    let (km_end, years_end) = match &req.limits.battery_soh {
        Some(s) => (s.at_km, s.at_years),
        None => (req.cost.km_per_year * req.cost.years, req.cost.years),
    };
    let soh_curve = (0..=50)
        .map(|k| {
            let share = 1.25 * f64::from(k) / 50.0;
            let soh = state_of_health(
                &vehicle.drive.battery_ageing,
                &best.usage,
                share * km_end,
                share * years_end,
            );
            (share * km_end, soh)
        })
        .collect();
    let v = design_vehicle(vehicle, &best.point);
    let b = &v.drive.battery;
    let chosen = ChosenDesign {
        em_max_power_kw: best.point.em_max_power_kw,
        em_base_speed_rpm: best.point.em_base_speed_rpm,
        em_peak_torque_nm: best.em_peak_torque_nm,
        battery_capacity_kwh: best.battery_capacity_kwh,
        battery_mass_kg: best.battery_mass_kg,
        pack: design_pack(
            &b.cell,
            b.nominal_voltage_v(),
            b.capacity_ah(),
            b.specific_energy_wh_kg,
        ),
    };
    Ok(DesignReport {
        chosen,
        cost: best.cost,
        result: best,
        requirements,
        relaxations,
        certificate,
        evaluations,
        pareto,
        evaluated,
        thermal_curve,
        soh_curve,
    })
}

fn relaxed_limit(l: &Limits, name: &str) -> f64 {
    match name {
        "co2_weighted_g_km_max" => l.co2_weighted_g_km_max,
        "eaer_km_min" => l.eaer_km_min,
        "electric_top_speed_kmh_min" => l.electric_top_speed_kmh_min,
        "electric_0_50_kmh_s_max" => l.electric_0_50_kmh_s_max,
        "gradeability_30_kmh_percent_min" => l.gradeability_30_kmh_percent_min,
        "battery_soh_min" => l.battery_soh.map(|s| s.min),
        "fuel_saving_min" => l.fuel_saving_min,
        "braking_recovery_min" => l.braking_recovery_min,
        "peak_current_a_max" => l.peak_current_a_max,
        _ => None,
    }
    .unwrap_or(f64::NAN)
}

/// The evaluated design that fails the fewest requirements, the least short of them first.
fn nearest(ev: &Evaluator, limits: &Limits) -> String {
    let mut best: Option<(usize, f64, &DesignResult)> = None;
    for r in ev.results() {
        let rows = rows(r, limits);
        let failed = rows.iter().filter(|x| !x.met).count();
        let short = rows
            .iter()
            .filter(|x| !x.met)
            .map(|x| -x.margin)
            .fold(0.0, f64::max);
        if best.is_none_or(|(f, s, _)| (failed, short) < (f, s)) {
            best = Some((failed, short, r));
        }
    }
    match best {
        None => "none ran".to_string(),
        Some((_, _, r)) => {
            let misses: Vec<String> = rows(r, limits)
                .into_iter()
                .filter(|x| !x.met)
                .map(|x| format!("{} {:.3} against {}", x.name, x.value, x.limit))
                .collect();
            format!(
                "{} kW at {} rpm with {} strings, misses {}",
                r.point.em_max_power_kw,
                r.point.em_base_speed_rpm,
                r.point.battery_parallel_strings,
                misses.join(", ")
            )
        }
    }
}

/// The front of (objective, CO2) over the designs that meet every requirement but the CO2
/// cap, and every design evaluated.
fn pareto(ev: &Evaluator, req: &Requirements) -> (Vec<ParetoPoint>, Vec<(f64, f64)>) {
    let others = Limits {
        co2_weighted_g_km_max: None,
        ..req.limits.clone()
    };
    let all: Vec<&DesignResult> = ev.results().collect();
    let evaluated = all
        .iter()
        .map(|r| (objective_value(req.objective, r), r.co2_weighted_g_km))
        .collect();
    let mut ok: Vec<&DesignResult> = all
        .into_iter()
        .filter(|r| super::check::meets(r, &others))
        .collect();
    ok.sort_by(|a, b| {
        let (oa, ob) = (
            objective_value(req.objective, a),
            objective_value(req.objective, b),
        );
        oa.total_cmp(&ob)
            .then(a.co2_weighted_g_km.total_cmp(&b.co2_weighted_g_km))
    });
    let mut front = Vec::new();
    let mut least_co2 = f64::INFINITY;
    for r in ok {
        if r.co2_weighted_g_km < least_co2 {
            least_co2 = r.co2_weighted_g_km;
            front.push(ParetoPoint {
                em_max_power_kw: r.point.em_max_power_kw,
                em_base_speed_rpm: r.point.em_base_speed_rpm,
                battery_parallel_strings: r.point.battery_parallel_strings,
                battery_capacity_kwh: r.battery_capacity_kwh,
                co2_weighted_g_km: r.co2_weighted_g_km,
                cost_usd: r.cost.total_usd,
                tco_usd: r.cost.tco_usd,
                battery_mass_kg: r.battery_mass_kg,
                objective: objective_value(req.objective, r),
            });
        }
    }
    (front, evaluated)
}
