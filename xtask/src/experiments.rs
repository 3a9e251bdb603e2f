//! The GA experiments of the paper's §III.B: the mutation-rate sweep
//! (Fig. 10) and population reuse against random initial populations
//! (Fig. 11).
//!
//! The measurements are `evaluate::experiments`'; this module parses the
//! arguments, prints the results, and writes the data and the charts.

use std::path::PathBuf;

use anyhow::{Context, Result};
use drawing::{BarGroup, bar_chart, heat_map};
use evaluate::TrialProtocol;
use evaluate::experiments::{
    RATES, ReuseComparison, SweepCell, parse_sweep_csv, prepare_trials, rank_cells, sweep_csv,
    sweep_grid,
};
use planner::{MutationKind, Paper, PaperConfig, PlanningContext, Policy};
use serde_json::json;

use crate::files::{load, root, write};

fn default_scene() -> PathBuf {
    root().join("scenes/narrow-passage.ron")
}

/// Arguments of the mutation sweep.
#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    /// Runs (random trials) per rate pair.
    #[arg(long, default_value_t = 100)]
    runs: usize,
    /// Scene (default: the narrow passage, as in the paper's Fig. 10).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Seed of the trials.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Mutation operator: gaussian (default) or reset.
    #[arg(long, default_value = "gaussian")]
    mutation: String,
    /// Also write the data into docs/data/ and the heat maps into docs/figures/.
    #[arg(long)]
    docs: bool,
}

pub fn mutation_kind(name: &str) -> Result<MutationKind> {
    match name {
        "gaussian" => Ok(MutationKind::default()),
        "reset" => Ok(MutationKind::UniformReset),
        other => anyhow::bail!("unknown mutation `{other}`: use gaussian or reset"),
    }
}

pub fn mutation_sweep(args: &SweepArgs) -> Result<()> {
    let file = args.scene.clone().unwrap_or_else(default_scene);
    let scene = load(&file)?;
    let kind = mutation_kind(&args.mutation)?;
    let planner = Paper::new(
        PlanningContext::new(scene.clone())?,
        PaperConfig::for_robot(&scene, scene.robot(), Policy::AllClasses),
    );
    let t0 = std::time::Instant::now();
    let prepared = prepare_trials(&TrialProtocol::new(&planner, args.seed), args.runs)?;
    println!(
        "mutation sweep on {}: {} rate pairs × {} runs (the trials of {} drawn whose start was solved; {} mutation)",
        scene.name(),
        RATES.len() * RATES.len(),
        prepared.len(),
        args.runs,
        args.mutation
    );
    let mut cells = Vec::new();
    for &b in &RATES {
        for &d in &RATES {
            cells.push(SweepCell::measure(&planner, &prepared, (b, d), kind));
        }
        println!("  base rate {b} done ({:.0} s)", t0.elapsed().as_secs_f64());
    }
    let csv = sweep_csv(&cells);
    let out = root().join("target/experiments").join(format!(
        "mutation-sweep-{}-{}",
        scene.name(),
        args.seed
    ));
    write(&out.join("mutation-sweep.csv"), &csv)?;
    for (name, svg) in sweep_maps(&cells, scene.name()) {
        write(&out.join(name), &svg)?;
    }
    let ranked = rank_cells(&cells);
    println!("best pairs (sum of ranks over the three criteria):");
    println!("  base  distal  reached  gens/goal  joint var (rad)");
    for (_, c) in ranked.iter().take(8) {
        println!(
            "  {:<5} {:<7} {:>6.1}%  {:>9.1}  {:>10.4}",
            c.base, c.distal, c.reached_pct, c.generations_per_goal, c.joint_variation
        );
    }
    println!("wall time {:.1} s", t0.elapsed().as_secs_f64());
    if args.docs {
        write(&root().join("docs/data/mutation-sweep.csv"), &csv)?;
        for (name, svg) in sweep_maps(&cells, scene.name()) {
            write(&root().join("docs/figures").join(name), &svg)?;
        }
    }
    Ok(())
}

fn sweep_maps(cells: &[SweepCell], scene: &str) -> Vec<(&'static str, String)> {
    let grid = |key: fn(&SweepCell) -> f64| sweep_grid(cells, key);
    let (x, y) = ("distal joint mutation rate", "base joint mutation rate");
    vec![
        (
            "mutation-sweep-reached.svg",
            heat_map(
                &format!("Intermediate goals reached (%), {scene}"),
                x,
                y,
                &RATES,
                &grid(|c| c.reached_pct),
                true,
            ),
        ),
        (
            "mutation-sweep-generations.svg",
            heat_map(
                &format!("Generations per goal, {scene}"),
                x,
                y,
                &RATES,
                &grid(|c| c.generations_per_goal),
                false,
            ),
        ),
        (
            "mutation-sweep-joint-variation.svg",
            heat_map(
                &format!("Mean joint variation per goal (rad), {scene}"),
                x,
                y,
                &RATES,
                &grid(|c| c.joint_variation),
                false,
            ),
        ),
    ]
}

/// Arguments of the joint-variation comparison.
#[derive(clap::Args, Debug)]
pub struct JointVariationArgs {
    /// Random trials.
    #[arg(long, default_value_t = 100)]
    trials: usize,
    /// Scene (default: the narrow passage, as in the paper's Fig. 11).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Seed of the trials.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Also write the data into docs/data/ and the chart into docs/figures/.
    #[arg(long)]
    docs: bool,
}

pub fn joint_variation(args: &JointVariationArgs) -> Result<()> {
    let file = args.scene.clone().unwrap_or_else(default_scene);
    let scene = load(&file)?;
    let planner = Paper::new(
        PlanningContext::new(scene.clone())?,
        PaperConfig::for_robot(&scene, scene.robot(), Policy::AllClasses),
    );
    let t0 = std::time::Instant::now();
    let prepared = prepare_trials(&TrialProtocol::new(&planner, args.seed), args.trials)?;
    let c = ReuseComparison::measure(&planner, &prepared);
    println!(
        "joint variation on {} over {} trials (reuse vs random initial population):",
        scene.name(),
        c.trials
    );
    println!("  joint   reuse (rad)   random (rad)   ratio");
    for j in 0..c.reuse.len() {
        println!(
            "  {:<7} {:>11.4} {:>14.4} {:>7.2}×",
            j + 1,
            c.reuse[j],
            c.random[j],
            c.ratio[j]
        );
    }
    let (gw, gr) = c.generations_per_goal;
    println!(
        "  ratio range {:.2}× – {:.2}× (paper: 4–8×)",
        c.ratio.iter().copied().fold(f64::INFINITY, f64::min),
        c.ratio.iter().copied().fold(0.0, f64::max)
    );
    println!(
        "  generations per goal: reuse {gw:.1}, random {gr:.1} (paper: only slightly fewer with reuse)"
    );
    let (rw, rr) = c.goals_reached_pct;
    println!("  goals reached: reuse {rw:.1}%, random {rr:.1}%");
    println!("  wall time {:.1} s", t0.elapsed().as_secs_f64());
    let data = json!({
        "scene": scene.name(),
        "trials": args.trials,
        "measured_trials": c.trials,
        "seed": args.seed,
        "reuse": c.reuse,
        "random": c.random,
        "ratio": c.ratio,
        "generations_per_goal": {"reuse": gw, "random": gr},
        "goals_reached_pct": {"reuse": rw, "random": rr},
        "rerun": format!("cargo xtask joint-variation --trials {} --seed {}", args.trials, args.seed),
    });
    let out = root().join("target/experiments").join(format!(
        "joint-variation-{}-{}",
        scene.name(),
        args.seed
    ));
    write(
        &out.join("joint-variation.json"),
        &serde_json::to_string_pretty(&data)?,
    )?;
    write(&out.join("joint-variation.svg"), &joint_chart(&data))?;
    if args.docs {
        write(
            &root().join("docs/data/joint-variation.json"),
            &serde_json::to_string_pretty(&data)?,
        )?;
        write(
            &root().join("docs/figures/joint-variation.svg"),
            &joint_chart(&data),
        )?;
    }
    Ok(())
}

fn joint_chart(data: &serde_json::Value) -> String {
    let get = |k: &str| -> Vec<f64> {
        data[k]
            .as_array()
            .map(|a| a.iter().filter_map(|v| v.as_f64()).collect())
            .unwrap_or_default()
    };
    let (reuse, random) = (get("reuse"), get("random"));
    let groups: Vec<BarGroup> = reuse
        .iter()
        .zip(&random)
        .enumerate()
        .map(|(j, (a, b))| BarGroup {
            label: format!("joint {}", j + 1),
            values: vec![Some(*a), Some(*b)],
        })
        .collect();
    bar_chart(
        &format!(
            "Mean joint variation per intermediate goal, {}",
            data["scene"].as_str().unwrap_or("")
        ),
        "radians",
        &[
            ("population reuse (non-random)", "#2a9d8f", false),
            ("random initial population", "#e76f51", false),
        ],
        &groups,
        None,
    )
}

/// Redraws the GA charts in docs/figures from docs/data.
pub fn redraw_docs_charts() -> Result<()> {
    let sweep = root().join("docs/data/mutation-sweep.csv");
    match std::fs::read_to_string(&sweep) {
        Ok(text) => {
            for (name, svg) in sweep_maps(&parse_sweep_csv(&text), "narrow-passage") {
                write(&root().join("docs/figures").join(name), &svg)?;
            }
        }
        Err(_) => println!("skipped the sweep heat maps: no {}", sweep.display()),
    }
    let jv = root().join("docs/data/joint-variation.json");
    match std::fs::read_to_string(&jv) {
        Ok(text) => {
            let data: serde_json::Value =
                serde_json::from_str(&text).context("joint-variation.json")?;
            write(
                &root().join("docs/figures/joint-variation.svg"),
                &joint_chart(&data),
            )?;
        }
        Err(_) => println!("skipped the joint-variation chart: no {}", jv.display()),
    }
    Ok(())
}
