//! The rerun of the trials hgpp left unsolved (`cargo xtask robustness
//! --rerun-unsolved`), and their classification.
//!
//! Each unsolved trial is first tried for a proof that no motion exists at
//! all ([`planner::prove_infeasible`], milliseconds each, at the planner's
//! [`reach_tolerance`](planner::HgppConfig::reach_tolerance)): a trial
//! proven infeasible needs no long run. The others are planned again by hgpp
//! with a long time limit, no iteration cap and more goal roots: each is
//! then solved on the rerun, or left probably infeasible (not proven, and no
//! motion found). Both steps run on the current rayon pool and give the same
//! result for any number of threads.

use std::time::Duration;

use planner::{
    CellMap, DEFAULT_GRID, Hgpp, InfeasibilityProof, Plan, Planner, Problem, QueryError, Robot,
    Stop, cell_map, prove_infeasible,
};
use rayon::prelude::*;
use serde_json::{Value, json};

use crate::run::{PlannerContender, Record, TrialOutcome, rerun_trials};
use crate::trials::Trial;

/// The longest time limit of a rerun, per trial, seconds.
pub const MAX_TIME_LIMIT_S: f64 = 3600.0;

/// Goal roots of the rerun's RRT-Connect (more than a normal run's).
const RERUN_GOALS: usize = 64;

/// Why a rerun cannot be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RerunError {
    /// A time limit that is not a number of seconds in (0, 3600].
    #[error(
        "the rerun's time limit must be a number of seconds in (0, {MAX_TIME_LIMIT_S}], not {seconds}"
    )]
    TimeLimit {
        /// The limit given.
        seconds: f64,
    },
}

/// The trials `planner` left unsolved among `records`, in record order.
pub fn unsolved_trials(records: &[&Record], planner: &str) -> Vec<Trial> {
    records
        .iter()
        .filter(|r| r.planner == planner && !r.solved)
        .map(|r| r.trial.clone())
        .collect()
}

/// A rerun of unsolved trials with hgpp: the proofs, then the long run.
#[derive(Debug)]
pub struct Rerun {
    /// hgpp with the run's own configuration (for the figures).
    planner: Hgpp,
    /// The run's own time limit per query (for the figures).
    run_time_limit: Duration,
    /// hgpp with the long budget.
    long: PlannerContender,
    /// The reach tolerance of the proofs.
    tolerance: f64,
    /// Seconds per trial of the long run.
    time_limit_s: f64,
}

impl Rerun {
    /// A rerun of trials of `planner`'s scene with hgpp under `planner`'s
    /// configuration, but `time_limit_s` seconds per trial, no iteration cap
    /// and more goal roots.
    pub fn new(
        planner: &Hgpp,
        run_time_limit: Duration,
        time_limit_s: f64,
    ) -> Result<Self, RerunError> {
        if !(time_limit_s.is_finite() && time_limit_s > 0.0 && time_limit_s <= MAX_TIME_LIMIT_S) {
            return Err(RerunError::TimeLimit {
                seconds: time_limit_s,
            });
        }
        let mut config = planner.config().clone();
        // No iteration cap: the rerun's deadline ends each search.
        config.rrt.max_iterations = None;
        config.rrt.max_goals = RERUN_GOALS;
        let long = Hgpp::new(planner.context().clone(), config);
        Ok(Rerun {
            planner: planner.clone(),
            run_time_limit,
            long: PlannerContender::new(
                Box::new(long),
                Some(Duration::from_secs_f64(time_limit_s)),
            ),
            // The loosest reach the planner accepts, as hgpp proves.
            tolerance: planner.config().reach_tolerance(),
            time_limit_s,
        })
    }

    /// Seconds per trial of the long run.
    pub fn time_limit_s(&self) -> f64 {
        self.time_limit_s
    }

    /// Tries to prove each of `unsolved` infeasible (first two joints,
    /// [`DEFAULT_GRID`]² cells), in parallel on the current rayon pool.
    pub fn prove(&self, unsolved: &[Trial]) -> Proofs {
        let scene = self.planner.context().scene();
        let proofs: Vec<Option<InfeasibilityProof>> = unsolved
            .par_iter()
            .map(|t| {
                let robot = t.robot(scene.robot());
                prove_infeasible(
                    scene,
                    &robot,
                    &t.query(),
                    None,
                    DEFAULT_GRID,
                    self.tolerance,
                )
            })
            .collect();
        let mut out = Proofs {
            proven: Vec::new(),
            unproven: Vec::new(),
        };
        for (t, proof) in unsolved.iter().zip(proofs) {
            match proof {
                Some(p) => out.proven.push((t.clone(), p)),
                None => out.unproven.push(t.clone()),
            }
        }
        out
    }

    /// The cell map of `trial`'s first two joints, as [`prove`](Self::prove)
    /// decides on it (for drawing a proof); `None` for an arm of one link.
    pub fn cell_map(&self, trial: &Trial) -> Option<CellMap> {
        let scene = self.planner.context().scene();
        let robot = trial.robot(scene.robot());
        cell_map(
            scene,
            &robot,
            &trial.query(),
            None,
            DEFAULT_GRID,
            self.tolerance,
        )
    }

    /// Plans `trials` again with the long budget, in parallel on the current
    /// rayon pool.
    pub fn rerun(&self, trials: &[Trial]) -> LongRun {
        LongRun {
            outcomes: rerun_trials(&self.long, trials),
        }
    }

    /// hgpp's plan of `trial` with the run's own budget (for drawing a
    /// trial left unsolved): the start configuration drawn is the same for
    /// any budget (the trial's seed fixes it).
    pub fn replan(&self, trial: &Trial) -> Result<(Robot, Plan), QueryError> {
        let robot = trial.robot(self.planner.context().scene().robot());
        let problem = Problem::from_query(robot.clone(), trial.query());
        let plan =
            self.planner
                .plan(&problem, &Stop::after(self.run_time_limit), trial.plan_seed)?;
        Ok((robot, plan))
    }

    /// The summary of a rerun (`unsolved.json`): every unsolved trial's
    /// index under its class.
    pub fn to_json(&self, proofs: &Proofs, long: &LongRun) -> Value {
        json!({
            "unsolved": proofs.unproven.len() + proofs.proven.len(),
            "proven_infeasible": proofs.proven_indices(),
            "proof_grid": DEFAULT_GRID,
            "time_limit_s": self.time_limit_s,
            "solved_by_long_run": long.solved(),
            "probably_infeasible": long.probably_infeasible().iter().map(|t| t.index).collect::<Vec<_>>(),
        })
    }
}

/// What the proofs decided, trials in the order given.
#[derive(Clone, Debug, PartialEq)]
pub struct Proofs {
    /// The trials proven infeasible, with their proofs.
    pub proven: Vec<(Trial, InfeasibilityProof)>,
    /// The others.
    pub unproven: Vec<Trial>,
}

impl Proofs {
    /// The indices of the trials proven infeasible.
    pub fn proven_indices(&self) -> Vec<usize> {
        self.proven.iter().map(|(t, _)| t.index).collect()
    }
}

/// What the long run did, trials in the order given.
#[derive(Clone, Debug, PartialEq)]
pub struct LongRun {
    /// One outcome per trial, hgpp's one record each.
    pub outcomes: Vec<TrialOutcome>,
}

impl LongRun {
    /// The indices of the trials it solved.
    pub fn solved(&self) -> Vec<usize> {
        self.outcomes
            .iter()
            .filter(|o| o.records[0].solved)
            .map(|o| o.trial.index)
            .collect()
    }

    /// The trials it left unsolved: probably infeasible (not proven).
    pub fn probably_infeasible(&self) -> Vec<&Trial> {
        self.outcomes
            .iter()
            .filter(|o| !o.records[0].solved)
            .map(|o| &o.trial)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_limits_outside_0_to_3600_seconds_are_refused() {
        let scene = planner::Scene::load(fixtures::scene_file("large-obstacle")).unwrap();
        let planner = Hgpp::for_scene(&scene).unwrap();
        let run = Duration::from_secs(2);
        for seconds in [0.0, -1.0, 3600.5, f64::NAN, f64::INFINITY] {
            let e = Rerun::new(&planner, run, seconds).unwrap_err();
            assert_eq!(
                e.to_string(),
                format!(
                    "the rerun's time limit must be a number of seconds in (0, 3600], not {seconds}"
                )
            );
        }
        assert_eq!(
            Rerun::new(&planner, run, 3600.0).unwrap().time_limit_s(),
            3600.0
        );
    }
}
