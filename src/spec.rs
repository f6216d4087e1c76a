//! The vehicle specification: a TOML schema (units in every field name, unknown fields refused)
//! and its validation into a checked [`Vehicle`]. Every error names the file, the line and
//! column, the field, and what would be valid.
//!
//! Schema version 1. Sections: `[body]` (with `road_load`), `[transmission]` (with
//! `[transmission.shift]` and `[transmission.torque_converter]`), `[engine]` (with `full_load`,
//! `motoring`, `fuel_map` and `fuel`), `[motor]` (with `losses`), `[battery]` (with `cell`),
//! `[auxiliary]`, `[ecms]` (with `hysteresis` for the SoC-hysteresis policy). The README
//! documents each field.

use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::ems::equivalence::{Hysteresis, SPolicy};
use crate::powertrain::RPM_TO_RAD_S;
use crate::powertrain::battery::{Battery, Cell};
use crate::powertrain::engine::{Engine, Fuel};
use crate::powertrain::motor::{LossModel, Motor};
use crate::powertrain::road::{Body, RoadLoad};
use crate::powertrain::transmission::{ShiftRule, Transmission};
use crate::table::{Table1, Table2, TableError};
use crate::vehicle::{Auxiliary, EcmsSettings, ElectricDrive, Vehicle};

/// The newest schema this program reads.
pub const SCHEMA_VERSION: u32 = 1;

/// A spec that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{}: {}{}", file.display(), location(text, span), if field.is_empty() { String::new() } else { format!("`{field}`: ") }, message)]
pub struct SpecError {
    pub file: PathBuf,
    /// The file's text, for rendering the offending line.
    pub text: String,
    /// Byte range of the offending value, where there is one.
    pub span: Option<Range<usize>>,
    /// Dotted path of the field (`battery.cell.capacity_ah`), empty for a file-level error.
    pub field: String,
    pub message: String,
}

impl SpecError {
    /// 1-based line and column of the span's start.
    pub fn line_column(&self) -> Option<(usize, usize)> {
        self.span.as_ref().map(|s| line_column(&self.text, s.start))
    }
}

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, column)
}

fn location(text: &str, span: &Option<Range<usize>>) -> String {
    match span {
        Some(s) => {
            let (l, c) = line_column(text, s.start);
            format!(":{l}:{c}")
        }
        None => String::new(),
    }
}

// ---- the schema ---------------------------------------------------------------------------

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecFile {
    schema_version: u32,
    name: String,
    body: BodySpec,
    transmission: TransmissionSpec,
    engine: EngineSpec,
    motor: MotorSpec,
    battery: BatterySpec,
    auxiliary: AuxiliarySpec,
    ecms: EcmsSpec,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BodySpec {
    mass_kg: f64,
    drag_coefficient: Option<f64>,
    frontal_area_m2: Option<f64>,
    rolling_resistance: Option<f64>,
    wheel_radius_m: f64,
    rotating_inertia_kg_m2: f64,
    air_density_kg_m3: Option<f64>,
    road_load: Option<RoadLoadSpec>,
}

/// `[body.road_load]`: coast-down coefficients instead of c_d, A and k_r.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RoadLoadSpec {
    f0_n: f64,
    f1_n_per_kmh: f64,
    f2_n_per_kmh2: f64,
    test_mass_kg: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TransmissionSpec {
    gear_ratios: Vec<f64>,
    gear_efficiencies: Vec<f64>,
    final_drive_ratio: f64,
    final_drive_efficiency: f64,
    shift: ShiftSpec,
    torque_converter: ConverterSpec,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShiftSpec {
    min_speed_rpm: f64,
    max_speed_rpm: f64,
    torque_reserve: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConverterSpec {
    lockup_speed_rpm: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct EngineSpec {
    idle_speed_rpm: f64,
    #[serde(default = "one")]
    torque_scale: f64,
    max_power_kw: Option<f64>,
    full_load: CurveSpec,
    motoring: CurveSpec,
    fuel_map: FuelMapSpec,
    fuel: FuelSpec,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CurveSpec {
    speed_rpm: Vec<f64>,
    torque_nm: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FuelMapSpec {
    csv: Option<String>,
    speed_rpm: Option<Vec<f64>>,
    torque_nm: Option<Vec<f64>>,
    fuel_g_s: Option<Vec<Vec<f64>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FuelSpec {
    density_kg_l: f64,
    lower_heating_value_mj_kg: f64,
    co2_g_l: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MotorSpec {
    peak_torque_nm: f64,
    continuous_torque_nm: f64,
    base_speed_rpm: f64,
    max_speed_rpm: f64,
    losses: LossSpec,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LossSpec {
    constant: f64,
    copper: f64,
    iron: f64,
    windage: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BatterySpec {
    cell: CellSpec,
    cells_in_series: Option<u32>,
    cells_in_parallel: Option<f64>,
    pack_voltage_v: Option<f64>,
    pack_capacity_kwh: Option<f64>,
    soc_min: f64,
    soc_max: f64,
    soc_initial: f64,
    max_discharge_c_rate: f64,
    max_charge_c_rate: f64,
    specific_energy_wh_kg: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CellSpec {
    capacity_ah: f64,
    nominal_voltage_v: f64,
    full_voltage_v: f64,
    ocv_beta: f64,
    discharge_resistance_mohm: f64,
    charge_resistance_mohm: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AuxiliarySpec {
    power_w: f64,
    alternator_efficiency: f64,
    dc_dc_efficiency: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct EcmsSpec {
    torque_grid_points: i64,
    ice_max_efficiency: f64,
    s_policy: String,
    s: Option<f64>,
    s_search_min: f64,
    s_search_max: f64,
    electric_drive_max_speed_kmh: Option<f64>,
    hysteresis: Option<HysteresisSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct HysteresisSpec {
    s_low: f64,
    s_mid: f64,
    s_high: f64,
    soc_min_1: f64,
    soc_min_2: f64,
    soc_max_1: f64,
    soc_max_2: f64,
}

// ---- locating fields ----------------------------------------------------------------------

/// The file being checked, to turn field paths into spans.
struct Ctx<'a> {
    file: &'a Path,
    text: &'a str,
    doc: Option<toml::Spanned<toml::de::DeTable<'a>>>,
}

impl<'a> Ctx<'a> {
    /// The dotted path of the deepest key whose key or value holds byte `offset` (empty when
    /// none does): names the field of a type, unknown-field or missing-field error.
    fn path_at(&self, offset: usize) -> String {
        fn walk(table: &toml::de::DeTable, offset: usize) -> Option<Vec<String>> {
            let holds = |r: Range<usize>| r.start <= offset && offset < r.end.max(r.start + 1);
            for (key, value) in table.iter() {
                let name = key.get_ref().to_string();
                // A table's span covers only its header: look inside it too.
                if let Some(inner) = value.get_ref().as_table()
                    && let Some(mut rest) = walk(inner, offset)
                {
                    rest.insert(0, name);
                    return Some(rest);
                }
                if holds(key.span()) || holds(value.span()) {
                    return Some(vec![name]);
                }
            }
            None
        }
        let path = self
            .doc
            .as_ref()
            .and_then(|doc| walk(doc.get_ref(), offset))
            .unwrap_or_default();
        path.join(".")
    }

    fn new(file: &'a Path, text: &'a str) -> Self {
        Self {
            file,
            text,
            doc: toml::de::DeTable::parse(text).ok(),
        }
    }

    /// The span of a dotted path such as `transmission.gear_ratios[3]`.
    fn span(&self, path: &str) -> Option<Range<usize>> {
        let doc = self.doc.as_ref()?;
        let mut table = doc.get_ref();
        let mut span = None;
        let mut parts = path.split('.').peekable();
        while let Some(part) = parts.next() {
            let (key, index) = match part.split_once('[') {
                Some((k, rest)) => (k, rest.trim_end_matches(']').parse::<usize>().ok()),
                None => (part, None),
            };
            let mut value = table.get(key)?;
            span = Some(value.span());
            if let Some(i) = index {
                let item = value.get_ref().as_array()?.get(i)?;
                span = Some(item.span());
                value = item;
            }
            if parts.peek().is_some() {
                table = value.get_ref().as_table()?;
            }
        }
        span
    }

    fn err(&self, field: &str, message: impl Into<String>) -> SpecError {
        // Point at the field, or at the nearest table that holds it.
        let mut span = self.span(field);
        let mut prefix = field;
        while span.is_none() {
            match prefix.rfind('.') {
                Some(i) => {
                    prefix = &prefix[..i];
                    span = self.span(prefix);
                }
                None => break,
            }
        }
        SpecError {
            file: self.file.to_path_buf(),
            text: self.text.to_string(),
            span,
            field: field.to_string(),
            message: message.into(),
        }
    }

    fn check(&self, ok: bool, field: &str, value: f64, valid: &str) -> Result<(), SpecError> {
        if ok && value.is_finite() {
            Ok(())
        } else {
            Err(self.err(field, format!("{value} is out of range: must be {valid}")))
        }
    }

    /// A value in (0, max]: a road vehicle's physical range.
    fn within(&self, field: &str, v: f64, max: f64) -> Result<f64, SpecError> {
        self.check(v > 0.0 && v <= max, field, v, &format!("> 0 and <= {max}"))?;
        Ok(v)
    }

    fn positive(&self, field: &str, v: f64) -> Result<f64, SpecError> {
        self.check(v > 0.0, field, v, "> 0")?;
        Ok(v)
    }

    fn non_negative(&self, field: &str, v: f64) -> Result<f64, SpecError> {
        self.check(v >= 0.0, field, v, ">= 0")?;
        Ok(v)
    }

    /// An efficiency or other fraction in (0, 1].
    fn fraction(&self, field: &str, v: f64) -> Result<f64, SpecError> {
        self.check(v > 0.0 && v <= 1.0, field, v, "in (0, 1]")?;
        Ok(v)
    }

    fn open_unit(&self, field: &str, v: f64) -> Result<f64, SpecError> {
        self.check(v > 0.0 && v < 1.0, field, v, "in (0, 1)")?;
        Ok(v)
    }

    fn table_err(&self, field: &str, axis: &str, e: TableError) -> SpecError {
        let at = match &e {
            TableError::NotIncreasing { index, .. } | TableError::NotFinite { index } => {
                format!("{axis}[{index}]")
            }
            _ => axis.to_string(),
        };
        let path = if at.is_empty() {
            field.to_string()
        } else {
            format!("{field}.{at}")
        };
        self.err(&path, e.to_string())
    }
}

// ---- loading ------------------------------------------------------------------------------

/// Reads and checks a vehicle spec file.
pub fn load(path: &Path) -> Result<Vehicle, SpecError> {
    let text = std::fs::read_to_string(path).map_err(|e| SpecError {
        file: path.to_path_buf(),
        text: String::new(),
        span: None,
        field: String::new(),
        message: format!("cannot read the spec file: {e}"),
    })?;
    parse(path, &text)
}

/// Checks spec text; `path` names it in errors and anchors relative file names in it.
pub fn parse(path: &Path, text: &str) -> Result<Vehicle, SpecError> {
    let ctx = Ctx::new(path, text);
    // The version first, so that a newer file is told so rather than given field errors.
    if let Some(doc) = &ctx.doc
        && let Some(v) = doc.get_ref().get("schema_version")
        && let Some(n) = v
            .get_ref()
            .as_integer()
            .and_then(|i| i.as_str().parse::<i64>().ok())
        && (n < 1 || n > i64::from(SCHEMA_VERSION))
    {
        return Err(ctx.err(
            "schema_version",
            format!("schema version {n} is not one this hevsize reads: it reads versions 1 to {SCHEMA_VERSION}"),
        ));
    }
    let spec: SpecFile = toml::from_str(text).map_err(|e| SpecError {
        file: path.to_path_buf(),
        text: text.to_string(),
        field: e.span().map(|s| ctx.path_at(s.start)).unwrap_or_default(),
        span: e.span(),
        message: e.message().trim().to_string(),
    })?;
    build(&ctx, spec)
}

fn build(c: &Ctx, s: SpecFile) -> Result<Vehicle, SpecError> {
    let version = f64::from(s.schema_version);
    c.check(
        (1..=SCHEMA_VERSION).contains(&s.schema_version),
        "schema_version",
        version,
        &format!("from 1 to {SCHEMA_VERSION}"),
    )?;
    let body = build_body(c, &s.body)?;
    let engine = build_engine(c, &s.engine)?;
    let transmission = build_transmission(c, &s.transmission, &engine)?;
    let motor = build_motor(c, &s.motor)?;
    let battery = build_battery(c, &s.battery)?;
    let auxiliary = Auxiliary {
        power_w: c.non_negative("auxiliary.power_w", s.auxiliary.power_w)?,
        alternator_efficiency: c.fraction(
            "auxiliary.alternator_efficiency",
            s.auxiliary.alternator_efficiency,
        )?,
        dc_dc_efficiency: c.fraction("auxiliary.dc_dc_efficiency", s.auxiliary.dc_dc_efficiency)?,
    };
    let ecms = build_ecms(c, &s.ecms, &battery)?;
    let b = &s.battery;
    let soc_initial = b.soc_initial;
    c.check(
        soc_initial >= b.soc_min && soc_initial <= b.soc_max,
        "battery.soc_initial",
        soc_initial,
        &format!("inside the SoC window [{}, {}]", b.soc_min, b.soc_max),
    )?;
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
        },
    };
    check_battery_can_drive_motor(c, &vehicle)?;
    Ok(vehicle)
}

/// Upper ends of the body's physical ranges: road vehicles, from a quadricycle to a heavy truck.
const BODY_LIMITS: [(&str, f64); 5] = [
    ("mass_kg", 100_000.0),
    ("drag_coefficient", 2.0),
    ("frontal_area_m2", 20.0),
    ("wheel_radius_m", 2.0),
    ("air_density_kg_m3", 2.0),
];

fn body_limit(name: &str) -> f64 {
    BODY_LIMITS
        .iter()
        .find(|(n, _)| *n == name)
        .map_or(f64::MAX, |(_, m)| *m)
}

fn build_body(c: &Ctx, b: &BodySpec) -> Result<Body, SpecError> {
    let within = |name: &str, v: f64| c.within(&format!("body.{name}"), v, body_limit(name));
    let inertia = b.rotating_inertia_kg_m2;
    c.check(
        (0.0..=1e4).contains(&inertia),
        "body.rotating_inertia_kg_m2",
        inertia,
        ">= 0 and <= 10000",
    )?;
    let mass_kg = within("mass_kg", b.mass_kg)?;
    Ok(Body {
        mass_kg,
        road_load: build_road_load(c, b, mass_kg)?,
        wheel_radius_m: within("wheel_radius_m", b.wheel_radius_m)?,
        rotating_inertia_kg_m2: inertia,
    })
}

/// The body's road load from exactly one of its two forms: c_d, A and k_r (with the air
/// density), or the `[body.road_load]` coefficients.
fn build_road_load(c: &Ctx, b: &BodySpec, mass_kg: f64) -> Result<RoadLoad, SpecError> {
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
    let f2 = r.f2_n_per_kmh2;
    c.check(
        f2 > 0.0 && f2 <= 1.0,
        &f("f2_n_per_kmh2"),
        f2,
        "> 0 and <= 1",
    )?;
    let f1 = r.f1_n_per_kmh;
    c.check(
        f1.abs() <= 100.0,
        &f("f1_n_per_kmh"),
        f1,
        ">= -100 and <= 100",
    )?;
    let f0 = c.within(&f("f0_n"), r.f0_n, 1e5)?;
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
        test_mass_kg: c.within(&f("test_mass_kg"), r.test_mass_kg, body_limit("mass_kg"))?,
    })
}

/// The c_d, A and k_r form (eq. 11) as coefficients at the body's mass.
fn drag_and_rolling_road_load(
    c: &Ctx,
    [drag, area, rolling]: [f64; 3],
    air_density_kg_m3: Option<f64>,
    mass_kg: f64,
) -> Result<RoadLoad, SpecError> {
    c.check(
        (0.0..=0.1).contains(&rolling),
        "body.rolling_resistance",
        rolling,
        ">= 0 and <= 0.1",
    )?;
    let rho = air_density_kg_m3.ok_or_else(|| {
        c.err(
            "body.air_density_kg_m3",
            "missing: the drag_coefficient form needs the air density",
        )
    })?;
    let within = |name: &str, v: f64| c.within(&format!("body.{name}"), v, body_limit(name));
    Ok(RoadLoad::from_drag_and_rolling(
        mass_kg,
        within("drag_coefficient", drag)?,
        within("frontal_area_m2", area)?,
        rolling,
        within("air_density_kg_m3", rho)?,
    ))
}

fn build_transmission(
    c: &Ctx,
    t: &TransmissionSpec,
    engine: &Engine,
) -> Result<Transmission, SpecError> {
    if t.gear_ratios.is_empty() {
        return Err(c.err(
            "transmission.gear_ratios",
            "no gears: give at least one ratio",
        ));
    }
    for (i, &r) in t.gear_ratios.iter().enumerate() {
        let f = format!("transmission.gear_ratios[{i}]");
        c.positive(&f, r)?;
        if i > 0 && r >= t.gear_ratios[i - 1] {
            return Err(c.err(
                &f,
                format!(
                    "{r} is not below the gear before it ({}): ratios go from first gear down",
                    t.gear_ratios[i - 1]
                ),
            ));
        }
    }
    if t.gear_efficiencies.len() != t.gear_ratios.len() {
        return Err(c.err(
            "transmission.gear_efficiencies",
            format!(
                "{} efficiencies for {} gears: give one per gear",
                t.gear_efficiencies.len(),
                t.gear_ratios.len()
            ),
        ));
    }
    for (i, &e) in t.gear_efficiencies.iter().enumerate() {
        c.fraction(&format!("transmission.gear_efficiencies[{i}]"), e)?;
    }
    let min = c.positive("transmission.shift.min_speed_rpm", t.shift.min_speed_rpm)?;
    let max = t.shift.max_speed_rpm;
    c.check(
        max > min,
        "transmission.shift.max_speed_rpm",
        max,
        &format!("above shift.min_speed_rpm ({min})"),
    )?;
    let engine_max_rpm = engine.max_speed_rad_s() / RPM_TO_RAD_S;
    c.check(
        max <= engine_max_rpm + 1e-9,
        "transmission.shift.max_speed_rpm",
        max,
        &format!("at most the engine's highest full-load speed ({engine_max_rpm:.1} rpm)"),
    )?;
    let idle_rpm = engine.idle_speed_rad_s / RPM_TO_RAD_S;
    let lockup = t.torque_converter.lockup_speed_rpm;
    c.check(
        lockup >= idle_rpm,
        "transmission.torque_converter.lockup_speed_rpm",
        lockup,
        &format!("at least the engine idle speed ({idle_rpm} rpm)"),
    )?;
    Ok(Transmission {
        gear_ratios: t.gear_ratios.clone(),
        gear_efficiencies: t.gear_efficiencies.clone(),
        final_drive_ratio: c.positive("transmission.final_drive_ratio", t.final_drive_ratio)?,
        final_drive_efficiency: c.fraction(
            "transmission.final_drive_efficiency",
            t.final_drive_efficiency,
        )?,
        shift: ShiftRule {
            min_speed_rad_s: min * RPM_TO_RAD_S,
            max_speed_rad_s: max * RPM_TO_RAD_S,
            torque_reserve: c
                .fraction("transmission.shift.torque_reserve", t.shift.torque_reserve)?,
        },
        lockup_speed_rad_s: lockup * RPM_TO_RAD_S,
    })
}

fn curve(c: &Ctx, field: &str, curve: &CurveSpec) -> Result<Table1, SpecError> {
    if curve.torque_nm.len() != curve.speed_rpm.len() {
        return Err(c.err(
            &format!("{field}.torque_nm"),
            format!(
                "{} torques for {} speeds: give one torque per speed",
                curve.torque_nm.len(),
                curve.speed_rpm.len()
            ),
        ));
    }
    let speeds = curve.speed_rpm.iter().map(|r| r * RPM_TO_RAD_S).collect();
    Table1::new(speeds, curve.torque_nm.clone()).map_err(|e| c.table_err(field, "speed_rpm", e))
}

fn build_engine(c: &Ctx, e: &EngineSpec) -> Result<Engine, SpecError> {
    let scale = c.positive("engine.torque_scale", e.torque_scale)?;
    let idle = c.positive("engine.idle_speed_rpm", e.idle_speed_rpm)? * RPM_TO_RAD_S;
    let mut full_load = curve(c, "engine.full_load", &e.full_load)?.scaled_values(scale);
    for (i, &t) in e.full_load.torque_nm.iter().enumerate() {
        c.positive(&format!("engine.full_load.torque_nm[{i}]"), t)?;
    }
    if let Some(p_kw) = e.max_power_kw {
        let p_w = c.positive("engine.max_power_kw", p_kw)? * 1e3;
        let capped = full_load
            .x()
            .iter()
            .zip(full_load.y())
            .map(|(w, t)| t.min(p_w / w))
            .collect();
        full_load = Table1::new(full_load.x().to_vec(), capped)
            .map_err(|e| c.table_err("engine.full_load", "speed_rpm", e))?;
    }
    let motoring = curve(c, "engine.motoring", &e.motoring)?;
    for (i, &t) in e.motoring.torque_nm.iter().enumerate() {
        c.check(
            t < 0.0,
            &format!("engine.motoring.torque_nm[{i}]"),
            t,
            "< 0 (a drag torque)",
        )?;
    }
    let last_rpm = e.full_load.speed_rpm.last().copied().unwrap_or(0.0);
    c.check(
        e.idle_speed_rpm < last_rpm,
        "engine.idle_speed_rpm",
        e.idle_speed_rpm,
        &format!("below the top of the full-load curve ({last_rpm} rpm)"),
    )?;
    let fuel_map = fuel_map(c, &e.fuel_map)?.scaled(scale, scale);
    let fuel = Fuel {
        density_kg_l: c.positive("engine.fuel.density_kg_l", e.fuel.density_kg_l)?,
        lower_heating_value_j_kg: c.positive(
            "engine.fuel.lower_heating_value_mj_kg",
            e.fuel.lower_heating_value_mj_kg,
        )? * 1e6,
        co2_g_l: c.positive("engine.fuel.co2_g_l", e.fuel.co2_g_l)?,
    };
    Ok(Engine {
        idle_speed_rad_s: idle,
        full_load_nm: full_load,
        motoring_nm: motoring,
        fuel_map_g_s: fuel_map,
        fuel,
    })
}

fn fuel_map(c: &Ctx, m: &FuelMapSpec) -> Result<Table2, SpecError> {
    let field = "engine.fuel_map";
    let (speed_rpm, torque_nm, rows) = match (&m.csv, &m.speed_rpm, &m.torque_nm, &m.fuel_g_s) {
        (Some(csv), None, None, None) => read_fuel_map_csv(c, csv)?,
        (None, Some(s), Some(t), Some(f)) => (s.clone(), t.clone(), f.clone()),
        _ => {
            return Err(c.err(field, "give either `csv` (a file beside the spec) or all of `speed_rpm`, `torque_nm` and `fuel_g_s`"));
        }
    };
    if rows.len() != speed_rpm.len() {
        return Err(c.err(
            &format!("{field}.fuel_g_s"),
            format!(
                "{} rows for {} speeds: give one row per speed",
                rows.len(),
                speed_rpm.len()
            ),
        ));
    }
    for (i, row) in rows.iter().enumerate() {
        if row.len() != torque_nm.len() {
            return Err(c.err(
                &format!("{field}.fuel_g_s[{i}]"),
                format!(
                    "row {i} has {} values for {} torques",
                    row.len(),
                    torque_nm.len()
                ),
            ));
        }
        for (j, &v) in row.iter().enumerate() {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(c.err(
                    &format!("{field}.fuel_g_s[{i}]"),
                    format!("value {j} ({v}) must be a fuel flow >= 0"),
                ));
            }
        }
    }
    let speeds = speed_rpm
        .iter()
        .map(|r| r * RPM_TO_RAD_S)
        .collect::<Vec<_>>();
    Table2::new(speeds, torque_nm.clone(), &rows).map_err(|e| match e {
        TableError::NotIncreasing { .. } | TableError::TooShort(_)
            if Table1::new(speed_rpm.clone(), speed_rpm.clone()).is_err() =>
        {
            c.table_err(field, "speed_rpm", e)
        }
        other => c.table_err(field, "torque_nm", other),
    })
}

/// Speed axis (rpm), torque axis (N m) and one row of values per speed.
type MapAxesAndRows = (Vec<f64>, Vec<f64>, Vec<Vec<f64>>);

/// A fuel map CSV: `#` comments, a header `speed_rpm,<torque 1>,<torque 2>,...` (N m), then one
/// row per speed (rpm) of fuel flows (g/s). The path is relative to the spec file.
fn read_fuel_map_csv(c: &Ctx, name: &str) -> Result<MapAxesAndRows, SpecError> {
    let path = c.file.parent().unwrap_or(Path::new(".")).join(name);
    let field = "engine.fuel_map.csv";
    let text = std::fs::read_to_string(&path)
        .map_err(|e| c.err(field, format!("cannot read {}: {e}", path.display())))?;
    let bad =
        |line: usize, what: String| c.err(field, format!("{}:{line}: {what}", path.display()));
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim_start().starts_with('#') && !l.trim().is_empty());
    let (hline, header) = lines.next().ok_or_else(|| {
        bad(
            1,
            "empty file: expected a header `speed_rpm,<torques>`".into(),
        )
    })?;
    let mut cols = header.split(',').map(str::trim);
    if cols.next() != Some("speed_rpm") {
        return Err(bad(
            hline + 1,
            "the header must start with `speed_rpm`".into(),
        ));
    }
    let number = |line: usize, s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| bad(line, format!("`{s}` is not a number")))
    };
    let torque_nm = cols
        .map(|s| number(hline + 1, s))
        .collect::<Result<Vec<_>, _>>()?;
    let mut speed_rpm = Vec::new();
    let mut rows = Vec::new();
    for (i, line) in lines {
        let mut cells = line.split(',');
        speed_rpm.push(number(i + 1, cells.next().unwrap_or(""))?);
        let row = cells
            .map(|s| number(i + 1, s))
            .collect::<Result<Vec<_>, _>>()?;
        if row.len() != torque_nm.len() {
            return Err(bad(
                i + 1,
                format!(
                    "{} values for {} torques in the header",
                    row.len(),
                    torque_nm.len()
                ),
            ));
        }
        rows.push(row);
    }
    Ok((speed_rpm, torque_nm, rows))
}

fn build_motor(c: &Ctx, m: &MotorSpec) -> Result<Motor, SpecError> {
    let peak = c.positive("motor.peak_torque_nm", m.peak_torque_nm)?;
    let cont = c.positive("motor.continuous_torque_nm", m.continuous_torque_nm)?;
    c.check(
        cont <= peak,
        "motor.continuous_torque_nm",
        cont,
        &format!("at most the peak torque ({peak} N m)"),
    )?;
    let base = c.positive("motor.base_speed_rpm", m.base_speed_rpm)?;
    let max = m.max_speed_rpm;
    c.check(
        max > base,
        "motor.max_speed_rpm",
        max,
        &format!("above the base speed ({base} rpm)"),
    )?;
    let l = &m.losses;
    let losses = LossModel {
        constant: c.non_negative("motor.losses.constant", l.constant)?,
        copper: c.non_negative("motor.losses.copper", l.copper)?,
        iron: c.non_negative("motor.losses.iron", l.iron)?,
        windage: c.non_negative("motor.losses.windage", l.windage)?,
    };
    Ok(Motor {
        peak_torque_nm: peak,
        continuous_torque_nm: cont,
        base_speed_rad_s: base * RPM_TO_RAD_S,
        max_speed_rad_s: max * RPM_TO_RAD_S,
        losses,
    })
}

fn build_battery(c: &Ctx, b: &BatterySpec) -> Result<Battery, SpecError> {
    let cs = &b.cell;
    let cell = Cell {
        capacity_ah: c.positive("battery.cell.capacity_ah", cs.capacity_ah)?,
        nominal_voltage_v: c.positive("battery.cell.nominal_voltage_v", cs.nominal_voltage_v)?,
        full_voltage_v: c.positive("battery.cell.full_voltage_v", cs.full_voltage_v)?,
        ocv_beta: c.open_unit("battery.cell.ocv_beta", cs.ocv_beta)?,
        discharge_resistance_ohm: c.positive(
            "battery.cell.discharge_resistance_mohm",
            cs.discharge_resistance_mohm,
        )? * 1e-3,
        charge_resistance_ohm: c.positive(
            "battery.cell.charge_resistance_mohm",
            cs.charge_resistance_mohm,
        )? * 1e-3,
    };
    let (series, parallel) = match (
        b.cells_in_series,
        b.cells_in_parallel,
        b.pack_voltage_v,
        b.pack_capacity_kwh,
    ) {
        (Some(s), Some(p), None, None) => {
            c.check(s > 0, "battery.cells_in_series", f64::from(s), ">= 1")?;
            (s, c.positive("battery.cells_in_parallel", p)?)
        }
        (None, None, Some(v), Some(e)) => {
            let series =
                Battery::series_for_voltage(&cell, c.positive("battery.pack_voltage_v", v)?);
            let kwh = c.positive("battery.pack_capacity_kwh", e)?;
            (
                series,
                kwh * 1e3 / (f64::from(series) * cell.nominal_voltage_v * cell.capacity_ah),
            )
        }
        _ => {
            return Err(c.err("battery", "give either `cells_in_series` and `cells_in_parallel`, or `pack_voltage_v` and `pack_capacity_kwh`"));
        }
    };
    let soc_min = c.open_unit("battery.soc_min", b.soc_min)?;
    let soc_max = b.soc_max;
    c.check(
        soc_max > soc_min && soc_max <= 1.0,
        "battery.soc_max",
        soc_max,
        &format!("in (soc_min = {soc_min}, 1]"),
    )?;
    Ok(Battery {
        cell,
        cells_in_series: series,
        cells_in_parallel: parallel,
        soc_min,
        soc_max,
        max_discharge_c_rate: c.positive("battery.max_discharge_c_rate", b.max_discharge_c_rate)?,
        max_charge_c_rate: c.positive("battery.max_charge_c_rate", b.max_charge_c_rate)?,
        specific_energy_wh_kg: c
            .positive("battery.specific_energy_wh_kg", b.specific_energy_wh_kg)?,
    })
}

fn build_ecms(c: &Ctx, e: &EcmsSpec, battery: &Battery) -> Result<EcmsSettings, SpecError> {
    let n = e.torque_grid_points;
    c.check(
        (3..=2001).contains(&n),
        "ecms.torque_grid_points",
        n as f64,
        "a whole number from 3 to 2001",
    )?;
    let lo = c.positive("ecms.s_search_min", e.s_search_min)?;
    c.check(
        e.s_search_max > lo,
        "ecms.s_search_max",
        e.s_search_max,
        &format!("above s_search_min ({lo})"),
    )?;
    let policy = match e.s_policy.as_str() {
        "constant" => {
            let s =
                e.s.ok_or_else(|| c.err("ecms.s", "the constant policy needs `s`"))?;
            SPolicy::Constant(c.non_negative("ecms.s", s)?)
        }
        "soc_hysteresis" => {
            let h = e.hysteresis.as_ref().ok_or_else(|| {
                c.err(
                    "ecms.hysteresis",
                    "the soc_hysteresis policy needs an [ecms.hysteresis] table",
                )
            })?;
            let f = |name: &str| format!("ecms.hysteresis.{name}");
            c.non_negative(&f("s_low"), h.s_low)?;
            c.check(
                h.s_mid >= h.s_low,
                &f("s_mid"),
                h.s_mid,
                &format!(">= s_low ({})", h.s_low),
            )?;
            c.check(
                h.s_high >= h.s_mid,
                &f("s_high"),
                h.s_high,
                &format!(">= s_mid ({})", h.s_mid),
            )?;
            let (lo_soc, hi_soc) = (battery.soc_min, battery.soc_max);
            c.check(
                h.soc_min_1 > lo_soc && h.soc_min_1 < hi_soc,
                &f("soc_min_1"),
                h.soc_min_1,
                &format!("inside the SoC window ({lo_soc}, {hi_soc})"),
            )?;
            c.check(
                h.soc_min_2 > h.soc_min_1,
                &f("soc_min_2"),
                h.soc_min_2,
                &format!("above soc_min_1 ({})", h.soc_min_1),
            )?;
            c.check(
                h.soc_max_1 >= h.soc_min_2,
                &f("soc_max_1"),
                h.soc_max_1,
                &format!("at least soc_min_2 ({})", h.soc_min_2),
            )?;
            c.check(
                h.soc_max_2 > h.soc_max_1 && h.soc_max_2 < hi_soc,
                &f("soc_max_2"),
                h.soc_max_2,
                &format!(
                    "above soc_max_1 ({}) and below soc_max ({hi_soc})",
                    h.soc_max_1
                ),
            )?;
            SPolicy::Hysteresis(Hysteresis {
                s_low: h.s_low,
                s_mid: h.s_mid,
                s_high: h.s_high,
                soc_min_1: h.soc_min_1,
                soc_min_2: h.soc_min_2,
                soc_max_1: h.soc_max_1,
                soc_max_2: h.soc_max_2,
            })
        }
        other => {
            return Err(c.err(
                "ecms.s_policy",
                format!("unknown policy `{other}`: valid are `constant` and `soc_hysteresis`"),
            ));
        }
    };
    Ok(EcmsSettings {
        torque_grid_points: n as usize,
        ice_max_efficiency: c.fraction("ecms.ice_max_efficiency", e.ice_max_efficiency)?,
        policy,
        s_search_min: lo,
        s_search_max: e.s_search_max,
        electric_drive_max_speed_m_s: match e.electric_drive_max_speed_kmh {
            Some(v) => c.non_negative("ecms.electric_drive_max_speed_kmh", v)? / 3.6,
            None => f64::INFINITY,
        },
    })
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
    let p_max_w = ocv * ocv / (4.0 * b.resistance_ohm(true));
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
