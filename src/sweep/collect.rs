//! The report of a sweep from its rows in id order: `points.csv`, the summary with the Pareto
//! front, and the figure of the front. The unsharded run and `hevsize merge` both feed their
//! rows through this, as text, so they write the same bytes.

use serde::Serialize;

use super::pareto::Front;
use super::plan::Goal;
use super::shard::PlanInfo;
use crate::report::plot::{Chart, PALETTE, Segment};

/// The status of a point that ran.
pub const OK: &str = "ok";
/// The status of a point the powertrain could not do.
pub const INFEASIBLE: &str = "infeasible";

/// Rows being collected.
pub struct Collector {
    info: PlanInfo,
    goals: Vec<Goal>,
    /// Column of each objective.
    objective_columns: Vec<usize>,
    status_column: usize,
    csv: csv::Writer<Vec<u8>>,
    front: Front<Vec<String>>,
    /// The first two objectives of every feasible point, for the figure.
    cloud: Vec<(f64, f64)>,
    feasible: usize,
    infeasible: usize,
    last_id: Option<String>,
}

/// A finished report.
pub struct Finished {
    pub points_csv: Vec<u8>,
    pub summary: Summary,
    pub figure: String,
}

#[derive(Debug, Serialize)]
pub struct Summary {
    pub command: &'static str,
    pub plan: PlanInfo,
    pub counts: Counts,
    /// The Pareto front, sorted by the first objective, then by id; every numeric column.
    pub front: Vec<toml::Table>,
}

#[derive(Debug, Serialize)]
pub struct Counts {
    pub points: usize,
    pub ok: usize,
    pub infeasible: usize,
    pub front: usize,
}

impl Collector {
    pub fn new(info: PlanInfo) -> Result<Self, String> {
        let column = |name: &str| {
            info.columns
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| format!("the columns name no `{name}`"))
        };
        let objective_columns = info
            .objectives
            .iter()
            .map(|o| column(&o.column))
            .collect::<Result<Vec<_>, _>>()?;
        let goals = info
            .objectives
            .iter()
            .map(|o| Goal::parse(&o.goal).ok_or_else(|| format!("`{}` is not a goal", o.goal)))
            .collect::<Result<Vec<_>, _>>()?;
        let status_column = column("status")?;
        let mut csv = csv::Writer::from_writer(Vec::new());
        csv.write_record(&info.columns).map_err(|e| e.to_string())?;
        Ok(Self {
            front: Front::new(goals.clone()),
            goals,
            objective_columns,
            status_column,
            csv,
            cloud: Vec::new(),
            feasible: 0,
            infeasible: 0,
            last_id: None,
            info,
        })
    }

    /// Adds the next row; ids must come in increasing order.
    pub fn push(&mut self, row: &[String]) -> Result<(), String> {
        if row.len() != self.info.columns.len() {
            return Err(format!(
                "a row of {} fields, for {} columns",
                row.len(),
                self.info.columns.len()
            ));
        }
        let id = &row[0];
        if let Some(last) = &self.last_id
            && last >= id
        {
            return Err(format!(
                "point {id} comes twice or out of order (after {last})"
            ));
        }
        self.last_id = Some(id.clone());
        self.csv.write_record(row).map_err(|e| e.to_string())?;
        match row[self.status_column].as_str() {
            OK => {
                let values = self
                    .objective_columns
                    .iter()
                    .map(|&c| {
                        row[c].parse::<f64>().map_err(|_| {
                            format!(
                                "point {id}: `{}` is {:?}, not a number",
                                self.info.columns[c], row[c]
                            )
                        })
                    })
                    .collect::<Result<Vec<f64>, String>>()?;
                self.cloud.push((values[0], values[1]));
                self.front.offer(values, row.to_vec());
                self.feasible += 1;
            }
            INFEASIBLE => self.infeasible += 1,
            other => return Err(format!("point {id}: status `{other}`")),
        }
        Ok(())
    }

    pub fn rows(&self) -> usize {
        self.feasible + self.infeasible
    }

    pub fn finish(self) -> Result<Finished, String> {
        let points_csv = self.csv.into_inner().map_err(|e| e.to_string())?;
        let mut members = self.front.into_members();
        members.sort_by(|a, b| a.0[0].total_cmp(&b.0[0]).then_with(|| a.1[0].cmp(&b.1[0])));
        let figure = figure(&self.info, &self.goals, &self.cloud, &members);
        let front: Vec<toml::Table> = members
            .iter()
            .map(|(_, row)| front_entry(&self.info.columns, row))
            .collect();
        Ok(Finished {
            points_csv,
            figure,
            summary: Summary {
                command: "sweep",
                counts: Counts {
                    points: self.feasible + self.infeasible,
                    ok: self.feasible,
                    infeasible: self.infeasible,
                    front: front.len(),
                },
                plan: self.info,
                front,
            },
        })
    }
}

/// A front point as a table: the id, vehicle, cycle and curve as text, every other column as a
/// number.
fn front_entry(columns: &[String], row: &[String]) -> toml::Table {
    let mut t = toml::Table::new();
    for (c, v) in columns.iter().zip(row) {
        match c.as_str() {
            "id" | "vehicle" | "cycle" | "utility_factor" => {
                t.insert(c.clone(), toml::Value::String(v.clone()));
            }
            "status" | "message" => {}
            _ => {
                if let Ok(x) = v.parse::<f64>() {
                    t.insert(c.clone(), toml::Value::Float(x));
                }
            }
        }
    }
    t
}

/// Units by the suffix of a column's name, as the project names quantities.
const UNITS: [(&str, &str); 13] = [
    ("_g_km", "g/km"),
    ("_l_100km", "l/100 km"),
    ("_kwh", "kWh"),
    ("_wh", "Wh"),
    ("_kg", "kg"),
    ("_kw", "kW"),
    ("_w", "W"),
    ("_nm", "N m"),
    ("_rpm", "rpm"),
    ("_km", "km"),
    ("_a", "A"),
    ("_v", "V"),
    ("_ah", "Ah"),
];

/// An axis label with its unit: `co2_weighted_g_km` -> `co2 weighted (g/km)`; a quantity
/// without a unit suffix is a ratio (`-`).
pub fn axis_label(column: &str) -> String {
    let name = column.rsplit('.').next().unwrap_or(column);
    let (stem, unit) = UNITS
        .iter()
        .find_map(|(suffix, unit)| name.strip_suffix(suffix).map(|s| (s, *unit)))
        .unwrap_or((name, "-"));
    let path = column
        .rsplit_once('.')
        .map_or(String::new(), |(p, _)| format!("{p}."));
    format!("{}{} ({unit})", path, stem.replace('_', " "))
}

/// Range of values with a 5 % margin.
fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if lo > hi {
        return (0.0, 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

fn figure(
    info: &PlanInfo,
    goals: &[Goal],
    cloud: &[(f64, f64)],
    front: &[(Vec<f64>, Vec<String>)],
) -> String {
    let label = |k: usize| {
        format!(
            "{}, {}d",
            axis_label(&info.objectives[k].column),
            goals[k].name()
        )
    };
    let marks: Vec<(f64, f64)> = front.iter().map(|(v, _)| (v[0], v[1])).collect();
    let links: Vec<Segment> = marks.windows(2).map(|w| (w[0], w[1])).collect();
    Chart::new(
        &format!(
            "Pareto front of plan {} ({} points)",
            info.name,
            cloud.len()
        ),
        &label(0),
        &label(1),
        span(cloud.iter().map(|p| p.0)),
        span(cloud.iter().map(|p| p.1)),
    )
    .scatter(cloud, PALETTE[0], "feasible points")
    .segments(&links, PALETTE[1], "")
    .scatter(&marks, PALETTE[1], "Pareto front")
    .render()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_carry_units() {
        assert_eq!(axis_label("co2_weighted_g_km"), "co2 weighted (g/km)");
        assert_eq!(axis_label("battery_mass_kg"), "battery mass (kg)");
        assert_eq!(
            axis_label("motor.peak_torque_nm"),
            "motor.peak torque (N m)"
        );
        assert_eq!(axis_label("fuel_saving"), "fuel saving (-)");
    }
}
