//! The RRT-Connect baseline: bidirectional RRT-Connect in joint space from
//! the start configuration to IK-sampled goal configurations, with certified
//! edges and shortcutting, unguided by the workspace.

use scene::{Robot, Scene};

use crate::certified_frame::{CertifiedPlanner, Found, Search, certified_chain};
use crate::context::PlanningContext;
use crate::cspace::ik::CcdConfig;
use crate::cspace::rrt::{RrtConfig, RrtProblem, rrt_connect};
use crate::engine::{Engine, Settings};
use crate::gpp::GppConfig;
use crate::lmp::LmpConfig;
use crate::plan::Policy;
use crate::plan::{Plan, Stage};
use crate::planners::{Planner, PlannerEntry, PlannerOptions, PlannerSpecs};
use crate::problem::{Problem, QueryError, Stop};

/// RRT-Connect's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct RrtConnectConfig {
    /// The global planner's parameters (for the goal IK's arm laid along a
    /// free path, where sampling finds no goal configuration).
    pub gpp: GppConfig,
    /// The GA inverse kinematics behind CCD, and the collision options.
    pub lmp: LmpConfig,
    /// The GA start IK's mutation step.
    pub start_sigma: f64,
    /// The CCD inverse kinematics.
    pub ccd: CcdConfig,
    /// The search.
    pub rrt: RrtConfig,
}

impl RrtConnectConfig {
    /// The defaults for `robot` in `scene`'s workspace.
    pub fn for_robot(scene: &Scene, robot: &Robot) -> Self {
        let s = Settings::paper_for(scene, robot, Policy::AllClasses);
        RrtConnectConfig {
            gpp: s.gpp,
            lmp: s.lmp,
            start_sigma: s.start_sigma,
            ccd: s.ccd,
            rrt: s.rrt,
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
        if options.rrt_iterations.is_some() {
            self.rrt.max_iterations = options.rrt_iterations;
        }
        if let Some(t) = options.goal_tolerance {
            self.ccd.tolerance = self.ccd.tolerance.min(t);
            self.lmp.goal_tolerance = self.lmp.goal_tolerance.min(t);
        }
        self
    }

    /// The settings of the stages in `scene`.
    fn settings(&self, scene: &Scene) -> Settings {
        Settings {
            gpp: self.gpp,
            lmp: self.lmp.clone(),
            start_sigma: self.start_sigma,
            ccd: self.ccd,
            rrt: self.rrt.clone(),
            ..Settings::paper_for(scene, scene.robot(), Policy::AllClasses)
        }
    }
}

/// The RRT-Connect baseline on one context.
#[derive(Clone, Debug)]
pub struct RrtConnect {
    ctx: PlanningContext,
    config: RrtConnectConfig,
    /// The stages' settings, made from `config` once.
    settings: Settings,
}

/// RRT-Connect's registry entry.
pub(crate) const ENTRY: PlannerEntry = PlannerEntry {
    name: "rrt-connect",
    summary: "the baseline: bidirectional RRT-Connect in joint space with certified edges",
    specs: PlannerSpecs {
        certified: true,
        proves_infeasibility: false,
        accepts_start_configuration: true,
        accepts_goal_configuration: true,
        uses_policy: false,
        workspace_guided: false,
    },
    make: |ctx, robot, options| {
        let config = RrtConnectConfig::for_robot(ctx.scene(), robot).with_options(options);
        Box::new(RrtConnect::new(ctx.clone(), config))
    },
};

/// RRT-Connect's search, for the certified frame.
const RRT_CONNECT: CertifiedPlanner = CertifiedPlanner {
    search: rrt_connect_search,
    proves_infeasibility: false,
};

impl RrtConnect {
    /// RRT-Connect on `ctx` with `config`.
    pub fn new(ctx: PlanningContext, config: RrtConnectConfig) -> Self {
        let settings = config.settings(ctx.scene());
        RrtConnect {
            ctx,
            config,
            settings,
        }
    }

    /// Its configuration.
    pub fn config(&self) -> &RrtConnectConfig {
        &self.config
    }
}

impl Planner for RrtConnect {
    fn entry(&self) -> &'static PlannerEntry {
        &ENTRY
    }

    fn context(&self) -> &PlanningContext {
        &self.ctx
    }

    fn plan(&self, problem: &Problem, stop: &Stop, seed: u64) -> Result<Plan, QueryError> {
        let engine = Engine::new(&self.ctx, &self.settings, stop);
        engine.plan_certified_problem(problem, seed, RRT_CONNECT)
    }
}

/// One search from the start configuration (and, for a start point, further
/// start configurations) to sampled goal configurations.
fn rrt_connect_search(
    engine: &Engine<'_>,
    s: Search<'_, '_>,
    _plan: &mut Plan,
) -> Result<Found, QueryError> {
    let out = rrt_connect(
        RrtProblem {
            robot: s.robot,
            checker: s.checker,
            starts: std::slice::from_ref(s.start),
            start_certificates: &[],
            other_starts: s.other_starts,
            goal_sampler: s.sample_goal,
            config: &engine.config.rrt,
            deadline: s.deadline,
        },
        s.rng,
    );
    Ok(Found {
        chain: certified_chain(out, Stage::RrtConnect),
        stage: Stage::RrtConnect,
        path: Vec::new(),
    })
}
