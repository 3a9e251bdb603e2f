//! Records as an OMPL benchmark log, so that `ompl_benchmark_statistics` can
//! turn a run into a Planner Arena database next to OMPL's own planners.

use ompl_log::{Experiment, LogError, PlannerBlock, PropertyType, Value, standard_properties};

use crate::run::Record;

/// The benchmark log of `records`, one planner block per name in `planners`
/// (in that order), under the header `experiment` (its name, host, date and
/// limits are the caller's to fill in).
///
/// Besides OMPL's standard properties, each run has hgpp's: classes found
/// and tried, generations, evaluations, and whether the motion is
/// continuously valid (sampled). OMPL's "correct solution" is whether the
/// plan is certified. Planners are named `hgpp-<name>`.
pub fn benchmark_log(
    experiment: &Experiment,
    planners: &[String],
    records: &[&Record],
) -> Result<String, LogError> {
    let mut properties = standard_properties();
    properties.extend([
        ("classes found".to_string(), PropertyType::Integer),
        ("classes tried".to_string(), PropertyType::Integer),
        ("generations".to_string(), PropertyType::Integer),
        ("evaluations".to_string(), PropertyType::Integer),
        ("continuous valid".to_string(), PropertyType::Boolean),
    ]);
    let blocks: Vec<PlannerBlock> = planners
        .iter()
        .map(|name| PlannerBlock {
            name: ompl_planner_name(name),
            params: vec![("planner".into(), name.clone())],
            properties: properties.clone(),
            runs: records
                .iter()
                .filter(|r| &r.planner == name)
                .map(|r| run_row(r))
                .collect(),
        })
        .collect();
    ompl_log::write_log(experiment, &blocks)
}

/// The name of `planner`'s block in a benchmark log: `hgpp-<name>`.
pub fn ompl_planner_name(planner: &str) -> String {
    format!("hgpp-{planner}")
}

/// One run's values, in the order of the properties above.
fn run_row(r: &Record) -> Vec<Value> {
    vec![
        Value::Real(r.time_s),
        Value::Boolean(r.solved),
        Value::Boolean(false),
        Value::Real(if r.solved { r.path_length } else { f64::NAN }),
        Value::Real(f64::NAN),
        Value::Integer(r.configurations.saturating_sub(1) as i64),
        Value::Integer(r.classes_found as i64),
        Value::Real(f64::NAN),
        Value::Boolean(r.certified),
        Value::Integer(r.classes_found as i64),
        Value::Integer(r.classes_tried as i64),
        Value::Integer(r.generations as i64),
        Value::Integer(r.evaluations as i64),
        Value::Boolean(r.continuous_valid),
    ]
}
