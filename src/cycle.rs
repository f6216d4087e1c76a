//! Drive cycles: a speed trace sampled at increasing times, split into named phases.
//!
//! Built in: the WLTC class 3b (the default) and class 3a, from UN GTR No. 15 Annex 1
//! (`cycles/wltc_class3b.csv`, `cycles/wltc_class3a.csv`). Any other cycle comes from a CSV file
//! with a time column `time_s` and a speed column `speed_kmh` or `speed_m_s`, and optionally a
//! `phase` column naming the phase of each sample's following interval. Any time step works.
//! A cycle without a `phase` column that runs 0..1800 s is a class 3 WLTC and gets its four
//! phases (Low, Medium, High, Extra high); any other is a single phase named `Cycle`.

use std::path::Path;

/// Seconds at which the class 3 WLTC phases end (GTR 15 Annex 1, Table A1/12).
pub const WLTC_CLASS3_PHASES: [(&str, f64); 4] = [
    ("Low", 589.0),
    ("Medium", 1022.0),
    ("High", 1477.0),
    ("Extra high", 1800.0),
];

const WLTC_CLASS3B_CSV: &str = include_str!("../cycles/wltc_class3b.csv");
const WLTC_CLASS3A_CSV: &str = include_str!("../cycles/wltc_class3a.csv");

/// The names `--cycle` accepts for the built-in traces.
pub const BUILT_IN: [&str; 2] = ["wltc_class3b", "wltc_class3a"];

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
}

/// What is wrong with a cycle; `line` is the 1-based line of the file, where there is one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{source_name}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct CycleError {
    pub source_name: String,
    pub line: Option<usize>,
    pub message: String,
}

impl Cycle {
    /// A built-in trace by name, or a CSV file by path.
    pub fn load(name_or_path: &str) -> Result<Self, CycleError> {
        match name_or_path {
            "wltc_class3b" | "wltc" => Self::parse_csv("wltc_class3b", WLTC_CLASS3B_CSV),
            "wltc_class3a" => Self::parse_csv("wltc_class3a", WLTC_CLASS3A_CSV),
            path => {
                let p = Path::new(path);
                if p.extension().is_none() && !p.exists() {
                    return Err(CycleError {
                        source_name: path.to_string(),
                        line: None,
                        message: format!(
                            "no built-in cycle of that name (built in: {}) and no such file",
                            BUILT_IN.join(", ")
                        ),
                    });
                }
                let text = std::fs::read_to_string(p).map_err(|e| CycleError {
                    source_name: path.to_string(),
                    line: None,
                    message: format!("cannot read the cycle file: {e}"),
                })?;
                let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("cycle");
                Self::parse_csv(stem, &text).map_err(|e| CycleError {
                    source_name: path.to_string(),
                    ..e
                })
            }
        }
    }

    /// The default cycle: WLTC class 3b.
    pub fn wltc_class3b() -> Self {
        Self::parse_csv("wltc_class3b", WLTC_CLASS3B_CSV).expect("the built-in WLTC parses")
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
            let v = field(speed_col, headers.get(speed_col).unwrap_or("speed"))?;
            if v < 0.0 {
                return Err(err(
                    line,
                    format!("negative speed {v}: speeds must be >= 0"),
                ));
            }
            if let Some(&last) = time_s.last()
                && !(t - last).is_finite()
            {
                return Err(err(
                    line,
                    format!("time {t} s is too far from the previous sample ({last} s)"),
                ));
            }
            if let Some(&last) = time_s.last()
                && t <= last
            {
                return Err(err(
                    line,
                    format!("time {t} s does not increase (previous sample at {last} s)"),
                ));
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
        let phases = if phase_col.is_some() {
            phases_from_names(&phase_names)
        } else {
            default_phases(&time_s)
        };
        Ok(Self {
            name: name.to_string(),
            time_s,
            speed_m_s,
            phases,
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

    pub fn duration_s(&self) -> f64 {
        self.time_s[self.time_s.len() - 1] - self.time_s[0]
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

fn phases_from_names(names: &[String]) -> Vec<Phase> {
    // The phase of a step is the phase of the sample that starts it.
    let steps = names.len() - 1;
    let mut phases: Vec<Phase> = Vec::new();
    for (i, name) in names.iter().take(steps).enumerate() {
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

fn default_phases(time_s: &[f64]) -> Vec<Phase> {
    let steps = time_s.len() - 1;
    let is_wltc_class3 = time_s[0] == 0.0 && time_s[steps] == 1800.0;
    if !is_wltc_class3 {
        return vec![Phase {
            name: "Cycle".into(),
            first_step: 0,
            end_step: steps,
        }];
    }
    let mut first = 0;
    WLTC_CLASS3_PHASES
        .iter()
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
        for (p, (name, km)) in c.phases.iter().zip(expect) {
            assert_eq!(p.name, name);
            let d: f64 = (p.first_step..p.end_step)
                .map(|i| c.step_distance_m(i))
                .sum();
            assert_relative_eq!(d / 1000.0, km, epsilon = 5e-5);
        }
        assert_eq!(c.phases[0].end_step, 589);
        assert_eq!(c.phases[3].end_step, 1800);
    }

    #[test]
    fn wltc_class3a_distance() {
        let c = Cycle::load("wltc_class3a").unwrap();
        assert_relative_eq!(c.distance_m() / 1000.0, 23.1936, epsilon = 5e-5);
    }

    #[test]
    fn any_time_step_and_m_s_units() {
        let c = Cycle::parse_csv("t", "time_s,speed_m_s\n0,0\n0.5,1\n2.5,3\n").unwrap();
        assert_eq!(c.steps(), 2);
        assert_relative_eq!(c.step_acceleration_m_s2(1), 1.0);
        assert_relative_eq!(c.distance_m(), 0.25 + 4.0);
        assert_eq!(c.phases.len(), 1);
    }

    #[test]
    fn phase_column_names_the_phases() {
        let c = Cycle::parse_csv(
            "t",
            "time_s,speed_kmh,phase\n0,0,a\n1,3.6,a\n2,7.2,b\n3,0,b\n",
        )
        .unwrap();
        assert_eq!(c.phases.len(), 2);
        assert_eq!((c.phases[0].first_step, c.phases[0].end_step), (0, 2));
        assert_eq!((c.phases[1].first_step, c.phases[1].end_step), (2, 3));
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
            ("time_s,speed_kmh\n0,0\n1,\n", Some(3), "missing"),
            (
                "time_s,speed_kmh,rpm\n0,0,0\n",
                Some(1),
                "unknown column `rpm`",
            ),
            ("", None, "empty"),
            ("time_s,speed_kmh\n0,0\n", None, "at least 2 samples"),
            ("time_s,speed_kmh\n0,0\n1,abc\n", Some(3), "not a number"),
        ];
        for (text, line, needle) in cases {
            let e = Cycle::parse_csv("bad.csv", text).unwrap_err();
            if line.is_some() {
                assert_eq!(e.line, line, "{text:?}: {e}");
            }
            assert!(e.message.contains(needle), "{text:?}: {e}");
        }
    }
}
