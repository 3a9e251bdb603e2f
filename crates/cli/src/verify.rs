//! `hgpp verify SCENE PLAN`: an independent re-check of a path, hgpp's own
//! or another tool's, with the validity crate's [`check_path`]; and the
//! check of one configuration that `hgpp render --config` reports.
//!
//! Three inputs are read, told apart by their first character: hgpp's plan
//! JSON (an object with `configurations`), a JSON array of configurations,
//! or rows of space-separated joint values (OMPL's
//! `PathGeometric::printAsMatrix`). Exit status: 0 when every check
//! passes, 1 when one fails, 2 when the input cannot be used.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow};
use planner::validity::{PathCheck, PathEnds, PathFailure, check_path};
use planner::{Collision, CollisionChecker, CollisionOptions, Point, Robot, Scene};
use serde::Deserialize;
use serde_json::{Value, json};

use crate::Io;
use crate::input::{STDIN_NAME, is_stdin, read_stdin};

/// Exit status of `hgpp verify` when a check fails.
pub(crate) const EXIT_CHECK_FAILED: u8 = 1;
/// Exit status of `hgpp verify` when its input cannot be used.
pub(crate) const EXIT_UNUSABLE: u8 = 2;

/// `hgpp verify`'s default `--step`, in degrees.
pub(crate) const DEFAULT_STEP_DEG: &str = "0.1";
/// `hgpp verify`'s default `--tolerance`: the paper's goal tolerance.
pub(crate) const DEFAULT_TOLERANCE: f64 = planner::PAPER_GOAL_TOLERANCE;

/// How the path's configurations are to be interpolated.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum InterpolationArg {
    /// Each joint at a constant rate from one angle to the next (hgpp's
    /// JSON, OMPL's real-vector spaces, a joint-trajectory controller).
    Linear,
    /// Each free joint the shorter way round (OMPL's SO2 joints, hgpp's
    /// JSON before angles were unwrapped).
    Shorter,
}

/// Arguments of `hgpp verify`.
#[derive(clap::Args, Debug)]
pub(crate) struct VerifyArgs {
    /// Scene file: RON, or JSON if the name ends in .json; `-` reads
    /// standard input (JSON if it starts with `{`).
    pub(crate) scene: PathBuf,
    /// The path: hgpp's plan JSON, a JSON array of configurations, or
    /// OMPL's printAsMatrix text (one configuration per row); `-` reads
    /// standard input.
    pub(crate) plan: PathBuf,
    /// Start point `x,y` (default: the scene's query).
    #[arg(long, value_parser = crate::parse_point, allow_hyphen_values = true)]
    pub(crate) start: Option<Point>,
    /// Goal point `x,y` (default: the scene's query).
    #[arg(long, value_parser = crate::parse_point, allow_hyphen_values = true)]
    pub(crate) goal: Option<Point>,
    /// How far the end effector may be from the start and the goal.
    #[arg(long, default_value_t = DEFAULT_TOLERANCE, value_parser = parse_tolerance)]
    pub(crate) tolerance: f64,
    /// The sampled check's step: no joint moves more than this many degrees
    /// between samples.
    #[arg(long, default_value = DEFAULT_STEP_DEG, value_parser = parse_step)]
    pub(crate) step: f64,
    /// How consecutive configurations are interpolated (default: linear,
    /// or what an hgpp plan's `interpolation` field says).
    #[arg(long, value_enum)]
    pub(crate) interpolation: Option<InterpolationArg>,
    /// Print the result as one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

fn parse_tolerance(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(t) if t.is_finite() && t >= 0.0 => Ok(t),
        _ => Err(format!("the tolerance is a distance ≥ 0, found `{s}`")),
    }
}

fn parse_step(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(d) if d.is_finite() && d > 0.0 && d <= 90.0 => Ok(d),
        _ => Err(format!(
            "the step is a number of degrees in (0, 90], found `{s}`"
        )),
    }
}

/// Which of the three inputs a path was read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PathFormat {
    HgppPlan,
    JsonArray,
    OmplMatrix,
}

impl PathFormat {
    fn name(self) -> &'static str {
        match self {
            PathFormat::HgppPlan => "hgpp plan JSON",
            PathFormat::JsonArray => "JSON array of configurations",
            PathFormat::OmplMatrix => "rows of joint values (OMPL printAsMatrix)",
        }
    }
}

/// A path as read: its configurations, its format and, for an hgpp plan,
/// the interpolation it states.
struct PathInput {
    configurations: Vec<Vec<f64>>,
    format: PathFormat,
    stated: Option<InterpolationArg>,
}

/// The fields of an hgpp plan that verify reads (the others are ignored).
#[derive(Deserialize)]
struct PlanFile {
    configurations: Vec<Vec<f64>>,
    #[serde(default)]
    interpolation: Option<String>,
}

/// Reads a path from `text`; `name` names it in errors (`file:line:col:`).
fn parse_path(text: &str, name: &str) -> Result<PathInput> {
    let json_error = |e: serde_json::Error, how: &str| {
        anyhow!(
            "{name}:{}:{}: {} ({how})",
            e.line().max(1),
            e.column().max(1),
            json_message(&e)
        )
    };
    let head = text.trim_start().chars().next();
    match head {
        Some('{') => {
            let plan: PlanFile = serde_json::from_str(text)
                .map_err(|e| json_error(e, "read as hgpp plan JSON: it starts with `{`"))?;
            // hgpp's JSON before its angles were unwrapped said the shorter
            // way round; since, it says linear.
            let stated = plan.interpolation.as_deref().map(|s| {
                if s.contains("shorter way round") {
                    InterpolationArg::Shorter
                } else {
                    InterpolationArg::Linear
                }
            });
            Ok(PathInput {
                configurations: plan.configurations,
                format: PathFormat::HgppPlan,
                stated,
            })
        }
        Some('[') => Ok(PathInput {
            configurations: serde_json::from_str(text).map_err(|e| {
                json_error(
                    e,
                    "read as a JSON array of configurations: it starts with `[`",
                )
            })?,
            format: PathFormat::JsonArray,
            stated: None,
        }),
        _ => Ok(PathInput {
            configurations: parse_matrix(text, name)?,
            format: PathFormat::OmplMatrix,
            stated: None,
        }),
    }
}

/// serde_json's message without the " at line L column C" it appends.
fn json_message(e: &serde_json::Error) -> String {
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    full.strip_suffix(&suffix).unwrap_or(&full).to_string()
}

/// Rows of whitespace-separated numbers, one configuration per row, as
/// OMPL's `printAsMatrix` writes them; blank lines and `#` comments are
/// skipped. Rows must all have the same length.
fn parse_matrix(text: &str, name: &str) -> Result<Vec<Vec<f64>>> {
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let content = line.split('#').next().unwrap_or("");
        if content.trim().is_empty() {
            continue;
        }
        let mut row = Vec::new();
        for (start, word) in words(content) {
            let v: f64 = word.parse().map_err(|_| {
                anyhow!(
                    "{name}:{}:{}: `{word}` is not a number (read as rows of joint values, as OMPL's printAsMatrix writes them)",
                    k + 1,
                    start + 1
                )
            })?;
            row.push(v);
        }
        if let Some(first) = rows.first().filter(|f| f.len() != row.len()) {
            return Err(anyhow!(
                "{name}:{}:1: this row has {} values, the first row {} (read as rows of joint values, as OMPL's printAsMatrix writes them)",
                k + 1,
                row.len(),
                first.len()
            ));
        }
        rows.push(row);
    }
    Ok(rows)
}

/// The whitespace-separated words of `line`, with the character column
/// (from 0) where each starts.
fn words(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = None;
    for (chars, (byte, c)) in line.char_indices().enumerate() {
        match (c.is_whitespace(), start) {
            (false, None) => start = Some((chars, byte)),
            (true, Some((col, from))) => {
                out.push((col, &line[from..byte]));
                start = None;
            }
            _ => {}
        }
    }
    if let Some((col, from)) = start {
        out.push((col, &line[from..]));
    }
    out
}

/// The text of the path file, or of standard input for `-`.
fn read_path_text(path: &Path) -> Result<(String, String)> {
    if is_stdin(path) {
        let text = read_stdin().map_err(|e| anyhow!(e))?;
        return Ok((text, STDIN_NAME.to_string()));
    }
    let name = path.display().to_string();
    let text = planner::read_input_text(path).with_context(|| format!("cannot read {name}"))?;
    Ok((text, name))
}

pub(crate) fn verify(args: &VerifyArgs, io: &mut Io<'_>) -> Result<u8> {
    if is_stdin(&args.scene) && is_stdin(&args.plan) {
        writeln!(
            io.err,
            "error: the scene and the plan cannot both be read from standard input"
        )?;
        return Ok(EXIT_UNUSABLE);
    }
    let prepared = match prepare(args) {
        Ok(p) => p,
        Err(e) => {
            writeln!(io.err, "error: {e}")?;
            for cause in e.chain().skip(1) {
                writeln!(io.err, "  caused by: {cause}")?;
            }
            return Ok(EXIT_UNUSABLE);
        }
    };
    let Prepared {
        scene,
        input,
        name,
        ends,
        interpolation,
    } = prepared;
    let robot = scene.robot();
    let checker = CollisionChecker::for_robot(&scene, robot, CollisionOptions::default());
    let path = match interpolation {
        InterpolationArg::Linear => input.configurations.clone(),
        // The shorter way round is linear once the angles are unwrapped;
        // configurations that are not the arm's are left to the check.
        InterpolationArg::Shorter
            if input.configurations.iter().all(|q| q.len() == robot.dof()) =>
        {
            robot.unwrapped(&input.configurations)
        }
        InterpolationArg::Shorter => input.configurations.clone(),
    };
    let check = check_path(robot, &checker, &path, Some(ends), args.step.to_radians());
    if args.json {
        let value = verify_json(&scene, &name, &input, interpolation, ends, args, &check);
        writeln!(io.out, "{value}")?;
    } else {
        print_verify(&name, &input, interpolation, ends, args, &check, io)?;
    }
    Ok(if check.passed() { 0 } else { EXIT_CHECK_FAILED })
}

/// What `verify` checks: the scene, the path, the ends and the interpolation.
struct Prepared {
    scene: Scene,
    input: PathInput,
    name: String,
    ends: PathEnds,
    interpolation: InterpolationArg,
}

fn prepare(args: &VerifyArgs) -> Result<Prepared> {
    let scene = crate::load(&args.scene)?;
    let (text, name) = read_path_text(&args.plan)?;
    let input = parse_path(&text, &name)?;
    let (start, goal) = match (
        args.start.or(scene.query().map(|q| q.start)),
        args.goal.or(scene.query().map(|q| q.goal)),
    ) {
        (Some(s), Some(g)) => (s, g),
        _ => {
            return Err(anyhow!(
                "{} has no default query: give both --start x,y and --goal x,y",
                args.scene.display()
            ));
        }
    };
    let interpolation = args
        .interpolation
        .or(input.stated)
        .unwrap_or(InterpolationArg::Linear);
    Ok(Prepared {
        scene,
        input,
        name,
        ends: PathEnds {
            start,
            goal,
            tolerance: args.tolerance,
        },
        interpolation,
    })
}

fn interpolation_name(i: InterpolationArg) -> &'static str {
    match i {
        InterpolationArg::Linear => "linear",
        InterpolationArg::Shorter => "shorter",
    }
}

fn print_verify(
    name: &str,
    input: &PathInput,
    interpolation: InterpolationArg,
    ends: PathEnds,
    args: &VerifyArgs,
    check: &PathCheck,
    io: &mut Io<'_>,
) -> Result<()> {
    let n = input.configurations.len();
    let o = &mut io.out;
    writeln!(
        o,
        "{name}: {} configurations ({}), {} motions, interpolated {}",
        n,
        input.format.name(),
        n.saturating_sub(1),
        match interpolation {
            InterpolationArg::Linear => "linearly",
            InterpolationArg::Shorter => "each free joint the shorter way round",
        }
    )?;
    let certified = check.certificates.iter().filter(|c| c.certified).count();
    match &check.failure {
        None => {
            writeln!(
                o,
                "  configurations  all within the joint limits and collision-free"
            )?;
            writeln!(
                o,
                "  start, goal     the end effector within {} of ({}, {}) and ({}, {})",
                ends.tolerance, ends.start.x, ends.start.y, ends.goal.x, ends.goal.y
            )?;
            writeln!(
                o,
                "  motions         {certified} certified; {} samples at {}° collision-free",
                check.samples, args.step
            )?;
            writeln!(o, "verified")?;
        }
        Some(f) => {
            writeln!(
                o,
                "  {certified} motions certified and {} samples checked before the failure",
                check.samples
            )?;
            writeln!(o, "NOT VERIFIED: {f}")?;
        }
    }
    Ok(())
}

fn verify_json(
    scene: &Scene,
    name: &str,
    input: &PathInput,
    interpolation: InterpolationArg,
    ends: PathEnds,
    args: &VerifyArgs,
    check: &PathCheck,
) -> Value {
    json!({
        "verified": check.passed(),
        "scene": scene.name(),
        "plan": name,
        "format": input.format.name(),
        "interpolation": interpolation_name(interpolation),
        "configurations": input.configurations.len(),
        "motions": input.configurations.len().saturating_sub(1),
        "start": [ends.start.x, ends.start.y],
        "goal": [ends.goal.x, ends.goal.y],
        "tolerance": ends.tolerance,
        "step_deg": args.step,
        "samples": check.samples,
        "certificates": check.certificates.iter().map(|c| json!({
            "certified": c.certified,
            "min_clearance": c.min_clearance,
            "steps": c.steps,
        })).collect::<Vec<_>>(),
        "failure": check.failure.as_ref().map(failure_json),
    })
}

/// A failure as JSON: its kind, its message, and its numbers.
fn failure_json(f: &PathFailure) -> Value {
    let mut v = json!({ "message": f.to_string() });
    match f {
        PathFailure::Empty => v["kind"] = json!("empty"),
        PathFailure::Configuration { index, problem } => {
            v["kind"] = json!("configuration");
            v["configuration"] = json!(index);
            if let planner::validity::ConfigurationProblem::Collides(c) = problem {
                v["collision"] = collision_json(c);
            }
        }
        PathFailure::MissesStart { distance, .. } => {
            v["kind"] = json!("misses-start");
            v["distance"] = json!(distance);
        }
        PathFailure::MissesGoal { distance, .. } => {
            v["kind"] = json!("misses-goal");
            v["distance"] = json!(distance);
        }
        PathFailure::MotionCollides {
            motion,
            t,
            collision,
        } => {
            v["kind"] = json!("motion-collides");
            v["motion"] = json!(motion);
            v["t"] = json!(t);
            v["collision"] = collision_json(collision);
        }
        PathFailure::MotionNotCertified {
            motion,
            min_clearance,
            ..
        } => {
            v["kind"] = json!("motion-not-certified");
            v["motion"] = json!(motion);
            v["min_clearance"] = json!(min_clearance);
        }
    }
    v
}

/// A collision as JSON: the link and what it touches (all from 0).
pub(crate) fn collision_json(c: &Collision) -> Value {
    match *c {
        Collision::Wall { link } => json!({ "link": link, "wall": true }),
        Collision::Obstacle { link, obstacle } => json!({ "link": link, "obstacle": obstacle }),
        Collision::Links { first, second } => json!({ "link": first, "other_link": second }),
        Collision::Unexplained => json!({ "unexplained": true }),
    }
}

/// The links of `robot` in `config` that collide (to mark them), and a
/// line per collision (to warn), through the check `verify` makes of a
/// configuration.
pub(crate) fn configuration_collisions(
    scene: &Scene,
    robot: &Robot,
    config: &[f64],
) -> (Vec<usize>, Vec<String>) {
    let checker = CollisionChecker::for_robot(scene, robot, CollisionOptions::default());
    let points = robot.joint_points(config);
    let all = checker.explain_all(&points);
    let mut links = Vec::new();
    let mut lines = Vec::new();
    for c in &all {
        match *c {
            Collision::Wall { link } | Collision::Obstacle { link, .. } => links.push(link),
            Collision::Links { first, second } => links.extend([first, second]),
            _ => {}
        }
        lines.push(c.to_string());
    }
    if all.is_empty() && checker.collides(&points) {
        lines.push(Collision::Unexplained.to_string());
    }
    links.sort_unstable();
    links.dedup();
    (links, lines)
}
