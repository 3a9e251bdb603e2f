//! `cargo xtask long-arms`: the long-arm benchmark (`evaluate::long_arms`),
//! planners side by side on OMPL's planar-manipulator worlds for arms of
//! 10 to 1,000 links, and on the paper's scenes with their arm split into
//! more links.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use drawing::{LinePoint, LineSeries, line_chart_loglog, plan_figure, render_scene_titled};
use evaluate::long_arms::{
    ArmSummary, GOAL_TOLERANCE, Lineup, LongArmRun, World, goal_configurations, plan_world,
    run_split, run_worlds, straight, summarize,
};
use evaluate::summary::Summary;
use planner::{PlannerEntry, PlannerOptions};
use serde_json::{Value, json};

use crate::files::{load, root, write};
use crate::robustness::print_rows;

/// Arguments of the long-arms task.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Writes records.jsonl, summary.json, long-arms-chart.svg, a plan picture per world \
at each --draw-links size (long-arms-WORLD-N.svg), and goals/WORLD-N.txt: per world \
and arm, the last configuration of hgpp's solved plan of the lowest solved seed, one \
line of comma-separated joint angles in radians (relative, within [-pi, pi]), to give \
OMPL's demo as a goal state instead of its IK goal sampler. OMPL's corridor has its \
goal inside a block from 112 links on: those arms are skipped (summary.json lists them).")]
pub struct LongArmArgs {
    /// Planners to run side by side.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "hgpp,rrt-connect",
        value_parser = clap::builder::TypedValueParser::try_map(
            clap::builder::PossibleValuesParser::new(planner::registry().iter().map(|e| e.name)),
            |name: String| planner::parse_planner_name(&name),
        )
    )]
    planners: Vec<&'static PlannerEntry>,
    /// OMPL's worlds to plan.
    #[arg(long, value_delimiter = ',', default_value = "corridor,constricted",
          value_parser = ["corridor", "constricted"])]
    worlds: Vec<String>,
    /// Arm sizes (links) in OMPL's worlds.
    #[arg(long, value_delimiter = ',', default_value = "10,20,30,50,100,200,500,1000",
          value_parser = clap::value_parser!(u32).range(2..=1000))]
    links: Vec<u32>,
    /// Runs per world, arm and planner, seeds 0, 1, … (0: no world runs).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(0..=10_000))]
    seeds: u64,
    /// Time limit per run in OMPL's worlds, seconds.
    #[arg(long, default_value_t = 10.0)]
    time_limit: f64,
    /// Iterations of the c-space search per run (default: none, the time
    /// limit decides, as OMPL's planners have no cap; hgpp then tries its
    /// proof of infeasibility before its fallback).
    #[arg(long)]
    iterations: Option<usize>,
    /// The paper's scenes whose arm is split (default: scenes/large-obstacle.ron
    /// and scenes/narrow-passage.ron).
    #[arg(long = "scene")]
    scenes: Vec<PathBuf>,
    /// Links the paper scenes' arm is split into (equal links, the same length in all).
    #[arg(long, value_delimiter = ',', default_value = "6,12,24,48,96",
          value_parser = clap::value_parser!(u32).range(1..=1000))]
    split: Vec<u32>,
    /// Random trials per paper scene and split (the paper's protocol; 0: none).
    #[arg(long, default_value_t = 100)]
    trials: usize,
    /// Seed of the paper scenes' trial generator (as `robustness --seed`).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Time limit per trial on the paper's scenes, seconds (as `robustness`).
    #[arg(long, default_value_t = 2.0)]
    trial_time_limit: f64,
    /// Arm sizes whose hgpp plan of seed 0 is drawn, per world.
    #[arg(long, value_delimiter = ',', default_value = "100,1000")]
    draw_links: Vec<usize>,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    threads: Option<u32>,
    /// Output directory (default: target/experiments/long-arms/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write the summary to docs/data/long-arms.json and the pictures to docs/figures/.
    #[arg(long)]
    docs: bool,
}

/// A positive number of seconds.
fn seconds(s: f64, flag: &str) -> Result<Duration> {
    Duration::try_from_secs_f64(s)
        .ok()
        .filter(|d| !d.is_zero())
        .with_context(|| format!("{flag} must be a positive number of seconds, not {s}"))
}

pub fn run(args: &LongArmArgs) -> Result<()> {
    let time_limit = seconds(args.time_limit, "--time-limit")?;
    let trial_limit = seconds(args.trial_time_limit, "--trial-time-limit")?;
    let (threads, pool) = crate::worker_pool(args.threads)?;
    let worlds: Vec<World> = args
        .worlds
        .iter()
        .filter_map(|w| World::from_name(w))
        .collect();
    let links: Vec<usize> = args.links.iter().map(|&n| n as usize).collect();
    let splits: Vec<usize> = args.split.iter().map(|&n| n as usize).collect();
    let names: Vec<&str> = args.planners.iter().map(|e| e.name).collect();
    let options = PlannerOptions {
        rrt_iterations: args.iterations,
        ..PlannerOptions::default()
    };
    let scene_files = if args.scenes.is_empty() {
        ["large-obstacle", "narrow-passage"]
            .map(|s| root().join(format!("scenes/{s}.ron")))
            .to_vec()
    } else {
        args.scenes.clone()
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| root().join("target/experiments/long-arms"));
    let t0 = Instant::now();

    println!(
        "long-arms: {} in OMPL's {:?} worlds, arms of {:?} links, {} seeds, {} s limit, goal within {GOAL_TOLERANCE}; {} threads",
        names.join(", "),
        args.worlds,
        links,
        args.seeds,
        args.time_limit,
        threads
    );
    // The arms each world defines (OMPL's corridor has its goal inside a
    // block from 112 links on): the others are skipped, and said so.
    let mut arms = Vec::new();
    let mut skipped = Vec::new();
    for &world in &worlds {
        for &n in &links {
            match world.scene(n) {
                Ok(_) => arms.push((world, n)),
                Err(e) => {
                    let why = format!("{:#}", anyhow::Error::from(e));
                    println!(
                        "{}-{n}: not run, the demo's world is not valid: {why}",
                        world.name()
                    );
                    skipped.push(json!({ "world": world.name(), "links": n, "why": why }));
                }
            }
        }
    }
    let mut runs = if args.seeds > 0 {
        pool.install(|| {
            let lineup = Lineup {
                planners: &args.planners,
                options: &options,
                time_limit: Some(time_limit),
            };
            run_worlds(&arms, &lineup, 0..args.seeds)
        })?
    } else {
        Vec::new()
    };
    let world_wall = t0.elapsed().as_secs_f64();
    let world_summaries = summarize(&runs, &names);
    for arm in &world_summaries {
        println!("\n{}, {} links:", arm.world, arm.links);
        print_rows(&arm.planners);
    }
    println!("\nOMPL's worlds: {world_wall:.1} s wall time");

    let mut scene_summaries = Vec::new();
    if args.trials > 0 && !splits.is_empty() {
        for file in &scene_files {
            let scene = load(file)?;
            println!(
                "\n{}: the arm split into {:?} links, {} trials (seed {}), {} s limit",
                scene.name(),
                splits,
                args.trials,
                args.seed,
                args.trial_time_limit
            );
            let total = args.trials * splits.len();
            let done = AtomicUsize::new(0);
            let every = (total / 10).max(1);
            let progress = || {
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                if n.is_multiple_of(every) || n == total {
                    println!("  {n}/{total} trials planned");
                }
            };
            let t = Instant::now();
            let split_runs = pool.install(|| {
                let lineup = Lineup {
                    planners: &args.planners,
                    options: &options,
                    time_limit: Some(trial_limit),
                };
                run_split(
                    &scene,
                    &splits,
                    &lineup,
                    0..args.trials,
                    args.seed,
                    &progress,
                )
            })?;
            let summaries = summarize(&split_runs, &names);
            for arm in &summaries {
                println!("\n{}, {} links:", arm.world, arm.links);
                print_rows(&arm.planners);
            }
            println!("  wall time {:.1} s", t.elapsed().as_secs_f64());
            scene_summaries.extend(summaries);
            runs.extend(split_runs);
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    println!("\nwhole run: {wall:.1} s wall time on {threads} threads");

    let mut lines = String::new();
    for r in &runs {
        // A world run's seed is its own; a paper scene's, the trials'.
        let seed = if is_world(r) {
            r.record.trial.index as u64
        } else {
            args.seed
        };
        lines.push_str(&r.to_json(seed).to_string());
        lines.push('\n');
    }
    write(&out.join("records.jsonl"), &lines)?;
    let data = json!({
        "task": "long-arms",
        "command": command(args),
        "threads": threads,
        "wall_time_s": wall,
        "times": "median, mean and p95 over every run; an unsolved run counts at the time it stopped (its time limit, or earlier); median_unsolved: the median run is unsolved, so the median is a lower bound",
        "goal_tolerance": GOAL_TOLERANCE,
        "time_limit_s": args.time_limit,
        "trial_time_limit_s": args.trial_time_limit,
        "worlds": world_summaries.iter().map(ArmSummary::to_json).collect::<Vec<_>>(),
        "skipped": skipped,
        "scenes": scene_summaries.iter().map(ArmSummary::to_json).collect::<Vec<_>>(),
    });
    let text = serde_json::to_string_pretty(&data)?;
    write(&out.join("summary.json"), &text)?;
    let chart = chart(&data);
    write(&out.join("long-arms-chart.svg"), &chart)?;
    if args.docs {
        write(&root().join("docs/data/long-arms.json"), &text)?;
        write(&root().join("docs/figures/long-arms-chart.svg"), &chart)?;
    }

    // The goal configurations hgpp found, for OMPL.
    for (world, n, seed, q) in goal_configurations(&runs, "hgpp") {
        // Shortest round-trip decimals: read back bit for bit.
        let angles: Vec<String> = q.iter().map(|a| format!("{a}")).collect();
        write(
            &out.join(format!("goals/{world}-{n}.txt")),
            &format!("{}\n", angles.join(",")),
        )?;
        println!("goal configuration of {world}-{n} (hgpp, seed {seed}) in goals/{world}-{n}.txt");
    }

    // hgpp's plan of seed 0 per world at the sizes asked for.
    if let Some(hgpp) = args.planners.iter().find(|e| e.name == "hgpp") {
        for &world in &worlds {
            for &n in args
                .draw_links
                .iter()
                .filter(|&&n| arms.contains(&(world, n)))
            {
                let svg = plan_picture(&runs, world, n, hgpp, &options, time_limit)?;
                let name = format!("long-arms-{}-{n}.svg", world.name());
                write(&out.join(&name), &svg)?;
                if args.docs {
                    write(&root().join("docs/figures").join(&name), &svg)?;
                }
            }
        }
    }
    println!("wrote {}", shown(&out));
    Ok(())
}

/// Whether `r` is a run of one of OMPL's worlds (not a paper scene).
fn is_world(r: &LongArmRun) -> bool {
    World::from_name(&r.world).is_some()
}

fn shown(path: &Path) -> String {
    path.strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string()
}

/// The command that reruns this run.
fn command(args: &LongArmArgs) -> String {
    let list = |v: &[u32]| {
        v.iter()
            .map(|n| n.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    format!(
        "cargo xtask long-arms --planners {} --worlds {} --links {} --seeds {} --time-limit {}{} --split {} --trials {} --seed {} --trial-time-limit {} --draw-links {}{}",
        args.planners
            .iter()
            .map(|e| e.name)
            .collect::<Vec<_>>()
            .join(","),
        args.worlds.join(","),
        list(&args.links),
        args.seeds,
        args.time_limit,
        args.iterations
            .map_or_else(String::new, |n| format!(" --iterations {n}")),
        list(&args.split),
        args.trials,
        args.seed,
        args.trial_time_limit,
        args.draw_links
            .iter()
            .map(|n| n.to_string())
            .collect::<Vec<_>>()
            .join(","),
        args.scenes
            .iter()
            .map(|f| format!(" --scene {}", f.display()))
            .collect::<String>()
    )
}

/// hgpp's plan of seed 0 on `world` at `n` links, drawn (planned again
/// with the run's seed and limit) when the run solved it; otherwise the
/// world with its start arm, marked unsolved.
fn plan_picture(
    runs: &[LongArmRun],
    world: World,
    n: usize,
    hgpp: &PlannerEntry,
    options: &PlannerOptions,
    time_limit: Duration,
) -> Result<String> {
    let record = runs
        .iter()
        .find(|r| {
            r.world == world.name()
                && r.links == n
                && r.record.planner == hgpp.name
                && r.record.trial.index == 0
        })
        .map(|r| &r.record);
    let scene = world.scene(n)?;
    let unsolved = |why: &str| {
        render_scene_titled(
            &scene,
            Some(&straight(n)),
            &format!(
                "{}: hgpp's plan of seed 0 is unsolved ({why}); the start arm shown",
                scene.name()
            ),
        )
    };
    let Some(record) = record else {
        return Ok(unsolved("not run"));
    };
    if !record.solved {
        return Ok(unsolved(record.failure.as_deref().unwrap_or("unknown")));
    }
    let (scene, _, plan) = plan_world(world, n, hgpp, options, Some(time_limit), 0)?;
    match plan {
        Ok(plan) if plan.solved() => {
            let every = (plan.configurations.len() / 12).max(1);
            Ok(plan_figure(&scene, scene.robot(), &plan, every))
        }
        Ok(plan) => Ok(unsolved(&format!(
            "when planned again for the picture: {}",
            plan.failure()
                .map(|f| f.kind().to_string())
                .unwrap_or_default()
        ))),
        Err(e) => Ok(unsolved(&e.to_string())),
    }
}

/// The log-log chart of median time against links, one line per world (or
/// scene) and planner, from a summary written by [`run`].
fn chart(data: &Value) -> String {
    const COLOURS: [&str; 4] = ["#264653", "#e76f51", "#2a9d8f", "#8d6cab"];
    let arms: Vec<&Value> = ["worlds", "scenes"]
        .iter()
        .flat_map(|k| data[k].as_array().into_iter().flatten())
        .collect();
    let mut worlds: Vec<&str> = Vec::new();
    let mut planners: Vec<String> = Vec::new();
    for arm in &arms {
        let w = arm["world"].as_str().unwrap_or("?");
        if !worlds.contains(&w) {
            worlds.push(w);
        }
        for p in arm["planners"].as_array().into_iter().flatten() {
            if let Some(s) = Summary::from_json(p)
                && !planners.contains(&s.planner)
            {
                planners.push(s.planner);
            }
        }
    }
    let mut series = Vec::new();
    for (wi, world) in worlds.iter().enumerate() {
        for (pi, planner) in planners.iter().enumerate() {
            let points: Vec<LinePoint> = arms
                .iter()
                .filter(|a| a["world"].as_str() == Some(world))
                .filter_map(|a| {
                    let p = a["planners"]
                        .as_array()?
                        .iter()
                        .find(|p| p["planner"].as_str() == Some(planner))?;
                    let s = Summary::from_json(p)?;
                    Some(LinePoint {
                        x: a["links"].as_f64()?,
                        y: s.median_time_s,
                        hollow: p["median_unsolved"].as_bool().unwrap_or(false),
                    })
                })
                .collect();
            if points.is_empty() {
                continue;
            }
            series.push(LineSeries {
                name: format!("{world}, {planner}"),
                colour: COLOURS[wi % COLOURS.len()].to_string(),
                dashed: pi % 2 == 1,
                points,
            });
        }
    }
    let limits = format!(
        "Limits: {} s per run in OMPL's worlds, {} s per trial on the paper's scenes.",
        data["time_limit_s"], data["trial_time_limit_s"]
    );
    line_chart_loglog(
        "Long arms: median planning time against links",
        "links (log)",
        "median time, s (log)",
        &series,
        &[
            "Median over every run, an unsolved run counted at the time it stopped. Open marker: the median run is unsolved,",
            "so the true median is higher (at or beyond the limit). Solid: hgpp; dashed: the other planner.",
            &limits,
            "OMPL's worlds: unit chain, self-collision, joints within ±π, goal within 1e-3. Paper scenes: the six-link arm cut into",
            "equal links, on the paper's random trials.",
        ],
    )
}

/// Redraws docs/figures/long-arms-chart.svg from docs/data/long-arms.json.
pub fn redraw_docs_chart() -> Result<()> {
    let path = root().join("docs/data/long-arms.json");
    let Ok(text) = std::fs::read_to_string(&path) else {
        println!("skipped the long-arms chart: no {}", path.display());
        return Ok(());
    };
    let data: Value = serde_json::from_str(&text).context("docs/data/long-arms.json")?;
    write(
        &root().join("docs/figures/long-arms-chart.svg"),
        &chart(&data),
    )
}
