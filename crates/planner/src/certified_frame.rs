//! The frame both certified planners ([`crate::Hgpp`], [`crate::RrtConnect`])
//! plan in: the start configuration checked or found by inverse
//! kinematics, goal and further start configurations sampled on demand, the
//! planner's own search, then a plan whose every motion carries a
//! certificate ([`validity::certify_motion`]), or the failure with its kind
//! (with a proof of infeasibility where the planner tries one).

use std::cell::OnceCell;
use std::time::Instant;

use geometry::Point;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use scene::{Query, Robot, wrap};
use validity::CollisionChecker;

use crate::backbone::{self, Backbone, laid_on_path};
pub(crate) use crate::chain::Chain;
use crate::cspace::ik::{CcdConfig, ccd, finish_laid, free_ik, laid_along, sampled_ik};
use crate::cspace::rrt::{RrtOutcome, Sampler};
use crate::engine::{Engine, streams};
use crate::gpp::PathClass;
use crate::plan::{Plan, PlanFailure, Stage};
use crate::problem::{Problem, QueryError, Start};
use validity::{InfeasibilityProof, prove_infeasible};

/// Classes hgpp follows before its fallback (arms of fewer than
/// [`LONG_ARM_LINKS`] links). With the bridges, a second class raised the
/// share of trials the classes solve from 86% to 90% on narrow-passage
/// (1000 trials, seed 1) and cost no time: the fallback it spares costs
/// more than following a class.
pub(crate) const HGPP_CLASSES: usize = 2;
/// The spacing of hgpp's intermediate goals, in mean link lengths (0.3 of a
/// link is 2.4 on narrow-passage, near the paper's 2.5).
pub(crate) const TRACK_SPACING: f64 = 0.3;
/// Random restarts of the CCD inverse kinematics per goal sample.
const GOAL_SAMPLE_RESTARTS: usize = 100;
/// Arms of this many links or more track a class by laying the arm along
/// the free space from the base (`laid_along`) first.
pub(crate) const LONG_ARM_LINKS: usize = 10;
/// GPP classes from the base along which a thorough IK lays the arm.
const PATH_IK_CLASSES: usize = 3;
/// Points beyond this fraction of the arm's reach from its base are tried
/// with the arm stretched toward them first (`Engine::stretched_ik`).
const STRETCHED_FROM: f64 = 0.95;
/// Attempts of the sampled (analytic-tail) IK in a thorough search.
const SAMPLED_IK_ATTEMPTS: usize = 3000;
/// Attempts of the sampled IK for a further goal or start root, once the
/// search has one: another root helps, but is not worth milliseconds.
const QUICK_IK_ATTEMPTS: usize = 300;

/// How hard `Engine::thorough_ik` tries.
#[derive(Clone, Copy, Debug)]
pub(crate) enum IkEffort {
    /// The sampled IK, briefly.
    Quick,
    /// The sampled IK, CCD restarts, then GA runs.
    Thorough { ga_runs: usize },
}
/// GA runs behind CCD for the start configuration: a start the trial
/// protocol found reachable with one GA run should not be given up on.
const START_GA_RUNS: usize = 12;
/// Cells per joint of the infeasibility proof hgpp tries when its search
/// fails: about 2 ms on a paper scene. (Tried before the fallback instead,
/// it cost every fallback those milliseconds: the narrow-passage median
/// went from 0.72 to 2.2 ms when it cost 5.)
pub(crate) const PROOF_GRID: usize = 256;
/// Cells per joint of the quick proof hgpp tries before its fallback: a
/// sixteenth of the cells, about 0.2 ms, and 16 of the 23 proofs of
/// narrow-passage's 1000 robustness trials (each then spares the
/// fallback's 20 ms). Each proof is sound on its own grid. Its cells nest
/// in [`PROOF_GRID`]'s, so a quick proof is nearly always one there too
/// (the exclusion and the corner legs of the reach bounds are monotone
/// under refinement, up to rounding; the straight leg's blocking margin is
/// not quite); on the robustness trials checked it always was.
pub(crate) const QUICK_PROOF_GRID: usize = 64;
/// Iterations of the c-space search that bridges one motion in a repair.
pub(crate) const REPAIR_ITERATIONS: usize = 150;

/// What a certified planner's search is given: the checked query, its start
/// configuration, samplers of goal and further start configurations, the
/// proof slot, the random stream.
pub(crate) struct Search<'s, 'r> {
    pub(crate) robot: &'s Robot,
    pub(crate) checker: &'s CollisionChecker<'s>,
    pub(crate) query: &'s Query,
    pub(crate) start: &'s Vec<f64>,
    /// The string a long arm's start was laid along, when it was.
    pub(crate) start_string: Option<&'s Backbone>,
    pub(crate) start_is_a_point: bool,
    pub(crate) deadline: Option<Instant>,
    pub(crate) t0: Instant,
    pub(crate) other_starts: Option<Sampler<'r, ChaCha8Rng>>,
    pub(crate) sample_goal: Sampler<'r, ChaCha8Rng>,
    /// The goal configuration the plan must end in, if any (`sample_goal`
    /// then gives it, once, and nothing else).
    pub(crate) goal_configuration: Option<&'s [f64]>,
    pub(crate) proof: &'s OnceCell<Option<InfeasibilityProof>>,
    pub(crate) rng: &'s mut ChaCha8Rng,
}

/// What a search found: the chain (none if it failed), the stage credited
/// with the plan, the workspace path it followed (if any).
pub(crate) struct Found {
    pub(crate) chain: Option<Chain>,
    pub(crate) stage: Stage,
    pub(crate) path: Vec<Point>,
}

/// A configuration found by inverse kinematics and, for a long arm laid
/// along the taut string of a path from its base, that string.
pub(crate) struct IkSolution {
    pub(crate) angles: Vec<f64>,
    pub(crate) string: Option<Backbone>,
}

/// A certified planner, as the frame sees it: its search, and whether an
/// unsolved plan gets a proof of infeasibility when one exists.
#[derive(Clone, Copy)]
pub(crate) struct CertifiedPlanner {
    pub(crate) search: fn(&Engine<'_>, Search<'_, '_>, &mut Plan) -> Result<Found, QueryError>,
    pub(crate) proves_infeasibility: bool,
}

impl Engine<'_> {
    /// Plans `problem` with a certified planner: checks it (a start point's
    /// query, or a start configuration), then [`Self::plan_certified`].
    pub(crate) fn plan_certified_problem(
        &self,
        problem: &Problem,
        seed: u64,
        planner: CertifiedPlanner,
    ) -> Result<Plan, QueryError> {
        let robot = &problem.robot;
        // A goal configuration is checked first, and its end effector is
        // the goal point.
        let goal_configuration = match &problem.goal_configuration {
            Some(q) => Some(self.check_goal_configuration(robot, q)?),
            None => None,
        };
        let goal = goal_configuration
            .as_deref()
            .map_or(problem.goal, |q| robot.end_effector(q));
        let goal_configuration = goal_configuration.as_deref();
        match &problem.start {
            Start::Point(p) => {
                let query = Query { start: *p, goal };
                self.check_query(robot, &query)?;
                self.plan_certified(robot, &query, None, goal_configuration, seed, planner)
            }
            Start::Configuration(q) => {
                let (query, start) = self.check_start_configuration(robot, q, goal)?;
                self.plan_certified(
                    robot,
                    &query,
                    Some(&start),
                    goal_configuration,
                    seed,
                    planner,
                )
            }
        }
    }

    /// Checks a start configuration: the joint count, finite angles, no
    /// collision; gives the query from its end effector to `goal`, and the
    /// configuration wrapped into one turn per joint, as the planner uses it.
    pub(crate) fn check_start_configuration(
        &self,
        robot: &Robot,
        start: &[f64],
        goal: Point,
    ) -> Result<(Query, Vec<f64>), QueryError> {
        if start.len() != robot.dof() {
            return Err(QueryError::StartAngles {
                angles: start.len(),
                joints: robot.dof(),
            });
        }
        if let Some(k) = start.iter().position(|a| !a.is_finite()) {
            return Err(QueryError::StartNotFinite { joint: k });
        }
        if let Some(k) = start.iter().position(|a| a.abs() > scene::MAX_START_ANGLE) {
            return Err(QueryError::StartAngleTooLarge {
                joint: k,
                angle: start[k],
            });
        }
        // One turn per joint: the same configuration, and the forward
        // kinematics' range reduction holds for moderate angles only.
        let start: Vec<f64> = start.iter().map(|&a| wrap(a)).collect();
        if let Some(k) = (0..start.len()).find(|&k| start[k].abs() > robot.joint_limit(k)) {
            return Err(QueryError::StartBeyondLimit {
                joint: k,
                angle: start[k],
                limit: robot.joint_limit(k),
            });
        }
        let query = Query {
            start: robot.end_effector(&start),
            goal,
        };
        self.check_query(robot, &query)?;
        let checker = CollisionChecker::for_robot(self.scene, robot, self.config.lmp.collision);
        if let Some(collision) = checker.explain(&robot.joint_points(&start)) {
            return Err(QueryError::StartCollides(collision));
        }
        Ok((query, start))
    }

    /// A collision-free configuration reaching `point`. The sampled
    /// (analytic-tail) IK first, about a microsecond an attempt; with
    /// [`IkEffort::Thorough`], then CCD from random restarts and up to
    /// `ga_runs` runs of the GA start IK, which searches around obstacles
    /// where the others' solutions collide; a GA solution is refined by CCD
    /// when that stays free. The error is the best distance the GA reached
    /// (infinite when it did not run).
    pub(crate) fn thorough_ik<R: Rng + ?Sized>(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        point: Point,
        effort: IkEffort,
        rng: &mut R,
    ) -> Result<Vec<f64>, f64> {
        self.thorough_ik_laid(robot, checker, point, effort, rng)
            .map(|solution| solution.angles)
    }

    /// [`Self::thorough_ik`], with the string a long arm was laid along
    /// when it was ([`crate::backbone::laid_on_path`]): the backbone
    /// follower then starts on it.
    pub(crate) fn thorough_ik_laid<R: Rng + ?Sized>(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        point: Point,
        effort: IkEffort,
        rng: &mut R,
    ) -> Result<IkSolution, f64> {
        let bare = |angles: Vec<f64>| IkSolution {
            angles,
            string: None,
        };
        let tolerance = self.config.ccd.tolerance;
        let ga_runs = match effort {
            IkEffort::Quick => {
                return sampled_ik(
                    robot,
                    checker,
                    point,
                    QUICK_IK_ATTEMPTS,
                    tolerance,
                    self.stop,
                    rng,
                )
                .map(bare)
                .ok_or(f64::INFINITY);
            }
            IkEffort::Thorough { ga_runs } => ga_runs,
        };
        let quick = CcdConfig {
            restarts: GOAL_SAMPLE_RESTARTS,
            ..self.config.ccd
        };
        if robot.dof() >= LONG_ARM_LINKS
            && let Some(laid) = self.backbone_layout(robot, checker, point)
        {
            return Ok(IkSolution {
                angles: laid.angles,
                string: Some(laid.string),
            });
        }
        if let Some(q) = self.stretched_ik(robot, checker, point) {
            return Ok(bare(q));
        }
        if let Some(q) = sampled_ik(
            robot,
            checker,
            point,
            SAMPLED_IK_ATTEMPTS,
            tolerance,
            self.stop,
            rng,
        ) {
            return Ok(bare(q));
        }
        if let Some(q) = self.laid_along_path(robot, checker, point, None) {
            return Ok(bare(q));
        }
        if self.stop.expired() {
            return Err(f64::INFINITY);
        }
        if let Some(q) = free_ik(robot, checker, point, None, &quick, self.stop, rng) {
            return Ok(bare(q));
        }
        let mut best = f64::INFINITY;
        for _ in 0..ga_runs.max(1) {
            if self.stop.expired() {
                break;
            }
            let s = self.solve_start(robot, point, 1, rng);
            // The GA's best arm, reached or only near: CCD finishes the
            // reach from there when that stays free (the GA searches around
            // obstacles, CCD converges; near means within a link or so).
            let mut q = s.angles.clone();
            let refined = ccd(robot, point, &mut q, &self.config.ccd) < self.config.ccd.tolerance
                && !checker.collides(&robot.joint_points(&q));
            if refined {
                return Ok(bare(q));
            }
            if s.reached {
                return Ok(bare(s.angles));
            }
            best = best.min(s.distance);
        }
        Err(best)
    }

    /// A point near the rim of the arm's reach has almost only the arm
    /// stretched toward it as a solution, which random samples rarely hit:
    /// CCD from the straight arm pointed at it, kept if it ends within the
    /// loosest tolerance the planner accepts and is free. (A goal 0.025
    /// beyond the reach of narrow-passage's arm, within that tolerance, was
    /// left unsolved on some seeds, the goal sampler finding no posture.)
    fn stretched_ik(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        point: Point,
    ) -> Option<Vec<f64>> {
        let d = point - robot.base();
        if d.norm() < STRETCHED_FROM * robot.reach() {
            return None;
        }
        let mut q = vec![0.0; robot.dof()];
        q[0] = d.y.atan2(d.x);
        let distance = ccd(robot, point, &mut q, &self.config.ccd);
        let within_limits = (0..q.len()).all(|k| q[k].abs() <= robot.joint_limit(k));
        (distance <= self.config.reach_tolerance()
            && within_limits
            && !checker.collides(&robot.joint_points(&q)))
        .then_some(q)
    }

    /// The first [`PATH_IK_CLASSES`] of the GPP's classes from the base to
    /// `point` (shared from the cache when there is one).
    fn classes_from_base(&self, robot: &Robot, point: Point) -> Option<Vec<PathClass>> {
        Some(
            match self.cached_classes(robot.base(), point, robot.reach()) {
                Some(classes) => classes.into_iter().take(PATH_IK_CLASSES).collect(),
                None => self
                    .gpp
                    .class_stream(robot.base(), point, robot.reach(), &self.config.gpp, None)
                    .ok()?
                    .take(PATH_IK_CLASSES)
                    .collect(),
            },
        )
    }

    /// A long arm laid along the taut string of one of the GPP's classes
    /// from its base to `point` ([`crate::backbone::laid_on_path`]), the
    /// first that is free: the configuration the backbone follower itself
    /// would lay there, so that following a class from it starts with no
    /// settling motion.
    pub(crate) fn backbone_layout(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        point: Point,
    ) -> Option<backbone::LaidArm> {
        self.backbone_layouts(robot, checker, point).next()
    }

    /// The free layouts of [`Self::backbone_layout`], one per class from
    /// the base (of the first [`PATH_IK_CLASSES`]), laid as they are asked
    /// for: after the first, the start laid along the next classes, for a
    /// start point from whose first layout no class succeeded (mostly: its
    /// string leaves every class out of reach, the arm wound round an
    /// obstacle the wrong way for the goal). The class search stops at the
    /// query's deadline.
    pub(crate) fn backbone_layouts<'a>(
        &'a self,
        robot: &'a Robot,
        checker: &'a CollisionChecker<'_>,
        point: Point,
    ) -> Box<dyn Iterator<Item = backbone::LaidArm> + 'a> {
        let lay = |class: PathClass| laid_on_path(robot, checker, &class.path, &self.config.ccd);
        // The first class's layout is mostly free: the classes after it are
        // searched for only when it is not (collecting them first was half
        // of a long arm's start).
        match self.cached_classes(robot.base(), point, robot.reach()) {
            Some(classes) => Box::new(classes.into_iter().take(PATH_IK_CLASSES).filter_map(lay)),
            None => match self.gpp.class_stream(
                robot.base(),
                point,
                robot.reach(),
                &self.config.gpp,
                self.stop.deadline(),
            ) {
                Ok(stream) => Box::new(stream.take(PATH_IK_CLASSES).filter_map(lay)),
                Err(_) => Box::new(std::iter::empty()),
            },
        }
    }

    /// The arm laid along one of the GPP's shortest paths from its base to
    /// `point` ([`laid_along`]), the first of [`PATH_IK_CLASSES`] that is free:
    /// where the solutions are a thin set along a passage (a long arm's goal
    /// in a corridor), which random sampling does not find.
    ///
    /// With `near`, the free one whose layout is nearest `near` in joint
    /// space (each path, both zigzag phases): tracking then moves little.
    pub(crate) fn laid_along_path(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        point: Point,
        near: Option<&[f64]>,
    ) -> Option<Vec<f64>> {
        let classes = self.classes_from_base(robot, point)?;
        // Every path, both zigzag phases; with `near`, nearest first. The
        // layouts are ranked before CCD closes them (CCD moves a laid arm
        // little, and closing all of them was half of a 10-link tracking's
        // time), and the first that closes and is free is taken.
        let mut layouts: Vec<Vec<f64>> = classes
            .iter()
            .flat_map(|class| [true, false].map(|left| laid_along(robot, &class.path, left)))
            .flatten()
            .collect();
        if let Some(near) = near {
            // Each distance once (a sort's comparator would take them again).
            let mut ranked: Vec<(f64, Vec<f64>)> = layouts
                .into_iter()
                .map(|q| (crate::cspace::metric::distance(robot, near, &q), q))
                .collect();
            ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
            layouts = ranked.into_iter().map(|(_, q)| q).collect();
        }
        layouts
            .into_iter()
            .find_map(|q| finish_laid(robot, checker, q, point, &self.config.ccd))
    }

    /// Plans a checked query with a certified planner: the start
    /// configuration (given, or found by a thorough IK), the planner's
    /// search with goal and further start roots sampled on demand, then the
    /// certified plan or the failure with its kind.
    pub(crate) fn plan_certified(
        &self,
        robot: &Robot,
        query: &Query,
        start: Option<&[f64]>,
        goal_configuration: Option<&[f64]>,
        seed: u64,
        planner: CertifiedPlanner,
    ) -> Result<Plan, QueryError> {
        let t0 = Instant::now();
        let cfg = &self.config;
        let deadline = self.stop.deadline();
        let checker = CollisionChecker::for_robot(self.scene, robot, cfg.lmp.collision);
        let mut rng = streams::certified(seed);
        let mut plan = Plan::new(robot.base(), *query);
        plan.goal_configuration = goal_configuration.map(<[f64]>::to_vec);
        let start_is_a_point = start.is_none();
        // Out of time already (building the global planner took it all).
        if self.stop.expired() {
            plan.fail(PlanFailure::TimeLimit);
            plan.time = t0.elapsed();
            return Ok(plan);
        }
        // The cheapest proof first: an end point beyond the arm's reach
        // round the obstacles (microseconds; the start IK that would fail
        // there costs a fifth of a second).
        if planner.proves_infeasibility
            && let Some(failure) = self.beyond_reach(robot, query, start_is_a_point)
        {
            plan.fail(failure);
            plan.time = t0.elapsed();
            return Ok(plan);
        }
        let IkSolution {
            angles: start,
            string: start_string,
        } = match start {
            Some(q) => IkSolution {
                angles: q.to_vec(),
                string: None,
            },
            None => match self.thorough_ik_laid(
                robot,
                &checker,
                query.start,
                IkEffort::Thorough {
                    ga_runs: START_GA_RUNS,
                },
                &mut rng,
            ) {
                Ok(solution) => solution,
                Err(distance) => {
                    plan.fail(PlanFailure::UnreachableStart { distance });
                    plan.time = t0.elapsed();
                    return Ok(plan);
                }
            },
        };
        // The first goal configuration thoroughly (one GA run a call, at
        // most as many as the start gets), further ones quickly. A goal no
        // IK reaches is asked for again and again by the search while it
        // has none: unbounded, the GA runs made a failing assembly query
        // cost 1.1 s (64 of them) instead of 0.2 s.
        let (mut goals_found, mut thorough_calls) = (0, 0);
        // A goal configuration is the only goal root: given once.
        let mut goal_root = goal_configuration.map(<[f64]>::to_vec);
        let mut sample_goal = |rng: &mut rand_chacha::ChaCha8Rng| {
            if goal_configuration.is_some() {
                return goal_root.take();
            }
            let effort = if goals_found == 0 && thorough_calls < START_GA_RUNS {
                thorough_calls += 1;
                IkEffort::Thorough { ga_runs: 1 }
            } else {
                IkEffort::Quick
            };
            let q = self
                .thorough_ik(robot, &checker, query.goal, effort, rng)
                .ok();
            goals_found += usize::from(q.is_some());
            q
        };
        // Other start configurations, when the start is a point.
        let mut sample_start = |rng: &mut rand_chacha::ChaCha8Rng| {
            self.thorough_ik(robot, &checker, query.start, IkEffort::Quick, rng)
                .ok()
        };
        let other_starts: Option<Sampler<'_, rand_chacha::ChaCha8Rng>> =
            start_is_a_point.then_some(&mut sample_start);
        // hgpp's proof of infeasibility, when it tries one (before its
        // fallback, or after the fallback failed): tried at most once.
        let proof = OnceCell::new();
        let found = (planner.search)(
            self,
            Search {
                robot,
                checker: &checker,
                query,
                start: &start,
                start_string: start_string.as_ref(),
                start_is_a_point,
                deadline,
                t0,
                other_starts,
                sample_goal: &mut sample_goal,
                goal_configuration,
                proof: &proof,
                rng: &mut rng,
            },
            &mut plan,
        )?;
        match found.chain {
            Some(chain) => adopt_chain(&mut plan, robot, chain, found.stage),
            None => {
                let why = || self.proof(robot, query, &start, start_is_a_point);
                plan.fail(self.failure_of(planner, &proof, why));
                plan.configurations = vec![start.clone()];
                plan.end_effector = vec![robot.end_effector(&start)];
            }
        }
        plan.path = found.path;
        // The planning time, without the sampled re-check below: that is a
        // figure for the report (an oracle independent of the planner), which
        // a benchmark harness would not time either.
        plan.time = t0.elapsed();
        plan.measure_motions(robot, &checker, cfg.lmp.continuous_step);
        Ok(plan)
    }

    /// Why a certified search found no chain: the time ran out, or (where
    /// the planner tries a proof, from `prove`, at most once per plan) no
    /// motion exists, or the search failed within its budget.
    fn failure_of(
        &self,
        planner: CertifiedPlanner,
        proof: &OnceCell<Option<InfeasibilityProof>>,
        prove: impl FnOnce() -> Option<InfeasibilityProof>,
    ) -> PlanFailure {
        if self.stop.expired() {
            return PlanFailure::TimeLimit;
        }
        // Where no motion exists, the failure says so, with its proof
        // (milliseconds, against the search's tens).
        match planner
            .proves_infeasibility
            .then(|| proof.get_or_init(prove))
            .and_then(Option::as_ref)
        {
            Some(p) => PlanFailure::Infeasible {
                grid: p.grid,
                components: p.components,
            },
            None => PlanFailure::SearchFailed,
        }
    }

    /// The proof that the goal (or, for a start point, the start) is
    /// beyond the arm's reach round the obstacles
    /// ([`validity::geodesic_from_base`]), when it is.
    fn beyond_reach(
        &self,
        robot: &Robot,
        query: &Query,
        start_is_a_point: bool,
    ) -> Option<PlanFailure> {
        let tolerance = self.config.reach_tolerance();
        let ends = [(query.goal, "goal"), (query.start, "start")];
        ends.into_iter()
            .take(if start_is_a_point { 2 } else { 1 })
            .find_map(|(p, point)| {
                let distance =
                    validity::geodesic_from_base(self.scene, robot.base(), p, tolerance)?;
                // The same rounding slack as the straight-line reach check.
                (distance > robot.reach() * (1.0 + 1e-9)).then_some(PlanFailure::BeyondReach {
                    point,
                    distance,
                    reach: robot.reach(),
                })
            })
    }

    /// hgpp's proof that `query` has no motion, from `start` when the query
    /// started from a configuration, else from any start configuration.
    pub(crate) fn proof(
        &self,
        robot: &Robot,
        query: &Query,
        start: &[f64],
        start_is_a_point: bool,
    ) -> Option<InfeasibilityProof> {
        self.proof_on(PROOF_GRID, robot, query, start, start_is_a_point)
    }

    /// hgpp's proof on a `grid` × `grid` decomposition (see [`Self::proof`]).
    pub(crate) fn proof_on(
        &self,
        grid: usize,
        robot: &Robot,
        query: &Query,
        start: &[f64],
        start_is_a_point: bool,
    ) -> Option<InfeasibilityProof> {
        prove_infeasible(
            self.scene,
            robot,
            query,
            (!start_is_a_point).then_some(start),
            grid,
            self.config.reach_tolerance(),
        )
    }
}

/// Takes `chain` as the plan's motion, solved by `stage`.
fn adopt_chain(plan: &mut Plan, robot: &Robot, chain: Chain, stage: Stage) {
    plan.end_effector = chain
        .configurations
        .iter()
        .map(|q| robot.end_effector(q))
        .collect();
    plan.configurations = chain.configurations;
    plan.motions = chain.motions;
    plan.solve(stage);
}

/// The path a search found, with the certificates it proved for its edges,
/// as a chain, each motion credited to `stage`.
pub(crate) fn certified_chain(out: RrtOutcome, stage: Stage) -> Option<Chain> {
    let mut path = out.path?.into_iter();
    let mut chain = Chain::new(path.next()?);
    for (q, certificate) in path.zip(out.certificates) {
        chain.push(q, certificate, stage);
    }
    Some(chain)
}
