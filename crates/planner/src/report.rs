//! A plan as JSON (serde): the fields `hgpp plan --json` prints, so a
//! library user gets the command line's output ([`Plan::json`]). The command
//! adds only what the plan does not know: the scene's name, the seed, the
//! planner's name and the policy. Serde stays at this edge: `Plan` itself
//! holds plain values, and this view borrows them.
//!
//! The configurations are written unwrapped ([`Robot::unwrapped`]): a plan
//! keeps its angles wrapped and its motions go each free joint the shorter
//! way round, which plain linear interpolation of wrapped angles (numpy's,
//! a joint-trajectory controller's) does not; unwrapped, it does exactly.
//! Which joints are free is the robot's, so the view is built with it.

use serde::Serialize as Derive;
use serde::ser::{Serialize, Serializer};

use scene::Robot;

use crate::plan::{ClassAttempt, Motion, Plan};

/// How a motion between two configurations of the JSON is to be interpolated.
pub const INTERPOLATION: &str = "linear in joint space: each joint moves at a constant rate from one configuration's angle to the next one's (the angles are unwrapped, not wrapped to (-pi, pi], so this is the certified motion)";

#[derive(Derive)]
struct PlanView<'p> {
    solved: bool,
    stage: Option<&'static str>,
    certified: bool,
    interpolation: &'static str,
    motions: Vec<MotionView>,
    base: [f64; 2],
    start: [f64; 2],
    goal: [f64; 2],
    /// Absent (not `null`) for a point goal: that JSON is as before.
    #[serde(skip_serializing_if = "Option::is_none")]
    goal_config: Option<Vec<f64>>,
    configurations: Vec<Vec<f64>>,
    end_effector: Vec<[f64; 2]>,
    path: Vec<[f64; 2]>,
    class_index: Option<usize>,
    classes_found: usize,
    classes_tried: usize,
    attempts: Vec<AttemptView<'p>>,
    failure: Option<String>,
    failure_kind: Option<&'static str>,
    time_ms: f64,
    generations: usize,
    generations_per_goal: &'p [usize],
    evaluations: u64,
    joint_variation: &'p [f64],
    continuous_valid: bool,
}

#[derive(Derive)]
struct MotionView {
    certified: bool,
    min_clearance: f64,
    steps: usize,
    stage: &'static str,
}

#[derive(Derive)]
struct AttemptView<'p> {
    class_index: usize,
    attempt: usize,
    length: f64,
    signature: &'p str,
    goals: usize,
    goals_reached: usize,
    failure: Option<String>,
    failure_kind: Option<&'static str>,
    finished_after_ms: f64,
}

fn xy(p: geometry::Point) -> [f64; 2] {
    [p.x, p.y]
}

impl MotionView {
    fn of(m: &Motion) -> Self {
        MotionView {
            certified: m.certificate.certified,
            min_clearance: m.certificate.min_clearance,
            steps: m.certificate.steps,
            stage: m.stage.name(),
        }
    }
}

impl<'p> AttemptView<'p> {
    fn of(a: &'p ClassAttempt) -> Self {
        AttemptView {
            class_index: a.class_index,
            attempt: a.attempt,
            length: a.length,
            signature: &a.signature,
            goals: a.goals,
            goals_reached: a.goals_reached,
            failure: a.failure.as_ref().map(ToString::to_string),
            failure_kind: a.failure.as_ref().map(|f| f.kind()),
            finished_after_ms: a.finished_after.as_secs_f64() * 1e3,
        }
    }
}

/// A plan as `hgpp plan --json` writes it, for the robot that made it
/// ([`Plan::json`]).
#[derive(Clone, Copy, Debug)]
pub struct PlanJson<'p> {
    plan: &'p Plan,
    robot: &'p Robot,
}

impl Plan {
    /// The plan's JSON view (it implements `Serialize`): its configurations
    /// unwrapped for `robot`, the arm it was planned for, so that linear
    /// interpolation of consecutive ones is the certified motion.
    pub fn json<'p>(&'p self, robot: &'p Robot) -> PlanJson<'p> {
        PlanJson { plan: self, robot }
    }

    /// The fields of the JSON, with `configurations` as given.
    fn view(&self, configurations: Vec<Vec<f64>>, goal_config: Option<Vec<f64>>) -> PlanView<'_> {
        PlanView {
            solved: self.solved(),
            stage: self.stage().map(|s| s.name()),
            certified: self.certified(),
            interpolation: INTERPOLATION,
            motions: self.motions.iter().map(MotionView::of).collect(),
            base: xy(self.base),
            start: xy(self.query.start),
            goal: xy(self.query.goal),
            goal_config,
            configurations,
            end_effector: self.end_effector.iter().map(|p| xy(*p)).collect(),
            path: self.path.iter().map(|p| xy(*p)).collect(),
            class_index: self.class_index,
            classes_found: self.classes_found,
            classes_tried: self.classes_tried(),
            attempts: self.attempts.iter().map(AttemptView::of).collect(),
            failure: self.failure().map(ToString::to_string),
            failure_kind: self.failure().map(|f| f.kind()),
            time_ms: self.time.as_secs_f64() * 1e3,
            generations: self.total_generations(),
            generations_per_goal: &self.generations_per_goal,
            evaluations: self.evaluations,
            joint_variation: &self.joint_variation,
            continuous_valid: self.continuous_valid,
        }
    }
}

impl Serialize for PlanJson<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let (plan, robot) = (self.plan, self.robot);
        // The goal configuration as the plan ends in it, unwrapped like the
        // configurations (the last of them, when solved).
        let configurations = robot.unwrapped(&plan.configurations);
        let goal_config = plan.goal_configuration.as_ref().map(|g| {
            let last = configurations.last().filter(|_| plan.solved());
            last.cloned().unwrap_or_else(|| g.clone())
        });
        plan.view(configurations, goal_config).serialize(serializer)
    }
}
