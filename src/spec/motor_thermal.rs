//! `[motor.thermal]`: the EM's overload-buffer parameters (VECTO's model, rated by
//! `crate::design::thermal`), each optional, its default ([`ThermalParams::default`]) where
//! absent. Checked: the peak's hold time a machine's peak rating can have, the recovery fill
//! below the full buffer (at the full buffer a derated machine would recover at once).

use super::bounds::Bounds;
use super::error::SpecError;
use super::locate::Ctx;
use super::schema::MotorThermalSpec;
use crate::powertrain::motor_thermal::ThermalParams;

const OVERLOAD_TIME_S: Bounds = Bounds::above(
    0.0,
    3_600.0,
    "a peak rating's hold time: traction machines 10-60 s, industrial ones minutes; past an hour the peak is a continuous rating",
);
const RECOVERY_FACTOR: Bounds = Bounds::below(
    0.0,
    1.0,
    "the buffer's fill, a fraction, at which derating ends (VECTO 0.9): below the full buffer, or the machine would never stay derated",
);

/// The parameters, the spec's where given.
pub(super) fn build(c: &Ctx, t: Option<&MotorThermalSpec>) -> Result<ThermalParams, SpecError> {
    let d = ThermalParams::default();
    let Some(t) = t else { return Ok(d) };
    let f = |name: &str, v: Option<f64>, default: f64, bounds: Bounds| {
        c.range_or(&format!("motor.thermal.{name}"), v, default, bounds)
    };
    Ok(ThermalParams {
        overload_time_s: f(
            "overload_time_s",
            t.overload_time_s,
            d.overload_time_s,
            OVERLOAD_TIME_S,
        )?,
        recovery_factor: f(
            "recovery_factor",
            t.recovery_factor,
            d.recovery_factor,
            RECOVERY_FACTOR,
        )?,
    })
}
