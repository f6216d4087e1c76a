//! Drive cycles: a speed trace sampled at increasing times, split into named phases.
//!
//! Built in ([`Standard`], sources in `cycles/README.md`): the WLTC classes 1, 2, 3a and 3b
//! (UN GTR No. 15 Annex 1), the NEDC (UN ECE R101), and the US EPA UDDS, FTP-75 and HWFET
//! (40 CFR 86 and 600). Any other cycle comes from a CSV file with a time column `time_s`, a
//! speed column `speed_kmh` or `speed_m_s`, and optionally a `phase` column naming the phase of
//! each sample: the interval between two samples belongs to the phase of the later one, as in
//! GTR 15's tables (the WLTC's Low phase ends at 589 s, its Medium phase starts with the interval
//! after it). A file without a `phase` column is one phase, `Cycle`.
//!
//! Any time step works up to [`MAX_TIME_STEP_S`]; speeds are finite, >= 0 and at most
//! [`MAX_SPEED_KMH`].

use std::path::Path;

use serde::Serialize;

/// The longest interval between two samples, s. The standard cycles are sampled at 1 Hz and a
/// modal cycle's longest constant-speed or stop segment is well under a minute (the ECE-15's is
/// 21 s); a longer gap is a logging fault, and the simulation takes each interval as one step of
/// constant acceleration.
pub const MAX_TIME_STEP_S: f64 = 60.0;

/// The highest speed a cycle may ask, km/h: above every road and test cycle (the WLTC tops out
/// at 131.3 km/h, motorway cycles near 150 km/h) with room for top-speed runs, and below the
/// fastest road cars; a higher value is a unit or logging fault.
pub const MAX_SPEED_KMH: f64 = 400.0;

/// Seconds at which the class 3 WLTC phases end (GTR 15 Annex 1, Table A1/12); the built-in
/// class 3a and 3b files carry no phase column.
const WLTC_CLASS3_PHASES: [(&str, f64); 4] = [
    ("Low", 589.0),
    ("Medium", 1022.0),
    ("High", 1477.0),
    ("Extra high", 1800.0),
];

/// The standard cycles built in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Standard {
    WltcClass1,
    WltcClass2,
    WltcClass3a,
    WltcClass3b,
    Nedc,
    Udds,
    Ftp75,
    Hwfet,
}

impl Standard {
    /// Every built-in cycle, in the order `hevsize cycles` lists them.
    pub const ALL: [Standard; 8] = [
        Standard::WltcClass1,
        Standard::WltcClass2,
        Standard::WltcClass3a,
        Standard::WltcClass3b,
        Standard::Nedc,
        Standard::Udds,
        Standard::Ftp75,
        Standard::Hwfet,
    ];

    /// The name `--cycle` takes.
    pub fn name(self) -> &'static str {
        match self {
            Standard::WltcClass1 => "wltc_class1",
            Standard::WltcClass2 => "wltc_class2",
            Standard::WltcClass3a => "wltc_class3a",
            Standard::WltcClass3b => "wltc_class3b",
            Standard::Nedc => "nedc",
            Standard::Udds => "udds",
            Standard::Ftp75 => "ftp75",
            Standard::Hwfet => "hwfet",
        }
    }

    /// What the cycle is and where it is defined.
    pub fn description(self) -> &'static str {
        match self {
            Standard::WltcClass1 => "WLTC class 1 (UN GTR 15 Annex 1): Low, Medium, Low again",
            Standard::WltcClass2 => "WLTC class 2 (UN GTR 15 Annex 1)",
            Standard::WltcClass3a => "WLTC class 3a, v_max < 120 km/h (UN GTR 15 Annex 1)",
            Standard::WltcClass3b => "WLTC class 3b (UN GTR 15 Annex 1), the default",
            Standard::Nedc => "NEDC (UN ECE R101 / R83): urban UDC and extra-urban EUDC",
            Standard::Udds => "US EPA UDDS (40 CFR 86 App. I), bags 1 and 2",
            Standard::Ftp75 => "US EPA FTP-75: UDDS and bag 1 hot, the 10 min soak left out",
            Standard::Hwfet => "US EPA HWFET, the highway cycle (40 CFR 600 App. I)",
        }
    }

    /// Whether the cycle is a WLTC, the cycle on which the WLTP procedures are defined.
    pub fn is_wltc(self) -> bool {
        matches!(
            self,
            Standard::WltcClass1
                | Standard::WltcClass2
                | Standard::WltcClass3a
                | Standard::WltcClass3b
        )
    }

    /// The built-in by its `--cycle` name; `wltc` is class 3b.
    pub fn by_name(name: &str) -> Option<Self> {
        if name == "wltc" {
            return Some(Standard::WltcClass3b);
        }
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    fn csv(self) -> &'static str {
        match self {
            Standard::WltcClass1 => include_str!("../cycles/wltc_class1.csv"),
            Standard::WltcClass2 => include_str!("../cycles/wltc_class2.csv"),
            Standard::WltcClass3a => include_str!("../cycles/wltc_class3a.csv"),
            Standard::WltcClass3b => include_str!("../cycles/wltc_class3b.csv"),
            Standard::Nedc => include_str!("../cycles/nedc.csv"),
            Standard::Udds => include_str!("../cycles/udds.csv"),
            Standard::Ftp75 => include_str!("../cycles/ftp75.csv"),
            Standard::Hwfet => include_str!("../cycles/hwfet.csv"),
        }
    }

    /// The trace.
    pub fn cycle(self) -> Cycle {
        let mut c = Cycle::parse_csv(self.name(), self.csv()).expect("the built-in cycles parse");
        if matches!(self, Standard::WltcClass3a | Standard::WltcClass3b) {
            c.phases = phases_ending_at(&c.time_s, &WLTC_CLASS3_PHASES);
        }
        c.standard = Some(self);
        c
    }
}

/// A named part of a cycle: steps `first_step..end_step`.
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    pub name: String,
    pub first_step: usize,
    pub end_step: usize,
}

/// A speed trace. Step `i` is the interval from sample `i` to sample `i + 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct Cycle {
    pub name: String,
    pub time_s: Vec<f64>,
    pub speed_m_s: Vec<f64>,
    pub phases: Vec<Phase>,
    /// Which built-in this is; `None` for a file.
    pub standard: Option<Standard>,
}

/// What is wrong with a cycle; `line` is the 1-based line of the file, where there is one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{source_name}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct CycleError {
    pub source_name: String,
    pub line: Option<usize>,
    pub message: String,
}

/// The names `--cycle` accepts for the built-in traces, comma-separated.
pub fn built_in_names() -> String {
    Standard::ALL.map(Standard::name).join(", ")
}

impl Cycle {
    /// A built-in trace by name, or a CSV file by path.
    pub fn load(name_or_path: &str) -> Result<Self, CycleError> {
        if let Some(standard) = Standard::by_name(name_or_path) {
            return Ok(standard.cycle());
        }
        let p = Path::new(name_or_path);
        if p.extension().is_none() && !p.exists() {
            return Err(CycleError {
                source_name: name_or_path.to_string(),
                line: None,
                message: format!(
                    "no built-in cycle of that name (built in: {}; `wltc` is wltc_class3b) and no such file",
                    built_in_names()
                ),
            });
        }
        let text = std::fs::read_to_string(p).map_err(|e| CycleError {
            source_name: name_or_path.to_string(),
            line: None,
            message: format!("cannot read the cycle file: {e}"),
        })?;
        let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("cycle");
        Self::parse_csv(stem, &text).map_err(|e| CycleError {
            source_name: name_or_path.to_string(),
            ..e
        })
    }

    /// The default cycle: WLTC class 3b.
    pub fn wltc_class3b() -> Self {
        Standard::WltcClass3b.cycle()
    }

    /// Whether the cycle is a built-in WLTC (the cycle the WLTP procedures are defined on).
    pub fn is_wltc(&self) -> bool {
        self.standard.is_some_and(Standard::is_wltc)
    }

    /// Parses CSV text; `name` names the cycle and, in errors, the source.
    pub fn parse_csv(name: &str, text: &str) -> Result<Self, CycleError> {
        let err = |line: Option<usize>, message: String| CycleError {
            source_name: name.to_string(),
            line,
            message,
        };
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let header_line = |r: &csv::Reader<&[u8]>| r.position().line() as usize;
        let headers = reader
            .headers()
            .map_err(|e| err(None, format!("cannot read the header: {e}")))?
            .clone();
        let hline = Some(header_line(&reader).saturating_sub(1).max(1));
        if headers.is_empty() || headers.iter().all(|h| h.is_empty()) {
            return Err(err(
                hline,
                "the file is empty: expected a header `time_s,speed_kmh` and samples".into(),
            ));
        }
        let mut time_col = None;
        let mut speed_col = None;
        let mut phase_col = None;
        for (i, h) in headers.iter().enumerate() {
            if let Some(first) = headers.iter().take(i).position(|g| g == h) {
                return Err(err(
                    hline,
                    format!(
                        "column `{h}` appears twice (columns {} and {}): give each column once",
                        first + 1,
                        i + 1
                    ),
                ));
            }
            match h {
                "time_s" => time_col = Some(i),
                "speed_kmh" | "speed_m_s" if speed_col.is_some() => {
                    return Err(err(
                        hline,
                        "two speed columns: give one of speed_kmh and speed_m_s".into(),
                    ));
                }
                "speed_kmh" => speed_col = Some((i, 1.0 / 3.6)),
                "speed_m_s" => speed_col = Some((i, 1.0)),
                "phase" => phase_col = Some(i),
                other => {
                    return Err(err(
                        hline,
                        format!(
                            "unknown column `{other}`: valid columns are time_s, speed_kmh or speed_m_s, and phase"
                        ),
                    ));
                }
            }
        }
        let time_col = time_col.ok_or_else(|| err(hline, "no `time_s` column".into()))?;
        let (speed_col, to_m_s) = speed_col.ok_or_else(|| {
            err(
                hline,
                "no speed column: name it `speed_kmh` or `speed_m_s`".into(),
            )
        })?;
        let speed_name = headers.get(speed_col).unwrap_or("speed");
        let max_speed_in_file_units = MAX_SPEED_KMH / 3.6 / to_m_s;
        let mut time_s: Vec<f64> = Vec::new();
        let mut speed_m_s = Vec::new();
        let mut phase_names: Vec<String> = Vec::new();
        for record in reader.records() {
            let record = record.map_err(|e| {
                let line = e.position().map(|p| p.line() as usize);
                err(line, format!("malformed row: {e}"))
            })?;
            let line = record.position().map(|p| p.line() as usize);
            let field = |col: usize, what: &str| -> Result<f64, CycleError> {
                let raw = record.get(col).unwrap_or("");
                if raw.is_empty() {
                    return Err(err(line, format!("missing {what}")));
                }
                let v: f64 = raw
                    .parse()
                    .map_err(|_| err(line, format!("{what} `{raw}` is not a number")))?;
                if !v.is_finite() {
                    return Err(err(line, format!("{what} `{raw}` is not a finite number")));
                }
                Ok(v)
            };
            let t = field(time_col, "time_s")?;
            let v = field(speed_col, speed_name)?;
            if v < 0.0 {
                return Err(err(
                    line,
                    format!("negative speed {v}: speeds must be >= 0"),
                ));
            }
            if v > max_speed_in_file_units {
                return Err(err(
                    line,
                    format!(
                        "{speed_name} {v} is above the {max_speed_in_file_units} {} a road cycle may ask ({MAX_SPEED_KMH} km/h): check the units",
                        if to_m_s == 1.0 { "m/s" } else { "km/h" }
                    ),
                ));
            }
            if let Some(&last) = time_s.last() {
                if t <= last {
                    return Err(err(
                        line,
                        format!("time {t} s does not increase (previous sample at {last} s)"),
                    ));
                }
                if t - last > MAX_TIME_STEP_S {
                    return Err(err(
                        line,
                        format!(
                            "time {t} s is {} s after the previous sample ({last} s): samples may be at most {MAX_TIME_STEP_S} s apart",
                            t - last
                        ),
                    ));
                }
            }
            if let Some(pc) = phase_col {
                let p = record.get(pc).unwrap_or("");
                if p.is_empty() {
                    return Err(err(line, "missing phase name".into()));
                }
                phase_names.push(p.to_string());
            }
            time_s.push(t);
            speed_m_s.push(v * to_m_s);
        }
        if time_s.len() < 2 {
            return Err(err(
                None,
                format!("a cycle needs at least 2 samples, found {}", time_s.len()),
            ));
        }
        let steps = time_s.len() - 1;
        let phases = if phase_col.is_some() {
            phases_from_names(&phase_names)
        } else {
            vec![Phase {
                name: "Cycle".into(),
                first_step: 0,
                end_step: steps,
            }]
        };
        Ok(Self {
            name: name.to_string(),
            time_s,
            speed_m_s,
            phases,
            standard: None,
        })
    }

    pub fn steps(&self) -> usize {
        self.time_s.len() - 1
    }

    pub fn step_duration_s(&self, i: usize) -> f64 {
        self.time_s[i + 1] - self.time_s[i]
    }

    /// Mean speed of step `i` (the WLTP cycle-energy convention).
    pub fn step_mean_speed_m_s(&self, i: usize) -> f64 {
        0.5 * (self.speed_m_s[i] + self.speed_m_s[i + 1])
    }

    pub fn step_acceleration_m_s2(&self, i: usize) -> f64 {
        (self.speed_m_s[i + 1] - self.speed_m_s[i]) / self.step_duration_s(i)
    }

    /// Distance of step `i` by the trapezoid rule.
    pub fn step_distance_m(&self, i: usize) -> f64 {
        self.step_mean_speed_m_s(i) * self.step_duration_s(i)
    }

    pub fn distance_m(&self) -> f64 {
        (0..self.steps()).map(|i| self.step_distance_m(i)).sum()
    }

    /// Distance of phase `k`.
    pub fn phase_distance_m(&self, k: usize) -> f64 {
        let p = &self.phases[k];
        (p.first_step..p.end_step)
            .map(|i| self.step_distance_m(i))
            .sum()
    }

    pub fn duration_s(&self) -> f64 {
        self.time_s[self.time_s.len() - 1] - self.time_s[0]
    }

    pub fn max_speed_m_s(&self) -> f64 {
        self.speed_m_s.iter().copied().fold(0.0, f64::max)
    }

    /// Phase index of every step.
    pub fn step_phases(&self) -> Vec<usize> {
        let mut out = vec![0; self.steps()];
        for (k, p) in self.phases.iter().enumerate() {
            out[p.first_step..p.end_step].fill(k);
        }
        out
    }
}

/// Phases from the samples' phase names: step `i` (samples `i` to `i + 1`) belongs to the phase
/// of sample `i + 1`, the sample that ends it.
fn phases_from_names(names: &[String]) -> Vec<Phase> {
    let mut phases: Vec<Phase> = Vec::new();
    for (i, name) in names.iter().skip(1).enumerate() {
        match phases.last_mut() {
            Some(p) if &p.name == name => p.end_step = i + 1,
            _ => phases.push(Phase {
                name: name.clone(),
                first_step: i,
                end_step: i + 1,
            }),
        }
    }
    phases
}

/// Phases that end at the given times.
fn phases_ending_at(time_s: &[f64], ends: &[(&str, f64)]) -> Vec<Phase> {
    let mut first = 0;
    ends.iter()
        .map(|&(name, end_time_s)| {
            let end = time_s.partition_point(|&t| t < end_time_s);
            let p = Phase {
                name: name.into(),
                first_step: first,
                end_step: end,
            };
            first = end;
            p
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn wltc_class3b_check_sums() {
        // REFERENCE.md: speed sum 83758.6 km/h, 23.2663 km, 131.3 km/h max at 1724 s,
        // 235 samples at standstill, and the four phase distances.
        let c = Cycle::wltc_class3b();
        assert_eq!(c.time_s.len(), 1801);
        let sum_kmh: f64 = c.speed_m_s.iter().map(|v| v * 3.6).sum();
        assert_relative_eq!(sum_kmh, 83758.6, epsilon = 1e-6);
        assert_relative_eq!(c.distance_m() / 1000.0, 23.2663, epsilon = 5e-5);
        let (imax, vmax) =
            c.speed_m_s.iter().enumerate().fold(
                (0, 0.0),
                |acc, (i, &v)| if v > acc.1 { (i, v) } else { acc },
            );
        assert_eq!(c.time_s[imax], 1724.0);
        assert_relative_eq!(vmax * 3.6, 131.3, epsilon = 1e-9);
        assert_eq!(c.speed_m_s.iter().filter(|&&v| v == 0.0).count(), 235);
        let expect = [
            ("Low", 3.0945),
            ("Medium", 4.7559),
            ("High", 7.1617),
            ("Extra high", 8.2541),
        ];
        assert_eq!(c.phases.len(), 4);
        for (k, (name, km)) in expect.into_iter().enumerate() {
            assert_eq!(c.phases[k].name, name);
            assert_relative_eq!(c.phase_distance_m(k) / 1000.0, km, epsilon = 5e-5);
        }
        assert_eq!(c.phases[0].end_step, 589);
        assert_eq!(c.phases[3].end_step, 1800);
        assert_eq!(c.standard, Some(Standard::WltcClass3b));
        assert_eq!(Cycle::load("wltc").unwrap(), c);
    }

    /// A built-in's expected trace figures: name, duration (s), km, max km/h, and per phase
    /// (name, duration s, km).
    type Expected = (
        &'static str,
        f64,
        f64,
        f64,
        &'static [(&'static str, f64, f64)],
    );

    #[test]
    fn every_built_in_against_its_check_values() {
        // Totals and maxima: ../shared/data/README.md (11.4277, 22.6491, 11.0132, 11.9904,
        // 17.7697, 16.5068 km) and REFERENCE.md (3a 23.1936 km, 3b 23.2663 km). The phase
        // durations and distances were summed independently of this code, by awk over the
        // CSV files (trapezoid rule; an interval belongs to the phase of its later sample; the
        // class 3 files, without a phase column, split at GTR 15's 589, 1022 and 1477 s):
        //   awk -F, 'NR>2{d=($2+pv)/2*($1-pt)/3600; km[$3]+=d; s[$3]+=$1-pt} {pt=$1; pv=$2}
        //            END{for(p in km) printf "%s %.6f km %d s\n", p, km[p], s[p]}' cycles/X.csv
        // The published figures agree: NEDC 11.0 km at 33.6 km/h mean, UDDS 7.45 mi, FTP-75
        // 17.77 km, HWFET 16.5 km at 77.7 km/h mean.
        let expected: [Expected; 8] = [
            (
                "wltc_class1",
                1611.0,
                11.427667,
                64.4,
                &[
                    ("Low", 589.0, 3.330111),
                    ("Medium", 433.0, 4.767444),
                    ("Low 2", 589.0, 3.330111),
                ],
            ),
            (
                "wltc_class2",
                1800.0,
                22.649139,
                123.1,
                &[
                    ("Low", 589.0, 3.100611),
                    ("Medium", 433.0, 4.737306),
                    ("High", 455.0, 6.791833),
                    ("Extra high", 323.0, 8.019389),
                ],
            ),
            (
                "wltc_class3a",
                1800.0,
                23.193583,
                131.3,
                &[
                    ("Low", 589.0, 3.094528),
                    ("Medium", 433.0, 4.721028),
                    ("High", 455.0, 7.123889),
                    ("Extra high", 323.0, 8.254139),
                ],
            ),
            (
                "wltc_class3b",
                1800.0,
                23.266278,
                131.3,
                &[
                    ("Low", 589.0, 3.094528),
                    ("Medium", 433.0, 4.755889),
                    ("High", 455.0, 7.161722),
                    ("Extra high", 323.0, 8.254139),
                ],
            ),
            (
                "nedc",
                1179.0,
                11.013193,
                120.0,
                &[("UDC", 780.0, 4.058332), ("EUDC", 399.0, 6.954861)],
            ),
            (
                "udds",
                1369.0,
                11.990434,
                91.2513,
                &[("Bag 1", 505.0, 5.779293), ("Bag 2", 864.0, 6.211141)],
            ),
            (
                "ftp75",
                1874.0,
                17.769726,
                91.2513,
                &[
                    ("Bag 1", 505.0, 5.779293),
                    ("Bag 2", 864.0, 6.211141),
                    ("Bag 3", 505.0, 5.779293),
                ],
            ),
            (
                "hwfet",
                765.0,
                16.506818,
                96.4013,
                &[("Highway", 765.0, 16.506818)],
            ),
        ];
        assert_eq!(expected.len(), Standard::ALL.len());
        for ((name, duration, km, vmax, phases), standard) in
            expected.into_iter().zip(Standard::ALL)
        {
            let c = Cycle::load(name).unwrap();
            assert_eq!(c.standard, Some(standard), "{name}");
            assert_eq!(c.name, name);
            assert_relative_eq!(c.duration_s(), duration);
            assert_relative_eq!(c.distance_m() / 1000.0, km, epsilon = 1e-6);
            assert_relative_eq!(c.max_speed_m_s() * 3.6, vmax, epsilon = 1e-9);
            assert_eq!(c.phases.len(), phases.len(), "{name}");
            assert_eq!(c.phases.last().unwrap().end_step, c.steps(), "{name}");
            for (k, &(pname, pduration, pkm)) in phases.iter().enumerate() {
                let p = &c.phases[k];
                assert_eq!(p.name, pname, "{name}");
                let t = c.time_s[p.end_step] - c.time_s[p.first_step];
                assert_relative_eq!(t, pduration);
                assert_relative_eq!(c.phase_distance_m(k) / 1000.0, pkm, epsilon = 1e-6);
            }
            assert_eq!(c.is_wltc(), name.starts_with("wltc"), "{name}");
        }
    }

    #[test]
    fn any_time_step_and_m_s_units() {
        let c = Cycle::parse_csv("t", "time_s,speed_m_s\n0,0\n0.5,1\n2.5,3\n").unwrap();
        assert_eq!(c.steps(), 2);
        assert_relative_eq!(c.step_acceleration_m_s2(1), 1.0);
        assert_relative_eq!(c.distance_m(), 0.25 + 4.0);
        assert_eq!(c.phases.len(), 1);
        assert_eq!(c.standard, None);
    }

    #[test]
    fn a_file_without_phases_is_one_phase_even_over_0_to_1800_s() {
        // The built-in class 3b's samples without its name: no WLTC phases are guessed.
        let text = Standard::WltcClass3b.csv();
        let c = Cycle::parse_csv("copy", text).unwrap();
        assert_eq!(c.phases.len(), 1);
        assert_eq!((c.phases[0].first_step, c.phases[0].end_step), (0, 1800));
        assert!(!c.is_wltc());
    }

    #[test]
    fn phase_column_names_the_phases() {
        // Steps 0 (0-1 s) and 1 (1-2 s) end at samples labelled a; step 2 at one labelled b.
        let c = Cycle::parse_csv(
            "t",
            "time_s,speed_kmh,phase\n0,0,a\n1,3.6,a\n2,0,a\n3,7.2,b\n4,0,b\n",
        )
        .unwrap();
        assert_eq!(c.phases.len(), 2);
        assert_eq!((c.phases[0].first_step, c.phases[0].end_step), (0, 2));
        assert_eq!((c.phases[1].first_step, c.phases[1].end_step), (2, 4));
        // a: 0.5 m + 0.5 m; b: 1 m + 1 m
        assert_relative_eq!(c.phase_distance_m(0), 1.0, epsilon = 1e-12);
        assert_relative_eq!(c.phase_distance_m(1), 2.0, epsilon = 1e-12);
    }

    #[test]
    fn bad_cycles_name_the_line() {
        let cases = [
            (
                "time_s,speed_kmh\n0,0\n1,5\n1,6\n",
                Some(4),
                "does not increase",
            ),
            ("time_s,speed_kmh\n0,0\n1,-5\n", Some(3), "negative speed"),
            ("time_s,speed_kmh\n0,0\n1,NaN\n", Some(3), "not a finite"),
            ("time_s,speed_kmh\n0,0\n1,inf\n", Some(3), "not a finite"),
            ("time_s,speed_kmh\n0,0\n1,\n", Some(3), "missing"),
            (
                "time_s,speed_kmh,rpm\n0,0,0\n",
                Some(1),
                "unknown column `rpm`",
            ),
            ("", None, "empty"),
            ("time_s,speed_kmh\n0,0\n", None, "at least 2 samples"),
            ("time_s,speed_kmh\n0,0\n1,abc\n", Some(3), "not a number"),
            // issue 8, item 13: a repeated column is an error, not the last one winning
            (
                "time_s,speed_kmh,time_s\n0,0,0\n1,5,1\n",
                Some(1),
                "column `time_s` appears twice (columns 1 and 3)",
            ),
            (
                "phase,time_s,speed_kmh,phase\n",
                Some(1),
                "column `phase` appears twice",
            ),
            // issue 8, item 6: a time gap above 60 s, and 1e308 s after 1 s
            (
                "time_s,speed_kmh\n0,0\n1,0\n1e308,0\n",
                Some(4),
                "at most 60 s apart",
            ),
            (
                "time_s,speed_kmh\n0,0\n60,0\n120.5,0\n",
                Some(4),
                "60.5 s after the previous sample",
            ),
            // issue 8, item 13: two samples over 0..1800 s
            ("time_s,speed_kmh\n0,0\n1800,0\n", Some(3), "at most 60 s"),
            // speeds above 400 km/h, in the file's units
            (
                "time_s,speed_kmh\n0,0\n1,400.5\n",
                Some(3),
                "speed_kmh 400.5 is above the 400 km/h",
            ),
            (
                "time_s,speed_m_s\n0,0\n1,112\n",
                Some(3),
                "speed_m_s 112 is above the 111.1",
            ),
            ("time_s,speed_kmh\n0,0\n1,1e308\n", Some(3), "is above"),
        ];
        for (text, line, needle) in cases {
            let e = Cycle::parse_csv("bad.csv", text).unwrap_err();
            if line.is_some() {
                assert_eq!(e.line, line, "{text:?}: {e}");
            }
            assert!(e.message.contains(needle), "{text:?}: {e}");
        }
        // the limits themselves are accepted: a 60 s gap and 400 km/h
        let c = Cycle::parse_csv("ok", "time_s,speed_kmh\n0,0\n60,0\n61,400\n").unwrap();
        assert_eq!(c.steps(), 2);
    }
}
