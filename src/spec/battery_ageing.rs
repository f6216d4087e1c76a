//! `[battery.ageing]`: the cells' capacity-fade model (Wang et al. 2011's cycle fit, Naumann et
//! al. 2018's calendar fit; the equations are `crate::design::ageing`'s), each parameter
//! optional, its default ([`AgeingParams::default`]) where absent. Checked: each parameter in
//! the range fits of lithium cells take, and the calendar fit's SoC factor
//! `c (SoC - 0.5)^3 + d` not negative at the storage SoC (a negative one would grow capacity).

use super::bounds::{Bounds, CELL_CAPACITY_AH};
use super::error::SpecError;
use super::locate::Ctx;
use super::schema::BatteryAgeingSpec;
use crate::powertrain::cell_ageing::AgeingParams;

const CYCLE_B: Bounds = Bounds::above(
    0.0,
    1e7,
    "the cycle fit's pre-exponential factor: Wang et al. 2011 fit 10 000-32 000 for LFP; other chemistries' fits within orders of magnitude",
);
const ACTIVATION_J_MOL: Bounds = Bounds::closed(
    0.0,
    2e5,
    "an activation energy of capacity fade: 10-100 kJ/mol in published fits (Wang et al. 2011 31.7, Naumann et al. 2018 17.1)",
);
const CYCLE_RATE_J_MOL: Bounds = Bounds::closed(
    -1e4,
    1e4,
    "the C-rate's share of the activation energy, J/mol per C (Wang et al. 2011 370.3): 10 kJ/mol per C would make the fade's rate term dominate at 3 C",
);
const CYCLE_EXPONENT: Bounds = Bounds::above(
    0.0,
    2.0,
    "the throughput's power: 0.5 (diffusion-limited growth of the solid-electrolyte interphase) to 1 (linear) in fits",
);
const CALENDAR_K_REF: Bounds = Bounds::closed(
    0.0,
    1.0,
    "the calendar fade's rate, % per sqrt(s) (Naumann et al. 2018 0.0012571): 1 would fade a cell fully in under 3 h",
);
const CALENDAR_C: Bounds = Bounds::closed(
    -1_000.0,
    1_000.0,
    "the calendar fit's cubic SoC coefficient (Naumann et al. 2018 2.8575)",
);
const CALENDAR_D: Bounds = Bounds::closed(
    0.0,
    1_000.0,
    "the calendar fit's SoC factor at 50 % (Naumann et al. 2018 0.60225)",
);
const TEMPERATURE_C: Bounds = Bounds::closed(
    -40.0,
    80.0,
    "a cell temperature of use and storage: a cold-climate -40 degC to 80 degC, past which lithium cells are shut down",
);
const STORAGE_SOC: Bounds = Bounds::closed(0.0, 1.0, "a state of charge");

/// The parameters, the spec's where given.
pub(super) fn build(c: &Ctx, a: Option<&BatteryAgeingSpec>) -> Result<AgeingParams, SpecError> {
    let d = AgeingParams::default();
    let Some(a) = a else { return Ok(d) };
    let f = |name: &str, v: Option<f64>, default: f64, bounds: Bounds| {
        c.range_or(&format!("battery.ageing.{name}"), v, default, bounds)
    };
    let p = AgeingParams {
        cycle_b: f("cycle_b", a.cycle_b, d.cycle_b, CYCLE_B)?,
        cycle_activation_j_mol: f(
            "cycle_activation_j_mol",
            a.cycle_activation_j_mol,
            d.cycle_activation_j_mol,
            ACTIVATION_J_MOL,
        )?,
        cycle_rate_j_mol: f(
            "cycle_rate_j_mol",
            a.cycle_rate_j_mol,
            d.cycle_rate_j_mol,
            CYCLE_RATE_J_MOL,
        )?,
        cycle_exponent: f(
            "cycle_exponent",
            a.cycle_exponent,
            d.cycle_exponent,
            CYCLE_EXPONENT,
        )?,
        reference_cell_ah: f(
            "reference_cell_ah",
            a.reference_cell_ah,
            d.reference_cell_ah,
            CELL_CAPACITY_AH,
        )?,
        calendar_k_ref: f(
            "calendar_k_ref",
            a.calendar_k_ref,
            d.calendar_k_ref,
            CALENDAR_K_REF,
        )?,
        calendar_activation_j_mol: f(
            "calendar_activation_j_mol",
            a.calendar_activation_j_mol,
            d.calendar_activation_j_mol,
            ACTIVATION_J_MOL,
        )?,
        calendar_c: f("calendar_c", a.calendar_c, d.calendar_c, CALENDAR_C)?,
        calendar_d: f("calendar_d", a.calendar_d, d.calendar_d, CALENDAR_D)?,
        temperature_c: f(
            "temperature_c",
            a.temperature_c,
            d.temperature_c,
            TEMPERATURE_C,
        )?,
        storage_soc: f("storage_soc", a.storage_soc, d.storage_soc, STORAGE_SOC)?,
    };
    let soc_factor = p.calendar_c * (p.storage_soc - 0.5).powi(3) + p.calendar_d;
    let field = match (a.storage_soc, a.calendar_c) {
        (Some(_), _) | (None, None) => "battery.ageing.storage_soc",
        (None, Some(_)) => "battery.ageing.calendar_c",
    };
    c.check(
        soc_factor >= 0.0,
        field,
        if field.ends_with("storage_soc") {
            p.storage_soc
        } else {
            p.calendar_c
        },
        &format!(
            "such that the calendar fit's SoC factor, calendar_c (storage_soc - 0.5)^3 + calendar_d = {soc_factor:.4}, is not negative (a negative fade would grow the cell)"
        ),
    )?;
    Ok(p)
}
