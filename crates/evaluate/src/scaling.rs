//! The scaling benchmark: hgpp on random scenes of 10 to 1,000 obstacles.
//!
//! A scene of `n` obstacles is `fixtures`' jittered grid: disjoint
//! rectangles of sides 2 to 6 on 12-unit cells, the workspace growing with
//! `n`; the arm (six links of 8) stands where two free corridors cross and
//! plans from two cells above it to two cells to its right. Three steps are measured:
//! building the global planner (decomposition, visibility graph, homotopy
//! cuts), finding the first class, and a whole plan with hgpp's planner.

use std::time::{Duration, Instant};

use planner::{
    GlobalPlanner, GppConfig, GppError, Hgpp, HgppConfig, Planner, PlanningContext, Point, Problem,
    Query, QueryError, Robot, RrtConfig, Scene, SceneError, Stop,
};

/// A step of the benchmark.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    /// Building the global planner.
    Build,
    /// Building it, then finding the first class.
    FirstClass,
    /// Building the planner, then a whole plan.
    Plan,
}

impl Step {
    /// Every step, in order.
    pub const ALL: [Step; 3] = [Step::Build, Step::FirstClass, Step::Plan];

    /// A short name: `build`, `first-class`, `plan`.
    pub fn name(self) -> &'static str {
        match self {
            Step::Build => "build",
            Step::FirstClass => "first-class",
            Step::Plan => "plan",
        }
    }

    /// The step of a name.
    pub fn from_name(name: &str) -> Option<Step> {
        Step::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// The random scene of `n` obstacles from `seed`, with its query.
pub fn scaling_scene(n: usize, seed: u64) -> Result<Scene, SceneError> {
    let (workspace, obstacles) = clutter::jittered_grid(n, seed);
    // The cells' gaps leave free corridors along x, y = 14.5 + 12 k (at
    // least 3 wide); the base stands where two cross, the start and the
    // goal two cells up and two cells right of it.
    let robot = Robot::new(Point::new(14.5, 14.5), vec![8.0; 6])?;
    let query = Query {
        start: Point::new(14.5, 38.5),
        goal: Point::new(38.5, 14.5),
    };
    Scene::new(
        format!("random-{n}"),
        workspace,
        obstacles,
        robot,
        Some(query),
    )
}

/// What one step took.
#[derive(Clone, Debug, PartialEq)]
pub struct StepTime {
    /// Wall time of the step.
    pub time: Duration,
    /// For [`Step::FirstClass`]: the time of the class search alone; for
    /// [`Step::Plan`]: the plan's own time (the planner built before it).
    pub inner: Option<Duration>,
    /// For [`Step::Plan`]: whether it was solved.
    pub solved: Option<bool>,
    /// For [`Step::Plan`]: why not, if not.
    pub failure: Option<String>,
}

/// Why a step could not run.
#[derive(Debug, thiserror::Error)]
pub enum ScalingError {
    /// The scene is invalid (a bug of the generator).
    #[error("scaling scene: {0}")]
    Scene(#[source] SceneError),
    /// The global planner failed.
    #[error("global planner: {0}")]
    Gpp(#[source] GppError),
    /// The planner refused the query.
    #[error("plan: {0}")]
    Query(#[source] QueryError),
}

/// Runs `step` once on the scene of `n` obstacles; a plan gets `time_limit`.
pub fn measure(
    n: usize,
    seed: u64,
    step: Step,
    time_limit: Duration,
) -> Result<StepTime, ScalingError> {
    let scene = scaling_scene(n, seed).map_err(ScalingError::Scene)?;
    let q = scene.query().expect("the scaling scene has a query");
    let t0 = Instant::now();
    match step {
        Step::Build => {
            GlobalPlanner::new(&scene).map_err(ScalingError::Gpp)?;
            Ok(StepTime {
                time: t0.elapsed(),
                inner: None,
                solved: None,
                failure: None,
            })
        }
        Step::FirstClass => {
            let gpp = GlobalPlanner::new(&scene).map_err(ScalingError::Gpp)?;
            let t1 = Instant::now();
            gpp.first_classes(
                q.start,
                q.goal,
                scene.robot().reach(),
                &GppConfig::default(),
                Some(1),
                None,
            )
            .map_err(ScalingError::Gpp)?;
            Ok(StepTime {
                time: t0.elapsed(),
                inner: Some(t1.elapsed()),
                solved: None,
                failure: None,
            })
        }
        Step::Plan => {
            let robot = scene.robot().clone();
            let mut config = HgppConfig::for_robot(&scene, &robot);
            // The search's previous budget, so that the figures stay
            // comparable (the planners are time-bounded by default).
            config.rrt.max_iterations = Some(RrtConfig::ITERATIONS_WITHOUT_DEADLINE);
            let ctx = PlanningContext::new(scene).map_err(ScalingError::Gpp)?;
            let planner = Hgpp::new(ctx, config);
            let plan = planner
                .plan(
                    &Problem::from_query(robot, q),
                    &Stop::after(time_limit),
                    seed,
                )
                .map_err(ScalingError::Query)?;
            Ok(StepTime {
                time: t0.elapsed(),
                inner: Some(plan.time),
                solved: Some(plan.solved()),
                failure: plan.failure().map(|f| f.to_string()),
            })
        }
    }
}
