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
    PlannerOptions, PlanningContext, Policy, Scene,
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
        // The protocol's options (`evaluate::protocol_options`, which
        // keeps the c-space searches' iteration cap), with this run's LMP
        // and attempts per class.
        let options = PlannerOptions {
            lmp: Some(lmp),
            class_attempts: Some(args.class_attempts as usize),
            ..evaluate::protocol_options(&scene)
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
            planner_config: planner_config_json(args, &options),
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
            "  {:<w$} {:>10} {:>10} {:>10} {:>8.1}ms {:>10}   (Java, 2.6 GHz Core i5; shortest {short}/1000)",
            "the paper",
            format!("{all}/1000"),
            "-",
            "-",
            t * 1e3,
            "-",
            w = name_width(summaries)
        );
    }
    println!("  wall time {wall:.1} s");
}

/// A planner's name in the table (the paper's two policies as
/// `paper-shortest` and `paper-all`).
fn table_name(s: &Summary) -> String {
    match s.planner.as_str() {
        "shortest" | "all" => format!("paper-{}", s.planner),
        other => other.to_string(),
    }
}

/// The width of the table's first column: its longest name, at least 12.
fn name_width(summaries: &[Summary]) -> usize {
    summaries
        .iter()
        .map(|s| table_name(s).chars().count())
        .chain([12, "the paper".len()])
        .max()
        .unwrap_or(12)
}

/// The header and one row per planner: solved, certified, times, failures.
pub fn print_rows(summaries: &[Summary]) {
    for line in table_lines(summaries) {
        println!("{line}");
    }
}

/// The lines [`print_rows`] prints, every column in line.
fn table_lines(summaries: &[Summary]) -> Vec<String> {
    let w = name_width(summaries);
    let mut lines = vec![format!(
        "  {:<w$} {:>10} {:>10} {:>10} {:>10} {:>10}   failures",
        "planner", "solved", "certified", "median", "mean", "p95"
    )];
    for s in summaries {
        let failures: Vec<String> = s.failures.iter().map(|(k, v)| format!("{k} {v}")).collect();
        lines.push(format!(
            "  {:<w$} {:>10} {:>10} {:>8.2}ms {:>8.2}ms {:>8.2}ms   {}",
            table_name(s),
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
        ));
    }
    lines
}

/// What one scene's run was: for the files that describe it.
struct RunInfo<'a> {
    file: &'a Path,
    scene: &'a Scene,
    args: &'a RobustnessArgs,
    threads: usize,
    /// How the planners were configured, as plain JSON.
    planner_config: Value,
    wall: f64,
}

/// The planners' configuration as plain JSON: what each planner was run
/// with, from the options every one of them was made from.
fn planner_config_json(args: &RobustnessArgs, options: &PlannerOptions) -> Value {
    let planners: Vec<Value> = args
        .planners
        .iter()
        .map(|entry| {
            let paper = entry.name == "paper";
            json!({
                "name": entry.name,
                // The paper's planner runs as the paper runs it, unbounded;
                // it reports both policies from one run of all classes.
                "time_limit_s": if paper { Value::Null } else { json!(args.time_limit) },
                "policies": if paper { json!(["shortest", "all"]) } else { Value::Null },
                "certified": entry.specs.certified,
            })
        })
        .collect();
    json!({
        "planners": planners,
        "class_attempts": options.class_attempts,
        "rrt_iterations": options.rrt_iterations,
        "mutation": args.mutation,
        "base_mutation_rate": planner::DEFAULT_BASE_MUTATION,
        "distal_mutation_rate": planner::DEFAULT_DISTAL_MUTATION,
        "continuous_motion": args.continuous,
    })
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
            rerun_flags(args, out)
        ),
        "planner_config": run.planner_config,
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
    let names: Vec<String> = planners
        .iter()
        .map(|p| evaluate::ompl_planner_name(p))
        .collect();
    check_with_ompl(out, &names, args.trials);
    Ok(())
}

/// The optional flags of the run, as the `rerun` command repeats them.
fn rerun_flags(args: &RobustnessArgs, out: &Path) -> String {
    let mut flags = String::new();
    if args.continuous {
        flags.push_str(" --continuous");
    }
    // The folder this scene's files went to (with several scenes, the
    // scene's own under the one given).
    if args.out.is_some() {
        flags.push_str(&format!(" --out {}", out.display()));
    }
    if let Some(limit) = args.rerun_unsolved {
        flags.push_str(&format!(" --rerun-unsolved {limit}"));
    }
    flags
}

/// This machine's memory in MB (`MemTotal` of /proc/meminfo), the only
/// bound on a run's memory; 0 where it cannot be read.
fn machine_memory_mb() -> f64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|m| {
            m.lines()
                .find_map(|l| l.strip_prefix("MemTotal:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        })
        .map_or(0.0, |kb| (kb / 1024.0).floor())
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
        // The limit of the time-bounded planners (the paper's runs
        // unbounded, as the setup line says); no memory limit is set, so
        // the machine's memory is the bound.
        time_limit_s: run.args.time_limit,
        memory_limit_mb: machine_memory_mb(),
        run_count: run.args.trials,
        total_time_s: run.wall,
        version: format!("hgpp {}", env!("CARGO_PKG_VERSION")),
        setup: format!(
            "scene {}; trials drawn as in the paper: random free base, start and goal reachable by one GA inverse-kinematics run; time limit {} s per query for every planner but paper, which runs unbounded as in the paper; no memory limit but the machine's",
            run.scene.name(),
            run.args.time_limit
        ),
    }
}
/// If OMPL's `ompl_benchmark_statistics` is installed (`pip install ompl`),
/// turns the log into a Planner Arena database and checks its contents with
/// xtask/ompl_check.py; otherwise says how to.
fn check_with_ompl(out: &Path, planners: &[String], trials: usize) {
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
                // The planners this run wrote, not a fixed pair (a run
                // without the paper's has no hgpp-shortest).
                .arg("--planners")
                .args(planners)
                .arg("--runs")
                .arg(trials.to_string())
                .output();
            match check {
                Ok(c) if c.status.success() => {
                    println!("OMPL's ompl_benchmark_statistics read the log into {shown}")
                }
                // The problems are on stderr: show them, not only the counts.
                Ok(c) => println!(
                    "warning: the OMPL database {shown} fails its check:\n{}{}",
                    String::from_utf8_lossy(&c.stdout),
                    String::from_utf8_lossy(&c.stderr)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regression_the_paper_shortest_row_was_two_columns_out_of_line() {
        let summaries: Vec<Summary> = ["shortest", "all", "hgpp", "rrt-connect"]
            .iter()
            .map(|p| Summary::of(p, &[]))
            .collect();
        let lines = table_lines(&summaries);
        assert!(lines[1].contains("paper-shortest"), "{lines:?}");
        // Every column ends where the header's does: the end of each
        // whitespace-separated field of the first six.
        let ends = |line: &str| -> Vec<usize> {
            let b = line.as_bytes();
            (1..b.len())
                .filter(|&i| b[i - 1] != b' ' && b[i] == b' ')
                .take(6)
                .collect()
        };
        let header = ends(&lines[0]);
        for line in &lines[1..] {
            // The name's end differs (names are left-aligned): compare the
            // right-aligned columns after it.
            assert_eq!(ends(line)[1..], header[1..], "{line}\n{}", lines[0]);
        }
    }

    #[test]
    fn regression_benchmark_log_stated_600_seconds_and_24576_mb() {
        use clap::Parser;
        #[derive(clap::Parser)]
        struct Cli {
            #[command(flatten)]
            args: RobustnessArgs,
        }
        let cli = Cli::try_parse_from([
            "robustness",
            "--time-limit",
            "2",
            "--planners",
            "hgpp,rrt-connect",
            "--out",
            "somewhere",
        ])
        .unwrap();
        let scene = load(&root().join("scenes/large-obstacle.ron")).unwrap();
        let options = PlannerOptions::default();
        let run = RunInfo {
            file: Path::new("scenes/large-obstacle.ron"),
            scene: &scene,
            args: &cli.args,
            threads: 2,
            planner_config: planner_config_json(&cli.args, &options),
            wall: 1.0,
        };
        let header = log_header(&run);
        assert_eq!(header.time_limit_s, 2.0);
        // No memory limit is set: the machine's memory is stated.
        let meminfo = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
        if meminfo.contains("MemTotal:") {
            assert!(header.memory_limit_mb > 0.0 && header.memory_limit_mb != 24576.0);
        }
        // params.json's planner_config is JSON naming the planners run, and
        // the rerun command keeps --out.
        let names: Vec<&str> = run.planner_config["planners"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["name"].as_str().unwrap())
            .collect();
        assert_eq!(names, ["hgpp", "rrt-connect"]);
        assert!(rerun_flags(&cli.args, Path::new("somewhere")).contains("--out somewhere"));
    }
}
