//! The local motion planner (paper §II.B, Fig. 6–8).
//!
//! Given an end-effector path from the global planner, the LMP places
//! [intermediate goals](intermediate_goals) along it and solves the inverse
//! kinematics of each with the genetic algorithm of the `ga` crate. The final
//! population of one goal is the initial population of the next (the paper's
//! non-random initial population), so consecutive solutions stay close in
//! joint space. A motion whose swept region holds an obstacle vertex passed
//! through the obstacle and fails the path, as does a goal the arm cannot get
//! within twice the goal spacing of.

//!
//! The module is split by concern: this file holds the configuration;
//! [`ik`] the inverse-kinematics objective and its GA solver; [`follow`] path
//! following (intermediate goals, population reuse, the swept-region check,
//! early failure); [`motion`] joint-space motions between configurations.

mod follow;
mod ik;

pub use follow::{LmpFailure, LmpRun};
pub use ik::IkProblem;

pub(crate) use follow::{follow_path, follow_path_while, intermediate_goals};
pub(crate) use ik::solve_ik_while;
pub(crate) use validity::{continuous_valid, mean_joint_variation};

use ga::GaConfig;

use scene::{Robot, Scene};
use validity::CollisionOptions;

/// The paper's collision penalty `V_max`.
pub const PAPER_V_MAX: f64 = 1000.0;
/// The paper's goal tolerance: a goal is reached when `D_s < 0.1`.
pub const PAPER_GOAL_TOLERANCE: f64 = 0.1;
/// Default mutation rate of the base joint. The paper's best rates lie on the
/// line from (base 0.4, distal 0.9) to (0.9, 0.4) of its Fig. 10; we take the
/// point (0.5, 0.8) on it. With our default Gaussian mutation the landscape
/// is flat (`cargo xtask mutation-sweep`: 57–84% of goals reached over the
/// whole grid, 82% at this point; see docs/reproduction.md).
pub const DEFAULT_BASE_MUTATION: f64 = 0.5;
/// Default mutation rate of the distal joint (see [`DEFAULT_BASE_MUTATION`]).
pub const DEFAULT_DISTAL_MUTATION: f64 = 0.8;
/// Standard deviation (radians) of the default Gaussian mutation step.
///
/// The paper's mutation "gives the gene a new value". Read literally, as a
/// uniformly random new angle, it turns the GA into a random search at the
/// paper's best rates (0.4–0.9 per gene): on the large-obstacle query it
/// reaches 6 of 26 intermediate goals, where the paper reports 96%. A small
/// Gaussian step around the old value reaches all 26 in a tenth of the
/// generations, so it is the default; [`MutationKind::UniformReset`] keeps the
/// literal reading available. See docs/reproduction.md.
pub const DEFAULT_MUTATION_SIGMA: f64 = 0.05;

/// Which mutation operator the LMP's GA uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MutationKind {
    /// A normal step of `sigma` radians (the default, `sigma` 0.05).
    Gaussian {
        /// Standard deviation in radians.
        sigma: f64,
    },
    /// A uniformly random new angle (the paper's text read literally).
    UniformReset,
}

impl MutationKind {
    /// The GA mutation with per-gene `rates`.
    pub fn mutation(self, rates: Vec<f64>) -> ga::Mutation {
        match self {
            MutationKind::Gaussian { sigma } => {
                let n = rates.len();
                ga::Mutation::gaussian(rates, ga::Sigma::PerGene(vec![sigma; n]))
            }
            MutationKind::UniformReset => ga::Mutation::uniform_reset(rates),
        }
    }
}

impl Default for MutationKind {
    fn default() -> Self {
        MutationKind::Gaussian {
            sigma: DEFAULT_MUTATION_SIGMA,
        }
    }
}

/// Parameters of the local motion planner. [`LmpConfig::paper`] gives the
/// paper's values for a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct LmpConfig {
    /// Population size (paper: 100).
    pub population: usize,
    /// The genetic algorithm's operators, budget and target.
    pub ga: GaConfig,
    /// Distance below which the end effector has reached a goal (paper: 0.1
    /// for its 48-unit arm; the default scales with the arm).
    pub goal_tolerance: f64,
    /// Largest distance between consecutive intermediate goals (paper:
    /// (w + h) / l, 2.5 on the narrow-passage scene; the default is that
    /// times l / 48, the same on the paper's 48-unit arm and a length in any
    /// units).
    pub spacing: f64,
    /// Collision penalty factor `V_max` of the fitness (paper: 1000).
    pub v_max: f64,
    /// Fail the path when the best end-effector distance to an intermediate
    /// goal exceeds this many spacings (paper: 2).
    pub fail_factor: f64,
    /// Reuse the final population of one goal as the next goal's initial
    /// population (paper: yes). `false` is the conventional GA with a random
    /// initial population at every goal, the baseline of the paper's Fig. 11.
    pub reuse_population: bool,
    /// Reject motions whose swept region contains an obstacle vertex (paper: yes).
    pub swept_region_check: bool,
    /// The collision model (paper: thin links, no self-collision).
    pub collision: CollisionOptions,
    /// Step, in radians of the largest joint change, at which a joint-space
    /// motion is checked for collisions (0.5°).
    pub continuous_step: f64,
    /// Require the straight joint-space motion from one goal's configuration
    /// to the next to be collision-free (checked every `continuous_step`).
    /// When the GA's best fails the check, the fittest member of the
    /// population that passes it and is as close to the goal is taken
    /// instead: the c-space check the paper proposes in its conclusion. Off by
    /// default, as in the paper.
    pub continuous_motion: bool,
}

/// The length of the paper's arm (six links of 8), the unit of its length
/// parameters.
pub const PAPER_ARM_LENGTH: f64 = 48.0;

impl LmpConfig {
    /// The paper's parameters for `scene`, with mutation rates in arithmetic
    /// progression from `base` to `distal` mutation, and mutation operator `kind`.
    pub fn paper(
        scene: &Scene,
        base_mutation: f64,
        distal_mutation: f64,
        kind: MutationKind,
    ) -> Self {
        Self::paper_for(scene, scene.robot(), base_mutation, distal_mutation, kind)
    }

    /// [`paper`](Self::paper) for `robot` (its joint count and length)
    /// rather than the scene's arm.
    pub fn paper_for(
        scene: &Scene,
        robot: &Robot,
        base_mutation: f64,
        distal_mutation: f64,
        kind: MutationKind,
    ) -> Self {
        let dof = robot.dof();
        let mut ga = GaConfig::paper(ga::linear_rates(base_mutation, distal_mutation, dof));
        ga.mutation = kind.mutation(ga.mutation.rates);
        // The paper's lengths are for its 48-unit arm; they scale with the
        // arm, so a scene drawn in other units plans the same (on the paper
        // scenes the unit is 1 and these are the paper's numbers).
        let unit = robot.reach() / PAPER_ARM_LENGTH;
        LmpConfig {
            population: GaConfig::PAPER_POPULATION,
            ga,
            goal_tolerance: PAPER_GOAL_TOLERANCE * unit,
            spacing: (scene.workspace().width + scene.workspace().height) / robot.reach() * unit,
            v_max: PAPER_V_MAX,
            fail_factor: 2.0,
            reuse_population: true,
            swept_region_check: true,
            collision: CollisionOptions::default(),
            continuous_step: 0.5_f64.to_radians(),
            continuous_motion: false,
        }
    }

    /// The paper's parameters with the default mutation rates and operator.
    pub fn default_for(scene: &Scene) -> Self {
        Self::default_for_robot(scene, scene.robot())
    }

    /// [`default_for`](Self::default_for) for `robot` rather than the scene's arm.
    pub fn default_for_robot(scene: &Scene, robot: &Robot) -> Self {
        Self::paper_for(
            scene,
            robot,
            DEFAULT_BASE_MUTATION,
            DEFAULT_DISTAL_MUTATION,
            MutationKind::default(),
        )
    }
}
