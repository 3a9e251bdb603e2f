//! What every planner of one scene shares (OMPL's SpaceInformation): the
//! scene, its global planner and the shared class searches, owned and
//! reference-counted, so that a planner holding it is `'static` and a
//! service or a Python object can keep one.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::Instant;

use geometry::Point;
use scene::{Query, Robot, Scene};

use crate::gpp::{GlobalPlanner, GppConfig, GppError, PathClass};
use crate::problem::QueryError;

/// The scene, its global planner (decomposition, graph, cuts: built once)
/// and, with [`PlanningContext::share_classes`], the first classes of given
/// queries, searched once for every arm. Cloning is cheap: the parts are
/// shared.
#[derive(Clone, Debug)]
pub struct PlanningContext {
    scene: Arc<Scene>,
    gpp: Arc<GlobalPlanner>,
    class_cache: Option<Arc<ClassCache>>,
}

/// The first classes of given (start, goal) pairs, searched once, before
/// any plan, with the cutoff of the longest arm that will ask: an arm takes
/// those within its own cutoff, which are the first ones its own search
/// would find (the search is shortest first). A pair whose search failed
/// or stopped at a cap before it had enough classes is not kept: arms
/// search it on their own, as they do any pair not given. Read-only once
/// made, so no plan depends on which thread asked first.
#[derive(Debug)]
struct ClassCache {
    arm_length: f64,
    gpp: GppConfig,
    classes: HashMap<[u64; 4], Vec<PathClass>>,
}

/// How many classes the cache keeps per (start, goal): as many as hgpp's
/// planner asks of one stream.
const CACHED_CLASSES: usize = 4;

fn pair_key(start: Point, goal: Point) -> [u64; 4] {
    [start.x, start.y, goal.x, goal.y].map(f64::to_bits)
}

impl PlanningContext {
    /// Builds the global planner of `scene`.
    pub fn new(scene: impl Into<Arc<Scene>>) -> Result<Self, GppError> {
        Self::new_within(scene, None)
    }

    /// [`new`](Self::new), giving up with [`GppError::TimeLimit`] once
    /// `deadline` has passed: for a command whose time limit covers building
    /// the global planner too.
    pub fn new_within(
        scene: impl Into<Arc<Scene>>,
        deadline: Option<Instant>,
    ) -> Result<Self, GppError> {
        let scene = scene.into();
        Ok(PlanningContext {
            gpp: Arc::new(GlobalPlanner::new_within(&scene, deadline)?),
            scene,
            class_cache: None,
        })
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The global planner.
    pub fn global(&self) -> &GlobalPlanner {
        &self.gpp
    }

    /// Whether `other` shares this context's global planner (a clone does).
    pub fn shares_global_planner(&self, other: &PlanningContext) -> bool {
        Arc::ptr_eq(&self.gpp, &other.gpp)
    }

    /// Shares the class searches of `pairs` (start, goal) among every plan
    /// made with this context (and its clones made afterwards): each runs
    /// now, once, with the cutoff of an arm of length `longest_arm` and the
    /// global planner configuration `gpp`, and each arm takes the classes
    /// within its own cutoff; they are the classes its own search would find
    /// first, so plans are the same as without. For evaluating many arms on
    /// the same queries (the assembly search): give each query's (start,
    /// goal), and (base, start) and (base, goal), which the long-arm inverse
    /// kinematics asks for. Arms longer than `longest_arm`, other pairs and
    /// other GPP configurations search on their own.
    pub fn share_classes(&mut self, gpp: &GppConfig, longest_arm: f64, pairs: &[(Point, Point)]) {
        self.share_classes_within(gpp, longest_arm, pairs, None, &mut |_| {});
    }

    /// [`Self::share_classes`], given up (sharing nothing, `false`) once
    /// `deadline` has passed, with `progress` told how many pairs are done
    /// after each. A search that finishes shares the same classes whatever
    /// the deadline: the deadline only ends the whole, never cuts one
    /// search short into the cache.
    pub fn share_classes_within(
        &mut self,
        gpp: &GppConfig,
        longest_arm: f64,
        pairs: &[(Point, Point)],
        deadline: Option<Instant>,
        progress: &mut dyn FnMut(usize),
    ) -> bool {
        let mut classes = HashMap::new();
        for (k, &(start, goal)) in pairs.iter().enumerate() {
            progress(k);
            if deadline.is_some_and(|d| Instant::now() > d) {
                return false;
            }
            let Ok(mut stream) = self
                .gpp
                .class_stream(start, goal, longest_arm, gpp, deadline)
            else {
                continue;
            };
            let found: Vec<PathClass> = stream.by_ref().take(CACHED_CLASSES).collect();
            if deadline.is_some_and(|d| Instant::now() > d) {
                // Possibly cut by the deadline: not what the search finds.
                return false;
            }
            // Cut short by a cap: a shorter arm's own search might find more.
            let complete = found.len() == CACHED_CLASSES || stream.stopped_by().is_none();
            if complete {
                classes.insert(pair_key(start, goal), found);
            }
        }
        progress(pairs.len());
        self.class_cache = Some(Arc::new(ClassCache {
            arm_length: longest_arm,
            gpp: *gpp,
            classes,
        }));
        true
    }

    /// The first classes from `start` to `goal` for an arm of length
    /// `arm_length` under `gpp`, from the shared cache when it holds them
    /// for this arm and configuration, else `None` (search on your own).
    pub(crate) fn cached_classes(
        &self,
        gpp: &GppConfig,
        start: Point,
        goal: Point,
        arm_length: f64,
    ) -> Option<Vec<PathClass>> {
        let cache = self.class_cache.as_ref()?;
        if arm_length > cache.arm_length || cache.gpp != *gpp {
            return None;
        }
        let all = cache.classes.get(&pair_key(start, goal))?;
        let cutoff = gpp.cutoff_factor * arm_length;
        Some(all.iter().filter(|c| c.length <= cutoff).cloned().collect())
    }

    /// Checks a query for `robot` before planning: its base, start and goal
    /// free, the start and goal within its reach plus `tolerance` (how
    /// close the planner's inverse kinematics must come to a point: the
    /// arm stretched toward a point just beyond its reach ends within it).
    pub fn check_query(
        &self,
        robot: &Robot,
        query: &Query,
        tolerance: f64,
    ) -> Result<(), QueryError> {
        let ck = |p: Point, what: &'static str| {
            self.scene
                .check_free_point(p)
                .map_err(|problem| QueryError::NotFree { what, problem })
        };
        ck(robot.base(), "base")?;
        for (p, what) in [(query.start, "start"), (query.goal, "goal")] {
            ck(p, what)?;
            let distance = (p - robot.base()).norm();
            // A relative slack of 1e-9 for rounding: the tip of a straight
            // arm lies at the reach, computed two ways.
            if distance > (robot.reach() + tolerance) * (1.0 + 1e-9) {
                return Err(QueryError::OutOfReach {
                    what,
                    distance,
                    reach: robot.reach(),
                    tolerance,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Scene {
        Scene::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/narrow-passage.ron"
        ))
        .unwrap()
    }

    #[test]
    fn shared_classes_are_the_first_classes_each_arm_would_find_itself() {
        let s = scene();
        let q = s.query().unwrap();
        let gpp = GppConfig::default();
        let mut shared = PlanningContext::new(s).unwrap();
        shared.share_classes(&gpp, 60.0, &[(q.start, q.goal)]);
        for reach in [30.0, 40.0, 48.0, 60.0] {
            let cached = shared.cached_classes(&gpp, q.start, q.goal, reach).unwrap();
            let own: Vec<PathClass> = shared
                .gpp
                .class_stream(q.start, q.goal, reach, &gpp, None)
                .unwrap()
                .take(cached.len())
                .collect();
            assert_eq!(cached, own, "reach {reach}");
            assert!(cached.iter().all(|c| c.length <= 2.5 * reach));
        }
        // A longer arm than the cache serves, and a pair not given, search
        // on their own.
        assert!(shared.cached_classes(&gpp, q.start, q.goal, 61.0).is_none());
        assert!(shared.cached_classes(&gpp, q.goal, q.start, 48.0).is_none());
        // Clones share the cache and the global planner.
        let other = shared.clone();
        assert!(other.shares_global_planner(&shared));
        assert!(Arc::ptr_eq(
            other.class_cache.as_ref().unwrap(),
            shared.class_cache.as_ref().unwrap()
        ));
    }
}
