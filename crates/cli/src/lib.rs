//! The `hgpp` command line: check, draw and plan scenes for redundant planar arms.
//!
//! A thin layer over the `planner` crate: argument parsing (clap), file I/O and
//! error reporting. It lives in a library so that the end-to-end tests can
//! drive the exact code path of the binary in process ([`run`]); `main.rs`
//! only forwards the process's arguments and streams. Every failure prints the
//! anyhow context chain and yields status 1; usage errors yield clap's 2.

use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use planner::Scene;

#[derive(Parser, Debug)]
#[command(
    name = "hgpp",
    version,
    about = "Hierarchical genetic path planner for redundant planar arms"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Validate scene files and print a summary of each.
    Check {
        /// Scene files (RON).
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
    },
    /// Draw a scene as SVG, optionally with the arm in a configuration.
    Render {
        /// Scene file (RON).
        scene: PathBuf,
        /// Output SVG file.
        #[arg(short, long)]
        output: PathBuf,
        /// Relative joint angles in radians, comma-separated: θ1 from +x, θk from link k-1.
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        config: Option<Vec<f64>>,
    },
}

/// Runs `hgpp` with `args` (the first is the program name), writing normal
/// output to `out` and diagnostics to `err`. Returns the exit status.
pub fn run<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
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
    let mut ctx = Io { out, err };
    match dispatch(cli, &mut ctx) {
        Ok(()) => 0,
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
struct Io<'a> {
    out: &'a mut dyn Write,
    err: &'a mut dyn Write,
}

fn dispatch(cli: Cli, io: &mut Io<'_>) -> Result<()> {
    match cli.command {
        Command::Check { scenes } => check(&scenes, io),
        Command::Render {
            scene,
            output,
            config,
        } => render(&scene, &output, config.as_deref()),
    }
}

fn load(path: &Path) -> Result<Scene> {
    Scene::load(path)
        .map_err(|e| anyhow::anyhow!("{e}"))
        .with_context(|| format!("invalid scene {}", path.display()))
}

fn check(paths: &[PathBuf], io: &mut Io<'_>) -> Result<()> {
    let mut failed = 0usize;
    for path in paths {
        match Scene::load(path) {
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
    let verts: usize = s.obstacles.polygons().iter().map(|p| p.len()).sum();
    writeln!(out, "{}: ok", path.display())?;
    writeln!(out, "  name       {}", s.name)?;
    writeln!(
        out,
        "  workspace  {} × {}",
        s.workspace.width, s.workspace.height
    )?;
    writeln!(
        out,
        "  obstacles  {} ({} vertices)",
        s.obstacles.len(),
        verts
    )?;
    writeln!(
        out,
        "  robot      base ({}, {}), {} links, reach {}",
        s.robot.base.x,
        s.robot.base.y,
        s.robot.dof(),
        s.robot.reach()
    )?;
    match s.query {
        Some(q) => {
            let reach = s.robot.reach();
            let note = |p: geometry::Point| {
                let d = (p - s.robot.base).norm();
                if d <= reach {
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

fn render(scene_path: &Path, output: &Path, config: Option<&[f64]>) -> Result<()> {
    let scene = load(scene_path)?;
    if let Some(c) = config {
        if c.len() != scene.robot.dof() {
            bail!(
                "--config has {} angles but the robot of {} has {} joints",
                c.len(),
                scene_path.display(),
                scene.robot.dof()
            );
        }
        if let Some(k) = c.iter().position(|a| !a.is_finite()) {
            bail!("--config angle {} is not finite", k + 1);
        }
    }
    let svg = planner::svg::render_scene(&scene, config);
    write_file(output, &svg)
}

fn write_file(path: &Path, contents: &str) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create directory {}", dir.display()))?;
    }
    std::fs::write(path, contents).with_context(|| format!("cannot write {}", path.display()))
}
