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
use crate::table::{Table1, Table2};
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

/// A number as messages show it: as written for everyday magnitudes, in scientific notation
/// when it is huge or tiny (`1e308`, not 309 digits).
pub fn show(v: f64) -> String {
    let magnitude = v.abs();
    if magnitude.is_finite() && magnitude != 0.0 && !(1e-4..1e6).contains(&magnitude) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A parser message with every number of more than 20 characters in scientific notation (serde
/// writes `1e308` out in full).
fn shorten_numbers(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(start) = rest.find(|ch: char| ch.is_ascii_digit()) {
        let end = rest[start..]
            .find(|ch: char| !(ch.is_ascii_digit() || ch == '.'))
            .map_or(rest.len(), |e| start + e);
        let number = &rest[start..end];
        out.push_str(&rest[..start]);
        match number.parse::<f64>() {
            Ok(v) if number.len() > 20 => out.push_str(&show(v)),
            _ => out.push_str(number),
        }
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

/// A field's physical range, from `min` to `max` with both ends included unless marked open,
/// and the reason for it (which the error message gives).
#[derive(Debug, Clone, Copy)]
struct Bounds {
    min: f64,
    max: f64,
    min_open: bool,
    max_open: bool,
    why: &'static str,
}

impl Bounds {
    /// `[min, max]`.
    const fn closed(min: f64, max: f64, why: &'static str) -> Self {
        Self {
            min,
            max,
            min_open: false,
            max_open: false,
            why,
        }
    }

    /// `(min, max]`.
    const fn above(min: f64, max: f64, why: &'static str) -> Self {
        Self {
            min_open: true,
            ..Self::closed(min, max, why)
        }
    }

    /// `[min, max)`.
    const fn below(min: f64, max: f64, why: &'static str) -> Self {
        Self {
            max_open: true,
            ..Self::closed(min, max, why)
        }
    }

    /// Whether `v` lies in the range (never for NaN).
    fn contains(&self, v: f64) -> bool {
        let above_min = if self.min_open {
            v > self.min
        } else {
            v >= self.min
        };
        let below_max = if self.max_open {
            v < self.max
        } else {
            v <= self.max
        };
        above_min && below_max
    }
}

impl std::fmt::Display for Bounds {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "in {}{}, {}{} ({})",
            if self.min_open { '(' } else { '[' },
            show(self.min),
            show(self.max),
            if self.max_open { ')' } else { ']' },
            self.why
        )
    }
}

/// What is wrong with `v` outside its range, `None` inside it.
fn out_of_range(v: f64, bounds: Bounds) -> Option<String> {
    (!bounds.contains(v)).then(|| format!("{} is out of range: must be {bounds}", show(v)))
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
    /// A whole number, read as a float so that any number gets the range message.
    cells_in_series: Option<f64>,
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
    /// A whole number, read as a float so that any number gets the range message.
    torque_grid_points: f64,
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

    /// The span of a dotted path such as `transmission.gear_ratios[3]` or
    /// `engine.fuel_map.fuel_g_s[2][5]`.
    fn span(&self, path: &str) -> Option<Range<usize>> {
        let doc = self.doc.as_ref()?;
        let mut table = doc.get_ref();
        let mut span = None;
        let mut parts = path.split('.').peekable();
        while let Some(part) = parts.next() {
            let (key, indices) = part.split_at(part.find('[').unwrap_or(part.len()));
            let mut value = table.get(key)?;
            span = Some(value.span());
            // `[i]` or, in a nested array, `[i][j]`.
            for index in indices.split('[').skip(1) {
                let i = index.trim_end_matches(']').parse::<usize>().ok()?;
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
            Err(self.err(
                field,
                format!("{} is out of range: must be {valid}", show(value)),
            ))
        }
    }

    /// `v` if it lies in its physical range.
    fn range(&self, field: &str, v: f64, bounds: Bounds) -> Result<f64, SpecError> {
        match out_of_range(v, bounds) {
            Some(message) => Err(self.err(field, message)),
            None => Ok(v),
        }
    }

    /// `v` if it is a whole number in its physical range.
    fn whole(&self, field: &str, v: f64, bounds: Bounds) -> Result<f64, SpecError> {
        self.check(
            bounds.contains(v) && v.fract() == 0.0,
            field,
            v,
            &format!("a whole number {bounds}"),
        )?;
        Ok(v)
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
    {
        let v = v.get_ref();
        // A float, or an integer of any size, as written.
        let written = match (v.as_integer(), v.as_float()) {
            (Some(i), _) => Some((i.as_str(), u32::from_str_radix(i.as_str(), i.radix()).ok())),
            (None, Some(f)) => Some((f.as_str(), None)),
            (None, None) => None,
        };
        if let Some((text, version)) = written
            && !version.is_some_and(|n| (1..=SCHEMA_VERSION).contains(&n))
        {
            let text = match text.parse::<f64>() {
                Ok(v) if text.len() > 20 => show(v),
                _ => text.to_string(),
            };
            return Err(ctx.err(
                "schema_version",
                format!("schema version {text} is not one this hevsize reads: it reads versions 1 to {SCHEMA_VERSION}"),
            ));
        }
    }
    let spec: SpecFile = toml::from_str(text).map_err(|e| SpecError {
        file: path.to_path_buf(),
        text: text.to_string(),
        field: e.span().map(|s| ctx.path_at(s.start)).unwrap_or_default(),
        span: e.span(),
        message: shorten_numbers(e.message().trim()),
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
    let a = &s.auxiliary;
    let auxiliary = Auxiliary {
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

// [body], [body.road_load]
const MASS_KG: Bounds = Bounds::closed(
    50.0,
    100_000.0,
    "from a light quadricycle to a heavy truck with its load",
);
const DRAG_COEFFICIENT: Bounds = Bounds::closed(
    0.1,
    2.0,
    "record cars reach 0.2, vans 0.3-0.4, trucks 0.6-1.0",
);
const FRONTAL_AREA_M2: Bounds =
    Bounds::closed(0.3, 20.0, "a motorcycle's 0.6 m2 to a truck's 10 m2");
const ROLLING_RESISTANCE: Bounds =
    Bounds::closed(0.0, 0.1, "road tyres roll at 0.005-0.015; 0.1 is deep sand");
const WHEEL_RADIUS_M: Bounds =
    Bounds::closed(0.1, 2.0, "a scooter's 0.15 m to a mining truck's 1.8 m");
const ROTATING_INERTIA_KG_M2: Bounds = Bounds::closed(
    0.0,
    10_000.0,
    "wheels and driveline at the axle: a car's few kg m2 to a truck's hundreds",
);
const AIR_DENSITY_KG_M3: Bounds = Bounds::closed(
    0.5,
    2.0,
    "1.2 at sea level, 0.74 at 5000 m; cold dense air 1.45",
);
const F0_N: Bounds = Bounds::above(0.0, 100_000.0, "a car's 100-200 N to a truck's 3000 N");
const F1_N_PER_KMH: Bounds = Bounds::closed(
    -100.0,
    100.0,
    "the speed-linear term of a coast-down fit, a few N per km/h",
);
const F2_N_PER_KMH2: Bounds = Bounds::above(
    0.0,
    1.0,
    "the quadratic term: a car's 0.03, a van's 0.06, a truck's 0.2 N per (km/h)2",
);

fn build_body(c: &Ctx, b: &BodySpec) -> Result<Body, SpecError> {
    let inertia = c.range(
        "body.rotating_inertia_kg_m2",
        b.rotating_inertia_kg_m2,
        ROTATING_INERTIA_KG_M2,
    )?;
    let mass_kg = c.range("body.mass_kg", b.mass_kg, MASS_KG)?;
    Ok(Body {
        mass_kg,
        road_load: build_road_load(c, b, mass_kg)?,
        wheel_radius_m: c.range("body.wheel_radius_m", b.wheel_radius_m, WHEEL_RADIUS_M)?,
        rotating_inertia_kg_m2: inertia,
    })
}

// ---- physical ranges ----------------------------------------------------------------------
//
// One table per section. Each range spans the road vehicles the model covers, from a moped to a
// heavy truck, with margin; a value outside is a typing or unit error. The reason is part of the
// error message. Ranges that depend on another field (soc_max above soc_min, a motor's maximum
// speed above its base speed, ...) are checked after these.

// [transmission], [transmission.shift], [transmission.torque_converter]
const GEAR_RATIO: Bounds = Bounds::closed(
    0.2,
    20.0,
    "from a car's 0.5 overdrive to a truck's 15:1 crawler gear",
);
const GEAR_EFFICIENCY: Bounds =
    Bounds::closed(0.5, 1.0, "a gear set loses a few per cent; 1 is ideal");
const FINAL_DRIVE_RATIO: Bounds = Bounds::closed(
    1.0,
    20.0,
    "2-5 in cars, up to 7 in trucks, more with hub reductions",
);
const FINAL_DRIVE_EFFICIENCY: Bounds =
    Bounds::closed(0.5, 1.0, "an axle loses a few per cent; 1 is ideal");
const SHIFT_SPEED_RPM: Bounds = Bounds::closed(
    300.0,
    20_000.0,
    "loaded engine speeds, from under a truck diesel's 500 rpm to a motorcycle's 20 000 rpm",
);
const TORQUE_RESERVE: Bounds =
    Bounds::closed(0.5, 1.0, "the share of the full load a gear may ask for");
const LOCKUP_SPEED_RPM: Bounds = Bounds::closed(
    300.0,
    20_000.0,
    "engine speeds, from under a truck diesel's 500 rpm to a motorcycle's 20 000 rpm",
);

// [engine], [engine.full_load], [engine.motoring], [engine.fuel_map], [engine.fuel]
const IDLE_SPEED_RPM: Bounds = Bounds::closed(
    300.0,
    2_000.0,
    "large diesels idle at 500 rpm, small petrol engines at up to 1000 rpm",
);
const TORQUE_SCALE: Bounds = Bounds::closed(
    0.1,
    10.0,
    "a map scaled to another engine of its kind, from a tenth to ten times its torque",
);
const MAX_POWER_KW: Bounds = Bounds::closed(
    1.0,
    2_000.0,
    "from a moped's 1 kW to the strongest road vehicles",
);
const ENGINE_SPEED_RPM: Bounds = Bounds::closed(
    0.0,
    20_000.0,
    "from standstill to a motorcycle engine's 20 000 rpm",
);
const FULL_LOAD_TORQUE_NM: Bounds =
    Bounds::above(0.0, 5_000.0, "a heavy truck's diesel gives 3500 N m");
const MOTORING_TORQUE_NM: Bounds = Bounds::below(
    -2_000.0,
    0.0,
    "a drag torque, up to a heavy truck's engine brake",
);
const MAP_TORQUE_NM: Bounds = Bounds::closed(
    -2_000.0,
    5_000.0,
    "from motoring to a heavy truck's full load",
);
const FUEL_FLOW_G_S: Bounds = Bounds::closed(
    0.0,
    500.0,
    "a 2000 kW engine at 25 % efficiency burns 190 g/s",
);
const FUEL_DENSITY_KG_L: Bounds = Bounds::closed(
    0.05,
    1.5,
    "liquid hydrogen 0.07, petrol 0.74, diesel 0.83, heavy fuel oil 1.0",
);
const LOWER_HEATING_VALUE_MJ_KG: Bounds = Bounds::closed(
    10.0,
    150.0,
    "ammonia 19, methanol 20, petrol and diesel 43, hydrogen 120",
);
const CO2_G_L: Bounds = Bounds::closed(
    0.0,
    5_000.0,
    "hydrogen 0, petrol 2330, diesel 2640, heavy fuel oil 3100",
);

// [motor], [motor.losses]
const MOTOR_TORQUE_NM: Bounds = Bounds::closed(
    1.0,
    10_000.0,
    "from a belt starter's 50 N m to a truck's direct-drive machine",
);
const MOTOR_SPEED_RPM: Bounds = Bounds::closed(
    100.0,
    30_000.0,
    "traction machines turn at up to 20 000-30 000 rpm",
);
const LOSS_FRACTION: Bounds = Bounds::closed(
    0.0,
    1.0,
    "a share of the rated power; a machine losing all of it is no traction machine",
);

// [battery], [battery.cell]
const CELLS_IN_SERIES: Bounds = Bounds::closed(
    1.0,
    1_000.0,
    "about 220 lithium cells make an 800 V pack, 670 NiMH cells one",
);
const CELLS_IN_PARALLEL: Bounds = Bounds::closed(
    1.0,
    1_000.0,
    "strings of cells; fractions sweep capacity continuously",
);
const PACK_VOLTAGE_V: Bounds = Bounds::closed(
    12.0,
    1_500.0,
    "from a 12 V micro hybrid to the 1500 V DC limit of low voltage",
);
const PACK_CAPACITY_KWH: Bounds = Bounds::closed(
    0.05,
    2_000.0,
    "from a 12 V hybrid's 0.1 kWh to a heavy truck's 600 kWh",
);
const SOC_MIN: Bounds = Bounds::below(
    0.05,
    1.0,
    "below 5 % a cell's voltage collapses; eq. 6 holds from about 10 %",
);
const C_RATE: Bounds = Bounds::closed(
    0.1,
    100.0,
    "from an energy cell's 1 C to a power cell's 50 C pulses",
);
const SPECIFIC_ENERGY_WH_KG: Bounds = Bounds::closed(
    1.0,
    1_000.0,
    "supercapacitors 5, lead-acid 35, lithium cells up to 300",
);
const CELL_CAPACITY_AH: Bounds = Bounds::closed(
    0.1,
    2_000.0,
    "from a small cylindrical cell's 1 Ah to a large prismatic cell's 300 Ah",
);
const CELL_VOLTAGE_V: Bounds = Bounds::closed(1.0, 5.0, "NiMH 1.2 V to lithium's 4.2 V");
const OCV_BETA: Bounds = Bounds::closed(
    0.5,
    0.99,
    "eq. 6's curvature: a lithium cell's flat plateau needs about 0.9",
);
const CELL_RESISTANCE_MOHM: Bounds = Bounds::closed(
    0.01,
    1_000.0,
    "from a large cell's 0.2 mOhm to a small cell's 100 mOhm",
);

// [auxiliary]
const AUXILIARY_POWER_W: Bounds =
    Bounds::closed(0.0, 50_000.0, "from none to a coach's air conditioning");
const ALTERNATOR_EFFICIENCY: Bounds =
    Bounds::closed(0.3, 1.0, "claw-pole alternators reach 0.5-0.7; 1 is ideal");
const DC_DC_EFFICIENCY: Bounds =
    Bounds::closed(0.5, 1.0, "DC/DC converters reach 0.9-0.97; 1 is ideal");

// [ecms], [ecms.hysteresis]
const TORQUE_GRID_POINTS: Bounds = Bounds::closed(
    3.0,
    2_001.0,
    "enough to find a minimum, few enough to bound the work per step",
);
const ICE_MAX_EFFICIENCY: Bounds =
    Bounds::closed(0.1, 0.6, "eq. 9: the best engines reach 0.3-0.5");
const EQUIVALENCE_FACTOR: Bounds = Bounds::closed(
    0.0,
    100.0,
    "s is about 1-3 (eq. 8); 0 makes electric energy free",
);
const S_SEARCH: Bounds = Bounds::above(
    0.0,
    100.0,
    "the tuner's range of s, which is about 1-3 (eq. 8)",
);
const ELECTRIC_DRIVE_MAX_SPEED_KMH: Bounds =
    Bounds::closed(0.0, 500.0, "from never to any road speed");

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
        c.range(&f, r, GEAR_RATIO)?;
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
        c.range(
            &format!("transmission.gear_efficiencies[{i}]"),
            e,
            GEAR_EFFICIENCY,
        )?;
    }
    let final_drive_ratio = c.range(
        "transmission.final_drive_ratio",
        t.final_drive_ratio,
        FINAL_DRIVE_RATIO,
    )?;
    let final_drive_efficiency = c.range(
        "transmission.final_drive_efficiency",
        t.final_drive_efficiency,
        FINAL_DRIVE_EFFICIENCY,
    )?;
    let min = c.range(
        "transmission.shift.min_speed_rpm",
        t.shift.min_speed_rpm,
        SHIFT_SPEED_RPM,
    )?;
    let max = c.range(
        "transmission.shift.max_speed_rpm",
        t.shift.max_speed_rpm,
        SHIFT_SPEED_RPM,
    )?;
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
    let torque_reserve = c.range(
        "transmission.shift.torque_reserve",
        t.shift.torque_reserve,
        TORQUE_RESERVE,
    )?;
    let idle_rpm = engine.idle_speed_rad_s / RPM_TO_RAD_S;
    let lockup_field = "transmission.torque_converter.lockup_speed_rpm";
    let lockup = c.range(
        lockup_field,
        t.torque_converter.lockup_speed_rpm,
        LOCKUP_SPEED_RPM,
    )?;
    c.check(
        lockup >= idle_rpm,
        lockup_field,
        lockup,
        &format!("at least the engine idle speed ({idle_rpm} rpm)"),
    )?;
    Ok(Transmission {
        gear_ratios: t.gear_ratios.clone(),
        gear_efficiencies: t.gear_efficiencies.clone(),
        final_drive_ratio,
        final_drive_efficiency,
        shift: ShiftRule {
            min_speed_rad_s: min * RPM_TO_RAD_S,
            max_speed_rad_s: max * RPM_TO_RAD_S,
            torque_reserve,
        },
        lockup_speed_rad_s: lockup * RPM_TO_RAD_S,
    })
}

/// The first fault of an axis in its file's units: `(Some(point), what)` for a point out of its
/// range or not above the one before it, `(None, what)` for an axis of under 2 points.
fn axis_fault(points: &[f64], bounds: Bounds, unit: &str) -> Option<(Option<usize>, String)> {
    if points.len() < 2 {
        return Some((
            None,
            format!("axis needs at least 2 points, found {}", points.len()),
        ));
    }
    points.iter().enumerate().find_map(|(i, &p)| {
        if let Some(message) = out_of_range(p, bounds) {
            Some((Some(i), message))
        } else if i > 0 && p <= points[i - 1] {
            Some((
                Some(i),
                format!(
                    "axis must be strictly increasing, but point {i} ({} {unit}) is not above the one before it ({} {unit})",
                    show(p),
                    show(points[i - 1])
                ),
            ))
        } else {
            None
        }
    })
}

/// `field` or, for one of its points, `field[i]`.
fn indexed(field: &str, point: Option<usize>) -> String {
    match point {
        Some(i) => format!("{field}[{i}]"),
        None => field.to_string(),
    }
}

/// A torque curve over engine speed, its torques in `torque` (N m).
fn curve(c: &Ctx, field: &str, curve: &CurveSpec, torque: Bounds) -> Result<Table1, SpecError> {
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
    let speed_field = format!("{field}.speed_rpm");
    if let Some((point, message)) = axis_fault(&curve.speed_rpm, ENGINE_SPEED_RPM, "rpm") {
        return Err(c.err(&indexed(&speed_field, point), message));
    }
    for (i, &t) in curve.torque_nm.iter().enumerate() {
        c.range(&format!("{field}.torque_nm[{i}]"), t, torque)?;
    }
    let speeds = curve.speed_rpm.iter().map(|r| r * RPM_TO_RAD_S).collect();
    Table1::new(speeds, curve.torque_nm.clone()).map_err(|e| c.err(field, e.to_string()))
}

fn build_engine(c: &Ctx, e: &EngineSpec) -> Result<Engine, SpecError> {
    let scale = c.range("engine.torque_scale", e.torque_scale, TORQUE_SCALE)?;
    let idle_rpm = c.range("engine.idle_speed_rpm", e.idle_speed_rpm, IDLE_SPEED_RPM)?;
    let mut full_load =
        curve(c, "engine.full_load", &e.full_load, FULL_LOAD_TORQUE_NM)?.scaled_values(scale);
    if let Some(p_kw) = e.max_power_kw {
        let p_w = c.range("engine.max_power_kw", p_kw, MAX_POWER_KW)? * 1e3;
        let capped = full_load
            .x()
            .iter()
            .zip(full_load.y())
            .map(|(w, t)| t.min(p_w / w))
            .collect();
        full_load = Table1::new(full_load.x().to_vec(), capped)
            .map_err(|err| c.err("engine.max_power_kw", err.to_string()))?;
    }
    let motoring = curve(c, "engine.motoring", &e.motoring, MOTORING_TORQUE_NM)?;
    let last_rpm = e.full_load.speed_rpm.last().copied().unwrap_or(0.0);
    c.check(
        idle_rpm < last_rpm,
        "engine.idle_speed_rpm",
        idle_rpm,
        &format!("below the top of the full-load curve ({last_rpm} rpm)"),
    )?;
    let fuel_map = fuel_map(c, &e.fuel_map)?.scaled(scale, scale);
    let f = &e.fuel;
    let fuel = Fuel {
        density_kg_l: c.range(
            "engine.fuel.density_kg_l",
            f.density_kg_l,
            FUEL_DENSITY_KG_L,
        )?,
        lower_heating_value_j_kg: c.range(
            "engine.fuel.lower_heating_value_mj_kg",
            f.lower_heating_value_mj_kg,
            LOWER_HEATING_VALUE_MJ_KG,
        )? * 1e6,
        co2_g_l: c.range("engine.fuel.co2_g_l", f.co2_g_l, CO2_G_L)?,
    };
    Ok(Engine {
        idle_speed_rad_s: idle_rpm * RPM_TO_RAD_S,
        full_load_nm: full_load,
        motoring_nm: motoring,
        fuel_map_g_s: fuel_map,
        fuel,
    })
}

/// A fuel map as written, in the file's units (rpm, N m, g/s), and where it is written.
struct MapInput {
    speed_rpm: Vec<f64>,
    torque_nm: Vec<f64>,
    rows: Vec<Vec<f64>>,
    source: MapSource,
}

/// Where a fuel map is written.
enum MapSource {
    /// In the spec, under `engine.fuel_map`.
    Inline,
    /// In a CSV file: its text and the byte ranges of the header line, of the header's torques
    /// and of each row's cells (its speed first).
    Csv {
        path: PathBuf,
        text: String,
        header_line: Range<usize>,
        header: Vec<Range<usize>>,
        rows: Vec<Vec<Range<usize>>>,
    },
}

/// A part of a fuel map that an error points at.
#[derive(Debug, Clone, Copy)]
enum MapPart {
    SpeedAxis(Option<usize>),
    TorqueAxis(Option<usize>),
    Rows,
    Row(usize),
    Value(usize, usize),
}

impl MapInput {
    /// An error at a part of the map: a field of the spec for an inline map, the file, line and
    /// column of a CSV map (the field is then `engine.fuel_map.csv`).
    fn err(&self, c: &Ctx, part: MapPart, message: String) -> SpecError {
        let field = "engine.fuel_map";
        match &self.source {
            MapSource::Inline => {
                let path = match part {
                    MapPart::SpeedAxis(i) => indexed(&format!("{field}.speed_rpm"), i),
                    MapPart::TorqueAxis(j) => indexed(&format!("{field}.torque_nm"), j),
                    MapPart::Rows => format!("{field}.fuel_g_s"),
                    MapPart::Row(i) => format!("{field}.fuel_g_s[{i}]"),
                    MapPart::Value(i, j) => format!("{field}.fuel_g_s[{i}][{j}]"),
                };
                c.err(&path, message)
            }
            MapSource::Csv {
                path,
                text,
                header_line,
                header,
                rows,
            } => {
                let cell = |i: usize, j: usize| rows.get(i).and_then(|r| r.get(j)).cloned();
                let header_line = Some(header_line.clone());
                let (span, what) = match part {
                    MapPart::SpeedAxis(Some(i)) => (cell(i, 0), "speed_rpm".to_string()),
                    MapPart::SpeedAxis(None) => (header_line, "speed_rpm".to_string()),
                    MapPart::TorqueAxis(Some(j)) => (
                        header.get(j).cloned(),
                        "torque_nm in the header".to_string(),
                    ),
                    MapPart::TorqueAxis(None) | MapPart::Rows => {
                        (header_line, "torque_nm in the header".to_string())
                    }
                    MapPart::Row(i) => (cell(i, 0), format!("row {i}")),
                    MapPart::Value(i, j) => {
                        let at = |axis: &[f64], k: usize| axis.get(k).map_or(f64::NAN, |v| *v);
                        (
                            cell(i, j + 1),
                            format!(
                                "fuel_g_s at {} rpm and {} N m",
                                show(at(&self.speed_rpm, i)),
                                show(at(&self.torque_nm, j))
                            ),
                        )
                    }
                };
                SpecError {
                    file: path.clone(),
                    text: text.clone(),
                    span,
                    field: format!("{field}.csv"),
                    message: format!("{what}: {message}"),
                }
            }
        }
    }
}

/// The fuel map (g/s by rad/s and N m): every axis point and flow in its range, the axes
/// strictly increasing, one row per speed and one flow per torque.
fn fuel_map(c: &Ctx, m: &FuelMapSpec) -> Result<Table2, SpecError> {
    let map = match (&m.csv, &m.speed_rpm, &m.torque_nm, &m.fuel_g_s) {
        (Some(csv), None, None, None) => read_fuel_map_csv(c, csv)?,
        (None, Some(s), Some(t), Some(f)) => MapInput {
            speed_rpm: s.clone(),
            torque_nm: t.clone(),
            rows: f.clone(),
            source: MapSource::Inline,
        },
        _ => {
            return Err(c.err("engine.fuel_map", "give either `csv` (a file beside the spec) or all of `speed_rpm`, `torque_nm` and `fuel_g_s`"));
        }
    };
    let (speeds, torques) = (map.speed_rpm.len(), map.torque_nm.len());
    if map.rows.len() != speeds {
        return Err(map.err(
            c,
            MapPart::Rows,
            format!(
                "{} rows for {speeds} speeds: give one row per speed",
                map.rows.len()
            ),
        ));
    }
    if let Some((i, row)) = map
        .rows
        .iter()
        .enumerate()
        .find(|(_, r)| r.len() != torques)
    {
        return Err(map.err(
            c,
            MapPart::Row(i),
            format!("row {i} has {} values for {torques} torques", row.len()),
        ));
    }
    if let Some((point, message)) = axis_fault(&map.speed_rpm, ENGINE_SPEED_RPM, "rpm") {
        return Err(map.err(c, MapPart::SpeedAxis(point), message));
    }
    if let Some((point, message)) = axis_fault(&map.torque_nm, MAP_TORQUE_NM, "N m") {
        return Err(map.err(c, MapPart::TorqueAxis(point), message));
    }
    for (i, row) in map.rows.iter().enumerate() {
        for (j, &flow) in row.iter().enumerate() {
            if let Some(message) = out_of_range(flow, FUEL_FLOW_G_S) {
                return Err(map.err(c, MapPart::Value(i, j), message));
            }
        }
    }
    let speeds_rad_s = map.speed_rpm.iter().map(|r| r * RPM_TO_RAD_S).collect();
    Table2::new(speeds_rad_s, map.torque_nm.clone(), &map.rows)
        .map_err(|e| c.err("engine.fuel_map", e.to_string()))
}

/// Byte ranges of the comma-separated cells of `text[line]`, each without its blanks.
fn cells(text: &str, line: &Range<usize>) -> Vec<Range<usize>> {
    let mut from = line.start;
    text[line.clone()]
        .split(',')
        .map(|cell| {
            let start = from + (cell.len() - cell.trim_start().len());
            from += cell.len() + 1;
            start..start + cell.trim().len()
        })
        .collect()
}

/// A fuel map CSV: `#` comments, a header `speed_rpm,<torque 1>,<torque 2>,...` (N m), then one
/// row per speed (rpm) of fuel flows (g/s); a UTF-8 byte-order mark first is allowed. The path
/// is relative to the spec file. Errors give the CSV's file, line and column.
fn read_fuel_map_csv(c: &Ctx, name: &str) -> Result<MapInput, SpecError> {
    let path = c.file.parent().unwrap_or(Path::new(".")).join(name);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        c.err(
            "engine.fuel_map.csv",
            format!("cannot read {}: {e}", path.display()),
        )
    })?;
    let bad = |span: Range<usize>, message: String| SpecError {
        file: path.clone(),
        text: text.clone(),
        span: Some(span),
        field: "engine.fuel_map.csv".to_string(),
        message,
    };
    // Lines without their ends, leaving out comments and blank lines.
    let start = if text.starts_with('\u{feff}') {
        '\u{feff}'.len_utf8()
    } else {
        0
    };
    let mut lines = Vec::new();
    let mut offset = start;
    for line in text[start..].split_inclusive('\n') {
        let content = line.trim_end_matches(['\n', '\r']);
        let trimmed = content.trim();
        if !trimmed.is_empty() && !trimmed.starts_with('#') {
            lines.push(offset..offset + content.len());
        }
        offset += line.len();
    }
    let Some(header_line) = lines.first() else {
        return Err(bad(
            start..start,
            "empty file: expected a header `speed_rpm,<torques>`".into(),
        ));
    };
    let header = cells(&text, header_line);
    if text[header[0].clone()] != *"speed_rpm" {
        return Err(bad(
            header[0].clone(),
            "the header must start with `speed_rpm`".into(),
        ));
    }
    let number = |span: &Range<usize>| {
        let s = &text[span.clone()];
        s.parse::<f64>()
            .map_err(|_| bad(span.clone(), format!("`{s}` is not a number")))
    };
    let torque_nm = header[1..]
        .iter()
        .map(number)
        .collect::<Result<Vec<_>, _>>()?;
    let mut speed_rpm = Vec::new();
    let mut rows = Vec::new();
    let mut spans = Vec::new();
    for line in &lines[1..] {
        let row = cells(&text, line);
        if row.len() != header.len() {
            return Err(bad(
                line.clone(),
                format!(
                    "{} values for {} torques in the header",
                    row.len() - 1,
                    torque_nm.len()
                ),
            ));
        }
        speed_rpm.push(number(&row[0])?);
        rows.push(row[1..].iter().map(number).collect::<Result<Vec<_>, _>>()?);
        spans.push(row);
    }
    Ok(MapInput {
        speed_rpm,
        torque_nm,
        rows,
        source: MapSource::Csv {
            header_line: header_line.clone(),
            header: header[1..].to_vec(),
            rows: spans,
            path,
            text,
        },
    })
}

fn build_motor(c: &Ctx, m: &MotorSpec) -> Result<Motor, SpecError> {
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

fn build_battery(c: &Ctx, b: &BatterySpec) -> Result<Battery, SpecError> {
    let cs = &b.cell;
    let f = |name: &str| format!("battery.cell.{name}");
    let cell = Cell {
        capacity_ah: c.range(&f("capacity_ah"), cs.capacity_ah, CELL_CAPACITY_AH)?,
        nominal_voltage_v: c.range(
            &f("nominal_voltage_v"),
            cs.nominal_voltage_v,
            CELL_VOLTAGE_V,
        )?,
        full_voltage_v: c.range(&f("full_voltage_v"), cs.full_voltage_v, CELL_VOLTAGE_V)?,
        ocv_beta: c.range(&f("ocv_beta"), cs.ocv_beta, OCV_BETA)?,
        discharge_resistance_ohm: c.range(
            &f("discharge_resistance_mohm"),
            cs.discharge_resistance_mohm,
            CELL_RESISTANCE_MOHM,
        )? * 1e-3,
        charge_resistance_ohm: c.range(
            &f("charge_resistance_mohm"),
            cs.charge_resistance_mohm,
            CELL_RESISTANCE_MOHM,
        )? * 1e-3,
    };
    let (series, parallel) = match (
        b.cells_in_series,
        b.cells_in_parallel,
        b.pack_voltage_v,
        b.pack_capacity_kwh,
    ) {
        (Some(s), Some(p), None, None) => {
            let series = c.whole("battery.cells_in_series", s, CELLS_IN_SERIES)?;
            let parallel = c.range("battery.cells_in_parallel", p, CELLS_IN_PARALLEL)?;
            (series as u32, parallel)
        }
        (None, None, Some(v), Some(e)) => {
            let series = Battery::series_for_voltage(
                &cell,
                c.range("battery.pack_voltage_v", v, PACK_VOLTAGE_V)?,
            );
            let kwh = c.range("battery.pack_capacity_kwh", e, PACK_CAPACITY_KWH)?;
            (
                series,
                kwh * 1e3 / (f64::from(series) * cell.nominal_voltage_v * cell.capacity_ah),
            )
        }
        _ => {
            return Err(c.err("battery", "give either `cells_in_series` and `cells_in_parallel`, or `pack_voltage_v` and `pack_capacity_kwh`"));
        }
    };
    let soc_min = c.range("battery.soc_min", b.soc_min, SOC_MIN)?;
    let soc_max = b.soc_max;
    c.check(
        soc_max > soc_min && soc_max <= 1.0,
        "battery.soc_max",
        soc_max,
        &format!("in (soc_min = {soc_min}, 1]"),
    )?;
    let c_rate = |name: &str, v: f64| c.range(&format!("battery.{name}"), v, C_RATE);
    Ok(Battery {
        cell,
        cells_in_series: series,
        cells_in_parallel: parallel,
        soc_min,
        soc_max,
        max_discharge_c_rate: c_rate("max_discharge_c_rate", b.max_discharge_c_rate)?,
        max_charge_c_rate: c_rate("max_charge_c_rate", b.max_charge_c_rate)?,
        specific_energy_wh_kg: c.range(
            "battery.specific_energy_wh_kg",
            b.specific_energy_wh_kg,
            SPECIFIC_ENERGY_WH_KG,
        )?,
    })
}

fn build_ecms(c: &Ctx, e: &EcmsSpec, battery: &Battery) -> Result<EcmsSettings, SpecError> {
    let n = c.whole(
        "ecms.torque_grid_points",
        e.torque_grid_points,
        TORQUE_GRID_POINTS,
    )?;
    let lo = c.range("ecms.s_search_min", e.s_search_min, S_SEARCH)?;
    let hi = c.range("ecms.s_search_max", e.s_search_max, S_SEARCH)?;
    c.check(
        hi > lo,
        "ecms.s_search_max",
        hi,
        &format!("above s_search_min ({lo})"),
    )?;
    let policy = match e.s_policy.as_str() {
        "constant" => {
            let s =
                e.s.ok_or_else(|| c.err("ecms.s", "the constant policy needs `s`"))?;
            SPolicy::Constant(c.range("ecms.s", s, EQUIVALENCE_FACTOR)?)
        }
        "soc_hysteresis" => {
            let h = e.hysteresis.as_ref().ok_or_else(|| {
                c.err(
                    "ecms.hysteresis",
                    "the soc_hysteresis policy needs an [ecms.hysteresis] table",
                )
            })?;
            let f = |name: &str| format!("ecms.hysteresis.{name}");
            for (name, s) in [("s_low", h.s_low), ("s_mid", h.s_mid), ("s_high", h.s_high)] {
                c.range(&f(name), s, EQUIVALENCE_FACTOR)?;
            }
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
            // Each bound inside the window first, so that a bad one is named, not its neighbour.
            for (name, soc) in [
                ("soc_min_2", h.soc_min_2),
                ("soc_max_1", h.soc_max_1),
                ("soc_max_2", h.soc_max_2),
            ] {
                c.check(
                    soc > lo_soc && soc < hi_soc,
                    &f(name),
                    soc,
                    &format!("inside the SoC window ({lo_soc}, {hi_soc})"),
                )?;
            }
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
                h.soc_max_2 > h.soc_max_1,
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
        ice_max_efficiency: c.range(
            "ecms.ice_max_efficiency",
            e.ice_max_efficiency,
            ICE_MAX_EFFICIENCY,
        )?,
        policy,
        s_search_min: lo,
        s_search_max: hi,
        electric_drive_max_speed_m_s: match e.electric_drive_max_speed_kmh {
            Some(v) => {
                c.range(
                    "ecms.electric_drive_max_speed_kmh",
                    v,
                    ELECTRIC_DRIVE_MAX_SPEED_KMH,
                )? / 3.6
            }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_show_as_written_unless_huge_or_tiny() {
        assert_eq!(show(1500.2), "1500.2");
        assert_eq!(show(-0.013), "-0.013");
        assert_eq!(show(0.0), "0");
        assert_eq!(show(999_999.0), "999999");
        assert_eq!(show(1e6), "1e6");
        assert_eq!(show(1e308), "1e308");
        assert_eq!(show(-1e308), "-1e308");
        assert_eq!(show(1e-308), "1e-308");
        assert_eq!(show(9_223_372_036_854_775_807.0), "9.223372036854776e18");
        assert_eq!(show(f64::NAN), "NaN");
        assert_eq!(show(f64::INFINITY), "inf");
    }

    #[test]
    fn parser_messages_lose_their_309_digits() {
        let digits = format!("1{}.0", "0".repeat(308));
        let message = format!("invalid type: floating point `{digits}`, expected u32");
        assert_eq!(
            shorten_numbers(&message),
            "invalid type: floating point `1e308`, expected u32"
        );
        // 20 characters or fewer stay as written, and so do the words around them.
        let short = "integer `18446744073709551616` as i128, expected f64 at 12.5";
        assert_eq!(shorten_numbers(short), short);
    }

    #[test]
    fn ranges_hold_their_ends_as_marked_and_never_nan() {
        let closed = Bounds::closed(0.5, 1.0, "why");
        assert!(closed.contains(0.5) && closed.contains(1.0) && !closed.contains(0.49));
        let below = Bounds::below(-2.0, 0.0, "why");
        assert!(below.contains(-2.0) && !below.contains(0.0));
        let above = Bounds::above(0.0, 5.0, "why");
        assert!(!above.contains(0.0) && above.contains(1e-308) && above.contains(5.0));
        for b in [closed, below, above] {
            assert!(!b.contains(f64::NAN) && !b.contains(f64::INFINITY));
        }
        assert_eq!(below.to_string(), "in [-2, 0) (why)");
        assert_eq!(
            out_of_range(1e308, Bounds::closed(1.0, 20_000.0, "r")).as_deref(),
            Some("1e308 is out of range: must be in [1, 20000] (r)")
        );
    }
}
