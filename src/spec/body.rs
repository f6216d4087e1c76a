//! `[body]` and `[body.road_load]`: the mass, the wheel and the road load in one of its two
//! forms.

use super::bounds::{
    AIR_DENSITY_KG_M3, DRAG_COEFFICIENT, F0_N, F1_N_PER_KMH, F2_N_PER_KMH2, FRONTAL_AREA_M2,
    MASS_KG, ROLLING_RESISTANCE, ROTATING_INERTIA_KG_M2, WHEEL_RADIUS_M,
};
use super::error::SpecError;
use super::locate::Ctx;
use super::schema::{BodySpec, RoadLoadSpec};
use crate::powertrain::road::{Body, RoadLoad};

/// The body, each value in its range.
pub(super) fn build(c: &Ctx, b: &BodySpec) -> Result<Body, SpecError> {
    let inertia = c.range(
        "body.rotating_inertia_kg_m2",
        b.rotating_inertia_kg_m2,
        ROTATING_INERTIA_KG_M2,
    )?;
    let mass_kg = c.range("body.mass_kg", b.mass_kg, MASS_KG)?;
    Ok(Body {
        mass_kg,
        road_load: road_load(c, b, mass_kg)?,
        wheel_radius_m: c.range("body.wheel_radius_m", b.wheel_radius_m, WHEEL_RADIUS_M)?,
        rotating_inertia_kg_m2: inertia,
    })
}

/// The body's road load from exactly one of its two forms: c_d, A and k_r (with the air
/// density), or the `[body.road_load]` coefficients.
fn road_load(c: &Ctx, b: &BodySpec, mass_kg: f64) -> Result<RoadLoad, SpecError> {
    const FORMS: &str = "give exactly one road-load form: either `drag_coefficient`, `frontal_area_m2` and `rolling_resistance` (with `air_density_kg_m3`), or a `[body.road_load]` table with `f0_n`, `f1_n_per_kmh`, `f2_n_per_kmh2` and `test_mass_kg`";
    let physical = [
        ("drag_coefficient", b.drag_coefficient),
        ("frontal_area_m2", b.frontal_area_m2),
        ("rolling_resistance", b.rolling_resistance),
    ];
    let given = physical.iter().find(|(_, v)| v.is_some());
    match (&b.road_load, given) {
        (Some(_), Some((name, _))) => Err(c.err(
            "body.road_load",
            format!("both forms are given (`body.{name}` and `[body.road_load]`): {FORMS}"),
        )),
        (None, None) => Err(c.err("body", format!("no road load: {FORMS}"))),
        (Some(r), None) => coast_down_road_load(c, r, b.air_density_kg_m3),
        (None, Some(_)) => {
            let mut values = [0.0; 3];
            for (value, (name, v)) in values.iter_mut().zip(physical) {
                *value =
                    v.ok_or_else(|| c.err(&format!("body.{name}"), format!("missing: {FORMS}")))?;
            }
            drag_and_rolling_road_load(c, values, b.air_density_kg_m3, mass_kg)
        }
    }
}

/// The `[body.road_load]` form; the air density is part of its f2 and may not be given too.
fn coast_down_road_load(
    c: &Ctx,
    r: &RoadLoadSpec,
    air_density_kg_m3: Option<f64>,
) -> Result<RoadLoad, SpecError> {
    if let Some(rho) = air_density_kg_m3 {
        return Err(c.err(
            "body.air_density_kg_m3",
            format!("{rho} is not used with `[body.road_load]`: its f2_n_per_kmh2 holds the air density; remove it"),
        ));
    }
    let f = |name: &str| format!("body.road_load.{name}");
    let f2 = c.range(&f("f2_n_per_kmh2"), r.f2_n_per_kmh2, F2_N_PER_KMH2)?;
    let f1 = c.range(&f("f1_n_per_kmh"), r.f1_n_per_kmh, F1_N_PER_KMH)?;
    let f0 = c.range(&f("f0_n"), r.f0_n, F0_N)?;
    // A negative f1 must not make the road load negative at any speed: its minimum, at
    // v = -f1 / 2 f2, is f0 - f1^2 / 4 f2.
    c.check(
        f0 - f1.min(0.0).powi(2) / (4.0 * f2) > 0.0,
        &f("f1_n_per_kmh"),
        f1,
        &format!(
            "above -2 sqrt(f0 f2) = {:.4}, so that the road load stays positive",
            -2.0 * (f0 * f2).sqrt()
        ),
    )?;
    Ok(RoadLoad {
        f0_n: f0,
        f1_n_per_kmh: f1,
        f2_n_per_kmh2: f2,
        test_mass_kg: c.range(&f("test_mass_kg"), r.test_mass_kg, MASS_KG)?,
    })
}

/// The c_d, A and k_r form (eq. 11) as coefficients at the body's mass.
fn drag_and_rolling_road_load(
    c: &Ctx,
    [drag, area, rolling]: [f64; 3],
    air_density_kg_m3: Option<f64>,
    mass_kg: f64,
) -> Result<RoadLoad, SpecError> {
    let rolling = c.range("body.rolling_resistance", rolling, ROLLING_RESISTANCE)?;
    let rho = air_density_kg_m3.ok_or_else(|| {
        c.err(
            "body.air_density_kg_m3",
            "missing: the drag_coefficient form needs the air density",
        )
    })?;
    Ok(RoadLoad::from_drag_and_rolling(
        mass_kg,
        c.range("body.drag_coefficient", drag, DRAG_COEFFICIENT)?,
        c.range("body.frontal_area_m2", area, FRONTAL_AREA_M2)?,
        rolling,
        c.range("body.air_density_kg_m3", rho, AIR_DENSITY_KG_M3)?,
    ))
}
