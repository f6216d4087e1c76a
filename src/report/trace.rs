//! The per-step trace as CSV, its numbers written by the precision policy
//! ([`crate::precision`]); a quantity that does not apply to a step (`s` where no ECMS ran) is
//! an empty field.

use crate::cycle::Cycle;
use crate::powertrain::RPM_TO_RAD_S;
use crate::precision::{DEFAULT, Resolution, resolution_of, rounded_text};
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

/// The report files that hold a trace: `simulate`'s, `power`'s charge-sustaining run and
/// `capacity`'s CD+CS test. Each is written by [`trace_csv`] alone, which checks every number
/// where it formats it (a non-finite one is an empty field), so their text is not scanned for
/// one again ([`super::finite::checked_where_formatted`]).
pub const TRACE_FILES: [&str; 3] = ["trace.csv", "cs_trace.csv", "cd_cs_trace.csv"];

/// Writes records as CSV. `cycle_index` numbers consecutive cycles (1 for a single run);
/// `distance_km` is cumulative from `start_km`.
pub fn write_trace<'a>(
    out: &mut csv::Writer<Vec<u8>>,
    cycle: &Cycle,
    runs: impl IntoIterator<Item = &'a [StepRecord]>,
) -> csv::Result<()> {
    out.write_record(TRACE_COLUMNS)?;
    // Each column's resolution (named as the column), found once rather than for every number.
    let [
        _,
        time_s,
        speed_kmh,
        _,
        _,
        _,
        engine_speed_rpm,
        engine_torque_nm,
        em_speed_rpm,
        em_torque_nm,
        brake_torque_nm,
        fuel_rate_g_s,
        battery_current_a,
        battery_voltage_v,
        soc,
        s,
        distance_km,
    ] = TRACE_COLUMNS.map(|c| resolution_of(c).unwrap_or(DEFAULT));
    let mut driven_km = 0.0;
    let mut time_offset_s = 0.0;
    for (k, records) in runs.into_iter().enumerate() {
        let mut last_time = time_offset_s;
        for (i, r) in records.iter().enumerate() {
            driven_km += r.speed_m_s * cycle.step_duration_s(i) / 1000.0;
            last_time = time_offset_s + r.time_s;
            // each field written as it is made, the record ended by an empty one
            out.write_field((k + 1).to_string())?;
            number(out, time_s, last_time)?;
            number(out, speed_kmh, r.speed_m_s * 3.6)?;
            out.write_field(&cycle.phases[r.phase].name)?;
            out.write_field(r.gear.to_string())?;
            out.write_field(r.mode.name())?;
            number(out, engine_speed_rpm, r.engine_speed_rad_s / RPM_TO_RAD_S)?;
            number(out, engine_torque_nm, r.engine_torque_nm)?;
            number(out, em_speed_rpm, r.em_speed_rad_s / RPM_TO_RAD_S)?;
            number(out, em_torque_nm, r.em_torque_nm)?;
            number(out, brake_torque_nm, r.brake_torque_nm)?;
            number(out, fuel_rate_g_s, r.fuel_rate_g_s)?;
            number(out, battery_current_a, r.battery_current_a)?;
            number(out, battery_voltage_v, r.battery_voltage_v)?;
            number(out, soc, r.soc)?;
            number(out, s, r.s)?;
            number(out, distance_km, driven_km)?;
            out.write_record(None::<&[u8]>)?;
        }
        time_offset_s = last_time - cycle.time_s[0];
    }
    out.flush()?;
    Ok(())
}

/// One number of a record, rounded by the policy; not finite (`s` where no ECMS ran), empty.
fn number(out: &mut csv::Writer<Vec<u8>>, resolution: Resolution, v: f64) -> csv::Result<()> {
    if v.is_finite() {
        out.write_field(rounded_text(resolution, v).as_str())
    } else {
        out.write_field("")
    }
}

/// The trace as CSV bytes.
pub fn trace_csv<'a>(cycle: &Cycle, runs: impl IntoIterator<Item = &'a [StepRecord]>) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    write_trace(&mut w, cycle, runs).expect("writing CSV to memory does not fail");
    w.into_inner().expect("an in-memory writer flushes")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ems::Mode;

    #[test]
    fn a_non_finite_number_is_never_written() {
        // every float of a record NaN or infinite: each is an empty field, so the text holds no
        // number that the scan of a report file would refuse
        let cycle = Cycle::parse_csv("two", "time_s,speed_kmh\n0,0\n1,36\n").unwrap();
        let record = StepRecord {
            time_s: 1.0,
            speed_m_s: 10.0,
            phase: 0,
            gear: 1,
            mode: Mode::Assist,
            engine_speed_rad_s: f64::NAN,
            engine_torque_nm: f64::INFINITY,
            em_speed_rad_s: f64::NEG_INFINITY,
            em_torque_nm: f64::NAN,
            brake_torque_nm: -f64::NAN,
            fuel_rate_g_s: f64::INFINITY,
            battery_current_a: f64::NAN,
            battery_voltage_v: f64::NAN,
            soc: f64::NAN,
            s: f64::NAN,
        };
        let bytes = trace_csv(&cycle, [[record].as_slice()]);
        assert_eq!(
            super::super::finite::first_non_finite("t.csv", &bytes),
            None
        );
        let text = String::from_utf8(bytes).unwrap();
        let row: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
        let empty: Vec<&str> = TRACE_COLUMNS
            .iter()
            .zip(&row)
            .filter(|(_, v)| v.is_empty())
            .map(|(c, _)| *c)
            .collect();
        assert_eq!(empty, &TRACE_COLUMNS[6..16]);
    }

    #[test]
    fn the_trace_files_are_written_by_trace_csv_alone() {
        // a trace file's name is spelled only here: every other writer takes it from
        // TRACE_FILES, beside trace_csv (test code, which writes files of its own, aside)
        fn sources(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
            for entry in std::fs::read_dir(dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() && !path.ends_with("tests") {
                    sources(&path, out);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    out.push(path);
                }
            }
        }
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut files = Vec::new();
        sources(&root, &mut files);
        assert!(files.len() > 50, "{} source files", files.len());
        let here = root.join("report/trace.rs");
        for file in files.iter().filter(|f| **f != here) {
            let text = std::fs::read_to_string(file).unwrap();
            let code = text.split("#[cfg(test)]").next().unwrap();
            for name in TRACE_FILES {
                let spelled = format!("\"{name}\"");
                assert!(
                    !code.contains(&spelled),
                    "{} spells {spelled}",
                    file.display()
                );
            }
            if code.contains("TRACE_FILES[") {
                assert!(code.contains("trace_csv("), "{}", file.display());
            }
        }
        let uses = files
            .iter()
            .filter(|f| **f != here && std::fs::read_to_string(f).unwrap().contains("TRACE_FILES["))
            .count();
        assert_eq!(uses, 3, "simulate, power and capacity write a trace");
    }

    #[test]
    fn every_value_is_under_its_column() {
        // One step with a distinct value for every column, read back by the header's names and
        // written to its column's resolution (1 decimal for rpm, 3 for N m, A, V and km/h, 5
        // for g/s and s, 6 for the SoC and km): the resolutions are bound by position, so a
        // column list and a record out of step show here.
        let cycle = Cycle::parse_csv("two", "time_s,speed_kmh\n0,0\n1,36\n").unwrap();
        let record = StepRecord {
            time_s: 1.0,
            speed_m_s: 10.012_345_6,
            phase: 0,
            gear: 3,
            mode: Mode::Assist,
            engine_speed_rad_s: 1100.2626 * RPM_TO_RAD_S,
            engine_torque_nm: 120.51234,
            em_speed_rad_s: 2200.1449 * RPM_TO_RAD_S,
            em_torque_nm: 35.25678,
            brake_torque_nm: -7.54321,
            fuel_rate_g_s: 0.875_432_1,
            battery_current_a: 41.123456,
            battery_voltage_v: 351.54321,
            soc: 0.625_123_45,
            s: 2.751_234_5,
        };
        let text = String::from_utf8(trace_csv(&cycle, [[record].as_slice()])).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header, TRACE_COLUMNS);
        let row: Vec<&str> = lines.next().unwrap().split(',').collect();
        let at = |name: &str| row[header.iter().position(|h| *h == name).unwrap()];
        let expected = [
            ("cycle", "1"),
            ("time_s", "1"),
            ("speed_kmh", "36.044"),
            ("gear", "3"),
            ("mode", Mode::Assist.name()),
            ("engine_speed_rpm", "1100.3"),
            ("engine_torque_nm", "120.512"),
            ("em_speed_rpm", "2200.1"),
            ("em_torque_nm", "35.257"),
            ("brake_torque_nm", "-7.543"),
            ("fuel_rate_g_s", "0.87543"),
            ("battery_current_a", "41.123"),
            ("battery_voltage_v", "351.543"),
            ("soc", "0.625123"),
            ("s", "2.75123"),
            ("distance_km", "0.010012"),
        ];
        for (name, value) in expected {
            assert_eq!(at(name), value, "{name}");
        }
    }
}
