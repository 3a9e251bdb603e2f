//! `hgpp plan`'s goal in joint space: `--goal-config`, else the scene's
//! `goal_config` when no `--goal` is given and the planner takes one.

use planner::{Point, Robot, Scene};

use crate::PlanArgs;

/// The goal configuration a plan must end in, and the goal point it gives
/// (its end effector; NaN while the angles do not fit the arm, which the
/// planner then refuses by name).
pub(crate) struct GoalConfig {
    pub(crate) angles: Vec<f64>,
    pub(crate) point: Point,
}

/// The plan's goal configuration, if any.
pub(crate) fn of_plan(args: &PlanArgs, scene: &Scene, robot: &Robot) -> Option<GoalConfig> {
    let angles = match (&args.goal_config, args.goal) {
        (Some(q), _) => q.0.clone(),
        (None, None) if args.planner.specs.accepts_goal_configuration => {
            scene.goal_config()?.to_vec()
        }
        _ => return None,
    };
    let point = if angles.len() == robot.dof() {
        robot.end_effector(&angles)
    } else {
        Point::new(f64::NAN, f64::NAN)
    };
    Some(GoalConfig { angles, point })
}
