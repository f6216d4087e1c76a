//! The per-step trace as CSV.

use crate::cycle::Cycle;
use crate::powertrain::RPM_TO_RAD_S;
use crate::sim::StepRecord;

/// Columns of `trace.csv`, with their units.
pub const TRACE_COLUMNS: [&str; 17] = [
    "cycle",
    "time_s",
    "speed_kmh",
    "phase",
    "gear",
    "mode",
    "engine_speed_rpm",
    "engine_torque_nm",
    "em_speed_rpm",
    "em_torque_nm",
    "brake_torque_nm",
    "fuel_rate_g_s",
    "battery_current_a",
    "battery_voltage_v",
    "soc",
    "s",
    "distance_km",
];

/// Writes records as CSV. `cycle_index` numbers consecutive cycles (1 for a single run);
/// `distance_km` is cumulative from `start_km`.
pub fn write_trace<'a>(
    out: &mut csv::Writer<Vec<u8>>,
    cycle: &Cycle,
    runs: impl IntoIterator<Item = &'a [StepRecord]>,
) -> csv::Result<()> {
    out.write_record(TRACE_COLUMNS)?;
    let mut distance_km = 0.0;
    let mut time_offset_s = 0.0;
    for (k, records) in runs.into_iter().enumerate() {
        let mut last_time = time_offset_s;
        for (i, r) in records.iter().enumerate() {
            distance_km += r.speed_m_s * cycle.step_duration_s(i) / 1000.0;
            let num = |v: f64, digits: usize| {
                if v.is_finite() {
                    format!("{v:.digits$}")
                } else {
                    String::new()
                }
            };
            last_time = time_offset_s + r.time_s;
            out.write_record([
                (k + 1).to_string(),
                num(last_time, 3),
                num(r.speed_m_s * 3.6, 3),
                cycle.phases[r.phase].name.clone(),
                r.gear.to_string(),
                r.mode.name().to_string(),
                num(r.engine_speed_rad_s / RPM_TO_RAD_S, 1),
                num(r.engine_torque_nm, 3),
                num(r.em_speed_rad_s / RPM_TO_RAD_S, 1),
                num(r.em_torque_nm, 3),
                num(r.brake_torque_nm, 3),
                num(r.fuel_rate_g_s, 5),
                num(r.battery_current_a, 3),
                num(r.battery_voltage_v, 3),
                num(r.soc, 6),
                num(r.s, 5),
                num(distance_km, 5),
            ])?;
        }
        time_offset_s = last_time - cycle.time_s[0];
    }
    out.flush()?;
    Ok(())
}

/// The trace as CSV bytes.
pub fn trace_csv<'a>(cycle: &Cycle, runs: impl IntoIterator<Item = &'a [StepRecord]>) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    write_trace(&mut w, cycle, runs).expect("writing CSV to memory does not fail");
    w.into_inner().expect("an in-memory writer flushes")
}
