//! Scene files: the RON and JSON formats (serde stays in this module),
//! reading input files within a size cap, and the one validation that
//! [`Scene::new`] and the loaders share. Every problem is reported with the
//! file, the line and column of the offending value, and what is wrong.
//!
//! JSON is the shape `json.dump` writes: points as `[x, y]`, optional
//! fields absent or `null`. It is read into the same structs as RON (the
//! JSON ones only add `null` for absent), so both run one validation.

use std::path::{Path, PathBuf};

use geometry::{ObstacleSet, Point, Polygon, PolygonError, Workspace, polygons_overlap};
use serde::Deserialize;

use crate::angles::wrap;
use crate::data::SceneData;
use crate::format::{fmt_num, fmt_point};
use crate::limits::{MAX_COORDINATE, MAX_NAME_CHARS, MAX_SCENE_BYTES, MAX_START_ANGLE};
use crate::model::{Query, Scene, free_point_problem};
use crate::robot::{Robot, RobotError, RobotProblem};
use crate::source_map::{Position, SourceMap};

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

impl From<RobotError> for SceneError {
    /// A robot's problems as a scene's, without a file or positions.
    fn from(e: RobotError) -> Self {
        SceneError {
            file: None,
            problems: e
                .problems
                .into_iter()
                .map(|p| SceneProblem {
                    position: None,
                    message: p.to_string(),
                })
                .collect(),
        }
    }
}

/// Why an input file could not be read. Its message does not name the file:
/// the caller does.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The file could not be opened or read.
    #[error("cannot read the file: {0}")]
    Io(#[source] std::io::Error),
    /// The file is larger than [`MAX_SCENE_BYTES`].
    #[error("the file is larger than {} MiB, the most an input file may be", MAX_SCENE_BYTES >> 20)]
    TooLarge,
    /// The file is not UTF-8 text.
    #[error("the file is not UTF-8 text (byte {byte} is invalid)")]
    NotUtf8 {
        /// The offset of the first invalid byte.
        byte: usize,
    },
}

/// Reads the text of an input file (a scene, or another RON file validated
/// the same way): at most [`MAX_SCENE_BYTES`], and UTF-8. A leading
/// byte-order mark (which some Windows editors write) is dropped, so that
/// the text parses and its line:column places stay those of the editor.
pub fn read_input_text(path: &Path) -> Result<String, InputError> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(InputError::Io)?;
    let mut bytes = Vec::new();
    file.take(MAX_SCENE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(InputError::Io)?;
    if bytes.len() as u64 > MAX_SCENE_BYTES {
        return Err(InputError::TooLarge);
    }
    String::from_utf8(bytes)
        .map(without_bom)
        .map_err(|e| InputError::NotUtf8 {
            byte: e.utf8_error().valid_up_to(),
        })
}

/// `text` without a leading byte-order mark (U+FEFF), if it has one.
pub fn without_bom(text: String) -> String {
    match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_owned(),
        None => text,
    }
}

/// A RON error's message in the file's own terms: ron names the Rust type
/// of the struct a field is missing from or unknown in (`SceneFile`); that
/// name means nothing to the file's author, so it is replaced by
/// `names`' reading of it (`("SceneFile", "the scene")`), or left out.
pub fn ron_message(error: &ron::Error, names: &[(&str, &str)]) -> String {
    use ron::Error as E;
    let readable = |outer: &Option<String>| {
        outer.as_deref().and_then(|o| {
            names
                .iter()
                .find(|(rust, _)| *rust == o)
                .map(|(_, text)| (*text).to_string())
        })
    };
    let (plain, outer) = match error {
        E::NoSuchStructField {
            expected,
            found,
            outer,
        } => (
            E::NoSuchStructField {
                expected,
                found: found.clone(),
                outer: None,
            },
            readable(outer),
        ),
        E::MissingStructField { field, outer } => (
            E::MissingStructField { field, outer: None },
            readable(outer),
        ),
        E::DuplicateStructField { field, outer } => (
            E::DuplicateStructField { field, outer: None },
            readable(outer),
        ),
        E::NoSuchEnumVariant {
            expected,
            found,
            outer,
        } => (
            E::NoSuchEnumVariant {
                expected,
                found: found.clone(),
                outer: None,
            },
            readable(outer),
        ),
        other => return other.to_string(),
    };
    match outer {
        Some(o) => format!("{plain} (in {o})"),
        None => plain.to_string(),
    }
}

/// The serde names of the scene file's structs, as a person reads them.
const SCENE_FILE_NAMES: &[(&str, &str)] = &[
    ("SceneFile", "the scene"),
    ("WorkspaceFile", "the workspace"),
    ("RobotFile", "the robot"),
    ("QueryFile", "the query"),
];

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
    #[serde(default)]
    max_joint_velocity: JointRates,
    #[serde(default)]
    max_joint_acceleration: JointRates,
}

/// A speed or acceleration limit: one number for every joint, or a list
/// of one per joint (absent: an empty list, the default).
#[derive(Deserialize)]
#[serde(untagged)]
enum JointRates {
    Every(f64),
    PerJoint(Vec<f64>),
}

impl Default for JointRates {
    fn default() -> Self {
        JointRates::PerJoint(Vec::new())
    }
}

impl JointRates {
    fn into_vec(self) -> Vec<f64> {
        match self {
            JointRates::Every(v) => vec![v],
            JointRates::PerJoint(v) => v,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct QueryFile {
    /// Optional when `start_config` is given (NaN marks it absent).
    #[serde(default = "absent_point")]
    start: (f64, f64),
    /// Optional when `goal_config` is given (NaN marks it absent).
    #[serde(default = "absent_point")]
    goal: (f64, f64),
    #[serde(default)]
    start_config: Option<Vec<f64>>,
    #[serde(default)]
    goal_config: Option<Vec<f64>>,
}

fn absent_point() -> (f64, f64) {
    (f64::NAN, f64::NAN)
}

// The JSON form: the same fields, each optional one also `null` (as Python's
// `None` dumps), read into the RON structs above.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonSceneFile {
    name: String,
    workspace: WorkspaceFile,
    #[serde(default)]
    obstacles: Option<Vec<Vec<JsonPoint>>>,
    robot: JsonRobotFile,
    #[serde(default)]
    query: Option<JsonQueryFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonRobotFile {
    base: JsonPoint,
    links: Vec<f64>,
    #[serde(default)]
    thickness: Option<Vec<f64>>,
    #[serde(default)]
    joint_limits: Option<Vec<f64>>,
    #[serde(default)]
    self_collision: Option<bool>,
    #[serde(default)]
    max_joint_velocity: Option<JointRates>,
    #[serde(default)]
    max_joint_acceleration: Option<JointRates>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonQueryFile {
    #[serde(default)]
    start: Option<JsonPoint>,
    #[serde(default)]
    goal: Option<JsonPoint>,
    #[serde(default)]
    start_config: Option<Vec<f64>>,
    #[serde(default)]
    goal_config: Option<Vec<f64>>,
}

/// A point `[x, y]`. Its own type so that a point of three numbers is
/// "invalid length 3, expected a point [x, y]" (a tuple's error is serde_json's
/// "trailing characters").
struct JsonPoint(f64, f64);

impl<'de> Deserialize<'de> for JsonPoint {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = JsonPoint;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a point [x, y]")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<JsonPoint, A::Error> {
                let mut xy = Vec::with_capacity(2);
                while let Some(v) = seq.next_element::<f64>()? {
                    xy.push(v);
                }
                match xy[..] {
                    [x, y] => Ok(JsonPoint(x, y)),
                    _ => Err(serde::de::Error::invalid_length(xy.len(), &self)),
                }
            }
        }
        d.deserialize_seq(Visitor)
    }
}

impl From<JsonPoint> for (f64, f64) {
    fn from(JsonPoint(x, y): JsonPoint) -> Self {
        (x, y)
    }
}

impl From<JsonSceneFile> for SceneFile {
    fn from(j: JsonSceneFile) -> Self {
        SceneFile {
            name: j.name,
            workspace: j.workspace,
            obstacles: j
                .obstacles
                .unwrap_or_default()
                .into_iter()
                .map(|o| o.into_iter().map(Into::into).collect())
                .collect(),
            robot: RobotFile {
                base: j.robot.base.into(),
                links: j.robot.links,
                thickness: j.robot.thickness,
                joint_limits: j.robot.joint_limits,
                self_collision: j.robot.self_collision.unwrap_or(false),
                max_joint_velocity: j.robot.max_joint_velocity.unwrap_or_default(),
                max_joint_acceleration: j.robot.max_joint_acceleration.unwrap_or_default(),
            },
            query: j.query.map(|q| QueryFile {
                start: q.start.map_or_else(absent_point, Into::into),
                goal: q.goal.map_or_else(absent_point, Into::into),
                start_config: q.start_config,
                goal_config: q.goal_config,
            }),
        }
    }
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
            links: robot.links().len(),
            base: robot.base(),
            robot: Ok(robot),
            query,
            start_config: None,
            goal_config: None,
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

    /// Reads and validates the scene file at `path`: JSON if its name ends
    /// in `.json` (any case), RON otherwise ([`SceneFormat::of_path`]).
    ///
    /// At most [`MAX_SCENE_BYTES`] are read: a longer file (or a device
    /// such as `/dev/zero`) is an error, not a read until memory runs out.
    pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        let text = read_input_text(path).map_err(|e| SceneError {
            file: Some(path.to_path_buf()),
            problems: vec![SceneProblem {
                position: None,
                message: e.to_string(),
            }],
        })?;
        let format = SceneFormat::of_path(path);
        let why = match format {
            SceneFormat::Json => "read as JSON: the file name ends in .json",
            SceneFormat::Ron => "read as RON: the file name does not end in .json",
        };
        Scene::parse_format(&text, path, format, why)
    }

    /// Parses and validates RON scene text; `file` names it in errors.
    pub fn parse(text: &str, file: impl AsRef<Path>) -> Result<Scene, SceneError> {
        Scene::parse_format(text, file, SceneFormat::Ron, "read as RON")
    }

    /// Parses and validates JSON scene text (the shape `json.dump` writes;
    /// see the README's "Scene format"); `file` names it in errors.
    pub fn parse_json(text: &str, file: impl AsRef<Path>) -> Result<Scene, SceneError> {
        Scene::parse_format(text, file, SceneFormat::Json, "read as JSON")
    }

    /// Parses and validates scene text in `format`; `file` names it in
    /// errors, and `why` (which format was assumed, and why) ends the
    /// message of a text that does not parse.
    pub fn parse_format(
        text: &str,
        file: impl AsRef<Path>,
        format: SceneFormat,
        why: &str,
    ) -> Result<Scene, SceneError> {
        let file = file.as_ref().to_path_buf();
        // A byte-order mark is no part of the scene (see `read_input_text`).
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let syntax_error = |position: Position, message: String| SceneError {
            file: Some(file.clone()),
            problems: vec![SceneProblem {
                position: Some(position),
                message: format!("{message} ({why})"),
            }],
        };
        let raw: SceneFile = match format {
            SceneFormat::Ron => ron::from_str(text).map_err(|e| {
                syntax_error(
                    Position {
                        line: e.span.start.line,
                        col: e.span.start.col,
                    },
                    ron_message(&e.code, SCENE_FILE_NAMES),
                )
            })?,
            SceneFormat::Json => serde_json::from_str::<JsonSceneFile>(text)
                .map_err(|e| {
                    let (position, message) = json_error(text, &e);
                    syntax_error(position, message)
                })?
                .into(),
        };
        // The problems with their fields' paths; the paths are placed in
        // the text only when there is a problem (mapping a scene of 10⁵
        // vertices takes longer than checking it).
        let mut found: Vec<(String, String)> = Vec::new();
        let mut report = |path: &str, message: String| found.push((path.to_owned(), message));
        let scene = validate(raw.into_parts(), &mut report);
        match scene {
            Some(scene) if found.is_empty() => Ok(scene),
            _ => {
                let map = SourceMap::build(text);
                let problems = found
                    .into_iter()
                    .map(|(path, message)| SceneProblem {
                        position: map.find(&path),
                        message,
                    })
                    .collect();
                Err(SceneError {
                    file: Some(file),
                    problems,
                })
            }
        }
    }
}

/// The format of a scene text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneFormat {
    /// RON, the format of the bundled scenes.
    Ron,
    /// JSON, as `json.dump` writes it.
    Json,
}

impl SceneFormat {
    /// The format a file's name says: JSON for `.json` (any case), RON
    /// for anything else.
    pub fn of_path(path: &Path) -> SceneFormat {
        match path.extension() {
            Some(e) if e.eq_ignore_ascii_case("json") => SceneFormat::Json,
            _ => SceneFormat::Ron,
        }
    }

    /// The format a nameless text (standard input) seems to be in: JSON if
    /// it starts with `{` (a RON scene starts with `(`, a comment or a
    /// struct name), RON otherwise.
    pub fn sniff(text: &str) -> SceneFormat {
        if text.trim_start().starts_with('{') {
            SceneFormat::Json
        } else {
            SceneFormat::Ron
        }
    }

    /// The format's name, as messages write it.
    pub fn name(self) -> &'static str {
        match self {
            SceneFormat::Ron => "RON",
            SceneFormat::Json => "JSON",
        }
    }
}

impl Scene {
    /// Builds a scene from plain values with exactly the validation of a
    /// scene file ([`Scene::parse`]): the same checks and messages, without
    /// positions. A start or start configuration needs a goal.
    pub fn from_data(data: SceneData) -> Result<Scene, SceneError> {
        let mut problems = Vec::new();
        let mut report = |_: &str, message| {
            problems.push(SceneProblem {
                position: None,
                message,
            })
        };
        let absent = Point::new(f64::NAN, f64::NAN);
        let has_goal = data.goal.is_some() || data.goal_config.is_some();
        let query = match (has_goal, data.start, &data.start_config) {
            // Without a start (goal) point, the start (goal) configuration's
            // end effector is the start (goal), filled in by the validation.
            (true, start, _) => Some(Query {
                start: start.unwrap_or(absent),
                goal: data.goal.unwrap_or(absent),
            }),
            (false, None, None) => None,
            (false, _, _) => {
                report("query.goal", "the query needs a goal".into());
                None
            }
        };
        let parts = SceneParts {
            name: data.name,
            width: data.workspace.0,
            height: data.workspace.1,
            obstacles: data
                .obstacles
                .into_iter()
                .map(|vertices| ObstacleInput {
                    polygon: Polygon::new(vertices.clone()),
                    vertices,
                })
                .collect(),
            base: data.base,
            links: data.links.len(),
            robot: Robot::builder(data.base, data.links)
                .thickness(data.thickness)
                .joint_limits(data.joint_limits)
                .self_collision(data.self_collision)
                .build(),
            start_config: query.and(data.start_config).map(|c| (c, data.start)),
            goal_config: query.and(data.goal_config).map(|c| (c, data.goal)),
            query,
        };
        let scene = validate(parts, &mut report);
        match scene {
            Some(scene) if problems.is_empty() => Ok(scene),
            _ => Err(SceneError {
                file: None,
                problems,
            }),
        }
    }
}

/// A JSON error's place and message. serde_json appends the place to its
/// message ("… at line 3 column 7"); the place is taken apart instead, to
/// be written as `file:line:col:` like every other problem.
fn json_error(text: &str, e: &serde_json::Error) -> (Position, String) {
    use serde_json::error::Category;
    let mut position = Position {
        line: e.line().max(1),
        col: e.column().max(1),
    };
    // A value of the wrong type is reported at its last character: point
    // at its first, as for RON and the validation's problems.
    if e.classify() == Category::Data {
        position = crate::source_map::value_start(text, position).unwrap_or(position);
    }
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let message = full.strip_suffix(&suffix).unwrap_or(&full).to_string();
    let kind = match e.classify() {
        Category::Syntax | Category::Eof => "invalid JSON: ",
        _ => "",
    };
    (position, format!("{kind}{message}"))
}

/// A scene before validation, whether read from a file or given in code.
struct SceneParts {
    name: String,
    width: f64,
    height: f64,
    obstacles: Vec<ObstacleInput>,
    /// The robot, or why its parameters are invalid.
    robot: Result<Robot, RobotError>,
    /// Its base and link count as given (checked even when the robot is not valid).
    base: Point,
    links: usize,
    query: Option<Query>,
    /// A start configuration, and the start point the file gave beside it.
    start_config: Option<(Vec<f64>, Option<Point>)>,
    /// A goal configuration, and the goal point the file gave beside it.
    goal_config: Option<(Vec<f64>, Option<Point>)>,
}

/// One obstacle as given: its vertices in the given order (for error
/// positions) and the polygon built from them, or why none could be.
struct ObstacleInput {
    vertices: Vec<Point>,
    polygon: Result<Polygon, PolygonError>,
}

impl RobotFile {
    /// The robot. An empty list of widths or limits means "none" to
    /// [`Robot::builder`], but in a file `Some([])` for an arm with links
    /// is a list of the wrong length, as any other would be.
    fn build(self) -> Result<Robot, RobotError> {
        let links = self.links.len();
        let empty: Vec<RobotProblem> = [
            ("thickness", &self.thickness),
            ("joint_limits", &self.joint_limits),
        ]
        .into_iter()
        .filter(|(_, list)| links > 0 && list.as_ref().is_some_and(Vec::is_empty))
        .map(|(field, _)| RobotProblem::WrongCount {
            field,
            links,
            values: 0,
        })
        .collect();
        let robot = Robot::builder(Point::new(self.base.0, self.base.1), self.links)
            .thickness(self.thickness.unwrap_or_default())
            .joint_limits(self.joint_limits.unwrap_or_default())
            .self_collision(self.self_collision)
            .max_joint_velocity(self.max_joint_velocity.into_vec())
            .max_joint_acceleration(self.max_joint_acceleration.into_vec())
            .build();
        if empty.is_empty() {
            return robot;
        }
        let mut problems = robot.err().map(|e| e.problems).unwrap_or_default();
        problems.extend(empty);
        Err(RobotError { problems })
    }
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
            base: pt(self.robot.base),
            links: self.robot.links.len(),
            robot: self.robot.build(),
            start_config: self.query.as_ref().and_then(|q| {
                let given = (!q.start.0.is_nan()).then(|| pt(q.start));
                q.start_config.clone().map(|c| (c, given))
            }),
            goal_config: self.query.as_ref().and_then(|q| {
                let given = (!q.goal.0.is_nan()).then(|| pt(q.goal));
                q.goal_config.clone().map(|c| (c, given))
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

/// Validates a scene; reports every problem through `report(path, msg)`.
/// Returns a scene only if the parts it is built from are valid. An invalid
/// workspace does not hide the file's other problems: the checks that need
/// it are skipped, the others still run.
fn validate(raw: SceneParts, report: &mut impl FnMut(&str, String)) -> Option<Scene> {
    let mut ok = check_name(&raw.name, report);
    let ws = check_workspace(raw.width, raw.height, report);
    ok &= ws.is_some();
    let polygons = check_obstacles(raw.obstacles, ws, &mut ok, report);
    let robot = match raw.robot {
        Ok(robot) => Some(robot),
        Err(e) => {
            for problem in e.problems {
                report(&problem.field(), problem.to_string());
            }
            ok = false;
            None
        }
    };
    // Obstacle checks for points are meaningful only on valid obstacles.
    let indexed = || polygons.iter().map(|(k, p)| (*k, p));
    if let Some(m) = ws.and_then(|ws| free_point_problem(&ws, indexed(), raw.base)) {
        report("robot.base", format!("the robot base {m}"));
        ok = false;
    }
    let mut query = raw.query;
    let mut start_config = None;
    if let (Some((angles, given)), Some(q)) = (raw.start_config, query.as_mut()) {
        match check_end_config(
            "start",
            angles,
            given,
            raw.links,
            robot.as_ref(),
            ok,
            report,
        ) {
            Some((angles, tip)) => {
                q.start = tip;
                start_config = Some(angles);
            }
            None => ok = false,
        }
    } else if query.as_ref().is_some_and(|q| q.start.x.is_nan()) {
        report(
            "query",
            "the query needs a start point or a start configuration".into(),
        );
        ok = false;
    }
    let mut goal_config = None;
    if let (Some((angles, given)), Some(q)) = (raw.goal_config, query.as_mut()) {
        match check_end_config("goal", angles, given, raw.links, robot.as_ref(), ok, report) {
            Some((angles, tip)) => {
                q.goal = tip;
                goal_config = Some(angles);
            }
            None => ok = false,
        }
    } else if query.as_ref().is_some_and(|q| q.goal.x.is_nan()) {
        report(
            "query",
            "the query needs a goal point or a goal configuration".into(),
        );
        ok = false;
    }
    if let Some(q) = query
        .as_ref()
        .filter(|q| !q.start.x.is_nan() && !q.goal.x.is_nan())
    {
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
        goal_config,
        name: raw.name,
        workspace: ws,
        obstacles: ObstacleSet::new(polygons.into_iter().map(|(_, p)| p).collect()),
        robot: robot?,
        query,
    })
}

/// The name goes into terminals, SVG and JSON: no control characters (they
/// would reach the terminal raw and make the SVG ill-formed XML), and not
/// too long. Whether it is valid.
fn check_name(name: &str, report: &mut impl FnMut(&str, String)) -> bool {
    let mut ok = true;
    if let Some((k, c)) = name.chars().enumerate().find(|(_, c)| c.is_control()) {
        report(
            "name",
            format!(
                "the scene name has a control character, U+{:04X}, at character {k}",
                c as u32
            ),
        );
        ok = false;
    }
    if name.chars().count() > MAX_NAME_CHARS {
        report(
            "name",
            format!("the scene name is longer than {MAX_NAME_CHARS} characters"),
        );
        ok = false;
    }
    ok
}

/// The workspace, if its sides are positive, finite and at most
/// [`MAX_COORDINATE`] (the geometry's tolerances are sound up to 1e4).
fn check_workspace(w: f64, h: f64, report: &mut impl FnMut(&str, String)) -> Option<Workspace> {
    let mut ok = true;
    for (field, v) in [("width", w), ("height", h)] {
        if !(v.is_finite() && v > 0.0) {
            report(
                &format!("workspace.{field}"),
                format!(
                    "the workspace {field} must be positive and finite, found {}",
                    fmt_num(v)
                ),
            );
            ok = false;
        } else if v > MAX_COORDINATE {
            report(
                &format!("workspace.{field}"),
                format!(
                    "the workspace {field} is {}; hgpp's geometric tolerances hold for sizes up to {MAX_COORDINATE}: rescale the scene",
                    fmt_num(v)
                ),
            );
            ok = false;
        }
    }
    ok.then(|| Workspace::new(w, h))
}

/// The valid obstacles with their index in the file; clears `ok` for any
/// that is invalid, outside the workspace or overlapping another.
fn check_obstacles(
    obstacles: Vec<ObstacleInput>,
    ws: Option<Workspace>,
    ok: &mut bool,
    report: &mut impl FnMut(&str, String),
) -> Vec<(usize, Polygon)> {
    let mut polygons = Vec::with_capacity(obstacles.len());
    for (k, ObstacleInput { vertices, polygon }) in obstacles.into_iter().enumerate() {
        // A vertex outside the workspace is the problem to name, whatever
        // else is wrong (huge coordinates also break the polygon's area).
        let outside = ws.and_then(|ws| {
            vertices
                .iter()
                .position(|p| p.x.is_finite() && p.y.is_finite() && !ws.contains(*p))
        });
        if let (Some(v), Some(ws)) = (outside, ws) {
            report(
                &format!("obstacles[{k}][{v}]"),
                format!(
                    "obstacle {k}, vertex {v}: {} is outside the workspace [0, {}] × [0, {}]",
                    fmt_point(vertices[v]),
                    fmt_num(ws.width),
                    fmt_num(ws.height)
                ),
            );
            *ok = false;
            continue;
        }
        match polygon {
            Err(e) => {
                let (vertex, msg) = polygon_problem(&e);
                let (path, place) = match vertex {
                    Some(v) => (
                        format!("obstacles[{k}][{v}]"),
                        format!("obstacle {k}, vertex {v}"),
                    ),
                    None => (format!("obstacles[{k}]"), format!("obstacle {k}")),
                };
                report(&path, format!("{place}: invalid polygon: {msg}"));
                *ok = false;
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
                *ok = false;
            }
        }
    }
    polygons
}

/// Checks an end configuration of the query (`end`: "start" or "goal",
/// the field `query.{end}_config`) against the robot (`links` as given;
/// the robot itself when valid) and the point given beside it. With
/// everything else valid (`ok`), gives the configuration and its end
/// effector, the query's point at that end: a point given beside it must
/// be there, up to rounding (the two name one end, and the planner starts
/// or ends at the configuration).
fn check_end_config(
    end: &str,
    angles: Vec<f64>,
    given: Option<Point>,
    links: usize,
    robot: Option<&Robot>,
    ok: bool,
    report: &mut impl FnMut(&str, String),
) -> Option<(Vec<f64>, Point)> {
    let field = format!("query.{end}_config");
    if angles.len() != links {
        report(
            &field,
            format!(
                "the {end} configuration needs {links} angles (one per link), found {}",
                angles.len()
            ),
        );
        return None;
    }
    // The same rule as `--start-config` on the command line.
    let mut angles_ok = true;
    for (k, &a) in angles.iter().enumerate() {
        let problem = if !a.is_finite() {
            format!(
                "joint {k}'s {end} angle is not finite, found {}",
                fmt_num(a)
            )
        } else if a.abs() > MAX_START_ANGLE {
            format!(
                "joint {k}'s {end} angle is {}; {end} angles are at most {} rad either way",
                fmt_num(a),
                fmt_num(MAX_START_ANGLE)
            )
        } else {
            continue;
        };
        report(&format!("{field}[{k}]"), problem);
        angles_ok = false;
    }
    if !angles_ok {
        return None;
    }
    let robot = robot?;
    if let Some(k) = (0..angles.len()).find(|&k| wrap(angles[k]).abs() > robot.joint_limit(k)) {
        report(
            &field,
            format!(
                "the {end} configuration turns joint {k} to {}, beyond its limit ±{}",
                fmt_num(angles[k]),
                fmt_num(robot.joint_limit(k))
            ),
        );
        return None;
    }
    if !ok {
        return None;
    }
    let tip = robot.end_effector(&angles);
    match given {
        Some(p) if (p - tip).norm() > 1e-6 => {
            report(
                &format!("query.{end}"),
                format!(
                    "the query {end} {} is not where the {end} configuration puts the end effector, {}",
                    fmt_point(p),
                    fmt_point(tip)
                ),
            );
            None
        }
        _ => Some((angles, tip)),
    }
}
