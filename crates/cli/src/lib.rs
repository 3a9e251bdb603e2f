//! The `hgpp` command line: check, draw and plan scenes for redundant planar arms.
//!
//! A thin layer over the `planner` crate (and `drawing` for its pictures,
//! `evaluate` for the assembly search): argument parsing (clap), file I/O and
//! error reporting. It lives in a library so that the end-to-end tests can
//! drive the exact code path of the binary in process ([`run`]); `main.rs`
//! only forwards the process's arguments and streams. Every failure prints the
//! anyhow context chain and yields status 1; usage errors yield clap's 2.

use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use planner::Point;
use planner::Scene;

mod assemble;
mod commands;
mod goal_config;
mod input;
mod streams;
mod trajectory;
mod verify;
use commands::{graph, plan};

#[derive(Parser, Debug)]
#[command(
    name = "hgpp",
    version,
    about = "Hierarchical genetic path planner for redundant planar arms",
    after_help = EXIT_STATUS_HELP
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

// One command is parsed per run: the size of its largest variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand, Debug)]
enum Command {
    /// Validate scene files and print a summary of each.
    Check {
        /// Scene files: RON, or JSON if the name ends in .json; `-` reads
        /// standard input (JSON if it starts with `{`).
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
    },
    /// Draw a scene as SVG, optionally with the arm in a configuration.
    Render {
        /// Scene file: RON, or JSON if the name ends in .json; `-` reads
        /// standard input (JSON if it starts with `{`).
        scene: PathBuf,
        /// Output SVG file.
        #[arg(short, long)]
        output: PathBuf,
        /// Relative joint angles in radians, comma-separated: θ1 from +x, θk from link k-1.
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        config: Option<Vec<f64>>,
    },
    /// Draw the global planner's Fig. 1 (free links, visibility graph, class
    /// paths) or print it as JSON.
    Graph {
        /// Scene file: RON, or JSON if the name ends in .json; `-` reads
        /// standard input (JSON if it starts with `{`).
        scene: PathBuf,
        /// Start point `x,y` (default: the scene's query).
        #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
        start: Option<Point>,
        /// Goal point `x,y` (default: the scene's query).
        #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
        goal: Option<Point>,
        /// Output SVG file.
        #[arg(short, long, required_unless_present = "json")]
        output: Option<PathBuf>,
        /// Print free links, nodes, edges and class paths as one JSON object.
        #[arg(long)]
        json: bool,
        /// Path length cutoff in arm lengths, in (0, 6].
        #[arg(long, default_value_t = 2.5, value_parser = parse_cutoff, allow_hyphen_values = true)]
        cutoff: f64,
        /// Path enumeration: best-first (exact per class) or depth-first (the paper's).
        #[arg(long, value_enum, default_value_t = SearchArg::BestFirst)]
        search: SearchArg,
        /// Find and show at most this many classes, shortest first.
        #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=100_000))]
        classes: u32,
        /// Give up after this many seconds (a positive number): loading,
        /// the decomposition, the visibility graph and the class search
        /// count against it.
        #[arg(long, value_parser = parse_seconds, allow_hyphen_values = true)]
        time_limit: Option<std::time::Duration>,
    },
    /// Plan the scene's query (or the one given) and report, draw or animate it.
    Plan(PlanArgs),
    /// Re-check a path, hgpp's or another tool's: every configuration, the
    /// start and goal, and every motion (certified and sampled). Exit 0 if
    /// all pass, 1 if a check fails, 2 if the input cannot be used.
    Verify(verify::VerifyArgs),
    /// Rank the assemblies of a module catalogue for a task: the Pareto
    /// front of (success, cost), written to a folder; resumable, shardable.
    Assemble {
        /// Task file (RON): a scene, queries, the required success.
        task: PathBuf,
        /// Module catalogue (RON).
        #[arg(long)]
        catalogue: PathBuf,
        /// Seed of every plan.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Worker threads (default: one per core). The result does not depend on it.
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..=1024))]
        threads: Option<u16>,
        /// Evaluate shard i of n (1 ≤ i ≤ n): a deterministic 1/n of the assemblies.
        #[arg(long, value_parser = assemble::parse_shard, default_value = "1/1")]
        shard: evaluate::assembly::Shard,
        /// Output folder (created; an interrupted run in it resumes).
        #[arg(long, default_value = "assembly-out")]
        out: PathBuf,
        /// Print summary.json.
        #[arg(long)]
        json: bool,
        /// Give up preparing the task after this many seconds (building the
        /// global planner, drawing the random queries, the class searches;
        /// default 600). The task's time_limit bounds each plan.
        #[arg(long, value_parser = parse_seconds, allow_hyphen_values = true)]
        prepare_time_limit: Option<std::time::Duration>,
    },
    /// Merge the output folders of the shards of one `assemble` run into
    /// the unsharded result.
    MergeAssemblies {
        /// Shard output folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Print summary.json.
        #[arg(long)]
        json: bool,
    },
}

/// Arguments of `hgpp plan`.
#[derive(clap::Args, Debug)]
pub(crate) struct PlanArgs {
    /// Scene file: RON, or JSON if the name ends in .json; `-` reads
    /// standard input (JSON if it starts with `{`).
    pub(crate) scene: PathBuf,
    /// Robot base `x,y` (default: the scene's).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub(crate) base: Option<Point>,
    /// Start point `x,y` (default: the scene's query).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub(crate) start: Option<Point>,
    /// Goal point `x,y` (default: the scene's query).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub(crate) goal: Option<Point>,
    /// End in this joint configuration `θ1,…,θn` (radians) instead of at a
    /// goal point (not with `--goal`, nor with `--planner paper`); default:
    /// the scene's `goal_config`, when no `--goal` is given.
    #[arg(long, value_parser = parse_angles, allow_hyphen_values = true, conflicts_with = "goal")]
    pub(crate) goal_config: Option<Angles>,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Which planner: hgpp (certified, GPP-guided, with repair, bridges and
    /// a c-space fallback), paper (the paper's GA pipeline, faithfully) or
    /// rrt-connect (the joint-space baseline).
    #[arg(
        long,
        default_value = "hgpp",
        value_parser = clap::builder::TypedValueParser::try_map(
            clap::builder::PossibleValuesParser::new(planner::registry().iter().map(|e| e.name)),
            |name: String| planner::parse_planner_name(&name),
        )
    )]
    pub(crate) planner: &'static planner::PlannerEntry,
    /// Start from this joint configuration `θ1,…,θn` (radians) instead of a
    /// start point (not with `--planner paper`).
    #[arg(long, value_parser = parse_angles, allow_hyphen_values = true, conflicts_with = "start")]
    pub(crate) start_config: Option<Angles>,
    /// Cap the c-space search (RRT-Connect; hgpp's fallback) at this many
    /// iterations (default: no cap, the search runs until the time limit).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=100_000_000))]
    pub(crate) iterations: Option<u32>,
    /// Which homotopy classes to try (default: all); only the paper's
    /// planner reads it, so it is an error with another.
    #[arg(long, value_enum)]
    pub(crate) policy: Option<PolicyArg>,
    /// Draw the plan (Fig. 8 style) into this SVG file.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Write a self-contained page that plays the certified motion.
    #[arg(long)]
    pub(crate) html: Option<PathBuf>,
    /// The animation's joint speed in rad/s: the fastest joint of each
    /// motion turns at it (default 1).
    #[arg(long, requires = "html", value_parser = trajectory::parse_speed, allow_hyphen_values = true)]
    pub(crate) speed: Option<f64>,
    /// Write the plan as a trajectory sampled every DT seconds, under the
    /// scene robot's joint speed and acceleration limits (to stdout unless
    /// --trajectory-out gives a file).
    #[arg(long, value_name = "DT", value_parser = trajectory::parse_period, allow_hyphen_values = true)]
    pub(crate) trajectory: Option<f64>,
    /// The trajectory's format: csv (time, positions, velocities,
    /// accelerations) or ros-json (a trajectory_msgs/JointTrajectory).
    #[arg(long, value_enum, requires = "trajectory", default_value_t = trajectory::TrajectoryFormat::Csv)]
    pub(crate) trajectory_format: trajectory::TrajectoryFormat,
    /// Write the trajectory to this file instead of stdout.
    #[arg(long, value_name = "FILE", requires = "trajectory")]
    pub(crate) trajectory_out: Option<PathBuf>,
    /// Print exactly one JSON object with the plan.
    #[arg(long)]
    pub(crate) json: bool,
    /// Draw every k-th configuration in the SVG.
    #[arg(long, default_value_t = 3)]
    pub(crate) every: usize,
    /// Random initial population at every goal (the conventional GA) instead of reuse.
    #[arg(long)]
    pub(crate) random_population: bool,
    /// Mutation operator: gaussian (default) or reset (the paper's text read literally).
    #[arg(long, value_enum, default_value_t = MutationArg::Gaussian)]
    pub(crate) mutation: MutationArg,
    /// Attempts per homotopy class, each from another start configuration
    /// (the paper: 1).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100))]
    pub(crate) class_attempts: u32,
    /// Require every motion between consecutive configurations to be
    /// collision-free in joint space (beyond the paper's swept-region check).
    #[arg(long)]
    pub(crate) continuous: bool,
    /// Try at most this many homotopy classes.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub(crate) max_classes: Option<u32>,
    /// Stop after this many seconds (a positive number; the limit OMPL's
    /// tools give by default): loading the scene and building the global
    /// planner count against it, and the c-space search runs until it
    /// unless `--iterations` caps it.
    #[arg(
        long,
        default_value = DEFAULT_PLAN_TIME_LIMIT,
        value_parser = parse_seconds,
        allow_hyphen_values = true
    )]
    pub(crate) time_limit: std::time::Duration,
    /// Mutation rates of the base and distal joints, `base,distal`.
    #[arg(long, value_parser = parse_rates)]
    pub(crate) rates: Option<(f64, f64)>,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PolicyArg {
    /// Try every homotopy class, shortest first (the paper's planner).
    All,
    /// Try only the shortest class (the planner of the paper's reference [1]).
    Shortest,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SearchArg {
    BestFirst,
    DepthFirst,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum MutationArg {
    Gaussian,
    Reset,
}

fn parse_rates(s: &str) -> std::result::Result<(f64, f64), String> {
    let p = parse_point(s).map_err(|_| format!("expected `base,distal` rates, found `{s}`"))?;
    for r in [p.x, p.y] {
        if !(0.0..=1.0).contains(&r) {
            return Err(format!(
                "mutation rates lie in [0, 1], found {}",
                planner::scene::fmt_num(r)
            ));
        }
    }
    Ok((p.x, p.y))
}

fn parse_seconds(s: &str) -> std::result::Result<std::time::Duration, String> {
    let t: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number of seconds"))?;
    if !(t.is_finite() && t > 0.0) {
        return Err(format!(
            "the time limit must be a positive number of seconds, found `{s}`"
        ));
    }
    std::time::Duration::try_from_secs_f64(t)
        .ok()
        .filter(|d| d.as_secs() <= 1_000_000)
        .ok_or_else(|| format!("the time limit of `{s}` seconds is out of range (at most 1e6)"))
}

/// The GPP's path-length cutoff in arm lengths: a number in (0, 6]. Above
/// 6 the class search explodes on cluttered scenes; the paper uses 2.5.
fn parse_cutoff(s: &str) -> std::result::Result<f64, String> {
    let c: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number of arm lengths"))?;
    if !(c.is_finite() && c > 0.0 && c <= 6.0) {
        return Err(format!(
            "the cutoff must lie in (0, 6] arm lengths, found `{s}`"
        ));
    }
    Ok(c)
}

/// Joint angles given on the command line, in radians.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Angles(pub(crate) Vec<f64>);

/// Joint angles `θ1,…,θn`: finite, and at most [`planner::scene::MAX_START_ANGLE`]
/// either way, the rule of a scene's `start_config` too.
fn parse_angles(s: &str) -> std::result::Result<Angles, String> {
    s.split(',')
        .enumerate()
        .map(|(k, v)| {
            let v = v.trim();
            let a = v
                .parse::<f64>()
                .ok()
                .filter(|f| f.is_finite())
                .ok_or_else(|| format!("angle {k}, `{v}`, is not a finite angle"))?;
            if a.abs() > planner::scene::MAX_START_ANGLE {
                return Err(format!(
                    "angle {k} is {}; start angles are at most {} rad either way",
                    planner::scene::fmt_num(a),
                    planner::scene::fmt_num(planner::scene::MAX_START_ANGLE)
                ));
            }
            Ok(a)
        })
        .collect::<std::result::Result<Vec<f64>, String>>()
        .map(Angles)
}

fn parse_point(s: &str) -> std::result::Result<Point, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y] = parts.as_slice() else {
        return Err(format!("expected `x,y`, found `{s}`"));
    };
    let parse = |v: &str| {
        v.parse::<f64>()
            .ok()
            .filter(|f| f.is_finite())
            .ok_or_else(|| format!("`{v}` is not a finite number"))
    };
    Ok(Point::new(parse(x)?, parse(y)?))
}

/// Runs `hgpp` with `args` (the first is the program name), writing normal
/// output to `out` and diagnostics to `err`. Returns the exit status.
pub fn run<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let started = std::time::Instant::now();
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let text = e.render().to_string();
            let _ = if e.use_stderr() {
                write!(err, "{text}")
            } else {
                write!(out, "{text}")
            };
            return u8::try_from(e.exit_code()).unwrap_or(2);
        }
    };
    // Every error of the normal output names it (`hgpp plan --json >
    // /dev/full`): "cannot write standard output: No space left on device".
    let mut out = streams::Named::new(out, "standard output");
    let mut ctx = Io {
        out: &mut out,
        err,
        started,
    };
    let plan_problem = match &cli.command {
        Command::Plan(args) => trajectory::usage_problem(args),
        _ => None,
    };
    if let Some(clash) = output_clash(&cli.command).or(plan_problem) {
        let _ = writeln!(ctx.err, "error: {clash}");
        return 2;
    }
    // What is still buffered is written before the status is final: a
    // failure to write it is an error like any other.
    let result = dispatch(cli, &mut ctx).and_then(|status| {
        ctx.out.flush()?;
        Ok(status)
    });
    match result {
        Ok(status) => status,
        // The reader went away (`hgpp plan ... | head`): stop quietly, as
        // command-line tools do.
        Err(e)
            if e.chain().any(|c| {
                c.downcast_ref::<std::io::Error>()
                    .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            }) =>
        {
            0
        }
        Err(e) => {
            let _ = writeln!(ctx.err, "error: {e}");
            for cause in e.chain().skip(1) {
                let _ = writeln!(ctx.err, "  caused by: {cause}");
            }
            1
        }
    }
}

/// The output streams of one invocation.
pub(crate) struct Io<'a> {
    pub(crate) out: &'a mut dyn Write,
    pub(crate) err: &'a mut dyn Write,
    /// When the command started (before its arguments were parsed).
    pub(crate) started: std::time::Instant,
}

impl Io<'_> {
    /// The instant by which a command given `--time-limit limit` must end
    /// its work: counted from the command's start, less a reserve for
    /// writing the output and exiting (3% of the limit, at most 20 ms), so
    /// that the whole command keeps to the limit.
    pub(crate) fn work_deadline(&self, limit: std::time::Duration) -> std::time::Instant {
        let reserve = limit
            .mul_f64(0.03)
            .min(std::time::Duration::from_millis(20));
        self.started + limit.saturating_sub(reserve)
    }
}

/// `hgpp plan`'s default `--time-limit`, in seconds: what OMPL's tools
/// typically give a query.
pub const DEFAULT_PLAN_TIME_LIMIT: &str = "10";

/// The exit statuses, as `hgpp --help` lists them.
const EXIT_STATUS_HELP: &str = "Exit status:
  0  success
  1  an error: a bad scene or query, a file that cannot be read or written
  2  a usage error: bad arguments or options that do not go together
  3  `hgpp plan` ran but found no motion
`hgpp verify`: 0 the plan passes every check, 1 a check fails, 2 its input cannot be used";

/// Exit status of `hgpp plan` when planning ran but found no motion.
pub const EXIT_NOT_SOLVED: u8 = 3;

/// Whether an output would overwrite the scene or another output of the same
/// command (`render x.ron -o x.ron`, `plan --svg f --html f`): a usage error.
fn output_clash(command: &Command) -> Option<String> {
    let (scene, outputs): (&Path, Vec<(&str, &Path)>) = match command {
        Command::Render { scene, output, .. } => (scene, vec![("--output", output.as_path())]),
        Command::Graph { scene, output, .. } => (
            scene,
            output.iter().map(|o| ("--output", o.as_path())).collect(),
        ),
        Command::Plan(args) => (
            &args.scene,
            [
                ("--svg", &args.svg),
                ("--html", &args.html),
                ("--trajectory-out", &args.trajectory_out),
            ]
            .into_iter()
            .filter_map(|(flag, p)| p.as_deref().map(|p| (flag, p)))
            .collect(),
        ),
        Command::Check { .. }
        | Command::Verify(_)
        | Command::Assemble { .. }
        | Command::MergeAssemblies { .. } => {
            return None;
        }
    };
    let same = same_file;
    for (k, (flag, out)) in outputs.iter().enumerate() {
        if same(out, scene) {
            return Some(format!(
                "{flag} {} is the scene file itself: writing it would destroy the scene",
                out.display()
            ));
        }
        if let Some((other, _)) = outputs[..k].iter().find(|(_, o)| same(o, out)) {
            return Some(format!(
                "{other} and {flag} name the same file, {}: one would overwrite the other",
                out.display()
            ));
        }
    }
    None
}

/// Whether two paths name the same file, however named: compared
/// canonically where they exist.
pub(crate) fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

fn dispatch(cli: Cli, io: &mut Io<'_>) -> Result<u8> {
    match cli.command {
        Command::Check { scenes } => check(&scenes, io).map(|()| 0),
        Command::Render {
            scene,
            output,
            config,
        } => render(&scene, &output, config.as_deref(), io).map(|()| 0),
        Command::Graph {
            scene,
            start,
            goal,
            output,
            json,
            cutoff,
            search,
            classes,
            time_limit,
        } => graph(
            &scene,
            (start, goal),
            output.as_deref(),
            json,
            commands::ClassOptions {
                cutoff,
                search,
                max_classes: classes as usize,
                time_limit: time_limit.map(|t| (t, io.work_deadline(t))),
            },
            io,
        )
        .map(|()| 0),
        Command::Plan(args) => plan(&args, io),
        Command::Verify(args) => verify::verify(&args, io),
        Command::Assemble {
            task,
            catalogue,
            seed,
            threads,
            shard,
            out,
            json,
            prepare_time_limit,
        } => assemble::assemble(
            &task,
            &catalogue,
            seed,
            threads.map(usize::from),
            shard,
            (&out, json),
            prepare_time_limit,
            io,
        ),
        Command::MergeAssemblies { dirs, out, json } => assemble::merge(&dirs, &out, json, io),
    }
}

pub(crate) fn load(path: &Path) -> Result<Scene> {
    input::load_scene(path).with_context(|| format!("invalid scene {}", path.display()))
}

/// [`load`], given up at `give_up_at`: `None` then. The largest scene a
/// file may hold (16 MiB, some 4·10⁵ vertices) takes about a second to
/// parse and check, and no step of the parser can be cut short, so loading
/// runs on a thread of its own and is left unseen to finish as the command
/// ends. A scene loaded after the command's deadline but before
/// `give_up_at` is given: the caller says it came too late (a plan out of
/// time, a graph's time-limit error).
pub(crate) fn load_within(
    path: &Path,
    give_up_at: Option<std::time::Instant>,
) -> Result<Option<Scene>> {
    let Some(give_up_at) = give_up_at else {
        return load(path).map(Some);
    };
    let (send, receive) = std::sync::mpsc::channel();
    let owned = path.to_path_buf();
    let spawned = std::thread::Builder::new()
        .name("load-scene".into())
        .spawn(move || {
            // The receiver is gone when the command gave up: nothing to tell.
            let _ = send.send(load(&owned));
        });
    if spawned.is_err() {
        // No thread to spare: load here.
        return load(path).map(Some);
    }
    let wait = give_up_at.saturating_duration_since(std::time::Instant::now());
    match receive.recv_timeout(wait) {
        Ok(loaded) => loaded.map(Some),
        Err(_) => Ok(None),
    }
}

/// When a command with `--time-limit` and work `deadline` stops waiting
/// for its scene: a little past the deadline (the limit's 15% and 30 ms),
/// so that a scene a little late still gives the command's usual answer
/// (an unsolved plan, a named step), within the limit's 20% and 50 ms.
pub(crate) fn loading_give_up(
    limit: std::time::Duration,
    deadline: std::time::Instant,
) -> std::time::Instant {
    deadline + limit.mul_f64(0.15) + std::time::Duration::from_millis(30)
}

fn check(paths: &[PathBuf], io: &mut Io<'_>) -> Result<()> {
    let mut failed = 0usize;
    for path in paths {
        match input::load_scene(path) {
            Ok(scene) => print_summary(path, &scene, io.out)?,
            Err(e) => {
                writeln!(io.err, "{e}")?;
                failed += 1;
            }
        }
    }
    if failed > 0 {
        bail!("{failed} of {} scene files are invalid", paths.len());
    }
    Ok(())
}

fn print_summary(path: &Path, s: &Scene, out: &mut dyn Write) -> Result<()> {
    let verts: usize = s.obstacles().polygons().iter().map(|p| p.len()).sum();
    writeln!(out, "{}: ok", path.display())?;
    writeln!(out, "  name       {}", s.name())?;
    writeln!(
        out,
        "  workspace  {} × {}",
        s.workspace().width,
        s.workspace().height
    )?;
    writeln!(
        out,
        "  obstacles  {} ({} vertices)",
        s.obstacles().len(),
        verts
    )?;
    writeln!(
        out,
        "  robot      base ({}, {}), {} links, reach {}",
        s.robot().base().x,
        s.robot().base().y,
        s.robot().dof(),
        s.robot().reach()
    )?;
    writeln!(out, "  arm        {}", arm_summary(s.robot()))?;
    match s.query() {
        Some(q) => {
            let reach = s.robot().reach();
            // Out of reach as the planners refuse it: beyond the reach plus
            // the goal tolerance, within which the stretched arm ends.
            let tolerance = planner::HgppConfig::for_robot(s, s.robot()).reach_tolerance();
            let note = |p: Point| {
                let d = (p - s.robot().base()).norm();
                if d <= (reach + tolerance) * (1.0 + 1e-9) {
                    format!("{d:.2} from the base")
                } else {
                    format!("{d:.2} from the base: OUT OF REACH")
                }
            };
            writeln!(
                out,
                "  query      ({}, {}) → ({}, {}); start {}, goal {}",
                q.start.x,
                q.start.y,
                q.goal.x,
                q.goal.y,
                note(q.start),
                note(q.goal)
            )?;
        }
        None => writeln!(out, "  query      none")?,
    }
    Ok(())
}

/// The arm's modules in one line: widths, joint limits, self-collision,
/// and the speed and acceleration limits of its trajectories.
fn arm_summary(robot: &planner::Robot) -> String {
    let list = |xs: Vec<String>| xs.join(", ");
    let n = robot.dof();
    let widths = if robot.has_thickness() {
        format!(
            "link widths {}",
            list(robot.thickness().iter().map(|w| w.to_string()).collect())
        )
    } else {
        "thin links".to_string()
    };
    let limits = if robot.has_joint_limits() {
        let each = (0..n).map(|k| match robot.joint_limit(k) {
            l if l.is_finite() => format!("±{l}"),
            _ => "free".to_string(),
        });
        format!("joint limits {} rad", list(each.collect()))
    } else {
        "free joints".to_string()
    };
    let rates = |f: &dyn Fn(usize) -> f64| {
        let all: Vec<f64> = (0..n).map(f).collect();
        if all.iter().all(|&x| x == all[0]) {
            all[0].to_string()
        } else {
            list(all.iter().map(|x| x.to_string()).collect())
        }
    };
    format!(
        "{widths}; {limits}; self-collision {}; joint speed ≤ {} rad/s, acceleration ≤ {} rad/s²",
        if robot.self_collision() {
            "checked"
        } else {
            "not checked"
        },
        rates(&|k| robot.max_velocity(k)),
        rates(&|k| robot.max_acceleration(k)),
    )
}

fn render(scene_path: &Path, output: &Path, config: Option<&[f64]>, io: &mut Io<'_>) -> Result<()> {
    let scene = load(scene_path)?;
    if let Some(c) = config {
        if c.len() != scene.robot().dof() {
            bail!(
                "--config has {} angles but the robot of {} has {} joints",
                c.len(),
                scene_path.display(),
                scene.robot().dof()
            );
        }
        if let Some(k) = c.iter().position(|a| !a.is_finite()) {
            bail!("--config angle {} is not finite", k + 1);
        }
    }
    // The configuration is checked as `hgpp verify` checks one: colliding
    // links are drawn red, and each collision is said.
    let colliding = match config {
        Some(c) => {
            let (links, lines) = verify::configuration_collisions(&scene, scene.robot(), c);
            for line in &lines {
                writeln!(io.err, "warning: --config collides: {line}")?;
            }
            links
        }
        None => Vec::new(),
    };
    let svg = drawing::render_scene_marked(&scene, config, &colliding);
    write_file(output, &svg)?;
    writeln!(
        io.out,
        "wrote {}: {}{}",
        output.display(),
        scene.name(),
        if config.is_some() {
            ", the arm in the given configuration"
        } else {
            ""
        }
    )?;
    Ok(())
}

pub(crate) fn write_file(path: &Path, contents: &str) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        streams::create_folder(dir)?;
    }
    std::fs::write(path, contents).with_context(|| format!("cannot write {}", path.display()))
}
