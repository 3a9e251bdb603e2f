//! `cargo xtask`: the project's automation, in Rust (matklad's cargo-xtask).
//!
//! Run through the alias in `.cargo/config.toml` (`cargo xtask <task>`), which
//! builds this crate in release mode. With no task it lists the tasks. The
//! tasks rerun the paper's experiments (§III) and regenerate every figure in
//! docs/; `slurm-test` runs the Slurm deployment's own test crate,
//! deploy/slurm/test/.

mod experiments;
mod files;
mod long_arms;
mod robustness;
mod scaling;

use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};

use files::{load, root, scene_files, write};

#[derive(Parser, Debug)]
#[command(name = "cargo xtask", about = "hgpp's automation tasks")]
struct Args {
    #[command(subcommand)]
    task: Option<Task>,
}

#[derive(Subcommand, Debug)]
enum Task {
    /// The main job: 1000-trial robustness runs of every planner side by side on every scene (paper §III.A).
    Robustness(robustness::RobustnessArgs),
    /// Long arms: OMPL's corridor and constricted worlds for 10 to 1000 links, and the paper's scenes with the arm split, planners side by side.
    LongArms(long_arms::LongArmArgs),
    /// Mutation-rate sweep over base and distal rates (paper Fig. 10).
    MutationSweep(experiments::SweepArgs),
    /// Joint variation with population reuse vs random initial populations (paper Fig. 11).
    JointVariation(experiments::JointVariationArgs),
    /// Scaling benchmark: 10 to 1000 random obstacles (build, first class, plan, peak memory).
    Scaling(scaling::ScalingArgs),
    /// Regenerate every picture in docs/ (scenes, graphs, plans, charts from docs/data).
    Figures,
    /// Write every scene in scenes/ as SVG into docs/scenes/.
    RenderScenes,
    /// deploy/slurm/ end to end on a throw-away single-node Slurm cluster (installs slurm-wlm, munge if missing).
    SlurmTest(SlurmTestArgs),
}

fn main() -> ExitCode {
    let args = Args::parse();
    let result = match args.task {
        None => {
            list_tasks();
            Ok(())
        }
        Some(Task::Robustness(a)) => robustness::run(&a),
        Some(Task::LongArms(a)) => long_arms::run(&a),
        Some(Task::MutationSweep(a)) => experiments::mutation_sweep(&a),
        Some(Task::JointVariation(a)) => experiments::joint_variation(&a),
        Some(Task::Scaling(a)) => scaling::run(&a),
        Some(Task::Figures) => figures(),
        Some(Task::RenderScenes) => render_scenes(),
        Some(Task::SlurmTest(a)) => return slurm_test(&a.args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// The arguments of `slurm-test`, passed on to hgpp-slurm-test.
#[derive(clap::Args, Debug)]
#[command(disable_help_flag = true)]
struct SlurmTestArgs {
    /// hgpp-slurm-test's arguments (`cargo xtask slurm-test --help` lists them).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    args: Vec<String>,
}

/// `cargo run --release -p hgpp-slurm-test -- ARGS` (deploy/slurm/test/),
/// exiting as it does.
fn slurm_test(args: &[String]) -> ExitCode {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = std::process::Command::new(cargo)
        .args(["run", "--release", "-p", "hgpp-slurm-test", "--"])
        .args(args)
        .current_dir(root())
        .status();
    match status {
        Ok(s) => s
            .code()
            .and_then(|c| u8::try_from(c).ok())
            .map_or(ExitCode::FAILURE, ExitCode::from),
        Err(e) => {
            eprintln!("error: cannot run cargo: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The rayon pool of a task: `threads` workers, or one per core.
pub(crate) fn worker_pool(threads: Option<u32>) -> Result<(usize, rayon::ThreadPool)> {
    use anyhow::Context;
    let threads = threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |t| t as usize,
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .with_context(|| {
            format!("cannot start {threads} worker threads; give fewer with --threads")
        })?;
    Ok((threads, pool))
}

fn list_tasks() {
    use clap::CommandFactory;
    println!("Tasks (run as `cargo xtask <task> [--help]`):");
    for sub in Args::command().get_subcommands() {
        let about = sub.get_about().map(|a| a.to_string()).unwrap_or_default();
        println!("  {:<16} {about}", sub.get_name());
    }
}

fn render_scenes() -> Result<()> {
    for file in scene_files()? {
        let scene = load(&file)?;
        let out = root()
            .join("docs/scenes")
            .join(format!("{}.svg", scene.name()));
        write(&out, &drawing::render_scene(&scene, None))?;
    }
    Ok(())
}

/// Scenes, Fig. 1-style graphs, Fig. 8-style plans (seed 1), and the charts
/// of the experiments from the data they left in docs/data/.
fn figures() -> Result<()> {
    render_scenes()?;
    for file in scene_files()? {
        let scene = load(&file)?;
        let gpp = planner::GlobalPlanner::new(&scene)?;
        let search = match scene.query() {
            Some(q) => Some((
                q,
                gpp.classes(q.start, q.goal, &planner::GppConfig::default())?,
            )),
            None => None,
        };
        let figure = drawing::graph_figure(
            &scene,
            &gpp,
            search.as_ref().map(|(q, s)| (q.start, q.goal, s)),
        );
        let name = scene.name();
        write(
            &root().join(format!("docs/figures/{name}-graph.svg")),
            &figure,
        )?;
        if let Some(q) = scene.query() {
            use planner::Planner as _;
            let config =
                planner::PaperConfig::for_robot(&scene, scene.robot(), planner::Policy::AllClasses);
            let paper = planner::Paper::new(planner::PlanningContext::new(scene.clone())?, config);
            let problem = planner::Problem::from_query(scene.robot().clone(), q);
            let plan = paper.plan(&problem, &planner::Stop::never(), 1)?;
            write(
                &root().join(format!("docs/figures/{name}-plan.svg")),
                &drawing::plan_figure(&scene, scene.robot(), &plan, 3),
            )?;
            write(
                &root().join(format!("docs/figures/{name}-plan.html")),
                &drawing::plan_html(&scene, scene.robot(), &plan),
            )?;
        }
    }
    robustness::redraw_docs_chart()?;
    long_arms::redraw_docs_chart()?;
    experiments::redraw_docs_charts()?;
    scaling::redraw_docs_chart()?;
    Ok(())
}
