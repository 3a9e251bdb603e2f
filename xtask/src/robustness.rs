//! `cargo xtask robustness`: the paper's 1000-trial robustness experiment
//! (§III.A), both planners on the same random trials.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::{Context, Result};
use planner::{PlannerConfig, Policy, Scene};
use serde_json::{Value, json};

use crate::charts::{BarGroup, bar_chart};
use crate::trials::{Record, run_all};
use crate::{load, root, scene_files, write};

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
    /// Also write the summary into docs/data/ and the chart into docs/figures/.
    #[arg(long)]
    docs: bool,
}

/// The paper's numbers for a scene: (shortest solved, all solved, mean time s).
fn paper_figures(scene: &str) -> Option<(usize, usize, f64)> {
    match scene {
        "narrow-passage" => Some((771, 987, 8.07)),
        "large-obstacle" => Some((906, 977, 0.089)),
        _ => None,
    }
}

/// Summary of one planner on one scene.
#[derive(Debug, Clone)]
struct Summary {
    policy: Policy,
    trials: usize,
    solved: usize,
    continuous_valid: usize,
    mean_time: f64,
    mean_time_solved: f64,
    failures: BTreeMap<String, usize>,
    evaluations: u64,
}

fn summarise(policy: Policy, records: &[&Record]) -> Summary {
    let solved: Vec<&&Record> = records.iter().filter(|r| r.solved).collect();
    let mean = |xs: &mut dyn Iterator<Item = f64>| {
        let (s, n) = xs.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
        if n > 0 { s / n as f64 } else { f64::NAN }
    };
    let mut failures = BTreeMap::new();
    for r in records.iter().filter(|r| !r.solved) {
        *failures
            .entry(r.failure.clone().unwrap_or_else(|| "unknown".into()))
            .or_insert(0) += 1;
    }
    Summary {
        policy,
        trials: records.len(),
        solved: solved.len(),
        continuous_valid: solved.iter().filter(|r| r.continuous_valid).count(),
        mean_time: mean(&mut records.iter().map(|r| r.time_s)),
        mean_time_solved: mean(&mut solved.iter().map(|r| r.time_s)),
        failures,
        evaluations: records.iter().map(|r| r.evaluations).sum(),
    }
}

impl Summary {
    fn to_json(&self) -> Value {
        json!({
            "planner": self.policy.name(),
            "trials": self.trials,
            "solved": self.solved,
            "continuous_valid": self.continuous_valid,
            "mean_time_s": self.mean_time,
            "mean_time_solved_s": self.mean_time_solved,
            "failures": self.failures,
            "evaluations": self.evaluations,
        })
    }
}

pub fn run(args: &RobustnessArgs) -> Result<()> {
    let scenes = if args.scenes.is_empty() {
        scene_files()?
    } else {
        args.scenes.clone()
    };
    let threads = args.threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |t| t as usize,
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the worker threads")?;
    let policies = [Policy::ShortestOnly, Policy::AllClasses];
    let t_all = Instant::now();
    let mut docs_summary = Vec::new();
    for file in &scenes {
        let scene = load(file)?;
        let mut config = PlannerConfig::paper(&scene, Policy::AllClasses);
        config.class_attempts = args.class_attempts as usize;
        let kind = crate::experiments::mutation_kind(&args.mutation)?;
        config.lmp = planner::lmp::LmpConfig::paper(
            &scene,
            planner::lmp::DEFAULT_BASE_MUTATION,
            planner::lmp::DEFAULT_DISTAL_MUTATION,
            kind,
        );
        config.lmp.continuous_motion = args.continuous;
        println!(
            "\n{}: {} trials, seed {}, {} threads",
            scene.name, args.trials, args.seed, threads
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
        let results =
            pool.install(|| run_all(&scene, &config, args.seed, args.trials, &progress))?;
        if let Some(b) = &bar {
            b.finish_and_clear();
        }
        let wall = t0.elapsed().as_secs_f64();
        let records: Vec<&Record> = results.iter().flat_map(|(_, rs)| rs.iter()).collect();
        let summaries: Vec<Summary> = policies
            .iter()
            .map(|&p| {
                let rs: Vec<&Record> = records.iter().copied().filter(|r| r.policy == p).collect();
                summarise(p, &rs)
            })
            .collect();
        print_table(&scene, &summaries, wall);
        let out = args
            .out
            .clone()
            .map(|d| {
                if scenes.len() > 1 {
                    d.join(&scene.name)
                } else {
                    d
                }
            })
            .unwrap_or_else(|| {
                root()
                    .join("target/experiments")
                    .join(format!("{}-{}", scene.name, args.seed))
            });
        write_outputs(
            &out, file, &scene, args, threads, &config, &records, &summaries, wall,
        )?;
        docs_summary.push(json!({
            "scene": scene.name,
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
        write(
            &root().join("docs/data/robustness.json"),
            &serde_json::to_string_pretty(&data)?,
        )?;
        redraw_docs_chart()?;
    }
    Ok(())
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
    println!(
        "  {:<10} {:>12} {:>18} {:>14} {:>16}   failures",
        "planner", "solved", "continuous-valid", "mean time", "mean (solved)"
    );
    for s in summaries {
        let failures: Vec<String> = s.failures.iter().map(|(k, v)| format!("{k} {v}")).collect();
        println!(
            "  {:<10} {:>12} {:>18} {:>12.1}ms {:>14.1}ms   {}",
            s.policy.name(),
            format!("{}/{}", s.solved, s.trials),
            format!("{}/{}", s.continuous_valid, s.solved),
            s.mean_time * 1e3,
            s.mean_time_solved * 1e3,
            if failures.is_empty() {
                "-".to_string()
            } else {
                failures.join(", ")
            }
        );
    }
    if let Some((short, all, t)) = paper_figures(&scene.name) {
        println!(
            "  {:<10} {:>12} {:>18} {:>12.1}ms   (Java, 2.6 GHz Core i5; shortest {short}/1000)",
            "paper",
            format!("{all}/1000"),
            "-",
            t * 1e3
        );
    }
    println!("  wall time {wall:.1} s");
}

#[allow(clippy::too_many_arguments)]
fn write_outputs(
    out: &Path,
    file: &Path,
    scene: &Scene,
    args: &RobustnessArgs,
    threads: usize,
    config: &PlannerConfig,
    records: &[&Record],
    summaries: &[Summary],
    wall: f64,
) -> Result<()> {
    let mut lines = String::new();
    for r in records {
        lines.push_str(&r.to_json(args.seed).to_string());
        lines.push('\n');
    }
    write(&out.join("records.jsonl"), &lines)?;
    let params = json!({
        "task": "robustness",
        "scene_file": file.display().to_string(),
        "scene": scene.name,
        "trials": args.trials,
        "seed": args.seed,
        "threads": threads,
        "rerun": format!(
            "cargo xtask robustness --scene {} --trials {} --seed {} --class-attempts {} --mutation {}{}",
            file.display(),
            args.trials,
            args.seed,
            args.class_attempts,
            args.mutation,
            if args.continuous { " --continuous" } else { "" }
        ),
        "planner_config": format!("{config:?}"),
        "wall_time_s": wall,
        "summaries": summaries.iter().map(Summary::to_json).collect::<Vec<_>>(),
        "version": env!("CARGO_PKG_VERSION"),
    });
    write(
        &out.join("params.json"),
        &serde_json::to_string_pretty(&params)?,
    )?;
    write(
        &out.join("chart.svg"),
        &chart(&[(scene.name.clone(), summaries.to_vec())]),
    )?;
    write(
        &out.join("benchmark.log"),
        &ompl_log(scene, args, threads, records, wall)?,
    )?;
    check_with_ompl(out, args.trials);
    Ok(())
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
            let pct = |p: Policy| {
                sums.iter()
                    .find(|s| s.policy == p)
                    .map(|s| 100.0 * s.solved as f64 / s.trials.max(1) as f64)
            };
            let paper = paper_figures(name);
            BarGroup {
                label: name.clone(),
                values: vec![
                    pct(Policy::ShortestOnly),
                    pct(Policy::AllClasses),
                    paper.map(|(s, _, _)| s as f64 / 10.0),
                    paper.map(|(_, a, _)| a as f64 / 10.0),
                ],
            }
        })
        .collect();
    bar_chart(
        "Solved trials (%): shortest class only vs all classes",
        "solved (%)",
        &[
            ("hgpp, shortest only", "#e76f51", false),
            ("hgpp, all classes", "#2a9d8f", false),
            ("paper, shortest only", "#e76f51", true),
            ("paper, all classes", "#2a9d8f", true),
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
            .map(|p| Summary {
                policy: if p["planner"] == "shortest" {
                    Policy::ShortestOnly
                } else {
                    Policy::AllClasses
                },
                trials: p["trials"].as_u64().unwrap_or(0) as usize,
                solved: p["solved"].as_u64().unwrap_or(0) as usize,
                continuous_valid: 0,
                mean_time: 0.0,
                mean_time_solved: 0.0,
                failures: BTreeMap::new(),
                evaluations: 0,
            })
            .collect();
        runs.push((name, sums));
    }
    write(&root().join("docs/figures/robustness.svg"), &chart(&runs))
}

fn ompl_log(
    scene: &Scene,
    args: &RobustnessArgs,
    threads: usize,
    records: &[&Record],
    wall: f64,
) -> Result<String> {
    use crate::ompl::{Experiment, PlannerBlock, PropertyType, Value as V, standard_properties};
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|_| "unknown".into());
    let date_unix_s = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let experiment = Experiment {
        name: format!("hgpp-robustness-{}", scene.name),
        host,
        cpu: format!("{threads} threads"),
        date_unix_s,
        seed: args.seed,
        time_limit_s: 600.0,
        memory_limit_mb: 24576.0,
        run_count: args.trials,
        total_time_s: wall,
        version: format!("hgpp {}", env!("CARGO_PKG_VERSION")),
        setup: format!(
            "scene {}; trials drawn as in the paper: random free base, start and goal reachable by one GA inverse-kinematics run",
            scene.name
        ),
    };
    let mut properties = standard_properties();
    properties.extend([
        ("classes found".to_string(), PropertyType::Integer),
        ("classes tried".to_string(), PropertyType::Integer),
        ("generations".to_string(), PropertyType::Integer),
        ("evaluations".to_string(), PropertyType::Integer),
        ("continuous valid".to_string(), PropertyType::Boolean),
    ]);
    let blocks = [Policy::ShortestOnly, Policy::AllClasses]
        .iter()
        .map(|&p| PlannerBlock {
            name: format!("hgpp-{}", p.name()),
            params: vec![("policy".into(), p.name().into())],
            properties: properties.clone(),
            runs: records
                .iter()
                .filter(|r| r.policy == p)
                .map(|r| {
                    vec![
                        V::Real(r.time_s),
                        V::Boolean(r.solved),
                        V::Boolean(false),
                        V::Real(if r.solved { r.path_length } else { f64::NAN }),
                        V::Real(f64::NAN),
                        V::Integer(r.configurations.saturating_sub(1) as i64),
                        V::Integer(r.classes_found as i64),
                        V::Real(f64::NAN),
                        V::Boolean(r.solved),
                        V::Integer(r.classes_found as i64),
                        V::Integer(r.classes_tried as i64),
                        V::Integer(r.generations as i64),
                        V::Integer(r.evaluations as i64),
                        V::Boolean(r.continuous_valid),
                    ]
                })
                .collect(),
        })
        .collect::<Vec<_>>();
    // The strict writer: a malformed row is a bug here, not something to repair.
    crate::ompl::try_write_log(&experiment, &blocks, &crate::ompl::LogExtras::default())
        .map_err(|e| anyhow::anyhow!("cannot write the OMPL log: {e}"))
}
