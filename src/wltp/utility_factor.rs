//! Utility factors: the share of distance a plug-in hybrid drives charge-depleting, by the
//! distance it can (UN GTR 15 Annex 8; REFERENCE.md). The paper's Figure 2 curve and its phase
//! factors (eq. 2).
//!
//! Built in, all of the exponential-polynomial form UF(d) = 1 - exp(-sum_{i=1..10} C_i (d/d_n)^i)
//! with the EU coefficients C_i:
//! - `eu-2017`: Regulation (EU) 2017/1151 Sub-Annex 8, d_n = 800 km (the default);
//! - `eu-6e-bis`: Regulation (EU) 2023/443, Euro 6e-bis (new types from 2025), d_n = 2200 km;
//! - `eu-6e-bis-fcm`: Regulation (EU) 2023/443, Euro 6e-bis-FCM (from 2027), d_n = 4260 km.
//!
//! A user's own curve comes from a file (see [`UtilityFactor::from_file`]): the same form with
//! its own coefficients and d_n, or a table of (distance, UF) points joined by straight lines
//! (which keeps a monotone table monotone). Every curve is checked to be non-decreasing in [0, 1].

use std::path::Path;

use serde::{Deserialize, Serialize};

/// EU coefficients C_1..C_10 (Regulation (EU) 2017/1151 Sub-Annex 8; kept by 2023/443).
pub const EU_COEFFICIENTS: [f64; 10] = [
    26.25, -38.94, -631.05, 5964.83, -25095.0, 60380.2, -87517.0, 75513.8, -35749.0, 7154.94,
];

/// d_n of Regulation (EU) 2017/1151, km.
pub const EU_2017_NORM_DISTANCE_KM: f64 = 800.0;
/// d_n of Euro 6e-bis, Regulation (EU) 2023/443, km.
pub const EU_6E_BIS_NORM_DISTANCE_KM: f64 = 2200.0;
/// d_n of Euro 6e-bis-FCM (from 2027), Regulation (EU) 2023/443, km.
pub const EU_6E_BIS_FCM_NORM_DISTANCE_KM: f64 = 4260.0;

/// The names `--utility-factor` takes for the built-in curves, with their d_n.
pub const BUILT_IN: [(&str, f64); 3] = [
    ("eu-2017", EU_2017_NORM_DISTANCE_KM),
    ("eu-6e-bis", EU_6E_BIS_NORM_DISTANCE_KM),
    ("eu-6e-bis-fcm", EU_6E_BIS_FCM_NORM_DISTANCE_KM),
];

/// The largest d_n and table distance a user curve may have, km (a fleet's daily distances are
/// far below; the largest regulatory d_n is 4260 km).
pub const MAX_DISTANCE_KM: f64 = 100_000.0;

/// The most coefficients of a user's exponential-polynomial curve (the EU curve has 10).
pub const MAX_COEFFICIENTS: usize = 20;

/// Points at which a user curve is checked to be non-decreasing.
const CHECK_POINTS: usize = 10_000;

/// How a curve gives UF(d).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "form", rename_all = "snake_case")]
pub enum Shape {
    /// UF(d) = 1 - exp(-sum_i C_i (d/d_n)^i), with d held in [0, d_n].
    Exponential {
        coefficients: Vec<f64>,
        norm_distance_km: f64,
    },
    /// Straight lines through (0, 0) and the points (distance km, UF); flat after the last.
    Table {
        distance_km: Vec<f64>,
        utility_factor: Vec<f64>,
    },
}

/// A named utility-factor curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UtilityFactor {
    pub name: String,
    #[serde(flatten)]
    pub shape: Shape,
}

/// What is wrong with a user's curve: the file, its 1-based line where known, the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {}{message}", line.map(|l| format!(":{l}")).unwrap_or_default(), if field.is_empty() { String::new() } else { format!("{field}: ") })]
pub struct UfError {
    pub file: String,
    pub line: Option<usize>,
    pub field: String,
    pub message: String,
}

impl UtilityFactor {
    /// A built-in curve of the EU form with normalisation distance `norm_distance_km`.
    fn eu(name: &str, norm_distance_km: f64) -> Self {
        Self {
            name: name.into(),
            shape: Shape::Exponential {
                coefficients: EU_COEFFICIENTS.to_vec(),
                norm_distance_km,
            },
        }
    }

    /// Regulation (EU) 2017/1151, the paper's curve.
    pub fn eu_2017() -> Self {
        Self::eu("eu-2017", EU_2017_NORM_DISTANCE_KM)
    }

    /// A built-in curve by name, or a user's curve from a file (`.toml` or `.csv`).
    pub fn resolve(name_or_path: &str) -> Result<Self, UfError> {
        if let Some(&(name, d_n)) = BUILT_IN.iter().find(|(n, _)| *n == name_or_path) {
            return Ok(Self::eu(name, d_n));
        }
        let path = Path::new(name_or_path);
        if path.extension().is_none() && !path.exists() {
            return Err(UfError {
                file: name_or_path.into(),
                line: None,
                field: String::new(),
                message: format!(
                    "no built-in utility factor of that name (built in: {}) and no such file",
                    BUILT_IN.map(|b| b.0).join(", ")
                ),
            });
        }
        Self::from_file(path)
    }

    /// A user's curve from a file, named by its path.
    ///
    /// - TOML with `norm_distance_km` and `coefficients` (C_1, C_2, ...: the exponential form),
    ///   or with `distance_km` and `utility_factor` arrays (a table);
    /// - CSV with a `distance_km,utility_factor` header and one point a row (a table).
    ///
    /// Table distances increase, from >= 0 up to [`MAX_DISTANCE_KM`]; UF values are in [0, 1] and
    /// never decrease. An exponential curve has 1 to [`MAX_COEFFICIENTS`] finite coefficients, d_n
    /// in (0, [`MAX_DISTANCE_KM`]] km, and must not decrease on [0, d_n] (checked at 10 000
    /// points).
    pub fn from_file(path: &Path) -> Result<Self, UfError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| UfError {
            file: file.clone(),
            line: None,
            field: String::new(),
            message: format!("cannot read the utility-factor file: {e}"),
        })?;
        let is_csv = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
        let shape = if is_csv {
            table_from_csv(&file, &text)?
        } else {
            shape_from_toml(&file, &text)?
        };
        Ok(Self { name: file, shape })
    }

    /// The cumulative utility factor phi(d) for a distance in km.
    pub fn value(&self, distance_km: f64) -> f64 {
        match &self.shape {
            Shape::Exponential {
                coefficients,
                norm_distance_km,
            } => exponential(coefficients, *norm_distance_km, distance_km),
            Shape::Table {
                distance_km: d,
                utility_factor: u,
            } => table(d, u, distance_km),
        }
    }

    /// The distance beyond which the curve no longer rises: d_n, or the table's last distance.
    pub fn max_distance_km(&self) -> f64 {
        match &self.shape {
            Shape::Exponential {
                norm_distance_km, ..
            } => *norm_distance_km,
            Shape::Table { distance_km, .. } => *distance_km.last().expect("a table has points"),
        }
    }

    /// d_n for the exponential form.
    pub fn norm_distance_km(&self) -> Option<f64> {
        match &self.shape {
            Shape::Exponential {
                norm_distance_km, ..
            } => Some(*norm_distance_km),
            Shape::Table { .. } => None,
        }
    }

    /// The shortest distance at which the curve reaches `phi` (the inverse used by eq. 4-5, by
    /// bisection on the non-decreasing curve); `None` outside [0, UF(max distance)].
    pub fn distance_for_km(&self, phi: f64) -> Option<f64> {
        let end = self.max_distance_km();
        if !(0.0..=self.value(end)).contains(&phi) {
            return None;
        }
        let (mut lo, mut hi) = (0.0, end);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if self.value(mid) < phi {
                lo = mid
            } else {
                hi = mid
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// Paper eq. 2: phase-specific factors UF_j = phi(d_1 + ... + d_j) - sum_{l<j} UF_l for the
    /// consecutive phase distances (km) driven from the start of the charge-depleting test.
    pub fn phase_factors(&self, phase_distances_km: &[f64]) -> Vec<f64> {
        let mut cumulative_km = 0.0;
        let mut sum = 0.0;
        phase_distances_km
            .iter()
            .map(|d| {
                cumulative_km += d;
                let uf = self.value(cumulative_km) - sum;
                sum += uf;
                uf
            })
            .collect()
    }
}

/// The exponential-polynomial form at `distance_km`, held in [0, d_n].
fn exponential(coefficients: &[f64], norm_distance_km: f64, distance_km: f64) -> f64 {
    let x = (distance_km / norm_distance_km).clamp(0.0, 1.0);
    // Horner on sum C_i x^i = x (C_1 + x (C_2 + ...)).
    let poly = coefficients.iter().rev().fold(0.0, |acc, c| acc * x + c) * x;
    1.0 - (-poly).exp()
}

/// Straight lines through (0, 0) and the points; the last value beyond the last point.
fn table(distance_km: &[f64], uf: &[f64], d: f64) -> f64 {
    let k = distance_km.partition_point(|&x| x < d);
    if k == distance_km.len() {
        return uf[k - 1];
    }
    let (x0, y0) = if k == 0 {
        (0.0, 0.0)
    } else {
        (distance_km[k - 1], uf[k - 1])
    };
    let (x1, y1) = (distance_km[k], uf[k]);
    // Here x0 < d <= x1, except d <= 0 before the first point.
    if d <= x0 {
        return y0;
    }
    y0 + (y1 - y0) * (d - x0) / (x1 - x0)
}

/// A field's value with the 1-based line it is on.
type Located<T> = (T, Option<usize>);

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CurveFile {
    norm_distance_km: Option<toml::Spanned<f64>>,
    coefficients: Option<toml::Spanned<Vec<toml::Spanned<f64>>>>,
    distance_km: Option<toml::Spanned<Vec<toml::Spanned<f64>>>>,
    utility_factor: Option<toml::Spanned<Vec<toml::Spanned<f64>>>>,
}

fn shape_from_toml(file: &str, text: &str) -> Result<Shape, UfError> {
    let err = |line: Option<usize>, field: &str, message: String| UfError {
        file: file.into(),
        line,
        field: field.into(),
        message,
    };
    let parsed: CurveFile = toml::from_str(text).map_err(|e| {
        err(
            e.span().map(|s| line_of(text, s.start)),
            "",
            e.message().to_string(),
        )
    })?;
    let located = |v: Vec<toml::Spanned<f64>>| -> Vec<Located<f64>> {
        v.into_iter()
            .map(|s| {
                let line = line_of(text, s.span().start);
                (s.into_inner(), Some(line))
            })
            .collect()
    };
    let whole_line =
        |s: &toml::Spanned<Vec<toml::Spanned<f64>>>| Some(line_of(text, s.span().start));
    match parsed {
        CurveFile {
            norm_distance_km: Some(d_n),
            coefficients: Some(c),
            distance_km: None,
            utility_factor: None,
        } => {
            let d_n_line = Some(line_of(text, d_n.span().start));
            let c_line = whole_line(&c);
            exponential_shape(
                file,
                (d_n.into_inner(), d_n_line),
                (located(c.into_inner()), c_line),
            )
        }
        CurveFile {
            norm_distance_km: None,
            coefficients: None,
            distance_km: Some(d),
            utility_factor: Some(u),
        } => {
            let (d_line, u_line) = (whole_line(&d), whole_line(&u));
            if d.get_ref().len() != u.get_ref().len() {
                return Err(err(
                    u_line,
                    "utility_factor",
                    format!(
                        "{} values for {} distances: give one UF per distance",
                        u.get_ref().len(),
                        d.get_ref().len()
                    ),
                ));
            }
            if d.get_ref().is_empty() {
                return Err(err(d_line, "distance_km", "no points".into()));
            }
            let points = located(d.into_inner())
                .into_iter()
                .zip(located(u.into_inner()))
                .map(|((d, d_line), (u, u_line))| (d, u, d_line, u_line))
                .collect::<Vec<_>>();
            table_shape(file, &points, "distance_km", "utility_factor")
        }
        _ => Err(err(
            None,
            "",
            "a utility-factor file gives either `norm_distance_km` and `coefficients` (the exponential form) or `distance_km` and `utility_factor` arrays (a table)".into(),
        )),
    }
}

fn exponential_shape(
    file: &str,
    (d_n, d_n_line): Located<f64>,
    (coefficients, c_line): Located<Vec<Located<f64>>>,
) -> Result<Shape, UfError> {
    let err = |line: Option<usize>, field: &str, message: String| UfError {
        file: file.into(),
        line,
        field: field.into(),
        message,
    };
    if !(d_n.is_finite() && d_n > 0.0 && d_n <= MAX_DISTANCE_KM) {
        return Err(err(
            d_n_line,
            "norm_distance_km",
            format!("{d_n} is out of range: d_n must be in (0, {MAX_DISTANCE_KM}] km"),
        ));
    }
    if coefficients.is_empty() || coefficients.len() > MAX_COEFFICIENTS {
        return Err(err(
            c_line,
            "coefficients",
            format!(
                "{} coefficients: give 1 to {MAX_COEFFICIENTS} (C_1, C_2, ...)",
                coefficients.len()
            ),
        ));
    }
    if let Some((i, (c, line))) = coefficients
        .iter()
        .enumerate()
        .find(|(_, (c, _))| !c.is_finite() || c.abs() > 1e12)
    {
        return Err(err(
            *line,
            &format!("coefficients[{i}]"),
            format!(
                "C_{} = {c} is out of range: coefficients are finite, |C| <= 1e12",
                i + 1
            ),
        ));
    }
    let c: Vec<f64> = coefficients.into_iter().map(|(c, _)| c).collect();
    let mut last = 0.0;
    for k in 1..=CHECK_POINTS {
        let d = d_n * k as f64 / CHECK_POINTS as f64;
        let u = exponential(&c, d_n, d);
        if u < last - 1e-12 {
            return Err(err(
                c_line,
                "coefficients",
                format!(
                    "the curve decreases at {d} km (UF {u:.6} after {last:.6}): a utility factor never decreases with distance"
                ),
            ));
        }
        last = u.max(last);
    }
    Ok(Shape::Exponential {
        coefficients: c,
        norm_distance_km: d_n,
    })
}

/// Checks a table of `(distance km, UF, line of the distance, line of the UF)` points.
fn table_shape(
    file: &str,
    points: &[(f64, f64, Option<usize>, Option<usize>)],
    distance_field: &str,
    uf_field: &str,
) -> Result<Shape, UfError> {
    let err = |line: Option<usize>, field: String, message: String| UfError {
        file: file.into(),
        line,
        field,
        message,
    };
    let (mut last_d, mut last_u) = (None::<f64>, 0.0);
    for (i, &(d, u, line, u_line)) in points.iter().enumerate() {
        let at = |f: &str| format!("{f}[{i}]");
        if !(d.is_finite() && (0.0..=MAX_DISTANCE_KM).contains(&d)) {
            return Err(err(
                line,
                at(distance_field),
                format!("{d} km is out of range: distances are in [0, {MAX_DISTANCE_KM}] km"),
            ));
        }
        if let Some(prev) = last_d
            && d <= prev
        {
            return Err(err(
                line,
                at(distance_field),
                format!("{d} km does not increase (previous point at {prev} km)"),
            ));
        }
        if !(u.is_finite() && (0.0..=1.0).contains(&u)) {
            return Err(err(
                u_line,
                at(uf_field),
                format!("{u} is out of range: a utility factor is in [0, 1]"),
            ));
        }
        if u < last_u {
            return Err(err(
                u_line,
                at(uf_field),
                format!(
                    "{u} at {d} km is below {last_u} before it: a utility factor never decreases with distance"
                ),
            ));
        }
        (last_d, last_u) = (Some(d), u);
    }
    Ok(Shape::Table {
        distance_km: points.iter().map(|p| p.0).collect(),
        utility_factor: points.iter().map(|p| p.1).collect(),
    })
}

fn table_from_csv(file: &str, text: &str) -> Result<Shape, UfError> {
    let err = |line: Option<usize>, message: String| UfError {
        file: file.into(),
        line,
        field: String::new(),
        message,
    };
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.trim_start_matches('\u{feff}').as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| err(None, format!("cannot read the header: {e}")))?
        .clone();
    let header_line = Some((reader.position().line() as usize).saturating_sub(1).max(1));
    if headers.iter().collect::<Vec<_>>() != ["distance_km", "utility_factor"] {
        return Err(err(
            header_line,
            format!(
                "the header is `{}`: expected `distance_km,utility_factor`",
                headers.iter().collect::<Vec<_>>().join(",")
            ),
        ));
    }
    let mut points = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            err(
                e.position().map(|p| p.line() as usize),
                format!("malformed row: {e}"),
            )
        })?;
        let line = record.position().map(|p| p.line() as usize);
        let number = |col: usize, name: &str| -> Result<f64, UfError> {
            let raw = record.get(col).unwrap_or("");
            raw.parse().map_err(|_| UfError {
                file: file.into(),
                line,
                field: name.into(),
                message: format!("`{raw}` is not a number"),
            })
        };
        points.push((
            number(0, "distance_km")?,
            number(1, "utility_factor")?,
            line,
            line,
        ));
    }
    if points.is_empty() {
        return Err(err(header_line, "no points after the header".into()));
    }
    // Errors name the column; the line says which row.
    table_shape(file, &points, "distance_km", "utility_factor").map_err(|e| UfError {
        field: e.field.split('[').next().unwrap_or("").into(),
        ..e
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn built_in(name: &str) -> UtilityFactor {
        UtilityFactor::resolve(name).unwrap()
    }

    #[test]
    fn eu_2017_against_the_reference_table_to_1e_4() {
        // REFERENCE.md check values
        let table = [
            (9.63, 0.26608),
            (18.74, 0.44404),
            (28.39, 0.57788),
            (37.87, 0.67144),
            (46.31, 0.73271),
            (55.62, 0.78336),
            (64.41, 0.81951),
            (73.11, 0.84726),
            (23.266, 0.5126),
        ];
        let uf = UtilityFactor::eu_2017();
        for (d, expected) in table {
            assert_relative_eq!(uf.value(d), expected, epsilon = 1e-4);
        }
        assert_eq!(uf.value(0.0), 0.0);
        // REFERENCE.md: the 6e-bis curve at 46.31 km is UF_2017(16.84 km) = 0.4117
        assert_relative_eq!(built_in("eu-6e-bis").value(46.31), 0.4117, epsilon = 1e-4);
    }

    /// The EU form by hand: 1 - exp(-sum C_i x^i) with x^i by repeated multiplication (not
    /// Horner), x = d / d_n.
    fn by_hand(d_km: f64, d_n_km: f64) -> f64 {
        let x = d_km / d_n_km;
        let mut power = 1.0;
        let mut sum = 0.0;
        for c in EU_COEFFICIENTS {
            power *= x;
            sum += c * power;
        }
        1.0 - (-sum).exp()
    }

    #[test]
    fn each_built_in_curve_at_10_25_50_100_200_km() {
        // Values to 5 decimals, from `by_hand` above and cross-checked with a python one-liner:
        // python3 -c "import math;C=[26.25,-38.94,-631.05,5964.83,-25095,60380.2,-87517,
        //   75513.8,-35749,7154.94];print([round(1-math.exp(-sum(c*(d/dn)**(i+1) for i,c in
        //   enumerate(C))),5) for dn in (800,2200,4260) for d in (10,25,50,100,200)])"
        let expected = [
            (
                "eu-2017",
                800.0,
                [0.27454, 0.53607, 0.75459, 0.90208, 0.96932],
            ),
            (
                "eu-6e-bis",
                2200.0,
                [0.11171, 0.25356, 0.43477, 0.65855, 0.84618],
            ),
            (
                "eu-6e-bis-fcm",
                4260.0,
                [0.05955, 0.14152, 0.26053, 0.44468, 0.66883],
            ),
        ];
        for (name, d_n, values) in expected {
            let uf = built_in(name);
            assert_eq!(uf.norm_distance_km(), Some(d_n));
            for (d, v) in [10.0, 25.0, 50.0, 100.0, 200.0].into_iter().zip(values) {
                assert_relative_eq!(uf.value(d), v, epsilon = 5e-6);
                assert_relative_eq!(uf.value(d), by_hand(d, d_n), epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn monotonic_and_inverse_for_every_built_in() {
        for (name, d_n) in BUILT_IN {
            let uf = built_in(name);
            let mut last = -1.0;
            for k in 0..=8000 {
                let u = uf.value(d_n * k as f64 / 8000.0);
                assert!(u >= last, "{name} not monotonic at step {k}");
                last = u;
            }
            for d in [1.0, 9.63, 46.31, 120.0, 500.0] {
                let back = uf.distance_for_km(uf.value(d)).unwrap();
                assert_relative_eq!(back, d, epsilon = 1e-6);
            }
            assert!(uf.distance_for_km(1.5).is_none());
        }
    }

    #[test]
    fn phase_factors_sum_to_the_cumulative_factor() {
        // eq. 2 by hand for two WLTC phases: UF_1 = phi(3.0945), UF_2 = phi(7.8504) - UF_1
        let uf = UtilityFactor::eu_2017();
        let ufs = uf.phase_factors(&[3.0945, 4.7559]);
        assert_relative_eq!(ufs[0], uf.value(3.0945), epsilon = 1e-15);
        assert_relative_eq!(ufs[0] + ufs[1], uf.value(7.8504), epsilon = 1e-12);
        assert!(ufs.iter().all(|&u| u > 0.0));
    }

    fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> std::path::PathBuf {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn a_users_exponential_curve_equals_the_built_in_with_the_same_numbers() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(
            &dir,
            "mine.toml",
            "# the EU coefficients with the 6e-bis d_n\nnorm_distance_km = 2200\ncoefficients = [26.25, -38.94, -631.05, 5964.83, -25095, 60380.2, -87517, 75513.8, -35749, 7154.94]\n",
        );
        let mine = UtilityFactor::resolve(p.to_str().unwrap()).unwrap();
        let theirs = built_in("eu-6e-bis");
        for d in [10.0, 25.0, 50.0, 100.0, 200.0, 3000.0] {
            assert_eq!(mine.value(d), theirs.value(d));
        }
        assert_eq!(mine.name, p.display().to_string());
    }

    #[test]
    fn a_table_interpolates_linearly_and_inverts() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(
            &dir,
            "table.csv",
            "distance_km,utility_factor\n20,0.4\n50,0.7\n100,0.7\n200,0.9\n",
        );
        let uf = UtilityFactor::resolve(p.to_str().unwrap()).unwrap();
        // By hand: (0,0)-(20,0.4): 10 km -> 0.2; (20,0.4)-(50,0.7): 25 km -> 0.45;
        // flat to 100 km; (100,0.7)-(200,0.9): 150 km -> 0.8; 0.9 beyond 200 km.
        for (d, v) in [
            (0.0, 0.0),
            (10.0, 0.2),
            (25.0, 0.45),
            (50.0, 0.7),
            (75.0, 0.7),
            (150.0, 0.8),
            (200.0, 0.9),
            (500.0, 0.9),
        ] {
            assert_relative_eq!(uf.value(d), v, epsilon = 1e-12);
        }
        assert_eq!(uf.max_distance_km(), 200.0);
        // The inverse: the shortest distance reaching phi; 0.7 first at 50 km.
        for (phi, d) in [
            (0.2, 10.0),
            (0.45, 25.0),
            (0.7, 50.0),
            (0.8, 150.0),
            (0.9, 200.0),
        ] {
            assert_relative_eq!(uf.distance_for_km(phi).unwrap(), d, epsilon = 1e-9);
        }
        assert!(uf.distance_for_km(0.95).is_none());
        // The same table in TOML
        let t = write(
            &dir,
            "table.toml",
            "distance_km = [20, 50, 100, 200]\nutility_factor = [0.4, 0.7, 0.7, 0.9]\n",
        );
        let same = UtilityFactor::resolve(t.to_str().unwrap()).unwrap();
        assert_eq!(same.shape, uf.shape);
    }

    #[test]
    fn bad_curves_name_file_line_and_field() {
        let dir = tempfile::tempdir().unwrap();
        let cases = [
            (
                "a.csv",
                "distance_km,utility_factor\n10,0.3\n20,0.2\n",
                Some(3),
                "utility_factor",
                "never decreases",
            ),
            (
                "b.csv",
                "distance_km,utility_factor\n10,0.3\n10,0.4\n",
                Some(3),
                "distance_km",
                "does not increase",
            ),
            (
                "c.csv",
                "distance_km,utility_factor\n10,1.2\n",
                Some(2),
                "utility_factor",
                "in [0, 1]",
            ),
            (
                "d.csv",
                "distance_km,utility_factor\n-5,0.1\n",
                Some(2),
                "distance_km",
                "out of range",
            ),
            (
                "e.csv",
                "distance_km,utility_factor\n5,abc\n",
                Some(2),
                "utility_factor",
                "not a number",
            ),
            (
                "f.csv",
                "km,uf\n5,0.1\n",
                Some(1),
                "",
                "expected `distance_km,utility_factor`",
            ),
            (
                "g.csv",
                "distance_km,utility_factor\n",
                Some(1),
                "",
                "no points",
            ),
            (
                "h.toml",
                "norm_distance_km = 800\ncoefficients = [-1.0]\n",
                Some(2),
                "coefficients",
                "decreases",
            ),
            (
                "i.toml",
                "norm_distance_km = 0\ncoefficients = [1.0]\n",
                Some(1),
                "norm_distance_km",
                "(0, 100000] km",
            ),
            (
                "j.toml",
                "norm_distance_km = 800\ncoefficients = []\n",
                Some(2),
                "coefficients",
                "give 1 to 20",
            ),
            (
                "k.toml",
                "distance_km = [10, 20]\nutility_factor = [0.5]\n",
                Some(2),
                "utility_factor",
                "one UF per distance",
            ),
            (
                "l.toml",
                "distance_km = [10,\n 20]\nutility_factor = [0.5,\n 0.4]\n",
                Some(4),
                "utility_factor[1]",
                "never decreases",
            ),
            (
                "m.toml",
                "norm_distance_km = 800\ncoefficients = [1.0]\nextra = 1\n",
                Some(3),
                "",
                "unknown field",
            ),
            (
                "n.toml",
                "norm_distance_km = 800\n",
                None,
                "",
                "either `norm_distance_km` and `coefficients`",
            ),
            (
                "o.toml",
                "norm_distance_km = 800\ncoefficients = [1.0,\n 1e300]\n",
                Some(3),
                "coefficients[1]",
                "C_2 = ",
            ),
        ];
        for (name, text, line, field, says) in cases {
            let p = write(&dir, name, text);
            let e = UtilityFactor::resolve(p.to_str().unwrap()).unwrap_err();
            assert_eq!(e.line, line, "{name}: {e}");
            assert_eq!(e.field, field, "{name}: {e}");
            assert!(e.message.contains(says), "{name}: {e}");
            assert!(e.to_string().starts_with(&p.display().to_string()), "{e}");
        }
        let e = UtilityFactor::resolve("eu-2030").unwrap_err();
        assert!(
            e.message
                .contains("built in: eu-2017, eu-6e-bis, eu-6e-bis-fcm"),
            "{e}"
        );
    }
}
