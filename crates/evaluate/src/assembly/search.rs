//! Enumerating assemblies, evaluating them on a task's queries with early
//! rejection, and ranking them.

use std::time::{Duration, Instant};

use planner::{
    Hgpp, HgppConfig, Paper, PaperConfig, Plan, Planner, PlanningContext, Policy, Problem, Query,
    Robot, RrtConfig, Scene,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde_json::{Value, json};

use super::inputs::{Catalogue, Task, for_each_sequence};

/// One assembly: an ordered sequence of modules, base first.
#[derive(Clone, Debug, PartialEq)]
pub struct Assembly {
    /// Its index in the catalogue's enumeration (by module count, then
    /// lexicographically by module index): the same in every shard.
    pub id: usize,
    /// Module indices into the catalogue, base first.
    pub modules: Vec<usize>,
}

impl Assembly {
    /// Its cost: the sum of its modules', added in module-index order, so
    /// that permutations of the same modules cost exactly the same.
    pub fn cost(&self, c: &Catalogue) -> f64 {
        let mut sorted = self.modules.clone();
        sorted.sort_unstable();
        sorted.iter().map(|&m| c.modules[m].cost).sum()
    }
    /// Its reach: the sum of its links.
    pub fn reach(&self, c: &Catalogue) -> f64 {
        self.modules.iter().map(|&m| c.modules[m].length).sum()
    }
    /// Its name: the module names joined by `-`.
    pub fn name(&self, c: &Catalogue) -> String {
        let names: Vec<&str> = self
            .modules
            .iter()
            .map(|&m| c.modules[m].name.as_str())
            .collect();
        names.join("-")
    }
    /// The arm it makes on `base`, with self-collision as `self_collision`
    /// (an error only for modules the catalogue's validation would refuse,
    /// or more than [`planner::scene::MAX_LINKS`] of them).
    pub fn robot(
        &self,
        c: &Catalogue,
        base: planner::Point,
        self_collision: bool,
    ) -> Result<Robot, planner::RobotError> {
        let m = |k: &usize| &c.modules[*k];
        Robot::builder(base, self.modules.iter().map(|k| m(k).length).collect())
            .thickness(self.modules.iter().map(|k| m(k).thickness).collect())
            .joint_limits(self.modules.iter().map(|k| m(k).joint_limit).collect())
            .self_collision(self_collision)
            .build()
    }
}

/// Every assembly of the catalogue, in id order.
pub fn enumerate(c: &Catalogue) -> Vec<Assembly> {
    let mut out = Vec::new();
    for_each_sequence(c, &mut |seq| {
        out.push(Assembly {
            id: out.len(),
            modules: seq.to_vec(),
        });
        true
    });
    out
}

/// One query's outcome for one assembly.
#[derive(Clone, Debug, PartialEq)]
pub struct QueryOutcome {
    /// Solved, with a certified motion.
    pub solved: bool,
    /// Every motion certified.
    pub certified: bool,
    /// The failure kind, if any.
    pub failure: Option<String>,
    /// The stage that solved it.
    pub stage: Option<String>,
    /// The joint travel of the motion (radians, summed over joints): its
    /// duration at unit joint speed.
    pub joint_travel: f64,
    /// Wall time, milliseconds (not reproducible; never ranked by).
    pub time_ms: f64,
}

/// Why an assembly's evaluation ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// Every query was tried.
    Completed,
    /// Too few queries are within the arm's reach to meet the required
    /// success (no query was planned).
    OutOfReach,
    /// It can no longer solve the required fraction.
    BelowRequired,
    /// A cheaper or equal assembly already solves at least as many as it
    /// still could: it cannot reach the Pareto front.
    Dominated,
}

impl Stop {
    /// The name in records.
    pub fn name(self) -> &'static str {
        match self {
            Stop::Completed => "completed",
            Stop::OutOfReach => "out-of-reach",
            Stop::BelowRequired => "below-required-success",
            Stop::Dominated => "dominated",
        }
    }
    /// The stop of `name`.
    pub fn from_name(name: &str) -> Option<Stop> {
        [
            Stop::Completed,
            Stop::OutOfReach,
            Stop::BelowRequired,
            Stop::Dominated,
        ]
        .into_iter()
        .find(|s| s.name() == name)
    }
}

/// What the search found of one assembly.
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblyRecord {
    /// The assembly.
    pub assembly: Assembly,
    /// Its name.
    pub name: String,
    /// Link lengths.
    pub links: Vec<f64>,
    /// Its cost.
    pub cost: f64,
    /// Outcomes of the queries tried, in query order.
    pub outcomes: Vec<QueryOutcome>,
    /// Why it ended.
    pub stop: Stop,
}

impl AssemblyRecord {
    /// Queries solved.
    pub fn solved(&self) -> usize {
        self.outcomes.iter().filter(|o| o.solved).count()
    }
    /// Its success rate over `queries` (exact once completed).
    pub fn success(&self, queries: usize) -> f64 {
        self.solved() as f64 / queries.max(1) as f64
    }
    /// Joint travel over the solved queries.
    pub fn joint_travel(&self) -> f64 {
        self.outcomes
            .iter()
            .filter(|o| o.solved)
            .map(|o| o.joint_travel)
            .sum()
    }
    /// Wall time of all its queries, milliseconds.
    pub fn time_ms(&self) -> f64 {
        self.outcomes.iter().map(|o| o.time_ms).sum()
    }

    /// The JSON record (one line of `assemblies.jsonl`).
    pub fn to_json(&self, queries: usize) -> Value {
        json!({
            "id": self.assembly.id,
            "modules": self.name,
            "module_indices": self.assembly.modules,
            "links": self.links,
            "cost": self.cost,
            "queries": queries,
            "tried": self.outcomes.len(),
            "solved": self.solved(),
            "certified": self.outcomes.iter().filter(|o| o.certified).count(),
            "joint_travel": self.joint_travel(),
            "time_ms": self.time_ms(),
            "stopped": self.stop.name(),
            "outcomes": self.outcomes.iter().map(|o| json!({
                "solved": o.solved,
                "certified": o.certified,
                "failure": o.failure,
                "stage": o.stage,
                "joint_travel": o.joint_travel,
                "time_ms": o.time_ms,
            })).collect::<Vec<_>>(),
        })
    }

    /// Reads a record written by [`to_json`](Self::to_json); `None` if it
    /// is not one.
    pub fn from_json(v: &Value) -> Option<AssemblyRecord> {
        let f = |x: &Value| x.as_f64();
        let outcomes = v["outcomes"]
            .as_array()?
            .iter()
            .map(|o| {
                Some(QueryOutcome {
                    solved: o["solved"].as_bool()?,
                    certified: o["certified"].as_bool()?,
                    failure: o["failure"].as_str().map(str::to_owned),
                    stage: o["stage"].as_str().map(str::to_owned),
                    joint_travel: f(&o["joint_travel"])?,
                    time_ms: f(&o["time_ms"])?,
                })
            })
            .collect::<Option<Vec<_>>>()?;
        Some(AssemblyRecord {
            assembly: Assembly {
                id: v["id"].as_u64()? as usize,
                modules: v["module_indices"]
                    .as_array()?
                    .iter()
                    .map(|m| m.as_u64().map(|m| m as usize))
                    .collect::<Option<_>>()?,
            },
            name: v["modules"].as_str()?.to_owned(),
            links: v["links"]
                .as_array()?
                .iter()
                .map(f)
                .collect::<Option<_>>()?,
            cost: f(&v["cost"])?,
            outcomes,
            stop: Stop::from_name(v["stopped"].as_str()?)?,
        })
    }
}

/// A deterministic 1/n of the assemblies: shard `i` of `n` (1-based) holds
/// the ids congruent to `i − 1` modulo `n`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard, from 1.
    pub index: usize,
    /// How many.
    pub count: usize,
}

impl Shard {
    /// The whole search.
    pub const ALL: Shard = Shard { index: 1, count: 1 };
    /// Whether the assembly `id` is in this shard.
    pub fn holds(self, id: usize) -> bool {
        id % self.count == self.index - 1
    }
}

/// What the search reports as it goes.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Assemblies finished (skipped, rejected or completed), resumed ones included.
    pub done: usize,
    /// Assemblies in this shard.
    pub total: usize,
    /// Assemblies completed that meet the required success.
    pub meeting: usize,
}

/// A task made ready: its queries (random ones drawn) and a planner whose
/// global planner and class searches all assemblies share.
#[derive(Debug)]
pub struct PreparedTask<'t> {
    /// The task.
    pub task: &'t Task,
    /// The catalogue.
    pub catalogue: &'t Catalogue,
    /// Every query: the file's, then the random ones.
    pub queries: Vec<Query>,
    /// The shared context: the global planner, each query's classes.
    ctx: PlanningContext,
    /// The longest reach of any assembly.
    pub longest_reach: f64,
    /// Per query, lower bounds on how far its start and its goal are from
    /// the base round the obstacles (`validity::geodesic_from_base`, at
    /// the longest arm's tolerance, the loosest); zero where no bound is
    /// made.
    around: Vec<[f64; 2]>,
}

/// Why a task could not be made ready ([`PreparedTask::new`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PrepareError {
    /// The catalogue describes no assembly.
    #[error("the catalogue describes no assembly")]
    NoAssembly,
    /// The longest assembly makes no valid arm (only for modules the
    /// catalogue's validation would refuse).
    #[error("assembly {id} makes no valid arm")]
    Robot {
        /// The assembly.
        id: usize,
        /// Why.
        #[source]
        source: planner::RobotError,
    },
    /// The global planner of the task's scene could not be built.
    #[error(transparent)]
    Planner(#[from] planner::GppError),
    /// No point of a random query turned up that the longest assembly
    /// reaches.
    #[error(
        "random query {query}: no point the longest assembly reaches turned up in {draws} draws"
    )]
    NoRandomQuery {
        /// The random query, from 0.
        query: usize,
        /// Points drawn for one of its ends.
        draws: usize,
    },
    /// Preparing the task took longer than its bound.
    #[error("preparing the task ran past its time limit of {limit} s while {step}")]
    TimeLimit {
        /// The bound, seconds.
        limit: f64,
        /// What it was doing.
        step: &'static str,
    },
}

/// How long preparing a task ([`PreparedTask::new`]) may take: building
/// the global planner, drawing the random queries, the shared class
/// searches. (The task's `time_limit` bounds each plan, not these.)
pub const DEFAULT_PREPARE_TIME_LIMIT: f64 = 600.0;

/// A step of [`PreparedTask::prepare`], for progress output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PrepareStep {
    /// Building the global planner of the task's scene has begun.
    GlobalPlanner,
    /// `drawn` of `total` random queries are drawn.
    RandomQueries {
        /// Drawn so far.
        drawn: usize,
        /// To draw.
        total: usize,
    },
    /// `done` of `total` shared class searches are done.
    ClassSearches {
        /// Done so far.
        done: usize,
        /// In all.
        total: usize,
    },
}

const STEP_GLOBAL_PLANNER: &str = "building the global planner";
const STEP_RANDOM_QUERIES: &str = "drawing the random queries";
const STEP_CLASS_SEARCHES: &str = "searching the queries' classes";
const STEP_BOUNDS: &str = "bounding the queries' distances round the obstacles";

/// Points drawn for one end of a random query before giving up.
const RANDOM_QUERY_DRAWS: usize = 2000;

/// Assemblies evaluated in one batch between dominance checks. Fixed, so
/// that the result does not depend on the number of threads.
const BATCH: usize = 16;

/// A per-(assembly, query) seed, from the run's seed: independent of the
/// shard and of the order of evaluation.
fn plan_seed(seed: u64, id: usize, query: usize) -> u64 {
    let mut z = seed ^ (id as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ ((query as u64) << 48);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl<'t> PreparedTask<'t> {
    /// Builds the global planner once and draws the random queries.
    ///
    /// A random query is drawn by the paper's protocol with the base fixed:
    /// start and goal uniform in the free part of the disc the longest
    /// assembly reaches, each accepted when that assembly's start inverse
    /// kinematics (one GA run, the paper's reachability test, with its widths
    /// and limits) reaches it. A point some assembly reaches lies in that
    /// disc; the test is of the longest, which reaches the most.
    pub fn new(task: &'t Task, catalogue: &'t Catalogue) -> Result<Self, PrepareError> {
        Self::prepare(
            task,
            catalogue,
            Duration::from_secs_f64(DEFAULT_PREPARE_TIME_LIMIT),
            &mut |_| {},
        )
    }

    /// [`Self::new`], given up with [`PrepareError::TimeLimit`] once `limit`
    /// has passed (the global planner's build, every random draw, every
    /// class search and bound checks the clock), reporting each step to
    /// `progress`. A preparation that finishes is the same whatever the
    /// limit.
    pub fn prepare(
        task: &'t Task,
        catalogue: &'t Catalogue,
        limit: Duration,
        progress: &mut dyn FnMut(PrepareStep),
    ) -> Result<Self, PrepareError> {
        let deadline = Instant::now().checked_add(limit);
        let out_of_time = |step: &'static str| PrepareError::TimeLimit {
            limit: limit.as_secs_f64(),
            step,
        };
        let expired = || deadline.is_some_and(|d| Instant::now() > d);
        let scene: &Scene = &task.scene;
        let all = enumerate(catalogue);
        let longest = all
            .iter()
            .max_by(|a, b| {
                a.reach(catalogue)
                    .total_cmp(&b.reach(catalogue))
                    .then(b.id.cmp(&a.id))
            })
            .ok_or(PrepareError::NoAssembly)?;
        let longest_reach = longest.reach(catalogue);
        let base = scene.robot().base();
        // The longest assembly has the most modules: if it makes a valid
        // arm, every assembly does (each module is valid, the catalogue
        // checked that), which `robot_of` relies on.
        let robot = longest
            .robot(catalogue, base, scene.robot().self_collision())
            .map_err(|source| PrepareError::Robot {
                id: longest.id,
                source,
            })?;
        progress(PrepareStep::GlobalPlanner);
        let mut ctx = match PlanningContext::new_within(scene.clone(), deadline) {
            Err(planner::GppError::TimeLimit) => return Err(out_of_time(STEP_GLOBAL_PLANNER)),
            built => built?,
        };
        // The start IK of the longest arm decides which random queries count.
        let planner = Paper::new(
            ctx.clone(),
            PaperConfig::for_robot(scene, &robot, Policy::AllClasses),
        );
        let mut queries = task.queries.clone();
        if let Some(r) = task.random_queries {
            let mut rng = ChaCha8Rng::seed_from_u64(r.seed);
            for k in 0..r.count {
                progress(PrepareStep::RandomQueries {
                    drawn: k,
                    total: r.count,
                });
                rng.set_stream(k as u64);
                let mut timed_out = false;
                let mut point = || -> Option<planner::Point> {
                    for _ in 0..RANDOM_QUERY_DRAWS {
                        // A draw runs the GA once: milliseconds, so the
                        // clock each time.
                        if expired() {
                            timed_out = true;
                            return None;
                        }
                        let (rad, phi) = (
                            longest_reach * rng.random_range(0.0f64..1.0).sqrt(),
                            rng.random_range(0.0..std::f64::consts::TAU),
                        );
                        let p =
                            planner::Point::new(base.x + rad * phi.cos(), base.y + rad * phi.sin());
                        if scene.check_free_point(p).is_ok()
                            && planner.solve_start(&robot, p, 1, &mut rng).reached
                        {
                            return Some(p);
                        }
                    }
                    None
                };
                let (start, goal) = (point(), point());
                if timed_out {
                    return Err(out_of_time(STEP_RANDOM_QUERIES));
                }
                let (Some(start), Some(goal)) = (start, goal) else {
                    return Err(PrepareError::NoRandomQuery {
                        query: k,
                        draws: RANDOM_QUERY_DRAWS,
                    });
                };
                queries.push(Query { start, goal });
            }
        }
        // Every query's class searches, once, before any plan is timed.
        let pairs: Vec<(planner::Point, planner::Point)> = queries
            .iter()
            .flat_map(|q| [(q.start, q.goal), (base, q.start), (base, q.goal)])
            .collect();
        if let Some(r) = task.random_queries {
            progress(PrepareStep::RandomQueries {
                drawn: r.count,
                total: r.count,
            });
        }
        let searched = ctx.share_classes_within(
            &HgppConfig::for_robot(scene, &robot).gpp,
            longest_reach,
            &pairs,
            deadline,
            &mut |done| {
                progress(PrepareStep::ClassSearches {
                    done,
                    total: pairs.len(),
                })
            },
        );
        if !searched {
            return Err(out_of_time(STEP_CLASS_SEARCHES));
        }
        let tolerance = HgppConfig::for_robot(scene, &robot).reach_tolerance();
        let mut around = Vec::with_capacity(queries.len());
        for q in &queries {
            if expired() {
                return Err(out_of_time(STEP_BOUNDS));
            }
            around
                .push([q.start, q.goal].map(|p| {
                    planner::geodesic_from_base(scene, base, p, tolerance).unwrap_or(0.0)
                }));
        }
        Ok(PreparedTask {
            task,
            catalogue,
            queries,
            ctx,
            longest_reach,
            around,
        })
    }

    /// Which queries `a` may reach, by the cheap bounds: both points no
    /// farther from the base than its reach, straight or round the
    /// obstacles (an arm is a free polyline from its base), and no nearer
    /// than its longest link less the rest.
    pub fn in_reach(&self, a: &Assembly) -> Vec<bool> {
        let base = self.task.scene.robot().base();
        let reach = a.reach(self.catalogue);
        let longest = a
            .modules
            .iter()
            .map(|&m| self.catalogue.modules[m].length)
            .fold(0.0, f64::max);
        // Within the planner's goal tolerance of the inner circle counts.
        let tolerance = planner::PAPER_GOAL_TOLERANCE * reach / 48.0;
        let inner = (2.0 * longest - reach - tolerance).max(0.0);
        self.queries
            .iter()
            .zip(&self.around)
            .map(|(q, around)| {
                [q.start, q.goal].iter().zip(around).all(|(p, &round)| {
                    let d = (*p - base).norm();
                    d <= reach * (1.0 + 1e-9) && d >= inner && round <= reach * (1.0 + 1e-9)
                })
            })
            .collect()
    }

    /// The arm `a` makes on the task's base (self-collision as the scene says).
    fn robot_of(&self, a: &Assembly) -> Robot {
        let base = self.task.scene.robot();
        a.robot(self.catalogue, base.base(), base.self_collision())
            .expect("every assembly makes a valid arm: checked when the task was prepared")
    }

    /// The shared planner, configured for `robot` with the task's time limit,
    /// proving infeasibility before its fallback.
    fn planner_for(&self, robot: &Robot) -> Hgpp {
        let mut config = HgppConfig::for_robot(&self.task.scene, robot);
        // Most of a search's time goes to queries an arm fails: a proof that
        // no motion exists spares the fallback's whole budget for them.
        config.prove_before_fallback = true;
        // The search's previous budget, not the task's whole time limit:
        // a failing query the proof leaves open would otherwise spend all
        // of it in the fallback (the planners are time-bounded by default).
        config.rrt.max_iterations = Some(RrtConfig::ITERATIONS_WITHOUT_DEADLINE);
        Hgpp::new(self.ctx.clone(), config)
    }

    /// Plans query `k` for `a`.
    fn plan(
        &self,
        a: &Assembly,
        robot: &Robot,
        planner: &Hgpp,
        k: usize,
        seed: u64,
    ) -> QueryOutcome {
        let t0 = Instant::now();
        let problem = Problem::from_query(robot.clone(), self.queries[k]);
        let stop = planner::Stop::after(std::time::Duration::from_secs_f64(self.task.time_limit));
        let result = planner.plan(&problem, &stop, plan_seed(seed, a.id, k));
        let time_ms = t0.elapsed().as_secs_f64() * 1e3;
        match result {
            Ok(plan) => outcome_of(robot, &plan, time_ms),
            Err(e) => QueryOutcome {
                solved: false,
                certified: false,
                failure: Some(format!("refused: {e}")),
                stage: None,
                joint_travel: 0.0,
                time_ms,
            },
        }
    }

    /// Evaluates `a` query by query, stopping early against `front`
    /// (completed assemblies that meet the required success, as (cost,
    /// success)).
    fn evaluate(&self, a: &Assembly, front: &[(f64, f64)], seed: u64) -> AssemblyRecord {
        let c = self.catalogue;
        let robot = self.robot_of(a);
        let mut record = AssemblyRecord {
            assembly: a.clone(),
            name: a.name(c),
            links: robot.links().to_vec(),
            cost: a.cost(c),
            outcomes: Vec::new(),
            stop: Stop::Completed,
        };
        let n = self.queries.len();
        let required = self.task.required_success;
        let reachable = self.in_reach(a);
        let in_reach = reachable.iter().filter(|&&r| r).count();
        let needed = required_solved(required, n);
        if in_reach < needed {
            // Too few queries in reach to meet the requirement: not planned.
            record.stop = Stop::OutOfReach;
            return record;
        }
        let planner = self.planner_for(&robot);
        // Stops once even solving every query still in reach would not
        // meet the requirement, or would not beat a front member.
        let stop_at = |record: &AssemblyRecord, k: usize| {
            let still = reachable[k..].iter().filter(|&&r| r).count();
            let upper = (record.solved() + still) as f64 / n as f64;
            if record.solved() + still < needed {
                Some(Stop::BelowRequired)
            } else if dominated(record.cost, upper, front) {
                Some(Stop::Dominated)
            } else {
                None
            }
        };
        for (k, &in_reach) in reachable.iter().enumerate() {
            if let Some(stop) = stop_at(&record, k) {
                record.stop = stop;
                return record;
            }
            record.outcomes.push(if in_reach {
                self.plan(a, &robot, &planner, k, seed)
            } else {
                QueryOutcome {
                    solved: false,
                    certified: false,
                    failure: Some("out-of-reach".into()),
                    stage: None,
                    joint_travel: 0.0,
                    time_ms: 0.0,
                }
            });
        }
        if let Some(stop) = stop_at(&record, n) {
            record.stop = stop;
        }
        record
    }

    /// Runs the search over the assemblies of `shard` (on `pool`, or the
    /// current rayon pool), skipping those in
    /// `done` (a resumed run's records, which also count for dominance),
    /// calling `finished` with each new record in a deterministic order and
    /// `progress` after each batch. Returns every record of the shard,
    /// `done` included, by id.
    #[allow(clippy::too_many_arguments)]
    pub fn search(
        &self,
        shard: Shard,
        seed: u64,
        pool: Option<&rayon::ThreadPool>,
        done: Vec<AssemblyRecord>,
        finished: &mut dyn FnMut(&AssemblyRecord) -> std::io::Result<()>,
        progress: &mut dyn FnMut(Progress),
    ) -> std::io::Result<Vec<AssemblyRecord>> {
        let c = self.catalogue;
        let n = self.queries.len();
        let required = self.task.required_success;
        let mut mine: Vec<Assembly> = enumerate(c)
            .into_iter()
            .filter(|a| shard.holds(a.id))
            .collect();
        let total = mine.len();
        let done_ids: std::collections::HashSet<usize> =
            done.iter().map(|r| r.assembly.id).collect();
        mine.retain(|a| !done_ids.contains(&a.id));
        // Cheapest first: a cheap assembly that meets the requirement
        // rejects every dearer one that cannot beat it, unplanned. (Costs
        // computed once, not per comparison.)
        let mut keyed: Vec<(f64, Assembly)> = mine.into_iter().map(|a| (a.cost(c), a)).collect();
        keyed.sort_by(|(ca, a), (cb, b)| {
            ca.total_cmp(cb)
                .then(a.modules.len().cmp(&b.modules.len()))
                .then(a.id.cmp(&b.id))
        });
        let mine: Vec<Assembly> = keyed.into_iter().map(|(_, a)| a).collect();
        let mut records = done;
        let needed = required_solved(required, n);
        let meets = |r: &AssemblyRecord| r.stop == Stop::Completed && r.solved() >= needed;
        // What early rejection compares with: the (cost, success) of the
        // completed assemblies that meet the requirement, only those no
        // other of them matches or beats (they answer `dominated` the same).
        let mut front: Vec<(f64, f64)> = Vec::new();
        let mut meeting = 0;
        for r in records.iter().filter(|r| meets(r)) {
            add_to_front(&mut front, (r.cost, r.success(n)));
            meeting += 1;
        }
        progress(Progress {
            done: records.len(),
            total,
            meeting,
        });
        for batch in mine.chunks(BATCH) {
            let snapshot = front.clone();
            let run = || -> Vec<AssemblyRecord> {
                batch
                    .par_iter()
                    .map(|a| self.evaluate(a, &snapshot, seed))
                    .collect()
            };
            let new = match pool {
                Some(pool) => pool.install(run),
                None => run(),
            };
            for r in new {
                finished(&r)?;
                if meets(&r) {
                    add_to_front(&mut front, (r.cost, r.success(n)));
                    meeting += 1;
                }
                records.push(r);
            }
            progress(Progress {
                done: records.len(),
                total,
                meeting,
            });
        }
        records.sort_by_key(|r| r.assembly.id);
        Ok(records)
    }

    /// The plan of query `k` for the assembly of `record`, as the search
    /// made it (same seed), for drawing.
    pub fn replan(&self, record: &AssemblyRecord, k: usize, seed: u64) -> Option<(Robot, Plan)> {
        let robot = self.robot_of(&record.assembly);
        let planner = self.planner_for(&robot);
        let problem = Problem::from_query(robot.clone(), self.queries[k]);
        let stop = planner::Stop::after(std::time::Duration::from_secs_f64(self.task.time_limit));
        let plan = planner
            .plan(&problem, &stop, plan_seed(seed, record.assembly.id, k))
            .ok()?;
        Some((robot, plan))
    }
}

/// The fewest of `queries` queries an assembly must solve to meet
/// `required` (a fraction in (0, 1]): the least k with k / queries ≥
/// required, both in floating point and with no tolerance (1e-13 of one
/// query needs one solved, not the 0 a tolerance of 1e-12 admitted). The
/// quotient is rounded as `required` was, so k of n meets the decimal
/// k / n written out (0.1 of 10 is 1, 0.7 of 10 is 7).
pub fn required_solved(required: f64, queries: usize) -> usize {
    let n = queries.max(1) as f64;
    let meets = |k: usize| k as f64 / n >= required;
    let mut k = ((required * n).ceil().max(0.0) as usize).min(queries + 1);
    while k > 0 && meets(k - 1) {
        k -= 1;
    }
    while k <= queries && !meets(k) {
        k += 1;
    }
    k
}

/// Whether an assembly of `cost` that can still reach at most `upper`
/// success is beaten by one of `front`: as cheap or cheaper, at least as
/// successful, and strictly better in one.
fn dominated(cost: f64, upper: f64, front: &[(f64, f64)]) -> bool {
    front
        .iter()
        .any(|&(c, s)| c <= cost && s + 1e-12 >= upper && (c < cost || s > upper + 1e-12))
}

/// Adds `(cost, success)` to `front`, keeping only entries that no other
/// matches or beats in both: an entry matched or beaten by another answers
/// [`dominated`] no differently (whatever it dominates, the other does),
/// so the set stays small however many assemblies complete.
fn add_to_front(front: &mut Vec<(f64, f64)>, (cost, success): (f64, f64)) {
    if front.iter().any(|&(c, s)| c <= cost && s >= success) {
        return;
    }
    front.retain(|&(c, s)| !(cost <= c && success >= s));
    front.push((cost, success));
}

fn outcome_of(robot: &Robot, plan: &Plan, time_ms: f64) -> QueryOutcome {
    let joint_travel = plan
        .configurations
        .windows(2)
        .map(|w| {
            robot
                .joint_steps(&w[0], &w[1])
                .iter()
                .map(|d| d.abs())
                .sum::<f64>()
        })
        .sum();
    QueryOutcome {
        solved: plan.solved() && plan.certified(),
        certified: plan.certified(),
        failure: plan.failure().as_ref().map(|f| f.kind().to_owned()),
        stage: plan.stage().map(|s| s.name().to_owned()),
        joint_travel,
        time_ms,
    }
}

/// The ranking of a search's records: the Pareto front of (success, cost)
/// among completed assemblies that meet the required success, ordered by
/// success (descending), cost, module count, joint travel and id; then
/// every other assembly in reach, by cost, module count and id. The
/// assemblies early rejection stopped are never on the front (a front
/// member beats them), so this is the same however the records were split
/// between shards or threads.
pub fn rank(records: &[AssemblyRecord], queries: usize, required: f64) -> (Vec<usize>, Vec<usize>) {
    let needed = required_solved(required, queries);
    let eligible: Vec<&AssemblyRecord> = records
        .iter()
        .filter(|r| r.stop == Stop::Completed && r.solved() >= needed)
        .collect();
    let mut front: Vec<&AssemblyRecord> = eligible
        .iter()
        .copied()
        .filter(|a| {
            !eligible.iter().any(|b| {
                let (sa, sb) = (a.success(queries), b.success(queries));
                sb >= sa && b.cost <= a.cost && (sb > sa || b.cost < a.cost)
            })
        })
        .collect();
    front.sort_by(|a, b| {
        b.success(queries)
            .total_cmp(&a.success(queries))
            .then(a.cost.total_cmp(&b.cost))
            .then(a.links.len().cmp(&b.links.len()))
            .then(a.joint_travel().total_cmp(&b.joint_travel()))
            .then(a.assembly.id.cmp(&b.assembly.id))
    });
    let front_ids: Vec<usize> = front.iter().map(|r| r.assembly.id).collect();
    let mut rest: Vec<&AssemblyRecord> = records
        .iter()
        .filter(|r| r.stop != Stop::OutOfReach && !front_ids.contains(&r.assembly.id))
        .collect();
    rest.sort_by(|a, b| {
        a.cost
            .total_cmp(&b.cost)
            .then(a.links.len().cmp(&b.links.len()))
            .then(a.assembly.id.cmp(&b.assembly.id))
    });
    (front_ids, rest.iter().map(|r| r.assembly.id).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assembly::inputs::Module;

    fn catalogue(caps: [usize; 3], min: usize, max: usize) -> Catalogue {
        let m = |name: &str, cap| Module {
            name: name.into(),
            length: 1.0,
            cost: 1.0,
            joint_limit: f64::INFINITY,
            thickness: 0.0,
            max_count: cap,
        };
        Catalogue {
            modules: vec![m("a", caps[0]), m("b", caps[1]), m("c", caps[2])],
            min_modules: min,
            max_modules: max,
        }
    }

    #[test]
    fn enumeration_lists_every_sequence_once_in_id_order() {
        let all = enumerate(&catalogue([9, 9, 9], 2, 3));
        assert_eq!(all.len(), 9 + 27);
        assert_eq!(all[0].modules, vec![0, 0]);
        assert_eq!(all[1].modules, vec![0, 1]);
        assert_eq!(all[9].modules, vec![0, 0, 0]);
        assert_eq!(all[35].modules, vec![2, 2, 2]);
        let mut seen: Vec<&Vec<usize>> = all.iter().map(|a| &a.modules).collect();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), all.len());
        assert!(all.iter().enumerate().all(|(k, a)| a.id == k));
    }

    #[test]
    fn module_caps_remove_the_sequences_that_use_too_many() {
        let all = enumerate(&catalogue([1, 9, 9], 2, 2));
        // Nine pairs less "a-a".
        assert_eq!(all.len(), 8);
        assert!(all.iter().all(|a| a.modules != vec![0, 0]));
    }

    #[test]
    fn regression_permutations_of_the_same_modules_cost_the_same() {
        let mut c = catalogue([9, 9, 9], 3, 3);
        for (m, cost) in c.modules.iter_mut().zip([0.1, 0.2, 0.3]) {
            m.cost = cost;
        }
        let all = enumerate(&c);
        let cost = |seq: &[usize]| all.iter().find(|a| a.modules == seq).unwrap().cost(&c);
        // Summed in sequence order, 0.1 + 0.2 + 0.3 and 0.3 + 0.2 + 0.1 differ.
        assert_eq!(cost(&[0, 1, 2]), cost(&[2, 1, 0]));
        assert_eq!(cost(&[0, 1, 2]), cost(&[1, 2, 0]));
    }

    #[test]
    fn the_kept_front_answers_dominance_as_every_entry_would() {
        let entries = [
            (3.0, 0.6),
            (2.0, 0.6),
            (2.0, 0.6),
            (4.0, 1.0),
            (5.0, 1.0),
            (1.0, 0.2),
            (2.5, 0.8),
        ];
        let mut kept = Vec::new();
        for &e in &entries {
            add_to_front(&mut kept, e);
        }
        assert_eq!(kept, vec![(2.0, 0.6), (4.0, 1.0), (1.0, 0.2), (2.5, 0.8)]);
        for cost in [0.5, 1.0, 2.0, 2.5, 3.0, 4.0, 4.5, 6.0] {
            for upper in [0.2, 0.4, 0.6, 0.8, 1.0] {
                assert_eq!(
                    dominated(cost, upper, &kept),
                    dominated(cost, upper, &entries),
                    "cost {cost}, upper {upper}"
                );
            }
        }
    }

    #[test]
    fn shards_partition_the_ids() {
        for n in [1, 3, 7] {
            for id in 0..50 {
                let holders = (1..=n)
                    .filter(|&i| Shard { index: i, count: n }.holds(id))
                    .count();
                assert_eq!(holders, 1);
            }
        }
    }

    /// A task on the large-obstacle scene with `random` random queries.
    fn task(random: usize) -> Task {
        let scene_file = fixtures::scene_file("large-obstacle");
        Task {
            file: "task.ron".into(),
            scene: Scene::load(&scene_file).unwrap(),
            scene_file,
            queries: vec![Query {
                start: planner::Point::new(14.0, 26.0),
                goal: planner::Point::new(45.0, 20.0),
            }],
            random_queries: (random > 0).then_some(super::super::RandomQueries {
                count: random,
                seed: 1,
            }),
            required_success: 1.0,
            time_limit: 1.0,
        }
    }

    #[test]
    fn a_task_that_cannot_be_prepared_says_why() {
        let task = task(0);
        let none = catalogue([9, 9, 9], 3, 2);
        let e = PreparedTask::new(&task, &none).unwrap_err();
        assert_eq!(e, PrepareError::NoAssembly);
        assert_eq!(e.to_string(), "the catalogue describes no assembly");
        // A module the catalogue's validation would refuse, in the longest
        // assembly (c-c).
        let mut bad = catalogue([9, 9, 9], 1, 2);
        bad.modules[2].length = 5.0;
        bad.modules[2].thickness = -1.0;
        let e = PreparedTask::new(&task, &bad).unwrap_err();
        assert!(matches!(e, PrepareError::Robot { id: 11, .. }), "{e:?}");
        assert_eq!(e.to_string(), "assembly 11 makes no valid arm");
        let source = std::error::Error::source(&e).expect("the robot's error");
        assert!(source.to_string().contains("width"), "{source}");
    }

    #[test]
    fn random_queries_that_no_assembly_reaches_are_an_error() {
        // One link far longer than the workspace: it leaves it in every
        // configuration, so no drawn point is ever reached (and few are
        // drawn inside the workspace at all).
        let task = task(1);
        let mut long = catalogue([9, 9, 9], 1, 1);
        for m in &mut long.modules {
            m.length = 1000.0;
        }
        let e = PreparedTask::new(&task, &long).unwrap_err();
        assert_eq!(
            e,
            PrepareError::NoRandomQuery {
                query: 0,
                draws: RANDOM_QUERY_DRAWS
            }
        );
        assert_eq!(
            e.to_string(),
            "random query 0: no point the longest assembly reaches turned up in 2000 draws"
        );
    }

    #[test]
    fn regression_required_success_1e_13_admitted_0_of_1_solved() {
        assert_eq!(required_solved(1e-13, 1), 1);
        assert_eq!(required_solved(1e-13, 10_000), 1);
        assert_eq!(required_solved(0.7, 10), 7);
        assert_eq!(required_solved(0.1, 10), 1);
        assert_eq!(required_solved(0.6, 5), 3);
        assert_eq!(required_solved(1.0, 5), 5);
        assert_eq!(required_solved(0.5, 3), 2);
        assert_eq!(required_solved(0.34, 3), 2);
        for n in 1..300usize {
            for k in 1..=n {
                // k of n written as the decimal k / n: exactly k needed.
                assert_eq!(required_solved(k as f64 / n as f64, n), k, "{k}/{n}");
            }
        }
    }

    #[test]
    fn dominance_needs_a_cheaper_or_equal_assembly_at_least_as_successful() {
        assert!(dominated(3.0, 1.0, &[(2.0, 1.0)]));
        assert!(!dominated(3.0, 1.0, &[(2.0, 0.9)]));
        assert!(
            !dominated(3.0, 1.0, &[(3.0, 1.0)]),
            "a tie is not dominated"
        );
        assert!(dominated(3.0, 0.8, &[(3.0, 0.9)]));
        assert!(!dominated(1.0, 0.5, &[(2.0, 1.0)]));
    }
}
