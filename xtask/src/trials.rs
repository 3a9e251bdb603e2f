//! Random trials as the paper draws them (§III.A), and running planners on them.
//!
//! Trial `i` of a run with seed `s` draws all its randomness from stream `i`
//! of a ChaCha8 generator seeded with `s`, so a trial does not depend on which
//! thread runs it or on any other trial: results are identical for any
//! thread count.

use ga::{Population, Problem};
use geometry::Point;
use planner::collision::CollisionChecker;
use planner::lmp::{IkProblem, LmpConfig, solve_ik};
use planner::{Planner, PlannerConfig, Policy, Query, Robot, Scene};
use rand::{Rng, RngExt};
use rayon::prelude::*;
use serde_json::{Value, json};

/// One random problem: a base, and a start and goal reachable from it.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    /// Index in the run.
    pub index: usize,
    /// The robot base.
    pub base: Point,
    /// The end-effector start.
    pub start: Point,
    /// The end-effector goal.
    pub goal: Point,
    /// The seed both planners use on this trial.
    pub plan_seed: u64,
}

/// How many points to try around one base before drawing another base.
const POINT_ATTEMPTS: usize = 50;

/// A uniformly random free point of `scene` inside the disc of radius
/// `radius` around `centre` (the whole workspace when `centre` is `None`).
fn random_free_point<R: Rng>(
    scene: &Scene,
    centre: Option<(Point, f64)>,
    rng: &mut R,
) -> Option<Point> {
    let ws = scene.workspace;
    for _ in 0..1000 {
        let p = match centre {
            None => Point::new(
                rng.random_range(0.0..ws.width),
                rng.random_range(0.0..ws.height),
            ),
            Some((c, r)) => {
                // Uniform in the disc: radius by the square root.
                let rho = r * rng.random_range(0.0f64..1.0).sqrt();
                let phi = rng.random_range(0.0..std::f64::consts::TAU);
                Point::new(c.x + rho * phi.cos(), c.y + rho * phi.sin())
            }
        };
        if scene.check_free_point(p, "point").is_ok() {
            return Some(p);
        }
    }
    None
}

/// Whether the GA solves the inverse kinematics for `p` once (the paper's
/// reachability test).
fn reachable<R: Rng>(scene: &Scene, robot: &Robot, p: Point, lmp: &LmpConfig, rng: &mut R) -> bool {
    let checker = CollisionChecker::new(scene, lmp.collision);
    let problem =
        IkProblem::new(robot, checker, p, lmp.v_max).with_collision_floor(lmp.goal_tolerance);
    let mut population =
        Population::random(problem.domains(), lmp.population, rng).expect("valid population");
    solve_ik(&problem, &mut population, lmp, rng).reached
}

/// How many bases to try before giving up on drawing a trial.
const BASE_ATTEMPTS: usize = 2000;

/// Draws trial `index` of the run with `seed`; an error when no base with a
/// reachable start and goal turns up (a scene where the arm reaches nothing).
pub fn draw_trial(
    scene: &Scene,
    seed: u64,
    index: usize,
    lmp: &LmpConfig,
) -> anyhow::Result<Trial> {
    let mut rng = planner::hierarchical::stream(seed, index as u64);
    for _ in 0..BASE_ATTEMPTS {
        let Some(base) = random_free_point(scene, None, &mut rng) else {
            continue;
        };
        let robot = Robot {
            base,
            links: scene.robot.links.clone(),
        };
        let pick = |rng: &mut rand_chacha::ChaCha8Rng| {
            (0..POINT_ATTEMPTS).find_map(|_| {
                let p = random_free_point(scene, Some((base, robot.reach())), rng)?;
                reachable(scene, &robot, p, lmp, rng).then_some(p)
            })
        };
        let Some(start) = pick(&mut rng) else {
            continue;
        };
        let Some(goal) = pick(&mut rng) else { continue };
        return Ok(Trial {
            index,
            base,
            start,
            goal,
            plan_seed: rng.next_u64(),
        });
    }
    anyhow::bail!(
        "{}: no trial found: after {BASE_ATTEMPTS} random bases, none had a start and a goal the arm reaches",
        scene.name
    )
}

/// What one planner did on one trial.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// The trial.
    pub trial: Trial,
    /// The policy.
    pub policy: Policy,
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
    /// Whether the motion is continuously collision-free.
    pub continuous_valid: bool,
    /// End-effector path length of the class followed.
    pub path_length: f64,
    /// Number of configurations.
    pub configurations: usize,
    /// Mean joint variation per goal, per joint.
    pub joint_variation: Vec<f64>,
}

impl Record {
    /// The JSON line of this record. Time is the only field that differs
    /// between identical runs.
    pub fn to_json(&self, seed: u64) -> Value {
        let xy = |p: Point| json!([p.x, p.y]);
        json!({
            "seed": seed,
            "trial": self.trial.index,
            "plan_seed": self.trial.plan_seed,
            "base": xy(self.trial.base),
            "start": xy(self.trial.start),
            "goal": xy(self.trial.goal),
            "planner": self.policy.name(),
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
            "path_length": self.path_length,
            "configurations": self.configurations,
            "joint_variation": self.joint_variation,
        })
    }
}

/// Runs `policy` on `trial` (the robustness task reads `ShortestOnly` off the
/// `AllClasses` plan instead; tests compare the two).
#[cfg(test)]
pub fn run_trial(planner: &Planner<'_>, trial: &Trial, policy: Policy) -> Record {
    record(trial, policy, plan_trial(planner, trial, policy))
}

fn plan_trial(
    planner: &Planner<'_>,
    trial: &Trial,
    policy: Policy,
) -> Result<planner::Plan, planner::QueryError> {
    let scene = planner.scene();
    let robot = Robot {
        base: trial.base,
        links: scene.robot.links.clone(),
    };
    let query = Query {
        start: trial.start,
        goal: trial.goal,
    };
    planner.plan_with_policy(&robot, &query, trial.plan_seed, policy)
}

/// The record of `policy`'s plan (or refusal) on `trial`.
fn record(
    trial: &Trial,
    policy: Policy,
    plan: Result<planner::Plan, planner::QueryError>,
) -> Record {
    match plan {
        Ok(plan) => {
            let failure_kind = plan.failure.as_ref().map(|f| f.kind().to_string());
            // "All classes failed" hides why; name the last class's reason.
            let failure = match (&plan.failure, plan.attempts.last()) {
                (Some(planner::PlanFailure::AllClassesFailed), Some(a)) => a
                    .failure
                    .as_ref()
                    .map(|f| format!("classes-failed:{}", f.kind()))
                    .or(failure_kind),
                _ => failure_kind,
            };
            Record {
                trial: trial.clone(),
                policy,
                solved: plan.solved,
                failure,
                failure_text: plan.failure.as_ref().map(|f| f.to_string()),
                time_s: plan.time.as_secs_f64(),
                class_index: plan.class_index,
                classes_found: plan.classes_found,
                classes_tried: plan.classes_tried(),
                generations: plan.total_generations(),
                evaluations: plan.evaluations,
                continuous_valid: plan.continuous_valid,
                path_length: plan.attempts.last().map_or(0.0, |a| a.length),
                configurations: plan.configurations.len(),
                joint_variation: plan.joint_variation.clone(),
            }
        }
        Err(e) => Record {
            trial: trial.clone(),
            policy,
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
            path_length: 0.0,
            configurations: 0,
            joint_variation: Vec::new(),
        },
    }
}

/// The `ShortestOnly` record of a trial, read off its `AllClasses` plan.
///
/// Both policies draw from the same streams (the start from stream 0, class
/// `k` from stream `k + 1`), so `ShortestOnly` makes exactly the attempts the
/// `AllClasses` plan made on class 0, and stops where those end. Running it
/// separately would repeat that work (a fifth of the run); a test checks
/// that the derived record equals the one of a separate run.
fn shortest_only_from_all(trial: &Trial, plan: &planner::Plan) -> Record {
    let mut r = record(trial, Policy::ShortestOnly, Ok(plan.clone()));
    let class0: Vec<&planner::hierarchical::ClassAttempt> = plan
        .attempts
        .iter()
        .filter(|a| a.class_index == 0)
        .collect();
    let Some(last) = class0.last() else {
        // Unreachable start or no path: the same outcome for both.
        return r;
    };
    if plan.class_index == Some(0) {
        return r;
    }
    r.solved = false;
    r.failure = last
        .failure
        .as_ref()
        .map(|f| format!("classes-failed:{}", f.kind()));
    r.failure_text = Some(planner::PlanFailure::AllClassesFailed.to_string());
    r.time_s = last.finished_after.as_secs_f64();
    r.class_index = None;
    r.classes_tried = 1;
    r.generations = plan.start_generations + class0.iter().map(|a| a.generations).sum::<usize>();
    r.evaluations = plan.start_evaluations + class0.iter().map(|a| a.evaluations).sum::<u64>();
    r.continuous_valid = false;
    r.path_length = last.length;
    r.configurations = last.configurations;
    // Not kept for attempts that failed; summaries do not use it.
    r.joint_variation = Vec::new();
    r
}

/// Draws `trials` trials and runs both policies on each (`ShortestOnly`
/// read off the `AllClasses` plan), in parallel on the current rayon pool.
/// `progress` is called once per finished trial.
pub fn run_all(
    scene: &Scene,
    config: &PlannerConfig,
    seed: u64,
    trials: usize,
    progress: &(dyn Fn() + Sync),
) -> anyhow::Result<Vec<(Trial, Vec<Record>)>> {
    let planner = Planner::new(scene, config.clone()).map_err(|e| anyhow::anyhow!("{e}"))?;
    (0..trials)
        .into_par_iter()
        .map(|i| {
            let trial = draw_trial(scene, seed, i, &config.start_ik_config())?;
            let all = plan_trial(&planner, &trial, Policy::AllClasses);
            let shortest = match &all {
                Ok(plan) => shortest_only_from_all(&trial, plan),
                Err(e) => record(&trial, Policy::ShortestOnly, Err(e.clone())),
            };
            let records = vec![shortest, record(&trial, Policy::AllClasses, all)];
            progress();
            Ok((trial, records))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Identical records (up to the wall time) whether 1 or 2 threads run them.
    #[test]
    fn results_do_not_depend_on_the_thread_count() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .unwrap();
        let scene = Scene::load(root.join("scenes/large-obstacle.ron")).unwrap();
        let config = PlannerConfig::paper(&scene, Policy::AllClasses);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| run_all(&scene, &config, 11, 4, &|| {}).unwrap())
        };
        let strip = |v: Vec<(Trial, Vec<Record>)>| -> Vec<Value> {
            v.into_iter()
                .flat_map(|(_, rs)| rs)
                .map(|r| {
                    let mut j = r.to_json(11);
                    j["time_s"] = json!(0);
                    j
                })
                .collect()
        };
        let one = strip(run(1));
        let two = strip(run(2));
        assert_eq!(one.len(), 8);
        assert_eq!(one, two);
    }

    /// The derived `ShortestOnly` records equal those of separate runs, up to
    /// the wall time (and the joint variation of failed attempts, not kept).
    #[test]
    fn shortest_only_read_off_all_classes_equals_a_separate_run() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .unwrap();
        for (name, attempts) in [("large-obstacle", 1), ("narrow-passage", 2)] {
            let scene = Scene::load(root.join(format!("scenes/{name}.ron"))).unwrap();
            let mut config = PlannerConfig::paper(&scene, Policy::AllClasses);
            config.class_attempts = attempts;
            let planner = Planner::new(&scene, config.clone()).unwrap();
            let mut failed = 0;
            for i in 0..8 {
                let trial = draw_trial(&scene, 21, i, &config.start_ik_config()).unwrap();
                let plan = plan_trial(&planner, &trial, Policy::AllClasses).unwrap();
                let derived = shortest_only_from_all(&trial, &plan);
                let direct = run_trial(&planner, &trial, Policy::ShortestOnly);
                let strip = |r: &Record| {
                    let mut j = r.to_json(21);
                    j["time_s"] = json!(0);
                    if !r.solved {
                        j["joint_variation"] = json!([]);
                    }
                    j
                };
                assert_eq!(strip(&derived), strip(&direct), "{name} trial {i}");
                failed += usize::from(!direct.solved);
            }
            // The comparison covered failures of the shortest class too.
            assert!(failed > 0, "{name}: no failed trial among 8");
        }
    }

    #[test]
    fn trials_are_valid_and_reproducible() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .unwrap();
        let scene = Scene::load(root.join("scenes/narrow-passage.ron")).unwrap();
        let lmp = LmpConfig::default_for(&scene);
        let a = draw_trial(&scene, 5, 3, &lmp).unwrap();
        assert_eq!(a, draw_trial(&scene, 5, 3, &lmp).unwrap());
        assert_ne!(a, draw_trial(&scene, 5, 4, &lmp).unwrap());
        for p in [a.base, a.start, a.goal] {
            assert!(scene.check_free_point(p, "p").is_ok());
        }
        assert!((a.start - a.base).norm() <= scene.robot.reach());
        assert!((a.goal - a.base).norm() <= scene.robot.reach());
    }
}
