//! The paper's planner, faithfully (paper §II, §III.A): GPP → LMP, with
//! fallback to the next homotopy class; the GA LMP with population reuse,
//! the swept-region criterion, no repair, no fallback.
//!
//! For a query, the inverse kinematics is first solved at the start point
//! (the paper's reachability check). The global planner's classes are then
//! tried in order of length until the local planner follows one to the goal.
//! [`Policy::ShortestOnly`] is the planner of the paper's reference [1], which
//! tries only the shortest class; [`Policy::AllClasses`] is the paper's.
//!
//! Everything is deterministic from the seed, through `engine::streams`: the
//! start IK draws from one stream, each attempt on each class from its own.
//! Both policies therefore make identical attempts on the classes they
//! share, `AllClasses` solves every query `ShortestOnly` does, and
//! [`Plan::shortest_only`] reads one plan off the other.

use std::time::{Duration, Instant};

use geometry::Point;
use rand::Rng;
use scene::{Query, Robot, Scene};
use validity::CollisionChecker;

use crate::context::PlanningContext;
use crate::engine::{Engine, PreparedQuery, Settings, StartIk, certify_all, streams};
use crate::gpp::{GppConfig, PathClass, SearchStop};
use crate::lmp::{self, LmpConfig, LmpFailure, LmpRun};
use crate::plan::{ClassAttempt, ClassRun, Plan, PlanFailure, Policy, Stage};
use crate::planners::{Planner, PlannerEntry, PlannerOptions, PlannerSpecs};
use crate::problem::{Problem, QueryError, Start, Stop};

/// The paper's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct PaperConfig {
    /// Which classes to try.
    pub policy: Policy,
    /// The global planner's parameters.
    pub gpp: GppConfig,
    /// The local planner's parameters.
    pub lmp: LmpConfig,
    /// Independent GA runs (fresh random populations) allowed for the
    /// inverse kinematics at the start before the start counts as
    /// unreachable. The paper runs the GA once to decide reachability; a
    /// planner that gives up on a reachable start because one run was
    /// unlucky only measures noise, so the default allows 3.
    pub start_attempts: usize,
    /// Attempts per class: after the first (from the start configuration),
    /// each further attempt solves the start IK afresh, giving another arm
    /// shape, and follows the class from there. The paper makes one attempt
    /// per class (the default, 1).
    pub class_attempts: usize,
    /// Standard deviation (radians) of the Gaussian mutation for the inverse
    /// kinematics at the start, which begins from a random population: a
    /// global search, where wider steps than the tracking steps of
    /// [`LmpConfig::ga`] pay (0.4 leaves a quarter of the unreachable starts
    /// of 0.05 on narrow-passage; see docs/reproduction.md). Only used when
    /// the LMP's mutation is Gaussian.
    pub start_sigma: f64,
    /// Try at most this many classes (`None`: all within the cutoff). A
    /// cluttered scene can have a thousand classes within 2.5 arm lengths.
    pub max_classes: Option<usize>,
}

impl PaperConfig {
    /// The paper's parameters for `robot` (its joint count and length) in
    /// `scene`'s workspace, with `policy`.
    pub fn for_robot(scene: &Scene, robot: &Robot, policy: Policy) -> Self {
        let s = Settings::paper_for(scene, robot, policy);
        PaperConfig {
            policy,
            gpp: s.gpp,
            lmp: s.lmp,
            start_attempts: s.start_attempts,
            class_attempts: s.class_attempts,
            start_sigma: s.start_sigma,
            max_classes: s.max_classes,
        }
    }

    /// The settings of the stages in `scene`.
    fn settings(&self, scene: &Scene) -> Settings {
        Settings {
            policy: self.policy,
            gpp: self.gpp,
            lmp: self.lmp.clone(),
            start_attempts: self.start_attempts,
            class_attempts: self.class_attempts,
            start_sigma: self.start_sigma,
            max_classes: self.max_classes,
            ..Settings::paper_for(scene, scene.robot(), self.policy)
        }
    }

    /// The configuration with `options` applied.
    pub fn with_options(mut self, options: &PlannerOptions) -> Self {
        if let Some(p) = options.policy {
            self.policy = p;
        }
        if let Some(l) = &options.lmp {
            self.lmp = l.clone();
        }
        if let Some(c) = options.collision {
            self.lmp.collision = c;
        }
        if let Some(n) = options.class_attempts {
            self.class_attempts = n;
        }
        if options.max_classes.is_some() {
            self.max_classes = options.max_classes;
        }
        self
    }
}

/// The paper's planner on one context.
#[derive(Clone, Debug)]
pub struct Paper {
    ctx: PlanningContext,
    config: PaperConfig,
    /// The stages' settings, made from `config` once.
    settings: Settings,
}

/// The paper's registry entry.
pub(crate) const ENTRY: PlannerEntry = PlannerEntry {
    name: "paper",
    summary: "the paper's pipeline, faithfully: GA LMP with population reuse, the swept-region criterion, no repair, no fallback",
    specs: PlannerSpecs {
        certified: false,
        proves_infeasibility: false,
        accepts_start_configuration: false,
        accepts_goal_configuration: false,
        uses_policy: true,
        workspace_guided: true,
    },
    make: |ctx, robot, options| {
        let config =
            PaperConfig::for_robot(ctx.scene(), robot, Policy::AllClasses).with_options(options);
        Box::new(Paper::new(ctx.clone(), config))
    },
};

impl Paper {
    /// The paper's planner on `ctx` with `config`.
    pub fn new(ctx: PlanningContext, config: PaperConfig) -> Self {
        let settings = config.settings(ctx.scene());
        Paper {
            ctx,
            config,
            settings,
        }
    }

    /// The paper's planner for `scene`'s own arm with `policy`, on a new
    /// context of `scene`.
    pub fn for_scene(scene: &Scene, policy: Policy) -> Result<Self, crate::gpp::GppError> {
        let config = PaperConfig::for_robot(scene, scene.robot(), policy);
        Ok(Paper::new(PlanningContext::new(scene.clone())?, config))
    }

    /// Its configuration.
    pub fn config(&self) -> &PaperConfig {
        &self.config
    }

    /// Its scene.
    pub fn scene(&self) -> &Scene {
        self.ctx.scene()
    }

    fn engine<'s>(&'s self, stop: &'s Stop) -> Engine<'s> {
        Engine::new(&self.ctx, &self.settings, stop)
    }

    /// The one entry point for the inverse kinematics at a start point:
    /// up to `runs` GA runs with the start-IK settings, each from a fresh
    /// random population drawn from `rng`, stopping at the first that
    /// reaches `point`. One run is the paper's reachability test. `robot`
    /// must have the configured joint count; its base is not checked here.
    pub fn solve_start<R: Rng + ?Sized>(
        &self,
        robot: &Robot,
        point: Point,
        runs: usize,
        rng: &mut R,
    ) -> StartIk {
        self.engine(&Stop::never())
            .solve_start(robot, point, runs, rng)
    }

    /// Checks a query for `robot` as the planner does before it plans.
    pub fn check_query(&self, robot: &Robot, query: &Query) -> Result<(), QueryError> {
        self.engine(&Stop::never()).check_query(robot, query)
    }

    /// Checks `query`, solves its start (from the plan's start stream, up to
    /// `start_attempts` runs) and, if the start is reached, finds its
    /// classes: the query made ready for [`follow_class`](Self::follow_class).
    pub fn prepare(
        &self,
        robot: &Robot,
        query: &Query,
        seed: u64,
    ) -> Result<PreparedQuery, QueryError> {
        self.engine(&Stop::never()).prepare(robot, query, seed)
    }

    /// Follows class `class` of a prepared query from its start, with the
    /// local planner configured by `lmp` and the random stream the plan's
    /// first attempt on that class uses. `None` if there is no such class.
    pub fn follow_class(
        &self,
        prepared: &PreparedQuery,
        class: usize,
        lmp: &LmpConfig,
    ) -> Option<LmpRun> {
        self.engine(&Stop::never())
            .follow_class(prepared, class, lmp)
    }
}

impl Planner for Paper {
    fn entry(&self) -> &'static PlannerEntry {
        &ENTRY
    }

    fn context(&self) -> &PlanningContext {
        &self.ctx
    }

    fn plan(&self, problem: &Problem, stop: &Stop, seed: u64) -> Result<Plan, QueryError> {
        let Start::Point(start) = problem.start else {
            return Err(QueryError::StartConfigurationNotAccepted {
                planner: ENTRY.name,
            });
        };
        // The paper's pipeline plans to an end-effector goal only.
        if problem.goal_configuration.is_some() {
            return Err(QueryError::GoalConfigurationNotAccepted {
                planner: ENTRY.name,
            });
        }
        let query = Query {
            start,
            goal: problem.goal,
        };
        self.engine(stop).plan_paper(&problem.robot, &query, seed)
    }
}

impl Engine<'_> {
    /// The paper's pipeline.
    pub(crate) fn plan_paper(
        &self,
        robot: &Robot,
        query: &Query,
        seed: u64,
    ) -> Result<Plan, QueryError> {
        let t0 = Instant::now();
        let deadline = self.stop.deadline();
        let prepared = self.prepare_within(robot, query, seed, deadline)?;
        let mut plan = Plan::new(robot.base(), *query);
        let start = &prepared.start;
        plan.start_generations = start.generations;
        plan.start_evaluations = start.evaluations;
        plan.evaluations = start.evaluations;
        let Some(search) = &prepared.classes else {
            plan.fail(PlanFailure::UnreachableStart {
                distance: start.distance,
            });
            plan.time = t0.elapsed();
            return Ok(plan);
        };
        plan.gpp_expansions = search.expansions;
        plan.classes_found = search.classes.len();
        if search.classes.is_empty() {
            plan.fail(match search.stopped_by {
                Some(SearchStop::Deadline) => PlanFailure::TimeLimit,
                _ => PlanFailure::NoPath,
            });
            plan.configurations = vec![start.angles.clone()];
            plan.end_effector = vec![robot.end_effector(&start.angles)];
            plan.time = t0.elapsed();
            return Ok(plan);
        }
        self.try_classes(&prepared, &search.classes, &mut plan, t0);
        self.finish(robot, &mut plan, t0);
        Ok(plan)
    }

    /// Tries the classes the policy allows, in order, each up to
    /// [`PlannerConfig::class_attempts`] times, until one is followed to the
    /// goal or the time runs out.
    fn try_classes(
        &self,
        prepared: &PreparedQuery,
        classes: &[PathClass],
        plan: &mut Plan,
        t0: Instant,
    ) {
        let cfg = &self.config;
        let tries = match cfg.policy {
            Policy::ShortestOnly => 1,
            Policy::AllClasses => classes.len(),
        }
        .min(cfg.max_classes.unwrap_or(usize::MAX).max(1));
        for (k, class) in classes.iter().enumerate().take(tries) {
            for attempt in 0..cfg.class_attempts.max(1) {
                if self.stop.expired() {
                    plan.fail(PlanFailure::TimeLimit);
                    return;
                }
                let (record, run) = self.attempt_class(prepared, k, class, attempt, t0);
                plan.push_attempt(record);
                let Some(run) = run else { continue };
                if k == 0 && run.failure.is_some() && tries > 1 {
                    plan.shortest.run = Some(Box::new(ClassRun::from_run(&run, class)));
                }
                let solved = run.failure.is_none();
                plan.adopt(ClassRun::from_run(&run, class));
                if solved {
                    plan.solve(Stage::Lmp);
                    plan.class_index = Some(k);
                    return;
                }
            }
            if k == 0 {
                plan.shortest.done = true;
            }
        }
        plan.fail(PlanFailure::AllClassesFailed);
    }

    /// One attempt on class `k`: attempt 0 follows the class from the
    /// prepared start configuration; later attempts from a fresh IK solution,
    /// i.e. another arm shape at the start. The run is `None` when no such
    /// solution was found.
    fn attempt_class(
        &self,
        prepared: &PreparedQuery,
        k: usize,
        class: &PathClass,
        attempt: usize,
        t0: Instant,
    ) -> (ClassAttempt, Option<LmpRun>) {
        let cfg = &self.config;
        let mut rng = streams::class_attempt(prepared.seed, k, attempt);
        let mut record = ClassAttempt {
            class_index: k,
            attempt,
            length: class.length,
            signature: class.signature.to_string(),
            goals: 0,
            goals_reached: 0,
            failure: None,
            configurations: 0,
            generations: 0,
            evaluations: 0,
            finished_after: Duration::ZERO,
        };
        let fresh;
        let (angles, initial) = if attempt == 0 {
            (&prepared.start.angles, prepared.start.population.clone())
        } else {
            fresh = self.solve_start(&prepared.robot, prepared.query.start, 1, &mut rng);
            record.generations += fresh.generations;
            record.evaluations += fresh.evaluations;
            if !fresh.reached {
                record.failure = Some(LmpFailure::NoStartConfiguration);
                record.finished_after = t0.elapsed();
                return (record, None);
            }
            (&fresh.angles, fresh.population.clone())
        };
        let run = lmp::follow_path_while(
            self.scene,
            &prepared.robot,
            &class.path,
            angles,
            initial,
            &cfg.lmp,
            &mut rng,
            &mut || !self.stop.expired(),
        );
        record.goals = run.goals.len();
        record.goals_reached = run.goals_reached;
        record.failure = run.failure.clone();
        record.configurations = run.configurations.len();
        record.generations += run.generations_per_goal.iter().sum::<usize>();
        record.evaluations += run.evaluations;
        record.finished_after = t0.elapsed();
        (record, Some(run))
    }

    /// The figures of the finished plan: joint variation, the joint-space
    /// continuity check, the wall time.
    fn finish(&self, robot: &Robot, plan: &mut Plan, t0: Instant) {
        let checker = CollisionChecker::for_robot(self.scene, robot, self.config.lmp.collision);
        if plan.solved() {
            plan.motions = certify_all(robot, &checker, &plan.configurations, Stage::Lmp);
            plan.solve(Stage::Lmp);
        }
        // The planning time, without the sampled re-check below: that is a
        // figure for the report (an oracle independent of the planner), which
        // a benchmark harness would not time either.
        plan.time = t0.elapsed();
        plan.measure_motions(robot, &checker, self.config.lmp.continuous_step);
    }
}
