//! `cargo xtask robustness`: the paper's 1000-trial robustness experiment
//! (§III.A), both planners on the same random trials.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::{Context, Result};
use drawing::{BarGroup, bar_chart};
use evaluate::rerun::{Rerun, unsolved_trials};
use evaluate::summary::Summary;
use evaluate::{
    Contender, Contenders, HierarchicalContender, PlannerContender, Record, Trial, TrialProtocol,
    run_trials,
};
use planner::{
    DEFAULT_GRID, Hgpp, HgppConfig, LmpConfig, Paper, PaperConfig, Planner, PlannerEntry,
    PlannerOptions, PlanningContext, Policy, RrtConfig, Scene,
};
use serde_json::{Value, json};

use crate::files::{load, root, scene_files, write};

/// Arguments of the robustness task.
#[derive(clap::Args, Debug)]
pub struct RobustnessArgs {
    /// Scene files (default: every file in scenes/).
    #[arg(long = "scene")]
    scenes: Vec<PathBuf>,
    /// Trials per scene.
    #[arg(long, default_value_t = 1000)]
    trials: usize,
    /// Seed of the trial generator (and through it of every plan).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    threads: Option<u32>,
    /// Output directory (default: target/experiments/<scene>-<seed>/ per scene).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Attempts per homotopy class, each from another start configuration
    /// (the paper: 1). More attempts solve more trials at the cost of time.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100))]
    class_attempts: u32,
    /// Require collision-free joint-space motions between configurations
    /// (beyond the paper).
    #[arg(long)]
    continuous: bool,
    /// Mutation operator: gaussian (the default) or reset (the paper's text
    /// read literally: a uniformly random new angle).
    #[arg(long, default_value = "gaussian")]
    mutation: String,
    /// Planners to run side by side on the same trials: hgpp, paper (both
    /// policies, the reproduction), rrt-connect.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "hgpp,paper,rrt-connect",
        value_parser = clap::builder::TypedValueParser::try_map(
            clap::builder::PossibleValuesParser::new(planner::registry().iter().map(|e| e.name)),
            |name: String| planner::parse_planner_name(&name),
        )
    )]
    planners: Vec<&'static PlannerEntry>,
    /// Time limit per query of the certified planners, seconds.
    #[arg(long, default_value_t = 2.0)]
    time_limit: f64,
    /// Also write the summary into docs/data/ and the chart into docs/figures/.
    #[arg(long)]
    docs: bool,
    /// Afterwards, plan every trial hgpp left unsolved again with this many
    /// seconds and an unbounded iteration budget: each is then solved, or
    /// marked probably infeasible (and the first few drawn).
    #[arg(long)]
    rerun_unsolved: Option<f64>,
}

/// The paper's numbers for a scene: (shortest solved, all solved, mean time s).
fn paper_figures(scene: &str) -> Option<(usize, usize, f64)> {
    match scene {
        "narrow-passage" => Some((771, 987, 8.07)),
        "large-obstacle" => Some((906, 977, 0.089)),
        _ => None,
    }
}

pub fn run(args: &RobustnessArgs) -> Result<()> {
    let scenes = if args.scenes.is_empty() {
        scene_files()?
    } else {
        args.scenes.clone()
    };
    let (threads, pool) = crate::worker_pool(args.threads)?;
    let t_all = Instant::now();
    let mut docs_summary = Vec::new();
    let mut docs_long = Vec::new();
    for file in &scenes {
        let scene = load(file)?;
        let kind = crate::experiments::mutation_kind(&args.mutation)?;
        let mut lmp = LmpConfig::paper(
            &scene,
            planner::DEFAULT_BASE_MUTATION,
            planner::DEFAULT_DISTAL_MUTATION,
            kind,
        );
        lmp.continuous_motion = args.continuous;
        let options = PlannerOptions {
            policy: Some(Policy::AllClasses),
            lmp: Some(lmp),
            class_attempts: Some(args.class_attempts as usize),
            // The protocol's c-space searches keep the cap they had before
            // the planners became time-bounded by default, so the published
            // figures stay comparable: without it, hgpp's and RRT-Connect's
            // unsolved trials spend their whole time limit (seed 1, 100
            // trials: the run took 54 s instead of 33 s, and 1 to 3 more
            // trials per planner and scene were solved).
            rrt_iterations: Some(RrtConfig::ITERATIONS_WITHOUT_DEADLINE),
            ..PlannerOptions::default()
        };
        println!(
            "\n{}: {} trials, seed {}, {} threads",
            scene.name(),
            args.trials,
            args.seed,
            threads
        );
        let t0 = Instant::now();
        let done = AtomicUsize::new(0);
        let bar = progress_bar(args.trials);
        let every = (args.trials / 10).max(1);
        let progress = || {
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            match &bar {
                Some(b) => b.inc(1),
                None if n.is_multiple_of(every) || n == args.trials => {
                    println!("  {n}/{} trials", args.trials)
                }
                None => {}
            }
        };
        let time_limit = std::time::Duration::try_from_secs_f64(args.time_limit)
            .ok()
            .filter(|d| !d.is_zero())
            .context("--time-limit must be a positive number of seconds")?;
        let ctx = PlanningContext::new(scene.clone())?;
        let config = PaperConfig::for_robot(&scene, scene.robot(), Policy::AllClasses)
            .with_options(&options);
        // The paper's planner as the paper runs it (no time limit), whose
        // start IK is also the trial protocol's reachability test.
        let paper = Paper::new(ctx.clone(), config.clone());
        let protocol = TrialProtocol::new(&paper, args.seed);
        let mut contender = Contenders::new();
        for entry in &args.planners {
            contender = if entry.name == "paper" {
                contender.with(HierarchicalContender::new(&paper, None))
            } else {
                let planner = (entry.make)(&ctx, scene.robot(), &options);
                contender.with(PlannerContender::new(planner, Some(time_limit)))
            };
        }
        let hgpp_config = HgppConfig::for_robot(&scene, scene.robot()).with_options(&options);
        let outcomes =
            pool.install(|| run_trials(&protocol, &contender, 0..args.trials, &progress))?;
        if let Some(b) = &bar {
            b.finish_and_clear();
        }
        let wall = t0.elapsed().as_secs_f64();
        let records: Vec<&Record> = outcomes.iter().flat_map(|o| &o.records).collect();
        let planners = contender.planners();
        let summaries: Vec<Summary> = planners.iter().map(|p| Summary::of(p, &records)).collect();
        print_table(&scene, &summaries, wall);
        let out = args
            .out
            .clone()
            .map(|d| {
                if scenes.len() > 1 {
                    d.join(scene.name())
                } else {
                    d
                }
            })
            .unwrap_or_else(|| {
                root()
                    .join("target/experiments")
                    .join(format!("{}-{}", scene.name(), args.seed))
            });
        let run = RunInfo {
            file,
            scene: &scene,
            args,
            threads,
            config: &config,
            wall,
        };
        write_outputs(&out, &run, &planners, &records, &summaries)?;
        if let Some(limit) = args.rerun_unsolved {
            let unsolved = unsolved_trials(&records, "hgpp");
            let hgpp = Hgpp::new(ctx.clone(), hgpp_config.clone());
            let long = rerun_unsolved(&hgpp, time_limit, &unsolved, limit, &pool, &out, args.docs)?;
            docs_long.push(json!({ "scene": scene.name(), "rerun": long }));
        }
        docs_summary.push(json!({
            "scene": scene.name(),
            "trials": args.trials,
            "seed": args.seed,
            "threads": threads,
            "wall_time_s": wall,
            "planners": summaries.iter().map(Summary::to_json).collect::<Vec<_>>(),
        }));
    }
    let total = t_all.elapsed().as_secs_f64();
    println!("\nwhole run: {total:.1} s wall time on {threads} threads");
    if args.docs {
        let data = json!({ "runs": docs_summary, "total_wall_time_s": total });
        if !docs_long.is_empty() {
            write(
                &root().join("docs/data/unsolved.json"),
                &serde_json::to_string_pretty(&json!({ "scenes": docs_long }))?,
            )?;
        }
        write(
            &root().join("docs/data/robustness.json"),
            &serde_json::to_string_pretty(&data)?,
        )?;
        redraw_docs_chart()?;
    }
    Ok(())
}

/// Plans `unsolved` again with hgpp, `limit` seconds each and no iteration
/// cap (`evaluate::rerun`); prints how many a long run solves, and draws the
/// first proof and the first three it does not solve (probably infeasible)
/// into `out` (and docs/figures/ with `docs`).
fn rerun_unsolved(
    planner: &Hgpp,
    time_limit: std::time::Duration,
    unsolved: &[Trial],
    limit: f64,
    pool: &rayon::ThreadPool,
    out: &Path,
    docs: bool,
) -> Result<Value> {
    anyhow::ensure!(
        limit.is_finite() && limit > 0.0 && limit <= 3600.0,
        "--rerun-unsolved must be a number of seconds in (0, 3600], not {limit}"
    );
    let scene = planner.context().scene();
    let rerun = Rerun::new(planner, time_limit, limit)?;
    let figure = |name: String, svg: String| -> Result<()> {
        write(&out.join(&name), &svg)?;
        if docs {
            write(&root().join("docs/figures").join(&name), &svg)?;
        }
        Ok(())
    };
    // First the proofs (milliseconds each): a trial proven infeasible needs
    // no long run.
    let t0 = Instant::now();
    let proofs = pool.install(|| rerun.prove(unsolved));
    println!(
        "  proven infeasible (no motion exists; first two joints, {DEFAULT_GRID}² cells): {} of {} {:?} ({:.1} s)",
        proofs.proven.len(),
        unsolved.len(),
        proofs.proven_indices(),
        t0.elapsed().as_secs_f64()
    );
    // The first proof of the scene, drawn: the cell map of its first two
    // joints.
    if let Some((t, _)) = proofs.proven.first()
        && let Some(map) = rerun.cell_map(t)
    {
        let title = format!(
            "{} trial {}: no motion exists (no set holds blue and green)",
            scene.name(),
            t.index
        );
        let svg = drawing::cell_map_figure(&map, &title);
        figure(format!("proof-{}-{}.svg", scene.name(), t.index), svg)?;
    }
    println!(
        "  rerunning the other {} trials hgpp left unsolved, {limit} s each",
        proofs.unproven.len()
    );
    let t0 = Instant::now();
    let long = pool.install(|| rerun.rerun(&proofs.unproven));
    let infeasible = long.probably_infeasible();
    println!(
        "  solved by a long run: {} {:?}; probably infeasible (not proven, no path in {limit} s): {} ({:.0} s)",
        long.solved().len(),
        long.solved(),
        infeasible.len(),
        t0.elapsed().as_secs_f64()
    );
    for t in infeasible.iter().take(3) {
        let (robot, plan) = rerun.replan(t)?;
        let svg = drawing::plan_figure(scene, &robot, &plan, 1);
        figure(format!("unsolved-{}-{}.svg", scene.name(), t.index), svg)?;
    }
    let summary = rerun.to_json(&proofs, &long);
    write(
        &out.join("unsolved.json"),
        &serde_json::to_string_pretty(&summary)?,
    )?;
    Ok(summary)
}

fn progress_bar(n: usize) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(n as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "  [{elapsed_precise}] {bar:40} {pos}/{len} trials ({eta} left)",
        )
        .ok()?,
    );
    Some(bar)
}

fn print_table(scene: &Scene, summaries: &[Summary], wall: f64) {
    print_rows(summaries);
    if let Some((short, all, t)) = paper_figures(scene.name()) {
        println!(
            "  {:<12} {:>10} {:>10} {:>10} {:>8.1}ms {:>10}   (Java, 2.6 GHz Core i5; shortest {short}/1000)",
            "the paper",
            format!("{all}/1000"),
            "-",
            "-",
            t * 1e3,
            "-"
        );
    }
    println!("  wall time {wall:.1} s");
}

/// The header and one row per planner: solved, certified, times, failures.
pub fn print_rows(summaries: &[Summary]) {
    println!(
        "  {:<12} {:>10} {:>10} {:>10} {:>10} {:>10}   failures",
        "planner", "solved", "certified", "median", "mean", "p95"
    );
    for s in summaries {
        let failures: Vec<String> = s.failures.iter().map(|(k, v)| format!("{k} {v}")).collect();
        let name = match s.planner.as_str() {
            "shortest" | "all" => format!("paper-{}", s.planner),
            other => other.to_string(),
        };
        println!(
            "  {:<12} {:>10} {:>10} {:>8.2}ms {:>8.2}ms {:>8.2}ms   {}",
            name,
            format!("{}/{}", s.solved, s.trials),
            format!("{}/{}", s.certified, s.solved),
            s.median_time_s * 1e3,
            s.mean_time_s * 1e3,
            s.p95_time_s * 1e3,
            if failures.is_empty() {
                "-".to_string()
            } else {
                failures.join(", ")
            }
        );
    }
}

/// What one scene's run was: for the files that describe it.
struct RunInfo<'a> {
    file: &'a Path,
    scene: &'a Scene,
    args: &'a RobustnessArgs,
    threads: usize,
    config: &'a PaperConfig,
    wall: f64,
}

fn write_outputs(
    out: &Path,
    run: &RunInfo<'_>,
    planners: &[String],
    records: &[&Record],
    summaries: &[Summary],
) -> Result<()> {
    let (args, scene) = (run.args, run.scene);
    let mut lines = String::new();
    for r in records {
        lines.push_str(&r.to_json(args.seed).to_string());
        lines.push('\n');
    }
    write(&out.join("records.jsonl"), &lines)?;
    let params = json!({
        "task": "robustness",
        "scene_file": run.file.display().to_string(),
        "scene": scene.name(),
        "trials": args.trials,
        "seed": args.seed,
        "threads": run.threads,
        "rerun": format!(
            "cargo xtask robustness --scene {} --trials {} --seed {} --class-attempts {} --mutation {} --time-limit {} --planners {}{}",
            run.file.display(),
            args.trials,
            args.seed,
            args.class_attempts,
            args.mutation,
            args.time_limit,
            args.planners.iter().map(|p| p.name).collect::<Vec<_>>().join(","),
            if args.continuous { " --continuous" } else { "" }
        ),
        "planner_config": format!("{:?}", run.config),
        "wall_time_s": run.wall,
        "summaries": summaries.iter().map(Summary::to_json).collect::<Vec<_>>(),
        "version": env!("CARGO_PKG_VERSION"),
    });
    write(
        &out.join("params.json"),
        &serde_json::to_string_pretty(&params)?,
    )?;
    write(
        &out.join("chart.svg"),
        &chart(&[(scene.name().to_string(), summaries.to_vec())]),
    )?;
    let log = evaluate::benchmark_log(&log_header(run), planners, records)
        .context("cannot write the OMPL log")?;
    write(&out.join("benchmark.log"), &log)?;
    check_with_ompl(out, args.trials);
    Ok(())
}

/// The OMPL log's header: the run, this machine, now.
fn log_header(run: &RunInfo<'_>) -> evaluate::ompl_log::Experiment {
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|_| "unknown".into());
    let date_unix_s = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    evaluate::ompl_log::Experiment {
        name: format!("hgpp-robustness-{}", run.scene.name()),
        host,
        cpu: format!("{} threads", run.threads),
        date_unix_s,
        seed: run.args.seed,
        time_limit_s: 600.0,
        memory_limit_mb: 24576.0,
        run_count: run.args.trials,
        total_time_s: run.wall,
        version: format!("hgpp {}", env!("CARGO_PKG_VERSION")),
        setup: format!(
            "scene {}; trials drawn as in the paper: random free base, start and goal reachable by one GA inverse-kinematics run",
            run.scene.name()
        ),
    }
}
/// If OMPL's `ompl_benchmark_statistics` is installed (`pip install ompl`),
/// turns the log into a Planner Arena database and checks its contents with
/// xtask/ompl_check.py; otherwise says how to.
fn check_with_ompl(out: &Path, trials: usize) {
    use std::process::Command;
    let log = out.join("benchmark.log");
    let db = out.join("benchmark.db");
    let _ = std::fs::remove_file(&db);
    let shown = db.strip_prefix(root()).unwrap_or(&db).display().to_string();
    match Command::new("ompl_benchmark_statistics")
        .arg(&log)
        .arg("-d")
        .arg(&db)
        .output()
    {
        Ok(o) if o.status.success() => {
            let check = Command::new("python3")
                .arg(root().join("xtask/ompl_check.py"))
                .arg(&db)
                .args(["--planners", "hgpp-shortest", "hgpp-all", "--runs"])
                .arg(trials.to_string())
                .output();
            match check {
                Ok(c) if c.status.success() => {
                    println!("OMPL's ompl_benchmark_statistics read the log into {shown}")
                }
                Ok(c) => println!(
                    "warning: the OMPL database {shown} fails its check:\n{}",
                    String::from_utf8_lossy(&c.stdout)
                ),
                Err(e) => println!("note: cannot run python3 to check {shown}: {e}"),
            }
        }
        Ok(o) => println!(
            "warning: ompl_benchmark_statistics rejected the log:\n{}",
            String::from_utf8_lossy(&o.stderr)
        ),
        Err(_) => println!(
            "note: `pip install ompl` provides ompl_benchmark_statistics, which turns benchmark.log into a Planner Arena database"
        ),
    }
}

/// Solved percentages per scene: ours and the paper's.
fn chart(runs: &[(String, Vec<Summary>)]) -> String {
    let groups: Vec<BarGroup> = runs
        .iter()
        .map(|(name, sums)| {
            let pct = |name: &str| {
                sums.iter()
                    .find(|s| s.planner == name)
                    .map(Summary::solved_pct)
            };
            let paper = paper_figures(name);
            BarGroup {
                label: name.clone(),
                values: vec![
                    pct(Policy::ShortestOnly.name()),
                    pct(Policy::AllClasses.name()),
                    paper.map(|(s, _, _)| s as f64 / 10.0),
                    paper.map(|(_, a, _)| a as f64 / 10.0),
                    pct("hgpp"),
                    pct("rrt-connect"),
                ],
            }
        })
        .collect();
    bar_chart(
        "Solved trials (%): the paper's planner (shortest class, all classes), hgpp and RRT-Connect",
        "solved (%)",
        &[
            ("paper's pipeline here, shortest only", "#e76f51", false),
            ("paper's pipeline here, all classes", "#2a9d8f", false),
            ("the paper's figure, shortest only", "#e76f51", true),
            ("the paper's figure, all classes", "#2a9d8f", true),
            ("hgpp (certified)", "#264653", false),
            ("rrt-connect (certified)", "#e9c46a", false),
        ],
        &groups,
        Some(100.0),
    )
}

/// Redraws docs/figures/robustness.svg from docs/data/robustness.json.
pub fn redraw_docs_chart() -> Result<()> {
    let path = root().join("docs/data/robustness.json");
    let Ok(text) = std::fs::read_to_string(&path) else {
        println!("skipped the robustness chart: no {}", path.display());
        return Ok(());
    };
    let data: Value = serde_json::from_str(&text).context("docs/data/robustness.json")?;
    let mut runs = Vec::new();
    for run in data["runs"].as_array().into_iter().flatten() {
        let name = run["scene"].as_str().unwrap_or("?").to_string();
        let sums = run["planners"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(Summary::from_json)
            .collect();
        runs.push((name, sums));
    }
    write(&root().join("docs/figures/robustness.svg"), &chart(&runs))
}
