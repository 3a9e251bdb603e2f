//! The certified planners: hgpp's default and the RRT-Connect baseline.
//! Every motion they return carries a certificate ([`crate::certify`]).
//!
//! **hgpp** follows the GPP's classes, shortest first, like the paper, but
//! tracks the intermediate goals with CCD inverse kinematics from the
//! previous configuration (small joint motions, microseconds per goal) and
//! accepts a motion only when it certifies. A motion that does not is
//! repaired: halved at the midpoint of its end-effector positions, up to
//! [`PlannerConfig::repair_depth`] times, then bridged by a short c-space
//! search between its two configurations. When every class tried fails, the
//! fallback searches c-space with RRT-Connect from the start and every
//! configuration the classes reached, toward goal configurations sampled by
//! IK, with samples pulled along the shortest class's workspace path.
//!
//! **RRT-Connect** is the plain bidirectional search from the start
//! configuration to IK-sampled goal configurations.

use std::time::Instant;

use geometry::Point;
use rand::Rng;

use crate::certify::{MotionCertificate, certify_motion};
use crate::collision::CollisionChecker;
use crate::cspace::ik::{CcdConfig, ccd, finish_laid, free_ik, laid_along, near_ik, sampled_ik};
use crate::cspace::rrt::{RrtConfig, RrtOutcome, RrtProblem, Sampler, rrt_connect};
use crate::gpp::PathClass;
use crate::hierarchical::{Planner, PlannerKind, QueryError, streams};
use crate::infeasibility::prove_infeasible;
use crate::lmp::{self, LmpFailure};
use crate::plan::{ClassAttempt, Motion, Plan, PlanFailure, Stage};
use scene::wrap;
use scene::{Query, Robot};

/// Classes hgpp follows before its fallback.
const HGPP_CLASSES: usize = 1;
/// The spacing of hgpp's intermediate goals, in mean link lengths (0.3 of a
/// link is 2.4 on narrow-passage, near the paper's 2.5).
const TRACK_SPACING: f64 = 0.3;
/// Random restarts of the CCD inverse kinematics per goal sample.
const GOAL_SAMPLE_RESTARTS: usize = 100;
/// Arms of this many links or more track a class by laying the arm along
/// the free space from the base (`laid_along`) first.
const LONG_ARM_LINKS: usize = 10;
/// GPP classes from the base along which a thorough IK lays the arm.
const PATH_IK_CLASSES: usize = 3;
/// Attempts of the sampled (analytic-tail) IK in a thorough search.
const SAMPLED_IK_ATTEMPTS: usize = 3000;
/// Attempts of the sampled IK for a further goal or start root, once the
/// search has one: another root helps, but is not worth milliseconds.
const QUICK_IK_ATTEMPTS: usize = 300;

/// How hard [`Planner::thorough_ik`] tries.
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
/// fails: about 5 ms on a paper scene. (Tried before the fallback instead,
/// it cost every fallback those 5 ms: the narrow-passage median went from
/// 0.72 to 2.2 ms.)
const PROOF_GRID: usize = 256;
/// Iterations of the c-space search that bridges one motion in a repair.
const REPAIR_ITERATIONS: usize = 150;

/// A chain of configurations, each motion certified, with the stage that
/// made it.
struct Chain {
    configurations: Vec<Vec<f64>>,
    motions: Vec<Motion>,
}

impl Chain {
    fn new(start: Vec<f64>) -> Self {
        Chain {
            configurations: vec![start],
            motions: Vec::new(),
        }
    }
    fn last(&self) -> &[f64] {
        self.configurations.last().expect("a chain has a start")
    }
    fn push(&mut self, q: Vec<f64>, certificate: MotionCertificate, stage: Stage) {
        self.configurations.push(q);
        self.motions.push(Motion { certificate, stage });
    }
}

impl Planner<'_> {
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
            return Err(QueryError::Robot(format!(
                "the start configuration has {} angles but the robot has {} joints",
                start.len(),
                robot.dof()
            )));
        }
        if let Some(k) = start.iter().position(|a| !a.is_finite()) {
            return Err(QueryError::Robot(format!(
                "angle {k} of the start configuration is not finite"
            )));
        }
        // One turn per joint: the same configuration, and the forward
        // kinematics' range reduction holds for moderate angles only.
        let start: Vec<f64> = start.iter().map(|&a| wrap(a)).collect();
        if let Some(k) = (0..start.len()).find(|&k| start[k].abs() > robot.joint_limit(k)) {
            return Err(QueryError::Robot(format!(
                "the start configuration turns joint {k} to {}, beyond its limit ±{}",
                start[k],
                robot.joint_limit(k)
            )));
        }
        let query = Query {
            start: robot.end_effector(&start),
            goal,
        };
        self.check_query(robot, &query)?;
        let checker = CollisionChecker::for_robot(self.scene, robot, self.config.lmp.collision);
        if checker.collides(&robot.joint_points(&start)) {
            return Err(QueryError::Robot(
                "the start configuration collides with an obstacle, a wall or itself".into(),
            ));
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
        let tolerance = self.config.ccd.tolerance;
        let ga_runs = match effort {
            IkEffort::Quick => {
                return sampled_ik(robot, checker, point, QUICK_IK_ATTEMPTS, tolerance, rng)
                    .ok_or(f64::INFINITY);
            }
            IkEffort::Thorough { ga_runs } => ga_runs,
        };
        let quick = CcdConfig {
            restarts: GOAL_SAMPLE_RESTARTS,
            ..self.config.ccd
        };
        if let Some(q) = sampled_ik(robot, checker, point, SAMPLED_IK_ATTEMPTS, tolerance, rng) {
            return Ok(q);
        }
        if let Some(q) = self.laid_along_path(robot, checker, point, None) {
            return Ok(q);
        }
        if let Some(q) = free_ik(robot, checker, point, None, &quick, rng) {
            return Ok(q);
        }
        let mut best = f64::INFINITY;
        for _ in 0..ga_runs.max(1) {
            let s = self.solve_start(robot, point, 1, rng);
            // The GA's best arm, reached or only near: CCD finishes the
            // reach from there when that stays free (the GA searches around
            // obstacles, CCD converges; near means within a link or so).
            let mut q = s.angles.clone();
            let refined = ccd(robot, point, &mut q, &self.config.ccd) < self.config.ccd.tolerance
                && !checker.collides(&robot.joint_points(&q));
            if refined {
                return Ok(q);
            }
            if s.reached {
                return Ok(s.angles);
            }
            best = best.min(s.distance);
        }
        Err(best)
    }

    /// The arm laid along one of the GPP's shortest paths from its base to
    /// `point` ([`laid_along`]), the first of [`PATH_IK_CLASSES`] that is free:
    /// where the solutions are a thin set along a passage (a long arm's goal
    /// in a corridor), which random sampling does not find.
    ///
    /// With `near`, the free one whose layout is nearest `near` in joint
    /// space (each path, both zigzag phases): tracking then moves little.
    fn laid_along_path(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        point: Point,
        near: Option<&[f64]>,
    ) -> Option<Vec<f64>> {
        let classes: Vec<PathClass> = match self.cached_classes(robot.base(), point, robot.reach())
        {
            Some(classes) => classes.into_iter().take(PATH_IK_CLASSES).collect(),
            None => self
                .gpp
                .class_stream(robot.base(), point, robot.reach(), &self.config.gpp, None)
                .ok()?
                .take(PATH_IK_CLASSES)
                .collect(),
        };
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

    /// hgpp's planner or the RRT-Connect baseline, by the configured kind, on
    /// a query its callers checked (`check_query`, or
    /// `check_start_configuration` for a start configuration).
    pub(crate) fn plan_certified(
        &self,
        robot: &Robot,
        query: &Query,
        start: Option<&[f64]>,
        seed: u64,
    ) -> Result<Plan, QueryError> {
        let t0 = Instant::now();
        let cfg = &self.config;
        let deadline = cfg.time_limit.map(|limit| t0 + limit);
        let checker = CollisionChecker::for_robot(self.scene, robot, cfg.lmp.collision);
        let mut rng = streams::certified(seed);
        let mut plan = Plan::new(robot.base(), *query);
        let start_is_a_point = start.is_none();
        // Out of time already (building the global planner took it all).
        if deadline.is_some_and(|d| Instant::now() > d) {
            plan.failure = Some(PlanFailure::TimeLimit);
            plan.time = t0.elapsed();
            return Ok(plan);
        }
        let start = match start {
            Some(q) => q.to_vec(),
            None => match self.thorough_ik(
                robot,
                &checker,
                query.start,
                IkEffort::Thorough {
                    ga_runs: START_GA_RUNS,
                },
                &mut rng,
            ) {
                Ok(q) => q,
                Err(distance) => {
                    plan.failure = Some(PlanFailure::UnreachableStart { distance });
                    plan.time = t0.elapsed();
                    return Ok(plan);
                }
            },
        };
        // The first goal configuration thoroughly, further ones quickly.
        let mut goals_found = 0;
        let mut sample_goal = |rng: &mut rand_chacha::ChaCha8Rng| {
            let effort = match goals_found {
                0 => IkEffort::Thorough { ga_runs: 1 },
                _ => IkEffort::Quick,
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
        let mut other_starts: Option<Sampler<'_, rand_chacha::ChaCha8Rng>> =
            start_is_a_point.then_some(&mut sample_start);
        let mut class_path = Vec::new();
        // hgpp's proof of infeasibility, when it tries one (before its
        // fallback, or after the fallback failed): tried at most once.
        let proof = std::cell::OnceCell::new();
        let (chain, stage) = match cfg.kind {
            PlannerKind::RrtConnect => {
                let out = rrt_connect(
                    RrtProblem {
                        robot,
                        checker: &checker,
                        starts: std::slice::from_ref(&start),
                        start_certificates: &[],
                        other_starts: other_starts.take(),
                        goal_sampler: &mut sample_goal,
                        guide: None,
                        config: &cfg.rrt,
                        deadline,
                    },
                    &mut rng,
                );
                (certified_chain(out, Stage::RrtConnect), Stage::RrtConnect)
            }
            _ => {
                // Classes on demand: the next only when the previous failed.
                // From the shared cache when there is one (the assembly
                // search), else searched for this arm alone.
                let mut cached = self
                    .cached_classes(query.start, query.goal, robot.reach())
                    .map(|c| c.into_iter());
                let mut stream = match cached {
                    Some(_) => None,
                    None => Some(
                        self.gpp
                            .class_stream(
                                query.start,
                                query.goal,
                                robot.reach(),
                                &cfg.gpp,
                                deadline,
                            )
                            .map_err(QueryError::Gpp)?,
                    ),
                };
                let tries = HGPP_CLASSES.min(cfg.max_classes.unwrap_or(usize::MAX).max(1));
                let mut best = Chain::new(start.clone());
                let mut solved = None;
                let mut classes: Vec<PathClass> = Vec::new();
                for k in 0..tries {
                    if deadline.is_some_and(|d| Instant::now() > d) {
                        break;
                    }
                    let next = match (&mut cached, &mut stream) {
                        (Some(c), _) => c.next(),
                        (None, Some(s)) => s.next(),
                        (None, None) => None,
                    };
                    let Some(class) = next else { break };
                    classes.push(class);
                    let class = &classes[k];
                    let (chain, attempt) =
                        self.follow_certified(robot, &checker, &start, k, class, &mut rng);
                    plan.attempts.push(ClassAttempt {
                        finished_after: t0.elapsed(),
                        ..attempt
                    });
                    if plan.attempts.last().is_some_and(|a| a.failure.is_none()) {
                        solved = Some(chain);
                        break;
                    }
                    if chain.configurations.len() > best.configurations.len() {
                        best = chain;
                    }
                }
                plan.classes_found = classes.len();
                plan.gpp_expansions = stream.as_ref().map_or(0, |s| s.expansions());
                match solved {
                    Some(chain) => {
                        let stage = if chain.motions.iter().any(|m| m.stage == Stage::Repair) {
                            Stage::Repair
                        } else {
                            Stage::Lmp
                        };
                        plan.class_index = plan.attempts.last().map(|a| a.class_index);
                        if let Some(k) = plan.class_index {
                            class_path = classes[k].path.clone();
                        }
                        (Some(chain), stage)
                    }
                    None if cfg.prove_before_fallback
                        && proof
                            .get_or_init(|| self.proof(robot, query, &start, start_is_a_point))
                            .is_some() =>
                    {
                        // No motion exists: the fallback would spend its
                        // whole budget for nothing.
                        (None, Stage::Fallback)
                    }
                    None => {
                        // The fallback grows from every configuration reached.
                        // Guided by the first class's path, except for long
                        // arms: on the 30-link corridor (10 s, seeds 5 to
                        // 14) the guided search solved 2 of 10 seeds, the
                        // unguided one 9 (docs/performance.md).
                        let guide = classes
                            .first()
                            .filter(|_| robot.dof() < LONG_ARM_LINKS)
                            .map(|c| c.path.as_slice());
                        let out = rrt_connect(
                            RrtProblem {
                                robot,
                                checker: &checker,
                                starts: &best.configurations,
                                start_certificates: &best
                                    .motions
                                    .iter()
                                    .map(|m| m.certificate)
                                    .collect::<Vec<_>>(),
                                other_starts: other_starts.take(),
                                goal_sampler: &mut sample_goal,
                                guide,
                                config: &cfg.rrt,
                                deadline,
                            },
                            &mut rng,
                        );
                        let chain = certified_chain(out, Stage::Fallback).map(|mut chain| {
                            // Motions kept from the classes keep their stage.
                            for (m, w) in chain
                                .motions
                                .iter_mut()
                                .zip(chain.configurations.windows(2))
                            {
                                let kept = best
                                    .configurations
                                    .iter()
                                    .position(|q| *q == w[0])
                                    .filter(|&i| best.configurations.get(i + 1) == Some(&w[1]));
                                if let Some(i) = kept {
                                    m.stage = best.motions[i].stage;
                                }
                            }
                            chain
                        });
                        (chain, Stage::Fallback)
                    }
                }
            }
        };
        match chain {
            Some(chain) => {
                plan.solved = true;
                plan.stage = Some(stage);
                plan.certified = chain.motions.iter().all(|m| m.certificate.certified);
                plan.end_effector = chain
                    .configurations
                    .iter()
                    .map(|q| robot.end_effector(q))
                    .collect();
                plan.configurations = chain.configurations;
                plan.motions = chain.motions;
            }
            None => {
                plan.failure = Some(if deadline.is_some_and(|d| Instant::now() > d) {
                    PlanFailure::TimeLimit
                } else if let Some(proof) = (cfg.kind == PlannerKind::Hgpp)
                    .then(|| {
                        // Why the search failed: where no motion exists, the
                        // failure says so, with its proof (milliseconds,
                        // against the search's tens; tried once per plan).
                        proof.get_or_init(|| self.proof(robot, query, &start, start_is_a_point))
                    })
                    .and_then(Option::as_ref)
                {
                    PlanFailure::Infeasible {
                        grid: proof.grid,
                        components: proof.components,
                    }
                } else {
                    PlanFailure::SearchFailed
                });
                plan.configurations = vec![start.clone()];
                plan.end_effector = vec![robot.end_effector(&start)];
            }
        }
        plan.path = class_path;
        // The planning time, without the sampled re-check below: that is a
        // figure for the report (an oracle independent of the planner), which
        // a benchmark harness would not time either.
        plan.time = t0.elapsed();
        plan.measure_motions(robot, &checker, cfg.lmp.continuous_step);
        Ok(plan)
    }

    /// hgpp's proof that `query` has no motion, from `start` when the query
    /// started from a configuration, else from any start configuration.
    fn proof(
        &self,
        robot: &Robot,
        query: &Query,
        start: &[f64],
        start_is_a_point: bool,
    ) -> Option<crate::infeasibility::InfeasibilityProof> {
        prove_infeasible(
            self.scene,
            robot,
            query,
            (!start_is_a_point).then_some(start),
            PROOF_GRID,
            self.config.reach_tolerance(),
        )
    }

    /// Follows class `k` from `start` with CCD tracking and certified,
    /// repaired motions; the chain as far as it got, and the attempt.
    fn follow_certified<R: Rng + ?Sized>(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        start: &[f64],
        k: usize,
        class: &PathClass,
        rng: &mut R,
    ) -> (Chain, ClassAttempt) {
        let cfg = &self.config;
        // Goals a fraction of a link apart, whatever the scene's units (the
        // paper's spacing, (w + h) / l, is not a length).
        let spacing = TRACK_SPACING * robot.reach() / robot.dof() as f64;
        let goals = lmp::intermediate_goals(&class.path, spacing);
        let mut chain = Chain::new(start.to_vec());
        let mut attempt = ClassAttempt {
            class_index: k,
            attempt: 0,
            length: class.length,
            signature: class.signature.to_string(),
            goals: goals.len(),
            goals_reached: 0,
            failure: None,
            configurations: 0,
            generations: 0,
            evaluations: 0,
            finished_after: std::time::Duration::ZERO,
        };
        for (g, &goal) in goals.iter().enumerate() {
            let previous = chain.last().to_vec();
            // Long arms track the arm laid along the free space from the
            // base (a family of shapes that changes little from goal to
            // goal); short ones by CCD from the previous configuration.
            let laid = (robot.dof() >= LONG_ARM_LINKS)
                .then(|| self.laid_along_path(robot, checker, goal, Some(&previous)))
                .flatten();
            let mut q = previous.clone();
            let reached = laid.is_none()
                && ccd(robot, goal, &mut q, &cfg.ccd) < cfg.ccd.tolerance
                && !checker.collides(&robot.joint_points(&q));
            let q = if let Some(laid) = laid {
                laid
            } else if reached {
                q
            } else {
                // Near the previous configuration (small motions). Where
                // that finds nothing free, the fallback's search does better
                // than CCD from random restarts: on narrow-passage those
                // solved no more trials, and without them 21 more of 1000
                // finish within 1 ms (docs/performance.md).
                match near_ik(robot, checker, goal, &previous, cfg.ccd.tolerance, rng) {
                    Some(q) => q,
                    None => {
                        attempt.failure = Some(LmpFailure::NoFreeConfiguration { goal: g });
                        break;
                    }
                }
            };
            if !self.connect(robot, checker, &mut chain, q, cfg.repair_depth, rng) {
                attempt.failure = Some(LmpFailure::BlockedMotion { goal: g });
                break;
            }
            attempt.goals_reached += 1;
        }
        attempt.configurations = chain.configurations.len();
        (chain, attempt)
    }

    /// Appends a certified way from the chain's last configuration to `q`:
    /// the straight motion, or halves of it (depth permitting), or a short
    /// c-space search. `false` if none was found.
    fn connect<R: Rng + ?Sized>(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        chain: &mut Chain,
        q: Vec<f64>,
        depth: usize,
        rng: &mut R,
    ) -> bool {
        let from = chain.last().to_vec();
        let certificate = certify_motion(robot, checker, &from, &q);
        if certificate.certified {
            let stage = if depth == self.config.repair_depth {
                Stage::Lmp
            } else {
                Stage::Repair
            };
            chain.push(q, certificate, stage);
            return true;
        }
        let top = depth == self.config.repair_depth;
        if depth > 0 {
            // Subdivision: a goal halfway between the two end-effector
            // positions, solved by CCD from the first configuration.
            let mid = robot.end_effector(&from)
                + (robot.end_effector(&q) - robot.end_effector(&from)) * 0.5;
            let mut m = from.clone();
            let ok = match (robot.dof() >= LONG_ARM_LINKS)
                .then(|| self.laid_along_path(robot, checker, mid, Some(&from)))
                .flatten()
            {
                Some(laid) => {
                    m = laid;
                    true
                }
                None => {
                    ccd(robot, mid, &mut m, &self.config.ccd) < self.config.ccd.tolerance
                        && !checker.collides(&robot.joint_points(&m))
                }
            };
            if ok {
                let saved = chain.configurations.len();
                if self.connect(robot, checker, chain, m, depth - 1, rng)
                    && self.connect(robot, checker, chain, q.clone(), depth - 1, rng)
                {
                    return true;
                }
                chain.configurations.truncate(saved);
                chain.motions.truncate(saved - 1);
            }
        }
        if !top {
            return false;
        }
        // A short bidirectional search between the two configurations.
        let mut target = Some(q);
        let mut goal = |_: &mut R| target.take();
        let bridge = RrtConfig {
            max_iterations: REPAIR_ITERATIONS,
            max_goals: 1,
            ..self.config.rrt.clone()
        };
        let out = rrt_connect(
            RrtProblem {
                robot,
                checker,
                starts: &[from],
                start_certificates: &[],
                other_starts: None,
                goal_sampler: &mut goal,
                guide: None,
                config: &bridge,
                deadline: None,
            },
            rng,
        );
        let Some(path) = out.path else {
            return false;
        };
        for (q, certificate) in path.into_iter().skip(1).zip(out.certificates) {
            chain.push(q, certificate, Stage::Repair);
        }
        true
    }
}

/// The path a search found, with the certificates it proved for its edges,
/// as a chain, each motion credited to `stage`.
fn certified_chain(out: RrtOutcome, stage: Stage) -> Option<Chain> {
    let mut path = out.path?.into_iter();
    let mut chain = Chain::new(path.next()?);
    for (q, certificate) in path.zip(out.certificates) {
        chain.push(q, certificate, stage);
    }
    Some(chain)
}
