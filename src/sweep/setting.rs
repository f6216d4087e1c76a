//! Setting one numeric field of a vehicle spec by its dotted path (`battery.pack_capacity_kwh`)
//! in the spec's TOML table, before the spec is checked: the sweep's axes vary specs this way,
//! so that every point passes the spec's own range checks.

/// The optional numeric fields of the spec (README, "Vehicle spec"): an axis may set them on a
/// spec that leaves them out. Whether each is an integer.
const OPTIONAL_NUMERIC: [(&str, bool); 16] = [
    ("body.drag_coefficient", false),
    ("body.frontal_area_m2", false),
    ("body.rolling_resistance", false),
    ("body.air_density_kg_m3", false),
    ("body.road_load.f0_n", false),
    ("body.road_load.f1_n_per_kmh", false),
    ("body.road_load.f2_n_per_kmh2", false),
    ("body.road_load.test_mass_kg", false),
    ("battery.cells_in_series", true),
    ("battery.cells_in_parallel", false),
    ("battery.pack_voltage_v", false),
    ("battery.pack_capacity_kwh", false),
    ("engine.torque_scale", false),
    ("engine.max_power_kw", false),
    ("ecms.s", false),
    ("ecms.electric_drive_max_speed_kmh", false),
];

/// Why a field cannot be set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettingError {
    #[error(
        "the spec has no field `{0}` and it is not one of the optional numeric fields ({list})",
        list = optional_list()
    )]
    NoSuchField(String),
    #[error("`{0}` is {1} in the spec, not a number")]
    NotNumeric(String, &'static str),
    #[error("`{0}` is an integer field: {1} is not a whole number")]
    NotInteger(String, f64),
}

fn optional_list() -> String {
    OPTIONAL_NUMERIC
        .iter()
        .map(|(p, _)| *p)
        .collect::<Vec<_>>()
        .join(", ")
}

/// A numeric field as found in the spec: its value (`None` for an optional field left out) and
/// whether it is an integer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    pub value: Option<f64>,
    pub integer: bool,
}

/// The numeric field at `path`, or why there is none.
pub fn numeric_field(table: &toml::Table, path: &str) -> Result<Field, SettingError> {
    let mut parts: Vec<&str> = path.split('.').collect();
    let last = parts.pop().unwrap_or_default();
    let mut current = Some(table);
    for part in &parts {
        current = current
            .and_then(|t| t.get(*part))
            .and_then(|v| v.as_table());
    }
    match current.and_then(|t| t.get(last)) {
        Some(toml::Value::Float(f)) => Ok(Field {
            value: Some(*f),
            integer: false,
        }),
        Some(toml::Value::Integer(i)) => Ok(Field {
            value: Some(*i as f64),
            integer: true,
        }),
        Some(other) => Err(SettingError::NotNumeric(path.into(), other.type_str())),
        None => OPTIONAL_NUMERIC
            .iter()
            .find(|(p, _)| *p == path)
            .map(|&(_, integer)| Field {
                value: None,
                integer,
            })
            .ok_or_else(|| SettingError::NoSuchField(path.into())),
    }
}

/// Sets the numeric field at `path` to `value` (an integer field takes a whole number).
pub fn set_number(table: &mut toml::Table, path: &str, value: f64) -> Result<(), SettingError> {
    let field = numeric_field(table, path)?;
    let new = if field.integer {
        if value.fract() != 0.0 || !value.is_finite() || value.abs() > 9.0e15 {
            return Err(SettingError::NotInteger(path.into(), value));
        }
        toml::Value::Integer(value as i64)
    } else {
        toml::Value::Float(value)
    };
    let mut parts: Vec<&str> = path.split('.').collect();
    let last = parts.pop().unwrap_or_default();
    let mut current = table;
    for part in parts {
        // numeric_field found the tables of the path, or the field is optional (in a section
        // every spec has, or in `[body.road_load]`, which is created).
        current = current
            .entry(part)
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
            .ok_or_else(|| SettingError::NoSuchField(path.into()))?;
    }
    current.insert(last.to_string(), new);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> toml::Table {
        "[battery]\nsoc_min = 0.15\n[battery.cell]\ncapacity_ah = 5.0\n[ecms]\ntorque_grid_points = 41\nname = \"x\"\n"
            .parse()
            .unwrap()
    }

    #[test]
    fn sets_floats_integers_and_optional_fields() {
        let mut t = spec();
        set_number(&mut t, "battery.cell.capacity_ah", 6.5).unwrap();
        set_number(&mut t, "ecms.torque_grid_points", 81.0).unwrap();
        set_number(&mut t, "battery.pack_capacity_kwh", 12.0).unwrap();
        assert_eq!(t["battery"]["cell"]["capacity_ah"].as_float(), Some(6.5));
        assert_eq!(t["ecms"]["torque_grid_points"].as_integer(), Some(81));
        assert_eq!(t["battery"]["pack_capacity_kwh"].as_float(), Some(12.0));
    }

    #[test]
    fn refuses_unknown_non_numeric_and_fractional_integer_fields() {
        let mut t = spec();
        assert_eq!(
            set_number(&mut t, "battery.cell.mass_kg", 1.0),
            Err(SettingError::NoSuchField("battery.cell.mass_kg".into()))
        );
        assert_eq!(
            set_number(&mut t, "ecms.name", 1.0),
            Err(SettingError::NotNumeric("ecms.name".into(), "string"))
        );
        assert_eq!(
            set_number(&mut t, "ecms.torque_grid_points", 40.5),
            Err(SettingError::NotInteger(
                "ecms.torque_grid_points".into(),
                40.5
            ))
        );
        assert_eq!(t, spec(), "a refused setting changes nothing");
    }
}
