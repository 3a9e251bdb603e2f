//! `hgpp.Scene`: a validated scene, its plans and its batch checks.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use numpy::{PyArray1, PyArray2};
use planner::scene::SceneData;
use planner::{
    CollisionChecker, CollisionOptions, PlannerOptions, PlanningContext, Point, Problem, Query,
    Robot, Stop,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};
use rayon::prelude::*;

use crate::arrays;
use crate::errors::{self, PlannerError, QueryError};
use crate::plan::{Certificate, Plan};

/// Configurations checked per rayon task: large enough that scheduling
/// costs nothing next to the checks, small enough to balance two to many
/// cores. The result does not depend on it (each answer is its row's).
const CHUNK: usize = 2048;

/// A scene: workspace, obstacles, the arm and an optional default query,
/// validated exactly as scene files are. Its global planner is built on the
/// first plan and shared by every later one.
#[pyclass(module = "hgpp", name = "Scene", frozen)]
#[derive(Debug)]
pub(crate) struct Scene {
    scene: Arc<planner::Scene>,
    /// The planning context (the global planner), once built.
    context: Mutex<Option<PlanningContext>>,
}

impl Scene {
    fn of(scene: planner::Scene) -> Self {
        Scene {
            scene: Arc::new(scene),
            context: Mutex::new(None),
        }
    }

    fn robot(&self) -> &Robot {
        self.scene.robot()
    }

    /// The planning context, built now (within `deadline`) if it was not.
    fn context(&self, deadline: Option<Instant>) -> Result<PlanningContext, planner::GppError> {
        let mut held = self.context.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(ctx) = held.as_ref() {
            return Ok(ctx.clone());
        }
        let ctx = PlanningContext::new_within(Arc::clone(&self.scene), deadline)?;
        *held = Some(ctx.clone());
        Ok(ctx)
    }

    fn checker(&self) -> CollisionChecker<'_> {
        CollisionChecker::for_robot(&self.scene, self.robot(), CollisionOptions::default())
    }
}

/// Whether each row of `flat` (configurations of `dof` angles) is free:
/// finite, within the joint limits and collision-free (obstacles, walls,
/// and the arm itself where the scene asks). Rows in parallel, answers in
/// row order.
fn free_rows(scene: &Scene, flat: &[f64], dof: usize) -> Vec<bool> {
    let robot = scene.robot();
    let checker = scene.checker();
    let mut free = vec![false; flat.len() / dof];
    free.par_chunks_mut(CHUNK)
        .zip(flat.par_chunks(CHUNK * dof))
        .for_each(|(answers, rows)| {
            let mut points = Vec::with_capacity(dof + 1);
            for (answer, q) in answers.iter_mut().zip(rows.chunks_exact(dof)) {
                *answer = q.iter().all(|a| a.is_finite()) && robot.within_limits(q) && {
                    robot.joint_points_into(q, &mut points);
                    !checker.collides(&points)
                };
            }
        });
    free
}

fn xy(p: Point) -> (f64, f64) {
    (p.x, p.y)
}

#[pymethods]
impl Scene {
    /// A scene from plain values (lists, tuples or numpy arrays).
    #[new]
    #[pyo3(signature = (
        workspace, obstacles, base, links, *, thickness=None, joint_limits=None,
        self_collision=false, start=None, goal=None, start_config=None, name="python"
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        workspace: &Bound<'_, PyAny>,
        obstacles: &Bound<'_, PyAny>,
        base: &Bound<'_, PyAny>,
        links: &Bound<'_, PyAny>,
        thickness: Option<&Bound<'_, PyAny>>,
        joint_limits: Option<&Bound<'_, PyAny>>,
        self_collision: bool,
        start: Option<&Bound<'_, PyAny>>,
        goal: Option<&Bound<'_, PyAny>>,
        start_config: Option<&Bound<'_, PyAny>>,
        name: &str,
    ) -> PyResult<Self> {
        let ws = arrays::point(workspace, "workspace (width, height)")?;
        let mut polygons = Vec::new();
        for (k, obstacle) in obstacles.try_iter()?.enumerate() {
            polygons.push(arrays::points(&obstacle?, &format!("obstacle {k}"))?);
        }
        let data = SceneData {
            name: name.to_string(),
            workspace: (ws.x, ws.y),
            obstacles: polygons,
            base: arrays::point(base, "base")?,
            links: arrays::vector(links, "links")?,
            thickness: thickness
                .map(|t| arrays::vector(t, "thickness"))
                .transpose()?
                .unwrap_or_default(),
            joint_limits: joint_limits
                .map(|t| arrays::vector(t, "joint_limits"))
                .transpose()?
                .unwrap_or_default(),
            self_collision,
            start: start.map(|p| arrays::point(p, "start")).transpose()?,
            goal: goal.map(|p| arrays::point(p, "goal")).transpose()?,
            start_config: start_config
                .map(|c| arrays::vector(c, "start_config"))
                .transpose()?,
            goal_config: None,
        };
        planner::Scene::from_data(data)
            .map(Scene::of)
            .map_err(|e| errors::scene_error(py, e))
    }

    /// Reads and validates the RON scene file at `path`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        planner::Scene::load(&path)
            .map(Scene::of)
            .map_err(|e| errors::scene_error(py, e))
    }

    /// Parses and validates RON scene text; `file` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, file="<string>"))]
    fn from_ron(py: Python<'_>, text: &str, file: &str) -> PyResult<Self> {
        planner::Scene::parse(text, file)
            .map(Scene::of)
            .map_err(|e| errors::scene_error(py, e))
    }

    /// Parses and validates JSON scene text (the shape `json.dump` writes
    /// of the README's JSON scene); `file` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, file="<string>"))]
    fn from_json(py: Python<'_>, text: &str, file: &str) -> PyResult<Self> {
        planner::Scene::parse_json(text, file)
            .map(Scene::of)
            .map_err(|e| errors::scene_error(py, e))
    }

    /// The scene's name.
    #[getter]
    fn name(&self) -> &str {
        self.scene.name()
    }

    /// The workspace's (width, height).
    #[getter]
    fn workspace(&self) -> (f64, f64) {
        let ws = self.scene.workspace();
        (ws.width, ws.height)
    }

    /// The obstacles, each a (k, 2) array of its vertices (counter-clockwise).
    #[getter]
    fn obstacles<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray2<f64>>> {
        self.scene
            .obstacles()
            .polygons()
            .iter()
            .map(|p| arrays::point_matrix(py, p.vertices()))
            .collect()
    }

    /// The arm's base (x, y).
    #[getter]
    fn base(&self) -> (f64, f64) {
        xy(self.robot().base())
    }

    /// The link lengths, from the base out.
    #[getter]
    fn links<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.robot().links())
    }

    /// The number of joints (one per link).
    #[getter]
    fn dof(&self) -> usize {
        self.robot().dof()
    }

    /// The arm's reach: the sum of its links.
    #[getter]
    fn reach(&self) -> f64 {
        self.robot().reach()
    }

    /// Each link's width (0 for thin links).
    #[getter]
    fn thickness<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let r = self.robot();
        let widths: Vec<f64> = (0..r.dof())
            .map(|k| r.thickness().get(k).copied().unwrap_or(0.0))
            .collect();
        PyArray1::from_vec(py, widths)
    }

    /// Each joint's limit ±limit (infinity for a free joint).
    #[getter]
    fn joint_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let r = self.robot();
        PyArray1::from_vec(py, (0..r.dof()).map(|k| r.joint_limit(k)).collect())
    }

    /// Whether non-adjacent links must not touch each other.
    #[getter]
    fn self_collision(&self) -> bool {
        self.robot().self_collision()
    }

    /// The default query's start point, if the scene has a query.
    #[getter]
    fn start(&self) -> Option<(f64, f64)> {
        self.scene.query().map(|q| xy(q.start))
    }

    /// The default query's goal, if the scene has a query.
    #[getter]
    fn goal(&self) -> Option<(f64, f64)> {
        self.scene.query().map(|q| xy(q.goal))
    }

    /// The default query's start configuration, if it has one.
    #[getter]
    fn start_config<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.scene
            .start_config()
            .map(|c| PyArray1::from_slice(py, c))
    }

    /// The base, the joints and the end effector of `config`: (n + 1, 2).
    fn joint_points<'py>(
        &self,
        py: Python<'py>,
        config: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.one_configuration(config, "config")?;
        Ok(arrays::point_matrix(py, &self.robot().joint_points(&q)))
    }

    /// Whether each configuration is free: finite, within the joint limits
    /// and collision-free. An (M, n) array gives an (M,) bool array, one
    /// configuration of n angles a bool. Parallel across cores; the GIL is
    /// released meanwhile.
    fn is_free<'py>(
        &self,
        py: Python<'py>,
        configs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let dof = self.robot().dof();
        let (array, single) = arrays::configurations(configs, dof, "configs")?;
        // A copy, so that no Python thread can change the angles while the
        // GIL is released (a memcpy: about 1% of the checks' time).
        let flat = array.as_slice()?.to_vec();
        drop(array);
        let free = py.detach(|| free_rows(self, &flat, dof));
        Ok(if single {
            PyBool::new(py, free[0]).to_owned().into_any()
        } else {
            PyArray1::from_vec(py, free).into_any()
        })
    }

    /// The certificate of the straight joint-space motion from `a` to `b`
    /// (each free joint the shorter way round, a limited joint directly):
    /// whether it is proven collision-free for every t.
    fn certify_motion(
        &self,
        py: Python<'_>,
        a: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
    ) -> PyResult<Certificate> {
        let a = self.one_configuration(a, "a")?;
        let b = self.one_configuration(b, "b")?;
        let c = py.detach(|| planner::certify_motion(self.robot(), &self.checker(), &a, &b));
        Ok(Certificate::of(c))
    }

    /// Plans a motion from `start` (an end-effector point) or
    /// `start_config` (joint angles) to the end-effector point `goal` or
    /// the joint configuration `goal_config`; missing ends are the scene's
    /// query's. `time_limit` (seconds, or
    /// None for none) covers building the global planner on the first plan.
    /// The same seed gives the same plan. The GIL is released meanwhile.
    #[pyo3(signature = (*, start=None, start_config=None, goal=None, goal_config=None, planner="hgpp", time_limit=Some(10.0), seed=1))]
    #[allow(clippy::too_many_arguments)]
    fn plan(
        &self,
        py: Python<'_>,
        start: Option<&Bound<'_, PyAny>>,
        start_config: Option<&Bound<'_, PyAny>>,
        goal: Option<&Bound<'_, PyAny>>,
        goal_config: Option<&Bound<'_, PyAny>>,
        planner: &str,
        time_limit: Option<f64>,
        seed: u64,
    ) -> PyResult<Plan> {
        let t0 = Instant::now();
        let entry = planner::parse_planner_name(planner)
            .map_err(|e| PlannerError::new_err(e.to_string()))?;
        let limit = match time_limit {
            Some(s) if !(s.is_finite() && s > 0.0) => {
                return Err(PyValueError::new_err(format!(
                    "time_limit must be a positive number of seconds (or None), found {s}"
                )));
            }
            Some(s) => Some(Duration::from_secs_f64(s)),
            None => None,
        };
        if start.is_some() && start_config.is_some() {
            return Err(QueryError::new_err(
                "give either start (a point) or start_config (joint angles), not both",
            ));
        }
        if goal.is_some() && goal_config.is_some() {
            return Err(QueryError::new_err(
                "give either goal (a point) or goal_config (joint angles), not both",
            ));
        }
        let query = self.scene.query();
        // The scene's goal configuration when the goal is the scene's too,
        // as `hgpp plan` does.
        let goal_config = match (goal_config, goal) {
            (Some(c), _) => Some(arrays::vector(c, "goal_config")?),
            (None, None) if entry.specs.accepts_goal_configuration => {
                self.scene.goal_config().map(<[f64]>::to_vec)
            }
            _ => None,
        };
        let goal = match goal {
            _ if goal_config.is_some() => planner::Point::new(f64::NAN, f64::NAN),
            Some(g) => arrays::point(g, "goal")?,
            None => query.map(|q| q.goal).ok_or_else(|| {
                QueryError::new_err("the scene has no default query: give goal=(x, y)")
            })?,
        };
        let start_config = match (start_config, start) {
            (Some(c), _) => Some(arrays::vector(c, "start_config")?),
            // The scene's start configuration when the start is the
            // scene's too, as `hgpp plan` does.
            (None, None) if entry.specs.accepts_start_configuration => {
                self.scene.start_config().map(<[f64]>::to_vec)
            }
            _ => None,
        };
        let start = match start {
            Some(p) => Some(arrays::point(p, "start")?),
            None => query.map(|q| q.start),
        };
        let robot = self.robot().clone();
        let problem = match (start_config, start) {
            (Some(q), _) if goal_config.is_some() => {
                let start = planner::Start::Configuration(q);
                Problem::to_configuration(robot.clone(), start, goal_config.unwrap_or_default())
            }
            (None, Some(p)) if goal_config.is_some() => {
                let start = planner::Start::Point(p);
                Problem::to_configuration(robot.clone(), start, goal_config.unwrap_or_default())
            }
            (Some(q), _) => Problem::from_configuration(robot.clone(), q, goal),
            (None, Some(start)) => Problem::from_query(robot.clone(), Query { start, goal }),
            (None, None) => {
                return Err(QueryError::new_err(
                    "the scene has no default query: give start=(x, y) or start_config",
                ));
            }
        };
        // The command line's options: a plan here is `hgpp plan`'s plan
        // (same seed, same result).
        let options = PlannerOptions::paper_defaults(&self.scene);
        let outcome = py.detach(|| {
            let deadline = limit.map(|l| t0 + l);
            match self.context(deadline) {
                // Out of time before planning could start: an unsolved plan.
                Err(planner::GppError::TimeLimit) => {
                    let start = match &problem.start {
                        planner::Start::Point(p) => *p,
                        planner::Start::Configuration(q) => robot.end_effector(q),
                    };
                    Ok(Ok(planner::Plan::out_of_time(
                        robot.base(),
                        Query {
                            start,
                            goal: problem.goal,
                        },
                        t0.elapsed(),
                    )))
                }
                Err(e) => Err(e),
                Ok(ctx) => {
                    let planner = (entry.make)(&ctx, &robot, &options);
                    Ok(planner.plan(&problem, &Stop::at_optional(deadline), seed))
                }
            }
        });
        let plan = outcome
            .map_err(|e| PlannerError::new_err(format!("cannot build the global planner: {e}")))?
            .map_err(errors::query_error)?;
        Ok(Plan::new(plan, robot, self.scene.name(), entry.name, seed))
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene({:?}: {}-link arm, {} obstacles)",
            self.scene.name(),
            self.robot().dof(),
            self.scene.obstacles().len()
        )
    }
}

impl Scene {
    /// One configuration of the arm's joint count.
    fn one_configuration(&self, value: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
        let dof = self.robot().dof();
        match arrays::configurations(value, dof, what)? {
            (array, true) => Ok(array.as_slice()?.to_vec()),
            (_, false) => Err(crate::errors::ConfigurationError::new_err(format!(
                "{what} must be one configuration of {dof} angles, found several"
            ))),
        }
    }
}

/// The planners by name, the default first: name → one line on what it is.
#[pyfunction]
pub(crate) fn planners(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for e in planner::registry() {
        d.set_item(e.name, e.summary)?;
    }
    Ok(d)
}
