//! `[motor]` and `[motor.losses]`.

use super::bounds::{LOSS_FRACTION, MOTOR_SPEED_RPM, MOTOR_TORQUE_NM};
use super::error::SpecError;
use super::locate::Ctx;
use super::schema::MotorSpec;
use crate::powertrain::RPM_TO_RAD_S;
use crate::powertrain::motor::{LossModel, Motor};

/// The electric machine, its continuous torque at most its peak and its top speed above its
/// base speed.
pub(super) fn build(c: &Ctx, m: &MotorSpec) -> Result<Motor, SpecError> {
    let peak = c.range("motor.peak_torque_nm", m.peak_torque_nm, MOTOR_TORQUE_NM)?;
    let cont = c.range(
        "motor.continuous_torque_nm",
        m.continuous_torque_nm,
        MOTOR_TORQUE_NM,
    )?;
    c.check(
        cont <= peak,
        "motor.continuous_torque_nm",
        cont,
        &format!("at most the peak torque ({peak} N m)"),
    )?;
    let base = c.range("motor.base_speed_rpm", m.base_speed_rpm, MOTOR_SPEED_RPM)?;
    let max = c.range("motor.max_speed_rpm", m.max_speed_rpm, MOTOR_SPEED_RPM)?;
    c.check(
        max > base,
        "motor.max_speed_rpm",
        max,
        &format!("above the base speed ({base} rpm)"),
    )?;
    let l = &m.losses;
    let loss = |name: &str, v: f64| c.range(&format!("motor.losses.{name}"), v, LOSS_FRACTION);
    let losses = LossModel {
        constant: loss("constant", l.constant)?,
        copper: loss("copper", l.copper)?,
        iron: loss("iron", l.iron)?,
        windage: loss("windage", l.windage)?,
    };
    Ok(Motor {
        peak_torque_nm: peak,
        continuous_torque_nm: cont,
        base_speed_rad_s: base * RPM_TO_RAD_S,
        max_speed_rad_s: max * RPM_TO_RAD_S,
        losses,
    })
}
