//! What `hevsize sweep` and `hevsize merge` print of a whole report: the counts and the Pareto
//! front's first points.

use crate::sweep::collect::Summary;

/// The summary file of a whole report.
pub const SUMMARY: &str = "summary.toml";

/// The text summary of a sweep report written by `command`, line by line.
pub fn text(command: &str, summary: &Summary) -> Vec<String> {
    let mut lines = Vec::new();
    let (plan, counts) = (&summary.plan, &summary.counts);
    lines.push(format!(
        "hevsize {command}: plan {} ({}), {} points: {} ok, {} infeasible",
        plan.name, plan.evaluation, counts.points, counts.ok, counts.infeasible
    ));
    let objectives: Vec<String> = plan
        .objectives
        .iter()
        .map(|o| format!("{} {}d", o.column, o.goal))
        .collect();
    lines.push(format!(
        "  Pareto front of {}: {} points",
        objectives.join(", "),
        counts.front
    ));
    for entry in summary.front.iter().take(20) {
        let values: Vec<String> = plan
            .objectives
            .iter()
            .map(|o| {
                entry
                    .get(&o.column)
                    .and_then(toml::Value::as_float)
                    .map_or_else(|| "-".into(), |v| format!("{v:.4}"))
            })
            .collect();
        let id = entry.get("id").and_then(toml::Value::as_str).unwrap_or("");
        lines.push(format!("    {id}  {}", values.join("  ")));
    }
    if counts.front > 20 {
        lines.push(format!("    ... {} more in {SUMMARY}", counts.front - 20));
    }
    lines
}
