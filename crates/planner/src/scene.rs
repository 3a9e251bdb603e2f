//! Scenes: the workspace, its obstacles, the robot and an optional query.
//!
//! A scene file is RON (see the README for the format). Loading validates it
//! completely; every problem is reported with the file, the line and column
//! of the offending value, and what is wrong. Serde types stay in this module:
//! the rest of the planner works on the validated [`Scene`].

use std::fmt;
use std::path::{Path, PathBuf};

use geometry::{ObstacleSet, Point, Polygon, PolygonError, Workspace, polygons_overlap};
use serde::Deserialize;

use crate::source_map::{Position, SourceMap};

/// A validated scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Human-readable name.
    pub name: String,
    /// The workspace rectangle.
    pub workspace: Workspace,
    /// The obstacles, counter-clockwise, pairwise interior-disjoint, inside the workspace.
    pub obstacles: ObstacleSet,
    /// The manipulator.
    pub robot: Robot,
    /// The default query, if the file gives one.
    pub query: Option<Query>,
}

/// A planar serial manipulator with revolute joints.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// The fixed base, in free space.
    pub base: Point,
    /// Link lengths from the base outwards; all positive and finite.
    pub links: Vec<f64>,
}

impl Robot {
    /// The total arm length: the radius of the reachable disc.
    pub fn reach(&self) -> f64 {
        self.links.iter().sum()
    }
}

/// An end-effector motion from `start` to `goal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Query {
    /// Where the end effector starts.
    pub start: Point,
    /// Where it must end, within the planner's tolerance.
    pub goal: Point,
}

/// One problem found in a scene file.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Where in the file, when known.
    pub position: Option<Position>,
    /// What is wrong, naming the value (e.g. "obstacle 2, vertex 1: ...").
    pub message: String,
}

/// A scene that could not be loaded: the file and every problem found.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    /// The file (or `<string>` for text given directly).
    pub file: PathBuf,
    /// Problems, in file order where possible. Never empty.
    pub problems: Vec<Problem>,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, p) in self.problems.iter().enumerate() {
            if k > 0 {
                writeln!(f)?;
            }
            match p.position {
                Some(pos) => write!(
                    f,
                    "{}:{}:{}: {}",
                    self.file.display(),
                    pos.line,
                    pos.col,
                    p.message
                )?,
                None => write!(f, "{}: {}", self.file.display(), p.message)?,
            }
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

// ---- The file format (serde) ------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    name: String,
    workspace: WorkspaceFile,
    #[serde(default)]
    obstacles: Vec<Vec<(f64, f64)>>,
    robot: RobotFile,
    #[serde(default)]
    query: Option<QueryFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WorkspaceFile {
    width: f64,
    height: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    base: (f64, f64),
    links: Vec<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct QueryFile {
    start: (f64, f64),
    goal: (f64, f64),
}

// ---- Loading and validation --------------------------------------------------

impl Scene {
    /// Reads and validates the scene file at `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| SceneError {
            file: path.to_path_buf(),
            problems: vec![Problem {
                position: None,
                message: format!("cannot read the file: {e}"),
            }],
        })?;
        Scene::parse(&text, path)
    }

    /// Parses and validates scene text; `file` names it in errors.
    pub fn parse(text: &str, file: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let file = file.as_ref().to_path_buf();
        let raw: SceneFile = ron::from_str(text).map_err(|e| SceneError {
            file: file.clone(),
            problems: vec![Problem {
                position: Some(Position {
                    line: e.span.start.line,
                    col: e.span.start.col,
                }),
                message: e.code.to_string(),
            }],
        })?;
        let map = SourceMap::build(text);
        let mut problems = Vec::new();
        let mut report = |path: &str, message: String| {
            problems.push(Problem {
                position: map.find(path),
                message,
            });
        };
        let scene = validate(raw, &mut report);
        match scene {
            Some(scene) if problems.is_empty() => Ok(scene),
            _ => Err(SceneError { file, problems }),
        }
    }

    /// Checks that `p` is a valid end-effector point for this scene: inside
    /// the workspace and outside every obstacle. `what` names it in the error.
    pub fn check_free_point(&self, p: Point, what: &str) -> Result<(), String> {
        free_point_problem(&self.workspace, self.obstacles.polygons(), p)
            .map_or(Ok(()), |m| Err(format!("{what} {m}")))
    }
}

fn fmt_point(p: Point) -> String {
    format!("({}, {})", p.x, p.y)
}

/// Why `p` cannot host the base or a query point, if it cannot.
fn free_point_problem(ws: &Workspace, obstacles: &[Polygon], p: Point) -> Option<String> {
    if !p.x.is_finite() || !p.y.is_finite() {
        return Some(format!("{} is not a finite point", fmt_point(p)));
    }
    if !ws.contains(p) {
        return Some(format!(
            "{} is outside the workspace [0, {}] × [0, {}]",
            fmt_point(p),
            ws.width,
            ws.height
        ));
    }
    if ws.on_boundary(p) {
        return Some(format!("{} lies on the workspace wall", fmt_point(p)));
    }
    obstacles
        .iter()
        .position(|o| o.contains(p))
        .map(|k| format!("{} is inside obstacle {k}", fmt_point(p)))
}

fn polygon_problem(e: &PolygonError) -> (Option<usize>, String) {
    let vertex = match e {
        PolygonError::NonFinite { vertex } | PolygonError::RepeatedVertex { vertex } => {
            Some(*vertex)
        }
        PolygonError::SelfIntersection { edge_b, .. } => Some(*edge_b),
        _ => None,
    };
    (vertex, e.to_string())
}

/// The largest workspace side (and so coordinate) accepted: the range for which
/// the tolerance policy of `geometry::tolerance` is sound.
pub const MAX_COORDINATE: f64 = 1e4;

/// Validates the raw file; reports every problem through `report(path, msg)`.
/// Returns a scene only if the parts it is built from are valid.
fn validate(raw: SceneFile, report: &mut impl FnMut(&str, String)) -> Option<Scene> {
    let (w, h) = (raw.workspace.width, raw.workspace.height);
    let mut ok = true;
    for (field, v) in [("width", w), ("height", h)] {
        if !(v.is_finite() && v > 0.0) {
            report(
                &format!("workspace.{field}"),
                format!("the workspace {field} must be positive and finite, found {v}"),
            );
            ok = false;
        } else if v > MAX_COORDINATE {
            // The geometry's tolerances are sound up to 1e4 (geometry::tolerance).
            report(
                &format!("workspace.{field}"),
                format!(
                    "the workspace {field} is {v}; hgpp's geometric tolerances hold for sizes up to {MAX_COORDINATE}: rescale the scene"
                ),
            );
            ok = false;
        }
    }
    if !ok {
        return None;
    }
    let ws = Workspace::new(w, h);

    let mut polygons = Vec::with_capacity(raw.obstacles.len());
    for (k, verts) in raw.obstacles.iter().enumerate() {
        let pts: Vec<Point> = verts.iter().map(|&(x, y)| Point::new(x, y)).collect();
        match Polygon::new(pts.clone()) {
            Err(e) => {
                let (vertex, msg) = polygon_problem(&e);
                let path = match vertex {
                    Some(v) => format!("obstacles[{k}][{v}]"),
                    None => format!("obstacles[{k}]"),
                };
                let place = match vertex {
                    Some(v) => format!("obstacle {k}, vertex {v}"),
                    None => format!("obstacle {k}"),
                };
                report(&path, format!("{place}: invalid polygon: {msg}"));
                ok = false;
            }
            Ok(poly) => {
                if let Some(v) = pts.iter().position(|p| !ws.contains(*p)) {
                    report(
                        &format!("obstacles[{k}][{v}]"),
                        format!(
                            "obstacle {k}, vertex {v}: {} is outside the workspace [0, {w}] × [0, {h}]",
                            fmt_point(pts[v])
                        ),
                    );
                    ok = false;
                }
                polygons.push((k, poly));
            }
        }
    }
    for (a, (i, p)) in polygons.iter().enumerate() {
        for (j, q) in polygons.iter().skip(a + 1) {
            if polygons_overlap(p, q) {
                report(
                    &format!("obstacles[{j}]"),
                    format!("obstacle {j} overlaps obstacle {i} (their interiors intersect)"),
                );
                ok = false;
            }
        }
    }
    let polygons: Vec<Polygon> = polygons.into_iter().map(|(_, p)| p).collect();

    if raw.robot.links.is_empty() {
        report(
            "robot.links",
            "the robot needs at least one link, the list is empty".into(),
        );
        ok = false;
    }
    for (k, &l) in raw.robot.links.iter().enumerate() {
        if !(l.is_finite() && l > 0.0) {
            report(
                &format!("robot.links[{k}]"),
                format!("link {k}: the length must be positive and finite, found {l}"),
            );
            ok = false;
        }
    }
    let base = Point::new(raw.robot.base.0, raw.robot.base.1);
    // Obstacle checks for points are meaningful only on valid obstacles.
    if let Some(m) = free_point_problem(&ws, &polygons, base) {
        report("robot.base", format!("the robot base {m}"));
        ok = false;
    }
    let query = raw.query.map(|q| Query {
        start: Point::new(q.start.0, q.start.1),
        goal: Point::new(q.goal.0, q.goal.1),
    });
    if let Some(q) = &query {
        for (field, p) in [("start", q.start), ("goal", q.goal)] {
            if let Some(m) = free_point_problem(&ws, &polygons, p) {
                report(&format!("query.{field}"), format!("the query {field} {m}"));
                ok = false;
            }
        }
    }
    ok.then(|| Scene {
        name: raw.name,
        workspace: ws,
        obstacles: ObstacleSet::new(polygons),
        robot: Robot {
            base,
            links: raw.robot.links,
        },
        query,
    })
}
