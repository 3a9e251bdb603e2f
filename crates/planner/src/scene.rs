//! Scenes: the workspace, its obstacles, the robot and an optional query.
//!
//! A scene file is RON (see the README for the format). Loading validates it
//! completely; every problem is reported with the file, the line and column
//! of the offending value, and what is wrong. Serde types stay in this module:
//! the rest of the planner works on the validated [`Scene`].

use std::path::{Path, PathBuf};

use geometry::{Location, ObstacleSet, Point, Polygon, PolygonError, Workspace, polygons_overlap};
use serde::Deserialize;

use crate::angles::wrap;
use crate::source_map::{Position, SourceMap};

/// A validated scene: valid by construction. The only ways to make one are
/// [`Scene::new`] and the loaders, which share one validation: the workspace
/// is a positive rectangle no larger than [`MAX_COORDINATE`]; obstacles are
/// simple, counter-clockwise, inside the workspace and pairwise
/// interior-disjoint; the robot has at least one link, each of positive
/// finite length; the base and the query points lie in free space. The
/// planner relies on these facts (the collision check, for one, assumes the
/// base is free).
#[derive(Clone, Debug)]
pub struct Scene {
    name: String,
    workspace: Workspace,
    obstacles: ObstacleSet,
    robot: Robot,
    query: Option<Query>,
    start_config: Option<Vec<f64>>,
}

impl Scene {
    /// Human-readable name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The workspace rectangle.
    pub fn workspace(&self) -> Workspace {
        self.workspace
    }

    /// The obstacles: counter-clockwise, pairwise interior-disjoint, inside the workspace.
    pub fn obstacles(&self) -> &ObstacleSet {
        &self.obstacles
    }

    /// The manipulator, its base in free space.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The default query, if the scene has one.
    pub fn query(&self) -> Option<Query> {
        self.query
    }

    /// The joint configuration the default query starts from, when the file
    /// gives one (`start_config`); the query's start is then its end
    /// effector.
    pub fn start_config(&self) -> Option<&[f64]> {
        self.start_config.as_deref()
    }
}

/// A planar serial manipulator with revolute joints.
///
/// Build one with [`Robot::new`] (thin links, joints that turn freely, no
/// self-collision) and the `with_` methods; the fields are public for
/// reading and for the scene loader, and every planner checks them
/// ([`Robot::problems`]) before it plans.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// The fixed base (the scene's is in free space; the planner checks any other).
    pub base: Point,
    /// Link lengths from the base outwards; positive and finite (checked by
    /// the scene's validation and by the planner before each query).
    pub links: Vec<f64>,
    /// Each link's width: link k is a capsule of radius `thickness[k] / 2`
    /// around its segment. Empty means every link is thin (width 0); else
    /// one finite, non-negative width per link.
    pub thickness: Vec<f64>,
    /// Each joint's limit, in radians: joint k turns within
    /// `[-joint_limits[k], joint_limits[k]]` of its zero (the previous
    /// link's direction; for the first joint, +x), and moves between two
    /// angles the direct way, never through the far side. `f64::INFINITY`,
    /// and any limit of π or more (read as infinite by
    /// [`Robot::joint_limit`]), is a joint that turns freely, on the circle.
    /// Empty means every joint turns freely.
    pub joint_limits: Vec<f64>,
    /// Whether non-adjacent links must not touch each other.
    pub self_collision: bool,
}

impl Robot {
    /// An arm of thin links and free joints on `base`, without
    /// self-collision: the paper's model.
    pub fn new(base: Point, links: Vec<f64>) -> Robot {
        Robot {
            base,
            links,
            thickness: Vec::new(),
            joint_limits: Vec::new(),
            self_collision: false,
        }
    }

    /// The same arm with link widths `thickness` (one per link).
    pub fn with_thickness(mut self, thickness: Vec<f64>) -> Robot {
        self.thickness = thickness;
        self
    }

    /// The same arm with joint limits `limits` (one per joint; a limit of π
    /// or more, or `f64::INFINITY`, is a free joint).
    pub fn with_joint_limits(mut self, limits: Vec<f64>) -> Robot {
        self.joint_limits = limits;
        self
    }

    /// The same arm with self-collision checked (`true`) or not.
    pub fn with_self_collision(mut self, on: bool) -> Robot {
        self.self_collision = on;
        self
    }

    /// The total arm length: the radius of the reachable disc.
    pub fn reach(&self) -> f64 {
        self.links.iter().sum()
    }

    /// The same arm on another base.
    pub fn on_base(&self, base: Point) -> Robot {
        Robot {
            base,
            ..self.clone()
        }
    }

    /// Half the width of link `k` (0 for a thin link).
    #[inline]
    pub fn link_radius(&self, k: usize) -> f64 {
        self.thickness.get(k).map_or(0.0, |w| 0.5 * w)
    }

    /// The limit of joint `k` (`f64::INFINITY` for a free joint; a limit
    /// of π or more, which allows every angle, is a free joint too, however
    /// the field was filled).
    #[inline]
    pub fn joint_limit(&self, k: usize) -> f64 {
        match self.joint_limits.get(k) {
            Some(&l) if l < std::f64::consts::PI => l,
            _ => f64::INFINITY,
        }
    }

    /// Whether any joint has a limit.
    pub fn has_joint_limits(&self) -> bool {
        (0..self.joint_limits.len()).any(|k| self.joint_limit(k).is_finite())
    }

    /// Whether any link has a width.
    pub fn has_thickness(&self) -> bool {
        self.thickness.iter().any(|&w| w > 0.0)
    }

    /// What is wrong with the arm's own parameters (not its base), as
    /// `(field, message)` pairs: link lengths, widths and limits, and their
    /// counts. Empty for a valid arm.
    pub fn problems(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        let n = self.links.len();
        if n == 0 {
            out.push((
                "robot.links".into(),
                "the robot needs at least one link, the list is empty".into(),
            ));
        }
        if n > MAX_LINKS {
            out.push((
                "robot.links".into(),
                format!("the robot has {n} links; hgpp plans arms of at most {MAX_LINKS}"),
            ));
        }
        for (k, &l) in self.links.iter().enumerate().take(MAX_LINKS) {
            if !(l.is_finite() && l > 0.0) {
                out.push((
                    format!("robot.links[{k}]"),
                    format!(
                        "link {k}: the length must be positive and finite, found {}",
                        fmt_num(l)
                    ),
                ));
            } else if l > 2.0 * MAX_COORDINATE {
                out.push((
                    format!("robot.links[{k}]"),
                    format!(
                        "link {k}: the length {} is over twice the largest workspace ({MAX_COORDINATE})",
                        fmt_num(l)
                    ),
                ));
            }
        }
        for (field, len) in [
            ("thickness", self.thickness.len()),
            ("joint_limits", self.joint_limits.len()),
        ] {
            if len != 0 && len != n {
                out.push((
                    format!("robot.{field}"),
                    format!(
                        "the robot has {n} links but {len} values in {field}: give one per link"
                    ),
                ));
            }
        }
        for (k, &w) in self.thickness.iter().enumerate().take(MAX_LINKS) {
            if !(w.is_finite() && w >= 0.0) {
                out.push((
                    format!("robot.thickness[{k}]"),
                    format!(
                        "link {k}: the width must be finite and not negative, found {}",
                        fmt_num(w)
                    ),
                ));
            } else if w > 2.0 * MAX_COORDINATE {
                out.push((
                    format!("robot.thickness[{k}]"),
                    format!(
                        "link {k}: the width {} is over twice the largest workspace ({MAX_COORDINATE})",
                        fmt_num(w)
                    ),
                ));
            }
        }
        for (k, &l) in self.joint_limits.iter().enumerate().take(MAX_LINKS) {
            if l.is_nan() || l <= 0.0 {
                out.push((
                    format!("robot.joint_limits[{k}]"),
                    format!(
                        "joint {k}: the limit must be a positive angle in radians, found {}",
                        fmt_num(l)
                    ),
                ));
            }
        }
        out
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

/// One problem found in a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneProblem {
    /// Where in the file, when known (never for [`Scene::new`]).
    pub position: Option<Position>,
    /// What is wrong, naming the value (e.g. "obstacle 2, vertex 1: ...").
    pub message: String,
}

/// A scene that could not be loaded or built: the file and every problem found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}", render_problems(self.file.as_deref(), &self.problems))]
pub struct SceneError {
    /// The file (`<string>` for text given directly), or `None` for a scene
    /// built with [`Scene::new`].
    pub file: Option<PathBuf>,
    /// Problems, in file order where possible. Never empty.
    pub problems: Vec<SceneProblem>,
}

/// One line per problem: `file:line:col: message`, as compilers write them.
fn render_problems(file: Option<&Path>, problems: &[SceneProblem]) -> String {
    let mut out = String::new();
    for (k, p) in problems.iter().enumerate() {
        if k > 0 {
            out.push('\n');
        }
        let at = match (file, p.position) {
            (Some(f), Some(pos)) => format!("{}:{}:{}: ", f.display(), pos.line, pos.col),
            (Some(f), None) => format!("{}: ", f.display()),
            (None, _) => String::new(),
        };
        out.push_str(&at);
        out.push_str(&p.message);
    }
    out
}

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
    #[serde(default)]
    thickness: Option<Vec<f64>>,
    #[serde(default)]
    joint_limits: Option<Vec<f64>>,
    #[serde(default)]
    self_collision: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct QueryFile {
    /// Optional when `start_config` is given (NaN marks it absent).
    #[serde(default = "absent_point")]
    start: (f64, f64),
    goal: (f64, f64),
    #[serde(default)]
    start_config: Option<Vec<f64>>,
}

fn absent_point() -> (f64, f64) {
    (f64::NAN, f64::NAN)
}

// ---- Loading and validation --------------------------------------------------

impl Scene {
    /// Builds a scene from its parts, with the validation of the loader (see
    /// [`Scene`]); problems are reported without positions.
    pub fn new(
        name: impl Into<String>,
        workspace: Workspace,
        obstacles: Vec<Polygon>,
        robot: Robot,
        query: Option<Query>,
    ) -> Result<Scene, SceneError> {
        let parts = SceneParts {
            name: name.into(),
            width: workspace.width,
            height: workspace.height,
            obstacles: obstacles
                .into_iter()
                .map(|p| ObstacleInput {
                    vertices: p.vertices().to_vec(),
                    polygon: Ok(p),
                })
                .collect(),
            robot,
            query,
            start_config: None,
        };
        let mut problems = Vec::new();
        let scene = validate(parts, &mut |_: &str, message| {
            problems.push(SceneProblem {
                position: None,
                message,
            })
        });
        match scene {
            Some(scene) if problems.is_empty() => Ok(scene),
            _ => Err(SceneError {
                file: None,
                problems,
            }),
        }
    }

    /// Reads and validates the scene file at `path`.
    ///
    /// At most [`MAX_SCENE_BYTES`] are read: a longer file (or a device
    /// such as `/dev/zero`) is an error, not a read until memory runs out.
    pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        let text = read_input_text(path).map_err(|message| SceneError {
            file: Some(path.to_path_buf()),
            problems: vec![SceneProblem {
                position: None,
                message,
            }],
        })?;
        Scene::parse(&text, path)
    }

    /// Parses and validates scene text; `file` names it in errors.
    pub fn parse(text: &str, file: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let file = file.as_ref().to_path_buf();
        let raw: SceneFile = ron::from_str(text).map_err(|e| SceneError {
            file: Some(file.clone()),
            problems: vec![SceneProblem {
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
            problems.push(SceneProblem {
                position: map.find(path),
                message,
            });
        };
        let scene = validate(raw.into_parts(), &mut report);
        match scene {
            Some(scene) if problems.is_empty() => Ok(scene),
            _ => Err(SceneError {
                file: Some(file),
                problems,
            }),
        }
    }

    /// Checks that `p` is a valid end-effector point for this scene: inside
    /// the workspace and outside every obstacle. `what` names it in the error.
    pub fn check_free_point(&self, p: Point, what: &str) -> Result<(), String> {
        free_point_problem(
            &self.workspace,
            self.obstacles.polygons().iter().enumerate(),
            p,
        )
        .map_or(Ok(()), |m| Err(format!("{what} {m}")))
    }
}

/// A scene before validation, whether read from a file or given in code.
struct SceneParts {
    name: String,
    width: f64,
    height: f64,
    obstacles: Vec<ObstacleInput>,
    robot: Robot,
    query: Option<Query>,
    /// A start configuration, and the start point the file gave beside it.
    start_config: Option<(Vec<f64>, Option<Point>)>,
}

/// One obstacle as given: its vertices in the given order (for error
/// positions) and the polygon built from them, or why none could be.
struct ObstacleInput {
    vertices: Vec<Point>,
    polygon: Result<Polygon, PolygonError>,
}

impl SceneFile {
    fn into_parts(self) -> SceneParts {
        let pt = |(x, y): (f64, f64)| Point::new(x, y);
        SceneParts {
            name: self.name,
            width: self.workspace.width,
            height: self.workspace.height,
            obstacles: self
                .obstacles
                .into_iter()
                .map(|verts| {
                    let vertices: Vec<Point> = verts.into_iter().map(pt).collect();
                    ObstacleInput {
                        polygon: Polygon::new(vertices.clone()),
                        vertices,
                    }
                })
                .collect(),
            robot: Robot::new(pt(self.robot.base), self.robot.links)
                .with_thickness(self.robot.thickness.unwrap_or_default())
                .with_joint_limits(self.robot.joint_limits.unwrap_or_default())
                .with_self_collision(self.robot.self_collision),
            start_config: self.query.as_ref().and_then(|q| {
                let given = (!q.start.0.is_nan()).then(|| pt(q.start));
                q.start_config.clone().map(|c| (c, given))
            }),
            query: self.query.map(|q| Query {
                // Without a start point, the start configuration's end
                // effector is the start (filled in by the validation).
                start: pt(q.start),
                goal: pt(q.goal),
            }),
        }
    }
}

fn fmt_point(p: Point) -> String {
    format!("({}, {})", fmt_num(p.x), fmt_num(p.y))
}

/// A number as a person would write it: plain in the usual range, in
/// scientific notation when huge or tiny (1e300 is not 301 digits, and a
/// subnormal not 300 zeros).
fn fmt_num(x: f64) -> String {
    let a = x.abs();
    if x.is_finite() && a != 0.0 && !(1e-4..1e7).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Why `p` cannot host the base or a query point, if it cannot. Obstacles
/// come with their index in the file (invalid ones are left out).
fn free_point_problem<'p>(
    ws: &Workspace,
    obstacles: impl IntoIterator<Item = (usize, &'p Polygon)>,
    p: Point,
) -> Option<String> {
    if !p.x.is_finite() || !p.y.is_finite() {
        return Some(format!("{} is not a finite point", fmt_point(p)));
    }
    if !ws.contains(p) {
        return Some(format!(
            "{} is outside the workspace [0, {}] × [0, {}]",
            fmt_point(p),
            fmt_num(ws.width),
            fmt_num(ws.height)
        ));
    }
    if ws.on_boundary(p) {
        return Some(format!("{} lies on the workspace wall", fmt_point(p)));
    }
    obstacles.into_iter().find_map(|(k, o)| match o.locate(p) {
        Location::Inside => Some(format!("{} is inside obstacle {k}", fmt_point(p))),
        Location::Boundary => Some(format!(
            "{} lies on the boundary of obstacle {k}",
            fmt_point(p)
        )),
        Location::Outside => None,
    })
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

/// The most links a robot may have: enough for any modular arm, few enough
/// that one forward kinematics stays microseconds.
pub const MAX_LINKS: usize = 1000;

/// The longest scene name, in characters.
pub const MAX_NAME_CHARS: usize = 200;

/// Reads the text of an input file (a scene, or another RON file validated
/// the same way): at most [`MAX_SCENE_BYTES`], and UTF-8. The error says
/// why not, without the file's name (the caller names it).
pub fn read_input_text(path: &Path) -> Result<String, String> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read the file: {e}"))?;
    let mut bytes = Vec::new();
    file.take(MAX_SCENE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read the file: {e}"))?;
    if bytes.len() as u64 > MAX_SCENE_BYTES {
        return Err(format!(
            "the file is larger than {} MiB, the most an input file may be",
            MAX_SCENE_BYTES >> 20
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "the file is not UTF-8 text (byte {} is invalid)",
            e.utf8_error().valid_up_to()
        )
    })
}

/// The largest scene file [`Scene::load`] reads, in bytes (16 MiB: a
/// thousand-obstacle scene is well under 1 MiB).
pub const MAX_SCENE_BYTES: u64 = 16 << 20;

/// The largest workspace side (and so coordinate) accepted: the range for which
/// the tolerance policy of `geometry::tolerance` is sound.
pub const MAX_COORDINATE: f64 = 1e4;

/// Validates a scene; reports every problem through `report(path, msg)`.
/// Returns a scene only if the parts it is built from are valid.
fn validate(raw: SceneParts, report: &mut impl FnMut(&str, String)) -> Option<Scene> {
    let (w, h) = (raw.width, raw.height);
    let mut ok = true;
    // The name goes into terminals, SVG and JSON: no control characters
    // (they would reach the terminal raw and make the SVG ill-formed XML).
    if let Some((k, c)) = raw.name.chars().enumerate().find(|(_, c)| c.is_control()) {
        report(
            "name",
            format!(
                "the scene name has a control character, U+{:04X}, at character {k}",
                c as u32
            ),
        );
        ok = false;
    }
    if raw.name.chars().count() > MAX_NAME_CHARS {
        report(
            "name",
            format!("the scene name is longer than {MAX_NAME_CHARS} characters"),
        );
        ok = false;
    }
    let mut ws_ok = true;
    for (field, v) in [("width", w), ("height", h)] {
        if !(v.is_finite() && v > 0.0) {
            report(
                &format!("workspace.{field}"),
                format!(
                    "the workspace {field} must be positive and finite, found {}",
                    fmt_num(v)
                ),
            );
            ws_ok = false;
        } else if v > MAX_COORDINATE {
            // The geometry's tolerances are sound up to 1e4 (geometry::tolerance).
            report(
                &format!("workspace.{field}"),
                format!(
                    "the workspace {field} is {}; hgpp's geometric tolerances hold for sizes up to {MAX_COORDINATE}: rescale the scene",
                    fmt_num(v)
                ),
            );
            ws_ok = false;
        }
    }
    // An invalid workspace does not hide the file's other problems: the
    // checks that need it are skipped, the others still run.
    ok &= ws_ok;
    let ws = ws_ok.then(|| Workspace::new(w, h));

    let mut polygons = Vec::with_capacity(raw.obstacles.len());
    for (
        k,
        ObstacleInput {
            vertices: pts,
            polygon,
        },
    ) in raw.obstacles.into_iter().enumerate()
    {
        // A vertex outside the workspace is the problem to name, whatever
        // else is wrong (huge coordinates also break the polygon's area).
        let outside = ws.and_then(|ws| {
            pts.iter()
                .position(|p| p.x.is_finite() && p.y.is_finite() && !ws.contains(*p))
        });
        if let (Some(v), Some(ws)) = (outside, ws) {
            report(
                &format!("obstacles[{k}][{v}]"),
                format!(
                    "obstacle {k}, vertex {v}: {} is outside the workspace [0, {}] × [0, {}]",
                    fmt_point(pts[v]),
                    fmt_num(ws.width),
                    fmt_num(ws.height)
                ),
            );
            ok = false;
            continue;
        }
        match polygon {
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
            Ok(poly) => polygons.push((k, poly)),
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

    for (field, message) in raw.robot.problems() {
        report(&field, message);
        ok = false;
    }
    let base = raw.robot.base;
    // Obstacle checks for points are meaningful only on valid obstacles.
    let indexed = || polygons.iter().map(|(k, p)| (*k, p));
    if let Some(m) = ws.and_then(|ws| free_point_problem(&ws, indexed(), base)) {
        report("robot.base", format!("the robot base {m}"));
        ok = false;
    }
    let mut query = raw.query;
    let mut start_config = None;
    if let (Some((angles, given)), Some(q)) = (raw.start_config, query.as_mut()) {
        let robot = &raw.robot;
        if angles.len() != robot.links.len() || angles.iter().any(|a| !a.is_finite()) {
            report(
                "query.start_config",
                format!(
                    "the start configuration needs {} finite angles (one per link), found {}",
                    robot.links.len(),
                    angles.len()
                ),
            );
            ok = false;
        } else if let Some(k) =
            (0..angles.len()).find(|&k| wrap(angles[k]).abs() > robot.joint_limit(k))
        {
            report(
                "query.start_config",
                format!(
                    "the start configuration turns joint {k} to {}, beyond its limit ±{}",
                    fmt_num(angles[k]),
                    fmt_num(robot.joint_limit(k))
                ),
            );
            ok = false;
        } else if ok {
            let tip = robot.end_effector(&angles);
            match given {
                Some(p) if (p - tip).norm() > 1e-6 => {
                    report(
                        "query.start",
                        format!(
                            "the query start {} is not where the start configuration puts the end effector, {}",
                            fmt_point(p),
                            fmt_point(tip)
                        ),
                    );
                    ok = false;
                }
                _ => q.start = tip,
            }
            start_config = Some(angles);
        }
    } else if query.as_ref().is_some_and(|q| q.start.x.is_nan()) {
        report(
            "query",
            "the query needs a start point or a start configuration".into(),
        );
        ok = false;
    }
    if let Some(q) = query.as_ref().filter(|q| !q.start.x.is_nan()) {
        for (field, p) in [("start", q.start), ("goal", q.goal)] {
            if let Some(m) = ws.and_then(|ws| free_point_problem(&ws, indexed(), p)) {
                report(&format!("query.{field}"), format!("the query {field} {m}"));
                ok = false;
            }
        }
    }
    let ws = ws.filter(|_| ok)?;
    Some(Scene {
        start_config,
        name: raw.name,
        workspace: ws,
        obstacles: ObstacleSet::new(polygons.into_iter().map(|(_, p)| p).collect()),
        robot: raw.robot,
        query,
    })
}
