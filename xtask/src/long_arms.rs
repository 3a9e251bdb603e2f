//! `cargo xtask corridors`: the long-arm corridor benchmark (OMPL's planar
//! manipulator "corridor", `evaluate::corridors`), the certified planners
//! side by side on arms of 10, 20 and 30 links.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use drawing::plan_figure;
use evaluate::corridors::{corridor_scene, run_corridors, straight};
use evaluate::summary::Summary;
use planner::{Hgpp, HgppConfig, Planner, PlannerOptions, PlanningContext, Problem, Stop};
use serde_json::json;

use crate::files::{root, write};
use crate::robustness::print_rows;

/// Arguments of the corridors task.
#[derive(clap::Args, Debug)]
pub struct CorridorArgs {
    /// Arm sizes (links).
    #[arg(long, value_delimiter = ',', default_value = "10,20,30",
          value_parser = clap::value_parser!(u32).range(2..=200))]
    links: Vec<u32>,
    /// Runs per arm and planner, seeds 0, 1, ….
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    seeds: u64,
    /// Time limit per run, seconds.
    #[arg(long, default_value_t = 10.0)]
    time_limit: f64,
    /// Iterations of the c-space search per run: a cap above what the time
    /// limit allows (OMPL's planners have none), so that the limit decides.
    /// At 200,000 the 30-link arm's last seeds stopped after 2 to 3 s.
    #[arg(long, default_value_t = 1_000_000)]
    iterations: usize,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    threads: Option<u32>,
    /// Output directory (default: target/experiments/corridors/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write the summary into docs/data/ and a plan per arm into docs/figures/.
    #[arg(long)]
    docs: bool,
}

pub fn run(args: &CorridorArgs) -> Result<()> {
    anyhow::ensure!(
        args.time_limit.is_finite() && args.time_limit > 0.0,
        "--time-limit must be a positive number of seconds, not {}",
        args.time_limit
    );
    let (threads, pool) = crate::worker_pool(args.threads)?;
    let links: Vec<usize> = args.links.iter().map(|&n| n as usize).collect();
    let planners = ["hgpp", "rrt-connect"]
        .map(|name| planner::planner_entry(name).expect("hgpp and rrt-connect are registered"));
    let options = PlannerOptions {
        rrt_iterations: Some(args.iterations),
        ..PlannerOptions::default()
    };
    let time_limit = Duration::from_secs_f64(args.time_limit);
    println!(
        "corridors: arms of {:?} links, {} seeds, {} s limit, {} threads",
        links, args.seeds, args.time_limit, threads
    );
    let t0 = Instant::now();
    let records = pool
        .install(|| run_corridors(&planners, &options, Some(time_limit), &links, 0..args.seeds))?;
    let wall = t0.elapsed().as_secs_f64();
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| root().join("target/experiments/corridors"));
    let mut lines = String::new();
    let mut summary = Vec::new();
    for &n in &links {
        let of_arm: Vec<_> = records
            .iter()
            .filter(|(m, _)| *m == n)
            .map(|(_, r)| r)
            .collect();
        let summaries: Vec<Summary> = planners
            .iter()
            .map(|k| Summary::of(k.name, &of_arm))
            .collect();
        println!("\ncorridor, {n} links:");
        print_rows(&summaries);
        for r in &of_arm {
            let mut line = r.to_json(r.trial.index as u64);
            line["links"] = json!(n);
            lines.push_str(&line.to_string());
            lines.push('\n');
        }
        summary.push(json!({
            "links": n,
            "planners": summaries.iter().map(Summary::to_json).collect::<Vec<_>>(),
        }));
    }
    println!("\nwall time {wall:.1} s on {threads} threads");
    write(&out.join("records.jsonl"), &lines)?;
    let data = json!({
        "task": "corridors",
        "command": format!(
            "cargo xtask corridors --links {} --seeds {} --time-limit {} --iterations {}",
            links.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(","),
            args.seeds, args.time_limit, args.iterations
        ),
        "threads": threads,
        "wall_time_s": wall,
        "arms": summary,
    });
    write(
        &out.join("summary.json"),
        &serde_json::to_string_pretty(&data)?,
    )?;
    if args.docs {
        write(
            &root().join("docs/data/corridors.json"),
            &serde_json::to_string_pretty(&data)?,
        )?;
        // One hgpp plan per arm, seed 0, drawn.
        for &n in &links {
            let scene = corridor_scene(n)?;
            let options = PlannerOptions {
                collision: Some(evaluate::corridors::collision()),
                ..options.clone()
            };
            let config = HgppConfig::for_robot(&scene, scene.robot()).with_options(&options);
            let planner = Hgpp::new(PlanningContext::new(scene.clone())?, config);
            let goal = scene
                .query()
                .map(|q| q.goal)
                .context("the corridor has a query")?;
            let problem = Problem::from_configuration(scene.robot().clone(), straight(n), goal);
            let plan = planner.plan(&problem, &Stop::after(time_limit), 0)?;
            let every = (plan.configurations.len() / 12).max(1);
            write(
                &root().join(format!("docs/figures/corridor-{n}.svg")),
                &plan_figure(&scene, scene.robot(), &plan, every),
            )?;
        }
    }
    Ok(())
}
