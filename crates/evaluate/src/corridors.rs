//! The long-arm corridor benchmark: OMPL's planar-manipulator "corridor"
//! problem (Ryan Luna's `PlanarManipulator` demo), for arms of many links.
//!
//! A unit-length arm of `n` equal links lies straight along the floor of a
//! 1.25 × 1.25 world, its base at the left wall. Two blocks fill the world
//! but for a channel of width `gap = (1/n)(1.1π + ln n / n)` along the floor,
//! a vertical slot of the same width between them, and the top. The goal is
//! a point up in the slot, `((w + gap) · 0.95, min(4 gap, 0.5))` with
//! `w = 0.625 − gap`: the arm must bend at the slot and thread into it. The
//! slot is three to four links wide, so the longer the arm, the narrower the
//! passage in joint space.
//!
//! Two departures from OMPL, both forced by hgpp's scene model: the base
//! sits [`BASE_X`] inside the left wall (a base must lie in free space), and
//! the goal is a point, not a pose (hgpp plans to end-effector positions).
//! Self-collision is on, as in OMPL's checker.

use std::ops::Range;

use planner::{
    CollisionOptions, GppError, PlannerEntry, PlannerOptions, PlanningContext, Point, Polygon,
    Problem, Query, Robot, Scene, SceneError, Stop, Workspace,
};
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

use crate::run::Record;
use crate::trials::Trial;

/// The world's side.
pub const WORLD: f64 = 1.25;
/// How far inside the left wall the base sits.
pub const BASE_X: f64 = 1e-3;

/// The width of the channel and the slot for an arm of `links` links.
pub fn gap(links: usize) -> f64 {
    let n = links as f64;
    (1.0 / n) * (1.1 * std::f64::consts::PI + n.ln() / n)
}

/// The corridor scene for an arm of `links` equal links of total length 1,
/// with its query: from the straight arm ([`straight`]) to the goal point in
/// the slot.
pub fn corridor_scene(links: usize) -> Result<Scene, CorridorError> {
    if links < 2 {
        return Err(CorridorError::TooFewLinks(links));
    }
    let g = gap(links);
    let w = 0.5 * WORLD - g;
    let (h1, h2) = (g, WORLD - g);
    let block = |x0: f64, x1: f64| Polygon::rectangle(x0, h1, x1, h2).map_err(CorridorError::Block);
    let robot = Robot::new(Point::new(BASE_X, 0.5 * g), vec![1.0 / links as f64; links])
        .map_err(|e| CorridorError::Scene(e.into()))?;
    let start = robot.end_effector(&straight(links));
    let goal = Point::new((w + g) * 0.95, (4.0 * g).min(0.5));
    Scene::new(
        format!("corridor-{links}"),
        Workspace::new(WORLD, WORLD),
        vec![block(0.0, w)?, block(w + g, WORLD)?],
        robot,
        Some(Query { start, goal }),
    )
    .map_err(CorridorError::Scene)
}

/// The straight start configuration: every joint at 0, the arm along the
/// floor of the channel.
pub fn straight(links: usize) -> Vec<f64> {
    vec![0.0; links]
}

/// The collision model of the benchmark: thin links, self-collision on.
pub fn collision() -> CollisionOptions {
    CollisionOptions {
        link_radius: 0.0,
        self_collision: true,
    }
}

/// Plans the corridor of every arm in `links` with every planner in
/// `planners`, made with `options` (their collision model replaced by the
/// corridor's), each plan held to `time_limit`, once per seed in `seeds`.
/// One record per run, in the order arm, seed, planner, the same for any
/// number of threads; the record's trial index is the seed's, its planner
/// the planner's name.
pub fn run_corridors(
    planners: &[&'static PlannerEntry],
    options: &PlannerOptions,
    time_limit: Option<std::time::Duration>,
    links: &[usize],
    seeds: Range<u64>,
) -> Result<Vec<(usize, Record)>, CorridorError> {
    let scenes = links
        .iter()
        .map(|&n| corridor_scene(n).map(|s| (n, s)))
        .collect::<Result<Vec<_>, _>>()?;
    let mut runs = Vec::new();
    for (n, scene) in &scenes {
        for seed in seeds.clone() {
            for &entry in planners {
                runs.push((*n, scene, seed, entry));
            }
        }
    }
    runs.into_par_iter()
        .map(|(n, scene, seed, entry)| {
            let options = PlannerOptions {
                collision: Some(collision()),
                ..options.clone()
            };
            let ctx = PlanningContext::new(scene.clone()).map_err(CorridorError::Planner)?;
            let planner = (entry.make)(&ctx, scene.robot(), &options);
            let query = scene.query().expect("the corridor has a query");
            // A seed per arm and run, the same for every planner.
            let plan_seed =
                rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ ((n as u64) << 32)).random::<u64>();
            let trial = Trial {
                index: seed as usize,
                base: scene.robot().base(),
                start: query.start,
                goal: query.goal,
                plan_seed,
            };
            let problem =
                Problem::from_configuration(scene.robot().clone(), straight(n), query.goal);
            let stop = time_limit.map_or_else(Stop::never, Stop::after);
            let plan = planner.plan(&problem, &stop, plan_seed);
            Ok((n, Record::of_plan(&trial, entry.name, plan)))
        })
        .collect()
}

/// Why the benchmark could not run.
#[derive(Debug, thiserror::Error)]
pub enum CorridorError {
    /// An arm needs two links or more to bend into the slot.
    #[error("a corridor arm needs at least 2 links, not {0}")]
    TooFewLinks(usize),
    /// A block of the corridor is not a valid polygon.
    #[error("corridor block: {0}")]
    Block(#[source] planner::PolygonError),
    /// A corridor scene failed validation.
    #[error("corridor scene: {0}")]
    Scene(#[source] SceneError),
    /// The planner could not be built for the scene.
    #[error("planner: {0}")]
    Planner(#[source] GppError),
}
