//! The one precision policy of every number hevsize writes to a report file (`summary.toml`,
//! every CSV table, the `--json` summaries): each quantity, known by its name, is written to a
//! resolution an engineer reads it at, so that no file shows float noise such as
//! `4.9699999999999385` and none loses a digit a check value needs.
//!
//! A quantity is known by the unit suffix of its key or column (the project's naming rule,
//! README "Report columns"), else by its unitless name, else by the key of the table that holds
//! it (`losses_kwh.engine` is in kWh); anything else gets [`DEFAULT`].
//!
//! | quantity | names | written to |
//! |---|---|---|
//! | fuel consumption | `_l_100km` | 4 decimals (0.1 ml/100 km) |
//! | CO2 | `_g_km` | 3 decimals (mg/km) |
//! | electric consumption | `_wh_km` | 3 decimals |
//! | range per capacity | `_km_per_kwh` | 5 decimals |
//! | fuel rate | `_g_s` | 5 decimals (10 ug/s) |
//! | fuel mass | `_g` | 3 decimals (mg) |
//! | energy | `_kwh`, `_wh` | 4 decimals (0.1 Wh), 2 decimals (0.01 Wh) |
//! | power | `_kw` | 3 decimals (1 W) |
//! | torque | `_nm` | 3 decimals (mN m) |
//! | force | `_n` | 2 decimals |
//! | rotational speed | `_rpm` | 1 decimal |
//! | vehicle speed | `_kmh` | 3 decimals |
//! | distance | `_km`, `_mi` | 6 decimals (1 mm, 1.6 mm) |
//! | US units: CO2, electric consumption, fuel economy | `_g_mi`, `_wh_mi`, `_mpg` | 3 decimals |
//! | time | `_s` | 3 decimals (1 ms) |
//! | angular and linear speed | `_rad_s`, `_m_s` | 3 decimals |
//! | a rate per second (a controller gain) | `_per_s` | 6 significant digits |
//! | mass | `_kg` | 3 decimals (1 g) |
//! | current, voltage | `_a`, `_v` | 3 decimals |
//! | charge | `_ah` | 3 decimals |
//! | resistance | `_mohm` | 4 decimals (0.1 uOhm) |
//! | C-rate, percent | `_c_rate`, `_percent` | 3 decimals |
//! | fractions: SoC, utility factors, efficiencies, shares, savings, densities, balance ratios | `soc*`, `*_soc_*`, `utility_factor*`, `*efficiency*`, `*share*`, `*saving*`, `density`, `change_to_*`, `balance_limit`, `ecms_gap`, `prediction_difference`, `target_recovery`, `r_squared` | 6 decimals |
//! | equivalence factor (eq. 8) | `s`, `s_*` | 5 decimals |
//! | relative energy balance error | `energy_balance_error` | 3 significant digits |
//! | utility-factor coefficients (an input echoed) | `coefficients` | 9 significant digits |
//! | anything else | | 6 significant digits ([`DEFAULT`]) |
//!
//! Every fixed number of decimals keeps at least [`MIN_SIGNIFICANT`] significant digits, so a
//! small value is never rounded to zero (the charge-sustaining ratio 0.00006276614 is written
//! `0.0000628`, not `0.000063` as six decimals would give), down to a millionth of the
//! resolution's step ([`RESIDUE`]): below that a number is the residue of float arithmetic (an
//! f64 carries 16 digits: torques of 1000 N m that cancel leave 1e-13 N m), not a quantity, and
//! is written `0`. No number is written with more than 15 significant digits (what an f64 holds
//! exactly). The residue rule is absolute, per quantity: a residue of large cancelling terms
//! above a millionth of the step (none in today's reports: no written value but the energy
//! balance error has five leading zeros) is written as the small number it is. Zero is written
//! `0`, never `-0`. Integers (counts, cell numbers) are written as
//! they are; only floats are rounded. A rounded number is the f64 nearest the
//! rounded decimal, so writing it in its shortest form gives that decimal exactly, and rounding
//! it again gives it back (a report read back and written again, as `merge` does, is unchanged).

mod decimal;
mod digits;
mod text;

use serde::Serialize;

pub use digits::Fixed;
pub use text::{Number, rounded_text};

/// How finely a quantity is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolution {
    /// A fixed number of decimals (a resolution in the quantity's unit), with at least
    /// [`MIN_SIGNIFICANT`] significant digits.
    Decimals(i32),
    /// A number of significant digits, for quantities without a natural resolution.
    Significant(i32),
}

/// The fewest significant digits a number written to a fixed number of decimals keeps.
pub const MIN_SIGNIFICANT: i32 = 3;
/// Below this fraction of its resolution's step a number is the residue of float arithmetic
/// (a brake torque of -1.1e-13 N m, a millionth of a millionth of its 0.001 N m), written `0`.
pub const RESIDUE: f64 = 1e-6;
/// The resolution of a quantity the policy does not name.
pub const DEFAULT: Resolution = Resolution::Significant(6);
/// The most significant digits an f64 holds exactly.
const MAX_SIGNIFICANT: i32 = 15;

/// Resolutions by unit suffix, the most specific suffix first.
const BY_UNIT: [(&str, Resolution); 29] = [
    ("_l_100km", Resolution::Decimals(4)),
    ("_g_mi", Resolution::Decimals(3)),
    ("_wh_mi", Resolution::Decimals(3)),
    ("_mpg", Resolution::Decimals(3)),
    ("_mi", Resolution::Decimals(6)),
    ("_g_km", Resolution::Decimals(3)),
    ("_wh_km", Resolution::Decimals(3)),
    ("_km_per_kwh", Resolution::Decimals(5)),
    ("_g_s", Resolution::Decimals(5)),
    ("_kwh", Resolution::Decimals(4)),
    ("_mohm", Resolution::Decimals(4)),
    ("_wh", Resolution::Decimals(2)),
    ("_kw", Resolution::Decimals(3)),
    ("_nm", Resolution::Decimals(3)),
    ("_rpm", Resolution::Decimals(1)),
    ("_kmh", Resolution::Decimals(3)),
    ("_km", Resolution::Decimals(6)),
    ("_kg", Resolution::Decimals(3)),
    ("_ah", Resolution::Decimals(3)),
    ("_a", Resolution::Decimals(3)),
    ("_v", Resolution::Decimals(3)),
    ("_n", Resolution::Decimals(2)),
    ("_c_rate", Resolution::Decimals(3)),
    ("_percent", Resolution::Decimals(3)),
    ("_g", Resolution::Decimals(3)),
    ("_per_s", DEFAULT),
    ("_rad_s", Resolution::Decimals(3)),
    ("_m_s", Resolution::Decimals(3)),
    ("_s", Resolution::Decimals(3)),
];

/// A fraction (0..1 and the like): six decimals.
const FRACTION: Resolution = Resolution::Decimals(6);
/// Words that make a unitless name a fraction.
const FRACTION_WORDS: [&str; 6] = [
    "soc",
    "efficiency",
    "share",
    "saving",
    "density",
    "recovery",
];
/// Prefixes and whole names of fractions.
const FRACTION_NAMES: [&str; 7] = [
    "utility_factor",
    "sweep_utility_factor",
    "change_to_",
    "balance_limit",
    "ecms_gap",
    "prediction_difference",
    "r_squared",
];

/// The resolution of a quantity by its key or column name (the part after the last `.` of a
/// dotted sweep column), or `None` when the name says nothing of it.
pub fn resolution_of(name: &str) -> Option<Resolution> {
    let name = name.rsplit('.').next().unwrap_or(name);
    if let Some((_, r)) = BY_UNIT.iter().find(|(suffix, _)| name.ends_with(suffix)) {
        return Some(*r);
    }
    if name == "s" || name.starts_with("s_") {
        return Some(Resolution::Decimals(5));
    }
    if name == "energy_balance_error" {
        return Some(Resolution::Significant(3));
    }
    if name == "coefficients" {
        return Some(Resolution::Significant(9));
    }
    let fraction = name.split('_').any(|w| FRACTION_WORDS.contains(&w))
        || FRACTION_NAMES.iter().any(|p| name.starts_with(p));
    fraction.then_some(FRACTION)
}

/// The significant digits `value` (finite, not zero) is written with at `resolution`, or `None`
/// when it is written as zero: the residue of float arithmetic.
fn significant_digits(resolution: Resolution, value: f64) -> Option<i32> {
    let digits = match resolution {
        Resolution::Decimals(d) if value.abs() < RESIDUE * 10f64.powi(-d) => return None,
        Resolution::Decimals(d) => (leading_exponent(value) + 1 + d).max(MIN_SIGNIFICANT),
        Resolution::Significant(n) => n,
    };
    Some(digits.clamp(1, MAX_SIGNIFICANT))
}

/// The decimal exponent of the leading digit of `value` (finite, not zero): without a `log10`
/// where it is sure ([`decimal::sure_exponent`], the same exponent).
fn leading_exponent(value: f64) -> i32 {
    decimal::sure_exponent(value.abs()).unwrap_or_else(|| value.abs().log10().floor() as i32)
}

/// `value` rounded to `resolution`: the f64 nearest the rounded decimal. Not finite: as it is
/// (the report's finite check refuses it).
pub fn round_to(resolution: Resolution, value: f64) -> f64 {
    if !value.is_finite() || value == 0.0 {
        return if value == 0.0 { 0.0 } else { value };
    }
    let Some(significant) = significant_digits(resolution, value) else {
        return 0.0;
    };
    let rounded = decimal::to_significant(value, significant);
    if rounded.is_infinite() {
        // Rounded up past f64::MAX (15 digits of 1.7976931348623157e308): the value as it is.
        return value;
    }
    if rounded == 0.0 { 0.0 } else { rounded }
}

/// The step of the last digit `value` of the quantity `name` is written with (0.001 for a
/// torque of 332.926 N m; the resolution's own step for a residue written as zero): a written
/// number is within half of it of the computed one.
pub fn step(name: &str, value: f64) -> f64 {
    if !value.is_finite() || value == 0.0 {
        return 0.0;
    }
    let resolution = resolution_of(name).unwrap_or(DEFAULT);
    match (significant_digits(resolution, value), resolution) {
        (Some(digits), _) => 10f64.powi(leading_exponent(value) + 1 - digits),
        (None, Resolution::Decimals(d)) => 10f64.powi(-d),
        (None, Resolution::Significant(_)) => unreachable!("significant digits never zero a value"),
    }
}

/// `value` of the quantity `name`, rounded by the policy.
pub fn round(name: &str, value: f64) -> f64 {
    round_to(resolution_of(name).unwrap_or(DEFAULT), value)
}

/// `value` of the quantity `name` as a CSV field: rounded, in its shortest form (`5`, `0.25`).
pub fn text(name: &str, value: f64) -> String {
    rounded_text(resolution_of(name).unwrap_or(DEFAULT), value).to_string()
}

/// Every float of a tree rounded by the name of its key, or of the nearest enclosing key that
/// names a quantity.
pub fn round_tree(value: &mut toml::Value) {
    fn walk(value: &mut toml::Value, enclosing: Option<Resolution>) {
        match value {
            toml::Value::Float(f) => *f = round_to(enclosing.unwrap_or(DEFAULT), *f),
            toml::Value::Array(items) => items.iter_mut().for_each(|v| walk(v, enclosing)),
            toml::Value::Table(table) => {
                for (key, v) in table.iter_mut() {
                    walk(v, resolution_of(key).or(enclosing));
                }
            }
            _ => {}
        }
    }
    walk(value, None);
}

/// `value` serialised as JSON, every float rounded by the name of its key, or of the nearest
/// enclosing key that names a quantity (as [`round_tree`]); `null`s stay (`validate --json`
/// says "not stated" with one), integers stay integers.
pub fn rounded_json<T: Serialize + ?Sized>(value: &T) -> serde_json::Value {
    fn walk(value: &mut serde_json::Value, enclosing: Option<Resolution>) {
        match value {
            serde_json::Value::Number(n) if n.is_f64() => {
                let f = n.as_f64().expect("an f64 number");
                let rounded = round_to(enclosing.unwrap_or(DEFAULT), f);
                if let Some(r) = serde_json::Number::from_f64(rounded) {
                    *n = r;
                }
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(|v| walk(v, enclosing)),
            serde_json::Value::Object(map) => {
                for (key, v) in map.iter_mut() {
                    walk(v, resolution_of(key).or(enclosing));
                }
            }
            _ => {}
        }
    }
    let mut tree = serde_json::to_value(value).expect("reports are trees of numbers and text");
    walk(&mut tree, None);
    tree
}

/// A report (a summary, a table's row) as a tree of its keys in their order, every float rounded
/// by the policy. Fields that are `None` are left out, as in TOML.
pub fn rounded<T: Serialize + ?Sized>(report: &T) -> toml::Value {
    let mut tree = toml::Value::try_from(report).expect("reports are trees of numbers and text");
    round_tree(&mut tree);
    tree
}

/// The next state of the 64-bit LCG (Knuth's MMIX constants) the precision tests draw their
/// deterministic samples from.
#[cfg(test)]
fn lcg_next(state: u64) -> u64 {
    state
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn float_noise_goes_and_the_resolution_stays() {
        assert_eq!(text("time_0_50_kmh_s", 4.569999999999947), "4.57");
        assert_eq!(text("top_speed_kmh", 155.5000000000035), "155.5");
        assert_eq!(text("fc_cs_l_100km", 8.265329068334992), "8.2653");
        assert_eq!(text("co2_weighted_g_km", 46.93916863885707), "46.939");
        assert_eq!(text("motor.peak_torque_nm", 117.60000000000001), "117.6");
        assert_eq!(text("r_cda_km", 56.00617089764771), "56.006171");
        assert_eq!(text("utility_factor_r_cda", 0.785155384239987), "0.785155");
        assert_eq!(text("s_mid", 0.8944271909999159), "0.89443");
        assert_eq!(text("soc_final", 0.30000000000000004), "0.3");
        assert_eq!(text("battery_mass_kg", 248.8495575221239), "248.85");
    }

    #[test]
    fn small_values_keep_three_significant_digits() {
        // a pure decimal rounding would give 0.000063 and 0 here
        assert_eq!(text("change_to_fuel", 6.276614204503731e-5), "0.0000628");
        assert_eq!(text("fuel_l_100km", 1.2345678e-7), "0.000000123");
        assert_eq!(
            round("energy_balance_error", -6.524472464412417e-16),
            -6.52e-16
        );
        assert_eq!(text("unnamed_ratio", 1234567.891), "1234570");
    }

    #[test]
    fn the_step_is_that_of_the_last_digit() {
        assert!((step("peak_torque_nm", 332.92641155746736) - 1e-3).abs() < 1e-15);
        assert!((step("change_to_fuel", 6.276614204503731e-5) - 1e-7).abs() < 1e-20);
        assert!((step("unnamed_ratio", 1234567.891) - 10.0).abs() < 1e-9);
        assert_eq!(step("soc", 0.0), 0.0);
    }

    #[test]
    fn float_residue_is_zero() {
        // a millionth of the step and below: 1e-9 N m at 3 decimals
        assert_eq!(text("brake_torque_nm", -1.1368683772161603e-13), "0");
        assert_eq!(text("brake_torque_nm", 2e-9), "0.000000002");
        assert_eq!(step("brake_torque_nm", -1.1368683772161603e-13), 1e-3);
        // a relative quantity has no residue
        assert_eq!(round("energy_balance_error", 1e-300), 1e-300);
    }

    #[test]
    fn the_largest_floats_stay_finite() {
        assert_eq!(round("x_kw", f64::MAX), f64::MAX);
        assert_eq!(round("x_kw", -f64::MAX), -f64::MAX);
        assert_eq!(round("other", 1.7976931348623e308), 1.79769e308);
    }

    #[test]
    fn json_trees_round_by_key_and_keep_nulls_and_integers() {
        let ratio = 0.47 * 10.0; // 4.699999999999999
        assert_ne!(ratio, 4.7);
        let tree = rounded_json(&serde_json::json!({
            "soc": 0.30000000000000004,
            "cells": 16,
            "grid_chargeable": null,
            "losses_kwh": {"engine": 1.396098229742393},
            "gears": [{"ratio": ratio}],
        }));
        assert_eq!(
            tree.to_string(),
            r#"{"cells":16,"gears":[{"ratio":4.7}],"grid_chargeable":null,"losses_kwh":{"engine":1.3961},"soc":0.3}"#
        );
    }

    #[test]
    fn zero_is_never_negative_and_non_finite_stays() {
        assert_eq!(text("em_torque_nm", -0.0), "0");
        assert!(round("soc", f64::NAN).is_nan());
        assert_eq!(round("soc", f64::INFINITY), f64::INFINITY);
    }

    #[test]
    fn rounding_twice_is_rounding_once() {
        for v in [9.99996, 0.000123456, 12345.678912, 99.99999999, 1.0 / 3.0] {
            for name in ["x_kwh", "soc", "fuel_g", "energy_balance_error", "other"] {
                let once = round(name, v);
                assert_eq!(round(name, once), once, "{name} {v}");
            }
        }
    }

    #[test]
    fn names_find_their_quantity() {
        assert_eq!(resolution_of("losses_kwh"), Some(Resolution::Decimals(4)));
        assert_eq!(
            resolution_of("wheel_force_n"),
            Some(Resolution::Decimals(2))
        );
        assert_eq!(
            resolution_of("fuel_rate_g_s"),
            Some(Resolution::Decimals(5))
        );
        assert_eq!(
            resolution_of("fuel_at_ecms_end_soc_g"),
            Some(Resolution::Decimals(3))
        );
        assert_eq!(resolution_of("ki_per_s"), Some(DEFAULT));
        assert_eq!(
            resolution_of("shaft_speed_rad_s"),
            Some(Resolution::Decimals(3))
        );
        assert_eq!(resolution_of("band_soc_max"), Some(FRACTION));
        assert_eq!(resolution_of("recovered_share_eq13"), Some(FRACTION));
        assert_eq!(resolution_of("by_utility_factor"), None);
        assert_eq!(resolution_of("slope"), None);
    }

    #[test]
    fn a_tree_rounds_by_the_enclosing_key() {
        let mut tree: toml::Value = toml::from_str(
            "cells = 16\nsoc = 0.30000000000000004\n[losses_kwh]\nengine = 1.396098229742393\n\
             [[sweep]]\nco2_g_km = [118.10286805715796]\n",
        )
        .unwrap();
        round_tree(&mut tree);
        assert_eq!(tree["cells"].as_integer(), Some(16));
        assert_eq!(tree["soc"].as_float(), Some(0.3));
        assert_eq!(tree["losses_kwh"]["engine"].as_float(), Some(1.3961));
        assert_eq!(tree["sweep"][0]["co2_g_km"][0].as_float(), Some(118.103));
    }
}
