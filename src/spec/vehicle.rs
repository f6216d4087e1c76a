//! The checked vehicle from the whole spec: each section by its own module, then the checks
//! that span sections (the initial SoC inside the battery's window, a battery that can drive
//! its machine).

use super::bounds::{ALTERNATOR_EFFICIENCY, AUXILIARY_POWER_W, DC_DC_EFFICIENCY};
use super::error::SpecError;
use super::locate::Ctx;
use super::schema::{AuxiliarySpec, SpecFile};
use super::{SCHEMA_VERSION, battery, body, ecms, engine, motor, transmission};
use crate::vehicle::{Auxiliary, ElectricDrive, Vehicle};

/// The vehicle of a parsed spec, or an error at the first field found wrong.
pub(super) fn build(c: &Ctx, s: SpecFile) -> Result<Vehicle, SpecError> {
    let version = f64::from(s.schema_version);
    c.check(
        (1..=SCHEMA_VERSION).contains(&s.schema_version),
        "schema_version",
        version,
        &format!("from 1 to {SCHEMA_VERSION}"),
    )?;
    let body = body::build(c, &s.body)?;
    let engine = engine::build(c, &s.engine)?;
    let transmission = transmission::build(c, &s.transmission, &engine)?;
    let motor = motor::build(c, &s.motor)?;
    let battery = battery::build(c, &s.battery)?;
    let auxiliary = auxiliary(c, &s.auxiliary)?;
    let b = &s.battery;
    let soc_initial = b.soc_initial;
    c.check(
        soc_initial >= b.soc_min && soc_initial <= b.soc_max,
        "battery.soc_initial",
        soc_initial,
        &format!("inside the SoC window [{}, {}]", b.soc_min, b.soc_max),
    )?;
    let ecms = ecms::build(c, &s.ecms, &battery, soc_initial)?;
    let vehicle = Vehicle {
        name: s.name,
        body,
        transmission,
        engine,
        auxiliary,
        drive: ElectricDrive {
            motor,
            battery,
            ecms,
            soc_initial,
            grid_chargeable: b.grid_chargeable,
        },
    };
    check_battery_can_drive_motor(c, &vehicle)?;
    Ok(vehicle)
}

/// The battery must be able to give the EM its rated power at the bottom of its SoC window (a
/// rated power beyond V^2 / 4R there is a battery too weak for its machine), and to carry the
/// auxiliaries and the idling machine within its discharge current limit.
fn check_battery_can_drive_motor(c: &Ctx, v: &Vehicle) -> Result<(), SpecError> {
    let b = &v.drive.battery;
    let m = &v.drive.motor;
    let p_w =
        m.electric_power_w(m.base_speed_rad_s, m.peak_torque_nm) + v.auxiliary.battery_power_w();
    let ocv = b.open_circuit_voltage_v(b.soc_min);
    let p_max_w = b.max_power_w(ocv);
    if p_w > p_max_w {
        return Err(c.err(
            "battery.cell.discharge_resistance_mohm",
            format!(
                "the battery cannot power its EM: the EM's rated point needs {:.1} kW but at soc_min the pack gives at most V^2/4R = {:.1} kW; lower the resistance or raise the voltage",
                p_w / 1e3,
                p_max_w / 1e3
            ),
        ));
    }
    // The auxiliaries and the idling machine at its highest speed draw on the battery whatever
    // the controller decides: the discharge limit must carry them.
    let idle_w = m.electric_power_w(m.max_speed_rad_s, 0.0) + v.auxiliary.battery_power_w();
    let idle_a = b.current_a(b.soc_min, idle_w).unwrap_or(f64::INFINITY);
    if idle_a > b.max_discharge_current_a() {
        return Err(c.err(
            "battery.max_discharge_c_rate",
            format!(
                "{} C allows {:.2} A, but the auxiliaries and the idling EM draw {:.2} A ({:.0} W) at soc_min: raise the C-rate to at least {:.4}",
                b.max_discharge_c_rate,
                b.max_discharge_current_a(),
                idle_a,
                idle_w,
                idle_a / b.capacity_ah()
            ),
        ));
    }
    Ok(())
}

/// `[auxiliary]`.
fn auxiliary(c: &Ctx, a: &AuxiliarySpec) -> Result<Auxiliary, SpecError> {
    Ok(Auxiliary {
        power_w: c.range("auxiliary.power_w", a.power_w, AUXILIARY_POWER_W)?,
        alternator_efficiency: c.range(
            "auxiliary.alternator_efficiency",
            a.alternator_efficiency,
            ALTERNATOR_EFFICIENCY,
        )?,
        dc_dc_efficiency: c.range(
            "auxiliary.dc_dc_efficiency",
            a.dc_dc_efficiency,
            DC_DC_EFFICIENCY,
        )?,
    })
}
