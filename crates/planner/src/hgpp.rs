//! hgpp's default planner: certified motions along the global planner's
//! classes.
//!
//! It follows the GPP's classes, shortest first, like the paper, but tracks
//! the intermediate goals with CCD inverse kinematics from the previous
//! configuration (small joint motions, microseconds per goal) and accepts a
//! motion only when it certifies. A motion that does not is repaired:
//! halved at the midpoint of its end-effector positions, up to
//! [`HgppConfig::repair_depth`] times, then bridged by a short c-space
//! search between its two configurations. Where the tracking is blocked at
//! a goal (no free posture near the last, or no certified way to it), a
//! bridge searches c-space briefly from the chain so far to other postures
//! at that goal, and the class is tracked on from there. Long arms follow
//! their classes with the backbone instead. When every class tried fails,
//! the fallback searches c-space with RRT-Connect from the start and every
//! configuration the classes reached, toward goal configurations sampled by
//! IK, within what the bridges left of the query's iteration budget.

use std::sync::atomic::{AtomicUsize, Ordering};

use rand::Rng;
use scene::{Robot, Scene};
use validity::{Certificate, CollisionChecker, MotionValidator};

use crate::backbone::{BACKBONE_CLASSES, Backbone, BackboneFailure, follow_backbone};
use crate::certified_frame::{
    CertifiedPlanner, Chain, Found, HGPP_CLASSES, LONG_ARM_LINKS, PROOF_GRID, QUICK_PROOF_GRID,
    REPAIR_ITERATIONS, Search, TRACK_SPACING, certified_chain,
};
use crate::context::PlanningContext;
use crate::cspace::ik::{CcdConfig, ccd, near_ik};
use crate::cspace::rrt::{RrtConfig, RrtProblem, rrt_connect};
use crate::engine::{Engine, Settings, streams};
use crate::gpp::{GppConfig, PathClass};
use crate::lmp::{self, LmpConfig, LmpFailure};
use crate::plan::Policy;
use crate::plan::{ClassAttempt, Plan, Stage};
use crate::planners::{Planner, PlannerEntry, PlannerOptions, PlannerSpecs};
use crate::problem::{Problem, QueryError, Stop};

/// Bridges past blocked goals one class may make.
const BRIDGES_PER_CLASS: usize = 8;
/// A long arm's start point is laid along at most this many more classes
/// from the base when no class succeeded from its first layout.
const OTHER_START_LAYOUTS: usize = 2;
/// Iterations of one bridge's search, taken from the query's cap. Measured
/// on 300 trials of each paper scene, the share of solved trials the
/// classes solve: 500 iterations 85% and 75%, 2,000 90% and 84%, 4,000
/// 90% and 90% (slower).
const BRIDGE_ITERATIONS: usize = 2000;
/// IK solutions at the blocked goal one bridge may sample.
const BRIDGE_GOALS: usize = 4;
/// Attempts of the sampled IK per solution.
const BRIDGE_IK_ATTEMPTS: usize = 300;
/// Goals, the blocked one first, at which a bridge looks for free IK
/// solutions.
const BRIDGE_LOOKAHEAD: usize = 4;

/// hgpp's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct HgppConfig {
    /// The global planner's parameters.
    pub gpp: GppConfig,
    /// The GA inverse kinematics behind CCD (its collision options, goal
    /// tolerance and mutation), and the sampled re-check's step.
    pub lmp: LmpConfig,
    /// The GA start IK's mutation step (see [`crate::paper::PaperConfig::start_sigma`]).
    pub start_sigma: f64,
    /// The CCD inverse kinematics.
    pub ccd: CcdConfig,
    /// The c-space search of repairs and the fallback.
    pub rrt: RrtConfig,
    /// Try at most this many classes (`None`: as many as hgpp follows).
    pub max_classes: Option<usize>,
    /// How many times hgpp halves a motion it cannot certify before it
    /// searches c-space between the two configurations.
    pub repair_depth: usize,
    /// Whether hgpp tries its proof of infeasibility before its fallback
    /// instead of after it fails (the quick proof on a coarse grid comes
    /// first either way). A proof costs about 2 ms on a paper scene (5 ms
    /// when this was measured): before, every fallback pays it (the
    /// robustness median on narrow-passage went from 0.72 to 2.2 ms);
    /// after, only the failures do. Worth it where failures dominate, as in an assembly search, whose
    /// failing queries cost a fallback's whole budget (off by default).
    /// A fallback bounded only by the query's deadline (the default with a
    /// deadline, see [`RrtConfig::max_iterations`]) is always preceded by
    /// the proof: on a query with no motion it would spend the whole
    /// deadline, leaving no time for the proof after it.
    pub prove_before_fallback: bool,
}

impl HgppConfig {
    /// hgpp's defaults for `robot` (its joint count and length) in `scene`'s
    /// workspace: the paper's GPP and scale, hgpp's own search settings.
    pub fn for_robot(scene: &Scene, robot: &Robot) -> Self {
        let s = Settings::paper_for(scene, robot, Policy::AllClasses);
        HgppConfig {
            gpp: s.gpp,
            lmp: s.lmp,
            start_sigma: s.start_sigma,
            ccd: s.ccd,
            rrt: s.rrt,
            max_classes: s.max_classes,
            repair_depth: s.repair_depth,
            prove_before_fallback: s.prove_before_fallback,
        }
    }

    /// The configuration with `options` applied.
    pub fn with_options(mut self, options: &PlannerOptions) -> Self {
        if let Some(l) = &options.lmp {
            self.lmp = l.clone();
        }
        if let Some(c) = options.collision {
            self.lmp.collision = c;
        }
        if options.max_classes.is_some() {
            self.max_classes = options.max_classes;
        }
        if options.rrt_iterations.is_some() {
            self.rrt.max_iterations = options.rrt_iterations;
        }
        if let Some(t) = options.goal_tolerance {
            self.ccd.tolerance = self.ccd.tolerance.min(t);
            self.lmp.goal_tolerance = self.lmp.goal_tolerance.min(t);
        }
        if let Some(p) = options.prove_before_fallback {
            self.prove_before_fallback = p;
        }
        self
    }

    /// How close to a point the end effector must come to count as there:
    /// the loosest tolerance hgpp accepts (its GA IK's, not CCD's), at which
    /// a proof of infeasibility must be made.
    pub fn reach_tolerance(&self) -> f64 {
        crate::engine::reach_tolerance(&self.ccd, &self.lmp)
    }

    /// The settings of the stages in `scene`.
    fn settings(&self, scene: &Scene) -> Settings {
        Settings {
            gpp: self.gpp,
            lmp: self.lmp.clone(),
            start_sigma: self.start_sigma,
            ccd: self.ccd,
            rrt: self.rrt.clone(),
            max_classes: self.max_classes,
            repair_depth: self.repair_depth,
            prove_before_fallback: self.prove_before_fallback,
            ..Settings::paper_for(scene, scene.robot(), Policy::AllClasses)
        }
    }
}

/// hgpp's planner on one context.
#[derive(Clone, Debug)]
pub struct Hgpp {
    ctx: PlanningContext,
    config: HgppConfig,
    /// The stages' settings, made from `config` once.
    settings: Settings,
}

/// hgpp's registry entry.
pub(crate) const ENTRY: PlannerEntry = PlannerEntry {
    name: "hgpp",
    summary: "certified, GPP-guided: CCD tracking of the two shortest classes with repair and bridges (the backbone for long arms), a c-space fallback, proofs of infeasibility",
    specs: PlannerSpecs {
        certified: true,
        proves_infeasibility: true,
        accepts_start_configuration: true,
        accepts_goal_configuration: true,
        uses_policy: false,
        workspace_guided: true,
    },
    make: |ctx, robot, options| {
        let config = HgppConfig::for_robot(ctx.scene(), robot).with_options(options);
        Box::new(Hgpp::new(ctx.clone(), config))
    },
};

/// What following the classes left: the chain that reached the goal, if
/// one did; else the longest chain (the fallback grows from it); the
/// classes pulled.
struct ClassesTried {
    solved: Option<Chain>,
    best: Chain,
    classes: Vec<PathClass>,
    /// Iterations the bridges' c-space searches made: the fallback's cap is
    /// what is left of the query's.
    bridge_iterations: usize,
}

/// One class of a long arm's query: the class, the class stream's
/// expansions once it was pulled, and its run (`None`: skipped, a lower
/// class having succeeded first).
type ClassRun = (PathClass, u64, Option<(Chain, ClassAttempt)>);

/// What every class run of a long arm's query shares
/// ([`Engine::follow_backbones`]).
struct ClassRuns<'a, 'c> {
    robot: &'a Robot,
    checker: &'a CollisionChecker<'c>,
    start: &'a [f64],
    /// The string the start was laid along, when it was.
    start_string: Option<&'a Backbone>,
    /// Classes to try at most.
    tries: usize,
    /// The lowest class that has succeeded so far (`usize::MAX`: none).
    won: &'a AtomicUsize,
    /// The seed of the classes' random streams.
    seed: u64,
    /// Which start layout the classes are followed from (0: the query's
    /// own start; then the other layouts of a start point), recorded as
    /// each attempt's `attempt`.
    round: usize,
    /// When the query began.
    t0: std::time::Instant,
}

/// What following a short arm's classes shares: the arm, its collision
/// model, and the start point when the start is one (bridges may then
/// start from other postures there).
struct ShortArm<'a, 'c> {
    robot: &'a Robot,
    checker: &'a CollisionChecker<'c>,
    start_point: Option<geometry::Point>,
}

/// hgpp's search, for the certified frame.
const HGPP: CertifiedPlanner = CertifiedPlanner {
    search: |engine, search, plan| engine.hgpp_search(search, plan),
    proves_infeasibility: true,
};

impl Hgpp {
    /// hgpp on `ctx` with `config`.
    pub fn new(ctx: PlanningContext, config: HgppConfig) -> Self {
        let settings = config.settings(ctx.scene());
        Hgpp {
            ctx,
            config,
            settings,
        }
    }

    /// hgpp for `scene`'s own arm with its defaults, on a new context of
    /// `scene`.
    pub fn for_scene(scene: &Scene) -> Result<Self, crate::gpp::GppError> {
        let config = HgppConfig::for_robot(scene, scene.robot());
        Ok(Hgpp::new(PlanningContext::new(scene.clone())?, config))
    }

    /// Its configuration.
    pub fn config(&self) -> &HgppConfig {
        &self.config
    }
}

impl Planner for Hgpp {
    fn entry(&self) -> &'static PlannerEntry {
        &ENTRY
    }

    fn context(&self) -> &PlanningContext {
        &self.ctx
    }

    fn plan(&self, problem: &Problem, stop: &Stop, seed: u64) -> Result<Plan, QueryError> {
        let engine = Engine::new(&self.ctx, &self.settings, stop);
        engine.plan_certified_problem(problem, seed, HGPP)
    }
}

impl Engine<'_> {
    /// hgpp's search: the classes, then (unless the query is cancelled or
    /// proven infeasible) the fallback ([`Self::fallback_or_proof`]).
    fn hgpp_search(&self, mut s: Search<'_, '_>, plan: &mut Plan) -> Result<Found, QueryError> {
        let tried = self.follow_classes(&mut s, plan)?;
        // With a goal configuration, the classes' chain ends at the goal
        // point; it must end at the configuration.
        let solved = match (tried.solved, s.goal_configuration) {
            (Some(chain), Some(goal)) => {
                match self.finish_at_goal_configuration(&mut s, chain, goal) {
                    Some(chain) => Some(chain),
                    None => {
                        return Ok(Found {
                            chain: None,
                            stage: Stage::Fallback,
                            path: Vec::new(),
                        });
                    }
                }
            }
            (solved, _) => solved,
        };
        if let Some(chain) = solved {
            // (Fallback motions only where the c-space search joined the
            // classes' chain to a goal configuration.)
            let stage = if chain.motions.iter().any(|m| m.stage == Stage::Fallback) {
                Stage::Fallback
            } else if chain.motions.iter().any(|m| m.stage == Stage::Bridge) {
                Stage::Bridge
            } else if chain.motions.iter().any(|m| m.stage == Stage::Repair) {
                Stage::Repair
            } else if chain.motions.iter().any(|m| m.stage == Stage::Backbone) {
                Stage::Backbone
            } else {
                Stage::Lmp
            };
            plan.class_index = plan.attempts.last().map(|a| a.class_index);
            let path = plan
                .class_index
                .map_or_else(Vec::new, |k| tried.classes[k].path.clone());
            return Ok(Found {
                chain: Some(chain),
                stage,
                path,
            });
        }
        let chain = self.fallback_or_proof(&mut s, &tried.best, tried.bridge_iterations);
        Ok(Found {
            chain,
            stage: Stage::Fallback,
            path: Vec::new(),
        })
    }

    /// Follows the classes, shortest first, pulled on demand (the next only
    /// when the previous failed) from the shared cache when there is one
    /// (the assembly search), else searched for this arm alone.
    fn follow_classes(
        &self,
        s: &mut Search<'_, '_>,
        plan: &mut Plan,
    ) -> Result<ClassesTried, QueryError> {
        let (robot, query, cfg) = (s.robot, s.query, &self.config);
        let mut cached = self
            .cached_classes(query.start, query.goal, robot.reach())
            .map(|c| c.into_iter());
        let mut stream = match cached {
            Some(_) => None,
            None => Some(
                self.gpp
                    .class_stream(query.start, query.goal, robot.reach(), &cfg.gpp, s.deadline)
                    .map_err(QueryError::Gpp)?,
            ),
        };
        // Long arms follow several classes with the backbone: a class out
        // of the arm's reach fails in a few steps (its string outgrows the
        // arm), so trying the next is cheap.
        let classes = if robot.dof() >= LONG_ARM_LINKS {
            BACKBONE_CLASSES
        } else {
            HGPP_CLASSES
        };
        let tries = classes.min(cfg.max_classes.unwrap_or(usize::MAX).max(1));
        let mut tried = ClassesTried {
            solved: None,
            best: Chain::new(s.start.clone()),
            classes: Vec::new(),
            bridge_iterations: 0,
        };
        if robot.dof() >= LONG_ARM_LINKS {
            // Long arms: the classes followed in parallel where a thread is
            // idle, the lowest that succeeds winning.
            let mut next = || {
                let class = match (&mut cached, &mut stream) {
                    (Some(c), _) => c.next(),
                    (None, Some(st)) => st.next(),
                    (None, None) => None,
                }?;
                Some((class, stream.as_ref().map_or(0, |st| st.expansions())))
            };
            let seed = s.rng.next_u64();
            self.backbone_round(
                s,
                s.start,
                s.start_string,
                tries,
                seed,
                &mut next,
                plan,
                &mut tried,
                0,
            );
            // A start point from whose first layout no class succeeded
            // (mostly: every class's final string longer than the arm, the
            // start wound round an obstacle the wrong way for the goal) is
            // laid along the next classes from the base, and the same
            // classes are followed from there, before the fallback (with
            // `backbone::track_rest`, 7 of the 17 narrow-passage trials
            // that fell back at 48 links now finish on the workspace's
            // guidance, 2 of them from another start layout:
            // docs/performance.md).
            if s.start_is_a_point && s.start_string.is_some() && tried.solved.is_none() {
                let found = tried.classes.clone();
                // (The first layout is the start's: laid again to be skipped.)
                let checker = s.checker;
                let mut others = self.backbone_layouts(robot, checker, query.start).skip(1);
                for round in 1..=OTHER_START_LAYOUTS {
                    if tried.solved.is_some() || self.stop.expired() || found.is_empty() {
                        break;
                    }
                    let Some(laid) = others.next() else {
                        break;
                    };
                    let expansions = plan.gpp_expansions;
                    let mut again = found.iter().cloned().map(|class| (class, expansions));
                    let mut next = || again.next();
                    let seed = s.rng.next_u64();
                    self.backbone_round(
                        s,
                        &laid.angles,
                        Some(&laid.string),
                        found.len(),
                        seed,
                        &mut next,
                        plan,
                        &mut tried,
                        round,
                    );
                }
            }
            plan.classes_found = tried.classes.len();
            return Ok(tried);
        }
        let arm = ShortArm {
            robot,
            checker: s.checker,
            // Bridges may start from other postures at a start point.
            start_point: s.start_is_a_point.then_some(query.start),
        };
        for k in 0..tries {
            if self.stop.expired() {
                break;
            }
            let next = match (&mut cached, &mut stream) {
                (Some(c), _) => c.next(),
                (None, Some(st)) => st.next(),
                (None, None) => None,
            };
            let Some(class) = next else { break };
            tried.classes.push(class);
            let class = &tried.classes[k];
            let (chain, attempt) = self.follow_certified(
                &arm,
                s.start,
                k,
                class,
                &mut tried.bridge_iterations,
                &mut *s.rng,
            );
            plan.attempts.push(ClassAttempt {
                finished_after: s.t0.elapsed(),
                ..attempt
            });
            if plan.attempts.last().is_some_and(|a| a.failure.is_none()) {
                tried.solved = Some(chain);
                break;
            }
            if chain.configurations.len() > tried.best.configurations.len() {
                tried.best = chain;
            }
        }
        plan.classes_found = tried.classes.len();
        plan.gpp_expansions = stream.as_ref().map_or(0, |st| st.expansions());
        Ok(tried)
    }

    /// The fallback, and the proof of infeasibility where it comes first:
    /// - asked to prove first ([`HgppConfig::prove_before_fallback`]): the
    ///   proof, then the fallback unless it proved the query infeasible;
    /// - otherwise the quick proof first, on [`QUICK_PROOF_GRID`] (0.2 ms):
    ///   a query it proves skips the fallback; then:
    /// - a search bounded only by the deadline (no iteration cap): a first
    ///   round of [`RrtConfig::ITERATIONS_WITHOUT_DEADLINE`] iterations
    ///   less the bridges' `spent`, then the proof, then the fallback again
    ///   until the deadline unless the proof succeeded. A query with no
    ///   motion is thus proven in tens of milliseconds, not at the
    ///   deadline, and a query the first round solves pays no proof (it had
    ///   cost every fallback on the split paper scenes a proof: at 12
    ///   links, medians of 15 and 22 ms against rrt-connect's 2);
    /// - otherwise: the fallback within what the bridges left of the cap
    ///   (the frame proves after it, when it fails, unless the fallback's
    ///   trees ruled the proof out: `validity::proof_ruled_out`).
    ///
    /// `None` when it found no way, or the query was cancelled.
    pub(crate) fn fallback_or_proof(
        &self,
        s: &mut Search<'_, '_>,
        best: &Chain,
        spent: usize,
    ) -> Option<Chain> {
        let cfg = &self.config;
        let (robot, query, start, at_point) = (s.robot, s.query, s.start, s.start_is_a_point);
        let proven = |s: &mut Search<'_, '_>| {
            s.proof
                .get_or_init(|| self.proof(robot, query, start, at_point))
                .is_some()
        };
        if self.stop.cancelled() || (cfg.prove_before_fallback && proven(s)) {
            return None;
        }
        // The quick proof, on a coarse grid: a query it proves has no
        // motion, and the fallback's whole budget is spared.
        if s.proof.get().is_none()
            && let Some(p) = self.proof_on(QUICK_PROOF_GRID, robot, query, start, at_point)
        {
            let _ = s.proof.set(Some(p));
            return None;
        }
        let cap = cfg.rrt.iteration_cap(s.deadline);
        if cap != usize::MAX {
            return self.fallback(s, best, Some(cap.saturating_sub(spent)));
        }
        let first = RrtConfig::ITERATIONS_WITHOUT_DEADLINE.saturating_sub(spent);
        if let Some(chain) = self.fallback(s, best, Some(first)) {
            return Some(chain);
        }
        if self.stop.expired() || proven(s) {
            return None;
        }
        self.fallback(s, best, None)
    }

    /// The c-space fallback: RRT-Connect in joint space grown from every
    /// configuration the classes reached (`best`), toward sampled goal
    /// configurations, for at most `iterations` (`None`: until the
    /// deadline). Unguided: samples pulled onto the first class's path cost
    /// more than they solved, on the 30-link corridor (2 of 10 seeds solved
    /// against 9) and on the paper scenes (docs/performance.md).
    fn fallback(
        &self,
        s: &mut Search<'_, '_>,
        best: &Chain,
        iterations: Option<usize>,
    ) -> Option<Chain> {
        let robot = s.robot;
        let config = RrtConfig {
            max_iterations: iterations,
            ..self.config.rrt.clone()
        };
        let certificates: Vec<_> = best.motions.iter().map(|m| m.certificate).collect();
        let out = rrt_connect(
            RrtProblem {
                robot,
                checker: s.checker,
                starts: &best.configurations,
                start_certificates: &certificates,
                other_starts: s.other_starts.as_mut().map(|f| &mut **f as _),
                goal_sampler: &mut *s.sample_goal,
                config: &config,
                deadline: s.deadline,
            },
            &mut *s.rng,
        );
        // A failed search whose trees meet in the first two joints' cells
        // settles the proof: it would fail (`validity::proof_ruled_out`),
        // and need not cost its milliseconds. The failure is the same.
        // (Not asked where the proof is settled already.)
        if let Some(trees) = out
            .failed_trees
            .as_ref()
            .filter(|_| s.proof.get().is_none())
        {
            let (start_side, goal_side) = trees.first_two_joints();
            if validity::proof_ruled_out(PROOF_GRID, start_side, goal_side) {
                let _ = s.proof.set(None);
            }
        }
        certified_chain(out, Stage::Fallback).map(|mut chain| {
            chain.keep_stages_of(best);
            chain
        })
    }

    /// One round of the long arm's classes from `start` (laid along
    /// `start_string`, when it was): the classes from `next` followed with
    /// the backbone ([`Self::follow_backbones`]), their attempts added to
    /// `plan` (as attempt `round`), the classes not seen before to
    /// `tried`, a success as `tried.solved`, else (in round 0, from the
    /// query's own start) the longest chain as `tried.best`, which the
    /// fallback grows from: a chain from another start layout can lead it
    /// astray (a 96-link trial solved in about 10 ms from the first start's
    /// chain was not solved in 2 s from the other's).
    #[allow(clippy::too_many_arguments)]
    fn backbone_round(
        &self,
        s: &Search<'_, '_>,
        start: &[f64],
        start_string: Option<&Backbone>,
        tries: usize,
        seed: u64,
        next: &mut (dyn FnMut() -> Option<(PathClass, u64)> + Send),
        plan: &mut Plan,
        tried: &mut ClassesTried,
        round: usize,
    ) {
        let won = AtomicUsize::new(usize::MAX);
        let runs = self.follow_backbones(
            &ClassRuns {
                robot: s.robot,
                checker: s.checker,
                start,
                start_string,
                tries,
                won: &won,
                seed,
                round,
                t0: s.t0,
            },
            0,
            next,
        );
        // Every class up to the lowest that succeeded ran (no class below
        // the winner is given up for another); those after it are dropped,
        // so the plan is the same on any number of threads.
        let last = won.into_inner();
        for (k, (class, expansions, run)) in
            runs.into_iter().take(last.saturating_add(1)).enumerate()
        {
            let (chain, attempt) =
                run.expect("no class up to the lowest that succeeded is given up");
            let solved = attempt.failure.is_none();
            if k == tried.classes.len() {
                tried.classes.push(class);
            }
            plan.attempts.push(attempt);
            plan.gpp_expansions = expansions;
            if solved {
                tried.solved = Some(chain);
            } else if round == 0 && chain.configurations.len() > tried.best.configurations.len() {
                tried.best = chain;
            }
        }
    }

    /// Follows the classes from class `k` on (pulled from `next` with the
    /// class stream's expansions after each) with the backbone, each on its
    /// own random stream: class `k` here while the classes after it are
    /// offered to idle threads (`rayon::join`: on a busy pool they run
    /// after it, and are skipped once it has succeeded). A class is given
    /// up as soon as a lower one has succeeded. The runs in class order, a
    /// class skipped as `None`.
    fn follow_backbones(
        &self,
        runs: &ClassRuns<'_, '_>,
        k: usize,
        next: &mut (dyn FnMut() -> Option<(PathClass, u64)> + Send),
    ) -> Vec<ClassRun> {
        let beaten = || runs.won.load(Ordering::Relaxed) < k;
        if k >= runs.tries || self.stop.expired() || beaten() {
            return Vec::new();
        }
        let Some((class, expansions)) = next() else {
            return Vec::new();
        };
        let (this, rest) = rayon::join(
            || {
                let mut rng = streams::class_attempt(runs.seed, k, 0);
                let give_up = || self.stop.expired() || beaten();
                let (chain, mut attempt) = self.follow_backbone_class(
                    runs.robot,
                    runs.checker,
                    runs.start,
                    runs.start_string,
                    k,
                    &class,
                    &give_up,
                    &mut rng,
                );
                attempt.finished_after = runs.t0.elapsed();
                attempt.attempt = runs.round;
                if attempt.failure.is_none() {
                    runs.won.fetch_min(k, Ordering::Relaxed);
                }
                Some((chain, attempt))
            },
            || self.follow_backbones(runs, k + 1, next),
        );
        let mut out = vec![(class, expansions, this)];
        out.extend(rest);
        out
    }

    /// Follows class `k` from `start` with the backbone follower: from the
    /// string the start was laid along when it was (`start_string`), else
    /// with the start settled onto its string by hgpp's repair; stops when
    /// `give_up` says.
    #[allow(clippy::too_many_arguments)]
    fn follow_backbone_class<R: Rng + ?Sized>(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        start: &[f64],
        start_string: Option<&Backbone>,
        k: usize,
        class: &PathClass,
        give_up: &dyn Fn() -> bool,
        rng: &mut R,
    ) -> (Chain, ClassAttempt) {
        let cfg = &self.config;
        let mut settle = |chain: &mut Chain, q: Vec<f64>| {
            self.connect(robot, checker, chain, q, cfg.repair_depth, &mut *rng)
        };
        let (chain, failure) = follow_backbone(
            robot,
            checker,
            start,
            start_string,
            &class.path,
            &cfg.ccd,
            give_up,
            &mut settle,
        );
        let mut attempt = self.backbone_attempt(k, class, &chain);
        attempt.failure = failure.map(|f| match f {
            BackboneFailure::OutOfReach => LmpFailure::OutOfReach {
                goal: chain.configurations.len() - 1,
            },
            BackboneFailure::Stuck | BackboneFailure::Stopped => LmpFailure::BlockedMotion {
                goal: chain.configurations.len() - 1,
            },
        });
        (chain, attempt)
    }

    /// Follows class `k` from `start` with CCD tracking and certified,
    /// repaired motions, bridging past goals where the tracking is blocked
    /// (their iterations added to `bridge_iterations`); the chain as far as
    /// it got, and the attempt.
    fn follow_certified<R: Rng + ?Sized>(
        &self,
        arm: &ShortArm<'_, '_>,
        start: &[f64],
        k: usize,
        class: &PathClass,
        bridge_iterations: &mut usize,
        rng: &mut R,
    ) -> (Chain, ClassAttempt) {
        let (robot, checker) = (arm.robot, arm.checker);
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
        let mut bridges = 0;
        let mut g = 0;
        while g < goals.len() {
            let goal = goals[g];
            let previous = chain.last().to_vec();
            // Short arms track by CCD from the previous configuration
            // (long ones never get here: the backbone follows their class).
            let mut q = previous.clone();
            let reached = ccd(robot, goal, &mut q, &cfg.ccd) < cfg.ccd.tolerance
                && !checker.collides(&robot.joint_points(&q));
            let q = if reached {
                Some(q)
            } else {
                // Near the previous configuration (small motions). Where
                // that finds nothing free, the fallback's search does better
                // than CCD from random restarts: on narrow-passage those
                // solved no more trials, and without them 21 more of 1000
                // finish within 1 ms (docs/performance.md).
                near_ik(robot, checker, goal, &previous, cfg.ccd.tolerance, rng)
            };
            attempt.failure = match q {
                None => Some(LmpFailure::NoFreeConfiguration { goal: g }),
                Some(q) => (!self.connect(robot, checker, &mut chain, q, cfg.repair_depth, rng))
                    .then_some(LmpFailure::BlockedMotion { goal: g }),
            };
            if attempt.failure.is_none() {
                attempt.goals_reached += 1;
                g += 1;
                continue;
            }
            // Blocked at this goal: bridge to another posture of the arm
            // there (or a little further on) with a short c-space search,
            // then track on from where it arrived.
            if bridges == BRIDGES_PER_CLASS {
                break;
            }
            bridges += 1;
            let Some((bridged, arrived)) =
                self.bridge(arm, &chain, &goals[g..], bridge_iterations, rng)
            else {
                break;
            };
            chain = bridged;
            attempt.failure = None;
            attempt.goals_reached += 1;
            g += arrived + 1;
        }
        attempt.configurations = chain.configurations.len();
        (chain, attempt)
    }

    /// The record of the backbone's attempt at class `k` that made `chain`
    /// (a goal for each motion; the failure, if any, set by the caller).
    fn backbone_attempt(&self, k: usize, class: &PathClass, chain: &Chain) -> ClassAttempt {
        ClassAttempt {
            class_index: k,
            attempt: 0,
            length: class.length,
            signature: class.signature.to_string(),
            goals: chain.motions.len(),
            goals_reached: chain.motions.len(),
            failure: None,
            configurations: chain.configurations.len(),
            generations: 0,
            evaluations: 0,
            finished_after: std::time::Duration::ZERO,
        }
    }

    /// A way past a blocked intermediate goal, the first of `ahead`: a
    /// short RRT-Connect from every configuration of `chain` (so that it
    /// may back up along it), and from other start postures when the start
    /// is a point, to free IK solutions at that goal: another posture of
    /// the arm, where the tracked one is boxed in. Where the sampled IK
    /// finds no free solution at a goal, the next of the first
    /// [`BRIDGE_LOOKAHEAD`] is taken. The new chain (motions kept from
    /// `chain` keep their stage, the search's are `Bridge`) and the index
    /// in `ahead` of the goal it arrived at; `None` if the search's small
    /// budget finds no way.
    fn bridge<R: Rng + ?Sized>(
        &self,
        arm: &ShortArm<'_, '_>,
        chain: &Chain,
        ahead: &[geometry::Point],
        iterations: &mut usize,
        rng: &mut R,
    ) -> Option<(Chain, usize)> {
        let (robot, checker, start_point) = (arm.robot, arm.checker, arm.start_point);
        let tolerance = self.config.ccd.tolerance;
        let stop = self.stop;
        let ahead = &ahead[..ahead.len().min(BRIDGE_LOOKAHEAD)];
        let ik = |point, rng: &mut R| {
            crate::cspace::ik::sampled_ik(
                robot,
                checker,
                point,
                BRIDGE_IK_ATTEMPTS,
                tolerance,
                stop,
                rng,
            )
        };
        let mut at = 0;
        let mut sample_goal = |rng: &mut R| {
            let q = ik(ahead[at], rng);
            if q.is_none() && at + 1 < ahead.len() {
                at += 1;
            }
            q
        };
        let mut sample_start = |rng: &mut R| ik(start_point?, rng);
        let config = RrtConfig {
            max_iterations: Some(BRIDGE_ITERATIONS),
            max_goals: BRIDGE_GOALS,
            // A goal where the quick IK finds no free posture after this
            // many tries (each of `BRIDGE_IK_ATTEMPTS`) is given up: 64
            // tries cost a blocked class about 14 ms.
            max_empty_goal_attempts: 2 * BRIDGE_LOOKAHEAD,
            ..self.config.rrt.clone()
        };
        let certificates: Vec<_> = chain.motions.iter().map(|m| m.certificate).collect();
        let out = rrt_connect(
            RrtProblem {
                robot,
                checker,
                starts: &chain.configurations,
                start_certificates: &certificates,
                other_starts: start_point.is_some().then_some(&mut sample_start),
                goal_sampler: &mut sample_goal,
                config: &config,
                deadline: self.stop.deadline(),
            },
            rng,
        );
        *iterations += out.iterations;
        let mut bridged = certified_chain(out, Stage::Bridge)?;
        bridged.keep_stages_of(chain);
        // The goal the search arrived at: its goal roots lie exactly on
        // them (the sampled IK's tolerance).
        let tip = robot.end_effector(bridged.last());
        let arrived = ahead
            .iter()
            .position(|p| (p - tip).norm() <= 2.0 * tolerance)
            .unwrap_or(0);
        Some((bridged, arrived))
    }

    /// Appends a certified way from the chain's last configuration to `q`:
    /// the straight motion, or halves of it (depth permitting), or a short
    /// c-space search. `false` if none was found.
    pub(crate) fn connect<R: Rng + ?Sized>(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        chain: &mut Chain,
        q: Vec<f64>,
        depth: usize,
        rng: &mut R,
    ) -> bool {
        let from = chain.last().to_vec();
        // hgpp's validator is the proof: a motion is kept with its certificate.
        let check = Certificate.check_motion(robot, checker, &from, &q);
        let certificate = check
            .certificate
            .expect("the certificate validator gives a certificate");
        if check.valid {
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
            max_iterations: Some(REPAIR_ITERATIONS),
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
