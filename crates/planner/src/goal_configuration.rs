//! Goals in joint space: the check of a goal configuration (as a start
//! configuration is checked), the certified planners' goal sampler that
//! gives it and only it, and hgpp's last step to it from the end of its
//! classes.

use scene::{Robot, wrap};
use validity::CollisionChecker;

use crate::certified_frame::{Chain, Search};
use crate::engine::Engine;
use crate::problem::QueryError;

impl Engine<'_> {
    /// Checks a goal configuration: the joint count, finite angles, the
    /// joint limits, no collision. Gives it wrapped into one turn per joint,
    /// as the planner uses it.
    pub(crate) fn check_goal_configuration(
        &self,
        robot: &Robot,
        goal: &[f64],
    ) -> Result<Vec<f64>, QueryError> {
        if goal.len() != robot.dof() {
            return Err(QueryError::GoalAngles {
                angles: goal.len(),
                joints: robot.dof(),
            });
        }
        if let Some(k) = goal.iter().position(|a| !a.is_finite()) {
            return Err(QueryError::GoalNotFinite { joint: k });
        }
        let goal: Vec<f64> = goal.iter().map(|&a| wrap(a)).collect();
        if let Some(k) = (0..goal.len()).find(|&k| goal[k].abs() > robot.joint_limit(k)) {
            return Err(QueryError::GoalBeyondLimit {
                joint: k,
                angle: goal[k],
                limit: robot.joint_limit(k),
            });
        }
        let checker = CollisionChecker::for_robot(self.scene, robot, self.config.lmp.collision);
        if let Some(collision) = checker.explain(&robot.joint_points(&goal)) {
            return Err(QueryError::GoalCollides(collision));
        }
        Ok(goal)
    }

    /// hgpp's end of a plan to a goal configuration: `chain` reached the
    /// goal point along the classes; it is joined to the goal configuration
    /// by the certified repair, else by the c-space search (the fallback's)
    /// grown from every configuration of the chain toward it. `None` if
    /// neither found a way.
    pub(crate) fn finish_at_goal_configuration(
        &self,
        s: &mut Search<'_, '_>,
        mut chain: Chain,
        goal: &[f64],
    ) -> Option<Chain> {
        let reached = chain.configurations.len();
        let depth = self.config.repair_depth;
        if self.connect(
            s.robot,
            s.checker,
            &mut chain,
            goal.to_vec(),
            depth,
            &mut *s.rng,
        ) {
            return Some(chain);
        }
        chain.configurations.truncate(reached);
        chain.motions.truncate(reached - 1);
        // The chain is a certified motion from the start to the goal point:
        // no proof can exist, so none is tried.
        let _ = s.proof.set(None);
        self.fallback_or_proof(s, &chain, 0)
    }
}
