//! Summaries of records: solved counts, times and failure kinds per planner.

use std::collections::BTreeMap;

use serde_json::{Value, json};

use crate::run::Record;

/// One planner's results over a set of trials.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// The planner's name.
    pub planner: String,
    /// Trials run.
    pub trials: usize,
    /// Trials solved.
    pub solved: usize,
    /// Solved trials whose motion is continuously collision-free (sampled).
    pub continuous_valid: usize,
    /// Solved trials whose every motion is certified.
    pub certified: usize,
    /// Median wall time per trial, seconds (NaN for no trials).
    pub median_time_s: f64,
    /// 95th-percentile wall time per trial, seconds (NaN for no trials).
    pub p95_time_s: f64,
    /// Mean wall time per trial, seconds (NaN for no trials).
    pub mean_time_s: f64,
    /// Mean wall time per solved trial, seconds (NaN for none solved).
    pub mean_time_solved_s: f64,
    /// Unsolved trials by failure kind.
    pub failures: BTreeMap<String, usize>,
    /// Fitness evaluations in all.
    pub evaluations: u64,
}

impl Summary {
    /// The summary of `planner`'s records among `records` (records of other
    /// planners are ignored).
    pub fn of(planner: &str, records: &[&Record]) -> Summary {
        let mine: Vec<&Record> = records
            .iter()
            .copied()
            .filter(|r| r.planner == planner)
            .collect();
        let solved: Vec<&Record> = mine.iter().copied().filter(|r| r.solved).collect();
        let mut failures = BTreeMap::new();
        for r in mine.iter().filter(|r| !r.solved) {
            *failures
                .entry(r.failure.clone().unwrap_or_else(|| "unknown".into()))
                .or_insert(0) += 1;
        }
        Summary {
            planner: planner.to_string(),
            trials: mine.len(),
            solved: solved.len(),
            continuous_valid: solved.iter().filter(|r| r.continuous_valid).count(),
            certified: solved.iter().filter(|r| r.certified).count(),
            median_time_s: quantile(mine.iter().map(|r| r.time_s), 0.5),
            p95_time_s: quantile(mine.iter().map(|r| r.time_s), 0.95),
            mean_time_s: mean(mine.iter().map(|r| r.time_s)),
            mean_time_solved_s: mean(solved.iter().map(|r| r.time_s)),
            failures,
            evaluations: mine.iter().map(|r| r.evaluations).sum(),
        }
    }

    /// The fraction of trials solved, in percent (0 for no trials).
    pub fn solved_pct(&self) -> f64 {
        100.0 * self.solved as f64 / self.trials.max(1) as f64
    }

    /// As JSON.
    pub fn to_json(&self) -> Value {
        json!({
            "planner": self.planner,
            "trials": self.trials,
            "solved": self.solved,
            "continuous_valid": self.continuous_valid,
            "certified": self.certified,
            "median_time_s": self.median_time_s,
            "p95_time_s": self.p95_time_s,
            "mean_time_s": self.mean_time_s,
            "mean_time_solved_s": self.mean_time_solved_s,
            "failures": self.failures,
            "evaluations": self.evaluations,
        })
    }

    /// Reads a summary written by [`to_json`](Self::to_json); `None` without
    /// a planner name. A missing count reads as 0, a missing time (or a NaN,
    /// which JSON writes as `null`) as NaN.
    pub fn from_json(v: &Value) -> Option<Summary> {
        let count = |k: &str| v[k].as_u64().unwrap_or(0);
        let time = |k: &str| v[k].as_f64().unwrap_or(f64::NAN);
        let failures = v["failures"].as_object().map_or_else(BTreeMap::new, |m| {
            m.iter()
                .map(|(k, n)| (k.clone(), n.as_u64().unwrap_or(0) as usize))
                .collect()
        });
        Some(Summary {
            planner: v["planner"].as_str()?.to_string(),
            trials: count("trials") as usize,
            solved: count("solved") as usize,
            continuous_valid: count("continuous_valid") as usize,
            certified: count("certified") as usize,
            median_time_s: time("median_time_s"),
            p95_time_s: time("p95_time_s"),
            mean_time_s: time("mean_time_s"),
            mean_time_solved_s: time("mean_time_solved_s"),
            failures,
            evaluations: count("evaluations"),
        })
    }
}

/// The `q`-quantile (nearest rank), NaN for none.
fn quantile(xs: impl Iterator<Item = f64>, q: f64) -> f64 {
    let mut v: Vec<f64> = xs.collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

/// The mean, NaN for none.
fn mean(xs: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = xs.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n > 0 { s / n as f64 } else { f64::NAN }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_summary_reads_back_from_its_json() {
        let s = Summary {
            planner: "hgpp".into(),
            trials: 10,
            solved: 7,
            continuous_valid: 6,
            certified: 7,
            median_time_s: 0.25,
            p95_time_s: 1.5,
            mean_time_s: 0.5,
            mean_time_solved_s: f64::NAN,
            failures: BTreeMap::from([("time-limit".to_string(), 3)]),
            evaluations: 12345,
        };
        let back = Summary::from_json(&s.to_json()).unwrap();
        assert!(back.mean_time_solved_s.is_nan());
        assert_eq!(
            Summary {
                mean_time_solved_s: 0.0,
                ..back
            },
            Summary {
                mean_time_solved_s: 0.0,
                ..s
            }
        );
        assert_eq!(Summary::from_json(&json!({ "trials": 3 })), None);
    }
}
