//! Planners run over trials: the [`Contender`] trait, hgpp's own contender,
//! and the records they produce.

use std::ops::Range;

use std::time::Duration;

use planner::{
    Paper, PaperConfig, Plan, PlanFailure, Planner, Point, Policy, Problem, QueryError, Stop,
};
use rayon::prelude::*;
use serde_json::{Value, json};

use crate::trials::{Trial, TrialError, TrialProtocol};

/// Anything that plans trials: one or more named planners, each giving one
/// [`Record`] per trial. Implementations must be deterministic in the trial
/// (its `plan_seed` is the seed to use), so that results do not depend on the
/// thread that runs them.
pub trait Contender: Sync {
    /// The names of its planners, in the order of the records of [`run`](Self::run).
    fn planners(&self) -> Vec<String>;
    /// Plans `trial`: one record per planner.
    fn run(&self, trial: &Trial) -> Vec<Record>;
}

/// The paper's planner under both policies, `shortest` and `all`. Each
/// trial is planned once, with [`Policy::AllClasses`]; the `shortest`
/// record is read off that plan ([`Plan::shortest_only`]), which is exactly
/// what a separate [`Policy::ShortestOnly`] run gives, at a fifth less work.
#[derive(Debug)]
pub struct HierarchicalContender {
    planner: Paper,
    time_limit: Option<Duration>,
}

impl HierarchicalContender {
    /// The contender of `planner`'s context and configuration (its policy
    /// is replaced by [`Policy::AllClasses`]), each plan held to `time_limit`.
    pub fn new(planner: &Paper, time_limit: Option<Duration>) -> Self {
        let config = PaperConfig {
            policy: Policy::AllClasses,
            ..planner.config().clone()
        };
        HierarchicalContender {
            planner: Paper::new(planner.context().clone(), config),
            time_limit,
        }
    }
}

impl Contender for HierarchicalContender {
    fn planners(&self) -> Vec<String> {
        vec![
            Policy::ShortestOnly.name().to_string(),
            Policy::AllClasses.name().to_string(),
        ]
    }

    fn run(&self, trial: &Trial) -> Vec<Record> {
        let robot = trial.robot(self.planner.scene().robot());
        let problem = Problem::from_query(robot, trial.query());
        let all = self
            .planner
            .plan(&problem, &stop_after(self.time_limit), trial.plan_seed);
        let shortest = all.as_ref().map(Plan::shortest_only).map_err(Clone::clone);
        vec![
            Record::of_plan(trial, Policy::ShortestOnly.name(), shortest),
            Record::of_plan(trial, Policy::AllClasses.name(), all),
        ]
    }
}

/// The stop condition of one plan held to `limit` from now.
fn stop_after(limit: Option<Duration>) -> Stop {
    limit.map_or_else(Stop::never, Stop::after)
}

/// Any planner through the [`Planner`] trait, named by its registry name.
#[derive(Debug)]
pub struct PlannerContender {
    planner: Box<dyn Planner>,
    time_limit: Option<Duration>,
}

impl PlannerContender {
    /// The contender of `planner`, each plan held to `time_limit`.
    pub fn new(planner: Box<dyn Planner>, time_limit: Option<Duration>) -> Self {
        PlannerContender {
            planner,
            time_limit,
        }
    }
}

impl Contender for PlannerContender {
    fn planners(&self) -> Vec<String> {
        vec![self.planner.name().to_string()]
    }

    fn run(&self, trial: &Trial) -> Vec<Record> {
        let robot = trial.robot(self.planner.context().scene().robot());
        let problem = Problem::from_query(robot, trial.query());
        let plan = self
            .planner
            .plan(&problem, &stop_after(self.time_limit), trial.plan_seed);
        vec![Record::of_plan(trial, self.planner.name(), plan)]
    }
}

/// Several contenders side by side, their records in order.
#[derive(Default)]
pub struct Contenders<'c> {
    members: Vec<Box<dyn Contender + 'c>>,
}

impl std::fmt::Debug for Contenders<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.planners()).finish()
    }
}

impl<'c> Contenders<'c> {
    /// No contender yet.
    pub fn new() -> Self {
        Contenders::default()
    }

    /// Adds `contender` after the others.
    pub fn with(mut self, contender: impl Contender + 'c) -> Self {
        self.members.push(Box::new(contender));
        self
    }
}

impl Contender for Contenders<'_> {
    fn planners(&self) -> Vec<String> {
        self.members.iter().flat_map(|c| c.planners()).collect()
    }

    fn run(&self, trial: &Trial) -> Vec<Record> {
        self.members.iter().flat_map(|c| c.run(trial)).collect()
    }
}

/// One trial and what every planner did on it.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialOutcome {
    /// The trial.
    pub trial: Trial,
    /// One record per planner, in the contender's order.
    pub records: Vec<Record>,
}

/// Draws trials `indices` of `protocol` and runs `contender` on each, in
/// parallel on the current rayon pool; `progress` is called once per
/// finished trial. The outcomes are in trial order and the same for any
/// number of threads.
pub fn run_trials(
    protocol: &TrialProtocol<'_>,
    contender: &dyn Contender,
    indices: Range<usize>,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<TrialOutcome>, TrialError> {
    indices
        .into_par_iter()
        .map(|i| {
            let trial = protocol.draw(i)?;
            let records = contender.run(&trial);
            progress();
            Ok(TrialOutcome { trial, records })
        })
        .collect()
}

/// Runs `contender` on trials already drawn (for example the unsolved
/// trials of a run, again with a larger budget), in parallel on the current
/// rayon pool; the outcomes are in the order given, the same for any number
/// of threads.
pub fn rerun_trials(contender: &dyn Contender, trials: &[Trial]) -> Vec<TrialOutcome> {
    trials
        .par_iter()
        .map(|trial| TrialOutcome {
            trial: trial.clone(),
            records: contender.run(trial),
        })
        .collect()
}

/// What one planner did on one trial.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// The trial.
    pub trial: Trial,
    /// The planner's name.
    pub planner: String,
    /// Whether solved.
    pub solved: bool,
    /// The failure kind, if not solved.
    pub failure: Option<String>,
    /// The failure, in words.
    pub failure_text: Option<String>,
    /// Wall time in seconds.
    pub time_s: f64,
    /// The class that succeeded.
    pub class_index: Option<usize>,
    /// Classes found by the GPP.
    pub classes_found: usize,
    /// Classes tried.
    pub classes_tried: usize,
    /// Generations in all.
    pub generations: usize,
    /// Fitness evaluations in all.
    pub evaluations: u64,
    /// Whether the motion is continuously collision-free (sampled check).
    pub continuous_valid: bool,
    /// Whether the plan is solved and every motion certified.
    pub certified: bool,
    /// The stage that solved it (`lmp`, `repair`, `fallback`, `rrt-connect`).
    pub stage: Option<&'static str>,
    /// End-effector path length of the class followed.
    pub path_length: f64,
    /// Number of configurations.
    pub configurations: usize,
    /// Mean joint variation per goal, per joint.
    pub joint_variation: Vec<f64>,
}

impl Record {
    /// The record of `planner`'s plan (or refusal) of `trial`.
    pub fn of_plan(trial: &Trial, planner: &str, plan: Result<Plan, QueryError>) -> Record {
        let plan = match plan {
            Ok(plan) => plan,
            Err(e) => return Record::refused(trial, planner, &e),
        };
        let failure_kind = plan.failure().as_ref().map(|f| f.kind().to_string());
        // "All classes failed" hides why; name the last class's reason.
        let failure = match (&plan.failure(), plan.attempts.last()) {
            (Some(PlanFailure::AllClassesFailed), Some(a)) => a
                .failure
                .as_ref()
                .map(|f| format!("classes-failed:{}", f.kind()))
                .or(failure_kind),
            _ => failure_kind,
        };
        Record {
            trial: trial.clone(),
            planner: planner.to_string(),
            solved: plan.solved(),
            failure,
            failure_text: plan.failure().as_ref().map(|f| f.to_string()),
            time_s: plan.time.as_secs_f64(),
            class_index: plan.class_index,
            classes_found: plan.classes_found,
            classes_tried: plan.classes_tried(),
            generations: plan.total_generations(),
            evaluations: plan.evaluations,
            continuous_valid: plan.continuous_valid,
            certified: plan.certified(),
            stage: plan.stage().map(|s| s.name()),
            path_length: plan.attempts.last().map_or(0.0, |a| a.length),
            configurations: plan.configurations.len(),
            joint_variation: plan.joint_variation,
        }
    }

    /// The record of a query the planner refused.
    fn refused(trial: &Trial, planner: &str, e: &QueryError) -> Record {
        Record {
            trial: trial.clone(),
            planner: planner.to_string(),
            solved: false,
            failure: Some("invalid-query".into()),
            failure_text: Some(e.to_string()),
            time_s: 0.0,
            class_index: None,
            classes_found: 0,
            classes_tried: 0,
            generations: 0,
            evaluations: 0,
            continuous_valid: false,
            certified: false,
            stage: None,
            path_length: 0.0,
            configurations: 0,
            joint_variation: Vec::new(),
        }
    }

    /// The JSON line of this record; `seed` is the run's. The wall time is
    /// the only field that differs between identical runs.
    pub fn to_json(&self, seed: u64) -> Value {
        let xy = |p: Point| json!([p.x, p.y]);
        json!({
            "seed": seed,
            "trial": self.trial.index,
            "plan_seed": self.trial.plan_seed,
            "base": xy(self.trial.base),
            "start": xy(self.trial.start),
            "goal": xy(self.trial.goal),
            "planner": self.planner,
            "solved": self.solved,
            "failure": self.failure,
            "failure_text": self.failure_text,
            "time_s": self.time_s,
            "class_index": self.class_index,
            "classes_found": self.classes_found,
            "classes_tried": self.classes_tried,
            "generations": self.generations,
            "evaluations": self.evaluations,
            "continuous_valid": self.continuous_valid,
            "certified": self.certified,
            "stage": self.stage,
            "path_length": self.path_length,
            "configurations": self.configurations,
            "joint_variation": self.joint_variation,
        })
    }
}
