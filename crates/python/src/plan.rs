//! `hgpp.Plan` and `hgpp.Certificate`: what a planner returned.

use numpy::{PyArray1, PyArray2};
use planner::{MotionCertificate, Robot};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays;

/// The certificate of one straight joint-space motion.
#[pyclass(module = "hgpp", name = "Certificate", frozen, eq)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Certificate {
    /// Whether the motion is proven collision-free for every t.
    #[pyo3(get)]
    certified: bool,
    /// The smallest clearance bound where the proof stopped (0 when a
    /// configuration collides).
    #[pyo3(get)]
    min_clearance: f64,
    /// Conservative-advancement steps taken.
    #[pyo3(get)]
    steps: usize,
}

impl Certificate {
    pub(crate) fn of(c: MotionCertificate) -> Self {
        Certificate {
            certified: c.certified,
            min_clearance: c.min_clearance,
            steps: c.steps,
        }
    }
}

#[pymethods]
impl Certificate {
    fn __repr__(&self) -> String {
        format!(
            "Certificate(certified={}, min_clearance={}, steps={})",
            if self.certified { "True" } else { "False" },
            self.min_clearance,
            self.steps
        )
    }
}

/// A planner's answer to one query. `configurations` are unwrapped: the
/// straight line between consecutive rows (as `numpy.interp` or a joint
/// trajectory controller would move) is the motion each certificate
/// covers.
#[pyclass(module = "hgpp", name = "Plan", frozen)]
#[derive(Debug)]
pub(crate) struct Plan {
    plan: planner::Plan,
    /// The arm it moves (for the unwrapping, and for what is derived from
    /// the plan later, e.g. trajectories).
    robot: Robot,
    /// `plan.configurations` unwrapped ([`Robot::unwrapped`]).
    unwrapped: Vec<Vec<f64>>,
    scene_name: String,
    planner: &'static str,
    seed: u64,
}

impl Plan {
    pub(crate) fn new(
        plan: planner::Plan,
        robot: Robot,
        scene_name: &str,
        planner: &'static str,
        seed: u64,
    ) -> Self {
        Plan {
            unwrapped: robot.unwrapped(&plan.configurations),
            plan,
            robot,
            scene_name: scene_name.to_string(),
            planner,
            seed,
        }
    }
}

#[pymethods]
impl Plan {
    /// The configurations, (N, n) float64, unwrapped so that linear
    /// interpolation between rows is the certified motion. (0, n) when
    /// unsolved.
    #[getter]
    fn configurations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        arrays::matrix(py, &self.unwrapped, self.robot.dof())
    }

    /// Whether the query was solved.
    #[getter]
    fn solved(&self) -> bool {
        self.plan.solved()
    }

    /// Whether it was solved with every motion certified.
    #[getter]
    fn certified(&self) -> bool {
        self.plan.certified()
    }

    /// The stage that solved it (`lmp`, `backbone`, `repair`, `bridge`, `fallback`,
    /// `rrt-connect`), or None when unsolved.
    #[getter]
    fn stage(&self) -> Option<&'static str> {
        self.plan.stage().map(|s| s.name())
    }

    /// Why it was not solved, or None.
    #[getter]
    fn failure(&self) -> Option<String> {
        self.plan.failure().map(ToString::to_string)
    }

    /// The failure's kind (e.g. `time-limit`, `infeasible`), or None.
    #[getter]
    fn failure_kind(&self) -> Option<&'static str> {
        self.plan.failure().map(|f| f.kind())
    }

    /// The certificate of each motion (N − 1 of them).
    #[getter]
    fn certificates(&self) -> Vec<Certificate> {
        self.plan
            .motions
            .iter()
            .map(|m| Certificate::of(m.certificate))
            .collect()
    }

    /// The stage that made each motion.
    #[getter]
    fn motion_stages(&self) -> Vec<&'static str> {
        self.plan.motions.iter().map(|m| m.stage.name()).collect()
    }

    /// The end effector at each configuration, (N, 2).
    #[getter]
    fn end_effector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        arrays::point_matrix(py, &self.plan.end_effector)
    }

    /// The workspace path followed (the homotopy class's), (K, 2).
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        arrays::point_matrix(py, &self.plan.path)
    }

    /// Seconds spent planning.
    #[getter]
    fn time(&self) -> f64 {
        self.plan.time.as_secs_f64()
    }

    /// The planner's name.
    #[getter]
    fn planner(&self) -> &'static str {
        self.planner
    }

    /// The seed it planned with.
    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }

    /// The plan as the JSON `hgpp plan --json` prints (one line).
    fn to_json(&self) -> String {
        let mut value =
            serde_json::to_value(self.plan.json(&self.robot)).expect("a plan serializes to JSON");
        value["scene"] = self.scene_name.clone().into();
        value["seed"] = self.seed.into();
        value["planner"] = self.planner.into();
        value["policy"] = planner::Policy::AllClasses.name().into();
        value.to_string()
    }

    /// The plan as a time-parameterized trajectory a controller can run:
    /// the certified motion (linear in the unwrapped angles, at rest at
    /// each configuration) under the arm's joint speed and acceleration
    /// limits (the scene's `max_joint_velocity` and
    /// `max_joint_acceleration`), sampled every `dt` seconds and at each
    /// configuration. A dict of numpy arrays: `time` (K,), `positions`,
    /// `velocities` and `accelerations` (K, n), and `waypoints` (N,), the
    /// sample index of each configuration.
    #[pyo3(signature = (dt))]
    fn trajectory<'py>(&self, py: Python<'py>, dt: f64) -> PyResult<Bound<'py, PyDict>> {
        if !self.plan.solved() {
            return Err(crate::errors::ConfigurationError::new_err(
                "the plan is not solved: it has no trajectory",
            ));
        }
        let t = trajectory::Trajectory::along(&self.robot, &self.plan.configurations, dt)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let n = self.robot.dof();
        let out = PyDict::new(py);
        out.set_item("time", PyArray1::from_slice(py, &t.times))?;
        out.set_item("positions", arrays::matrix(py, &t.positions, n))?;
        out.set_item("velocities", arrays::matrix(py, &t.velocities, n))?;
        out.set_item("accelerations", arrays::matrix(py, &t.accelerations, n))?;
        out.set_item("waypoints", PyArray1::from_slice(py, &t.waypoints))?;
        Ok(out)
    }

    fn __len__(&self) -> usize {
        self.unwrapped.len()
    }

    fn __repr__(&self) -> String {
        match (self.plan.stage(), self.plan.failure()) {
            (Some(stage), _) => format!(
                "Plan(solved by {} ({}): {} configurations, {})",
                self.planner,
                stage.name(),
                self.unwrapped.len(),
                if self.plan.certified() {
                    "certified"
                } else {
                    "not certified"
                }
            ),
            (None, Some(f)) => format!("Plan(not solved by {}: {f})", self.planner),
            (None, None) => format!("Plan(not solved by {})", self.planner),
        }
    }
}
