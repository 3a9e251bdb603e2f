//! The GA experiments of the paper's §III.B: the mutation-rate sweep
//! (Fig. 10) and population reuse against random initial populations
//! (Fig. 11).
//!
//! Both draw random trials exactly as the robustness task does (same seed,
//! same trials), solve each trial's start once with the planner's start-IK
//! settings, and then follow its shortest GPP path with the local planner
//! under every configuration compared, from that same start and population.
//! Every intermediate goal is attempted: early failure and the swept-region
//! check are off, because the criteria are measured per goal.

use std::path::PathBuf;

use anyhow::{Context, Result};
use ga::{Population, Problem};
use geometry::Point;
use planner::collision::CollisionChecker;
use planner::gpp::{GlobalPlanner, GppConfig};
use planner::lmp::{self, IkProblem, LmpConfig, MutationKind};
use planner::{PlannerConfig, Policy, Robot, Scene};
use rayon::prelude::*;
use serde_json::json;

use crate::charts::{BarGroup, bar_chart, heat_map};
use crate::trials::{Trial, draw_trial};
use crate::{load, root, write};

/// What following one path measured.
#[derive(Debug, Clone)]
struct LmpMetrics {
    goals: usize,
    reached: usize,
    generations: Vec<usize>,
    joint_variation: Vec<f64>,
}

/// A trial made ready for the LMP: its start solved, its shortest path found.
#[derive(Debug, Clone)]
struct Prepared {
    trial: Trial,
    robot: Robot,
    start: Vec<f64>,
    population: Population,
    path: Vec<Point>,
}

/// Draws trial `i` and solves its start as the planner would (up to
/// `start_attempts` runs of the start-IK settings); `None` when the start is
/// not solved or the graph has no path.
fn prepare(scene: &Scene, gpp: &GlobalPlanner, seed: u64, i: usize) -> Result<Option<Prepared>> {
    let config = PlannerConfig::paper(scene, Policy::AllClasses);
    let start_config = config.start_ik_config();
    let trial = draw_trial(scene, seed, i, &start_config)?;
    let robot = Robot {
        base: trial.base,
        links: scene.robot.links.clone(),
    };
    let mut rng = planner::hierarchical::stream(trial.plan_seed, 0);
    let checker = CollisionChecker::new(scene, start_config.collision);
    let problem = IkProblem::new(&robot, checker, trial.start, start_config.v_max)
        .with_collision_floor(start_config.goal_tolerance);
    for _ in 0..config.start_attempts.max(1) {
        let mut population =
            Population::random(problem.domains(), start_config.population, &mut rng)?;
        let start = lmp::solve_ik(&problem, &mut population, &start_config, &mut rng);
        if start.reached {
            let classes = gpp
                .classes(trial.start, trial.goal, &GppConfig::default())
                .map_err(|e| anyhow::anyhow!("{e}"))?;
            return Ok(classes.classes.first().map(|c| Prepared {
                path: c.path.clone(),
                trial,
                robot,
                start: start.angles,
                population,
            }));
        }
    }
    Ok(None)
}

/// The prepared trials `0..n` of `seed` (those whose start is solved).
fn prepare_all(scene: &Scene, gpp: &GlobalPlanner, seed: u64, n: usize) -> Result<Vec<Prepared>> {
    let all: Vec<Option<Prepared>> = (0..n)
        .into_par_iter()
        .map(|i| prepare(scene, gpp, seed, i))
        .collect::<Result<_>>()?;
    Ok(all.into_iter().flatten().collect())
}

/// Follows the prepared trial's shortest path with `config`.
fn follow(scene: &Scene, p: &Prepared, config: &LmpConfig) -> LmpMetrics {
    let mut config = config.clone();
    config.fail_factor = f64::INFINITY;
    config.swept_region_check = false;
    let mut rng = planner::hierarchical::stream(p.trial.plan_seed, 1);
    let run = lmp::follow_path(
        scene,
        &p.robot,
        &p.path,
        &p.start,
        p.population.clone(),
        &config,
        &mut rng,
    );
    LmpMetrics {
        goals: run.goals.len(),
        reached: run.goals_reached,
        generations: run.generations_per_goal,
        joint_variation: lmp::mean_joint_variation(&run.configurations),
    }
}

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

/// The rate grid of the paper: 0.01, then 0.1 to 0.9.
const RATES: [f64; 10] = [0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9];

pub fn mutation_kind(name: &str) -> Result<MutationKind> {
    match name {
        "gaussian" => Ok(MutationKind::default()),
        "reset" => Ok(MutationKind::UniformReset),
        other => anyhow::bail!("unknown mutation `{other}`: use gaussian or reset"),
    }
}

/// One cell of the sweep: averages over the runs.
#[derive(Debug, Clone, Copy)]
struct Cell {
    base: f64,
    distal: f64,
    reached_pct: f64,
    generations_per_goal: f64,
    joint_variation: f64,
    runs: usize,
}

pub fn mutation_sweep(args: &SweepArgs) -> Result<()> {
    let file = args.scene.clone().unwrap_or_else(default_scene);
    let scene = load(&file)?;
    let kind = mutation_kind(&args.mutation)?;
    let gpp = GlobalPlanner::new(&scene).map_err(|e| anyhow::anyhow!("{e}"))?;
    let t0 = std::time::Instant::now();
    let prepared = prepare_all(&scene, &gpp, args.seed, args.runs)?;
    println!(
        "mutation sweep on {}: {} rate pairs × {} runs (the trials of {} drawn whose start was solved; {} mutation)",
        scene.name,
        RATES.len() * RATES.len(),
        prepared.len(),
        args.runs,
        args.mutation
    );
    let mut cells = Vec::new();
    for &b in &RATES {
        for &d in &RATES {
            let config = LmpConfig::paper(&scene, b, d, kind);
            let metrics: Vec<LmpMetrics> = prepared
                .par_iter()
                .map(|p| follow(&scene, p, &config))
                .collect();
            let goals: usize = metrics.iter().map(|m| m.goals).sum();
            let reached: usize = metrics.iter().map(|m| m.reached).sum();
            let gens: usize = metrics.iter().flat_map(|m| m.generations.iter()).sum();
            let jv: Vec<f64> = metrics
                .iter()
                .filter(|m| !m.joint_variation.is_empty())
                .map(|m| m.joint_variation.iter().sum::<f64>() / m.joint_variation.len() as f64)
                .collect();
            cells.push(Cell {
                base: b,
                distal: d,
                reached_pct: 100.0 * reached as f64 / goals.max(1) as f64,
                generations_per_goal: gens as f64 / goals.max(1) as f64,
                joint_variation: jv.iter().sum::<f64>() / jv.len().max(1) as f64,
                runs: metrics.len(),
            });
        }
        println!("  base rate {b} done ({:.0} s)", t0.elapsed().as_secs_f64());
    }
    let csv = sweep_csv(&cells);
    let out = root()
        .join("target/experiments")
        .join(format!("mutation-sweep-{}-{}", scene.name, args.seed));
    write(&out.join("mutation-sweep.csv"), &csv)?;
    for (name, svg) in sweep_maps(&cells, &scene.name) {
        write(&out.join(name), &svg)?;
    }
    // The best pairs: rank by each criterion, then by the sum of the ranks.
    let mut ranked: Vec<(usize, Cell)> = cells
        .iter()
        .map(|c| {
            let rank = |key: &dyn Fn(&Cell) -> f64, higher: bool| {
                cells
                    .iter()
                    .filter(|o| {
                        if higher {
                            key(o) > key(c)
                        } else {
                            key(o) < key(c)
                        }
                    })
                    .count()
            };
            let r = rank(&|x| x.reached_pct, true)
                + rank(&|x| x.generations_per_goal, false)
                + rank(&|x| x.joint_variation, false);
            (r, *c)
        })
        .collect();
    ranked.sort_by_key(|(r, c)| (*r, (c.base * 100.0) as i64, (c.distal * 100.0) as i64));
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
        for (name, svg) in sweep_maps(&cells, &scene.name) {
            write(&root().join("docs/figures").join(name), &svg)?;
        }
    }
    Ok(())
}

fn sweep_csv(cells: &[Cell]) -> String {
    let mut csv = String::from(
        "base_rate,distal_rate,goals_reached_pct,generations_per_goal,joint_variation_rad,runs\n",
    );
    for c in cells {
        csv.push_str(&format!(
            "{},{},{:.3},{:.3},{:.6},{}\n",
            c.base, c.distal, c.reached_pct, c.generations_per_goal, c.joint_variation, c.runs
        ));
    }
    csv
}

fn sweep_maps(cells: &[Cell], scene: &str) -> Vec<(&'static str, String)> {
    let grid = |key: fn(&Cell) -> f64| -> Vec<Vec<f64>> {
        RATES
            .iter()
            .map(|&b| {
                RATES
                    .iter()
                    .map(|&d| {
                        cells
                            .iter()
                            .find(|c| c.base == b && c.distal == d)
                            .map_or(f64::NAN, key)
                    })
                    .collect()
            })
            .collect()
    };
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

fn parse_sweep_csv(text: &str) -> Vec<Cell> {
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let v: Vec<f64> = l.split(',').filter_map(|x| x.parse().ok()).collect();
            (v.len() == 6).then(|| Cell {
                base: v[0],
                distal: v[1],
                reached_pct: v[2],
                generations_per_goal: v[3],
                joint_variation: v[4],
                runs: v[5] as usize,
            })
        })
        .collect()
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
    let gpp = GlobalPlanner::new(&scene).map_err(|e| anyhow::anyhow!("{e}"))?;
    let reuse = LmpConfig::default_for(&scene);
    let mut random = reuse.clone();
    random.reuse_population = false;
    let t0 = std::time::Instant::now();
    let prepared = prepare_all(&scene, &gpp, args.seed, args.trials)?;
    let pairs: Vec<(LmpMetrics, LmpMetrics)> = prepared
        .par_iter()
        .map(|p| (follow(&scene, p, &reuse), follow(&scene, p, &random)))
        .collect();
    let dof = scene.robot.dof();
    let mean_per_joint = |pick: fn(&(LmpMetrics, LmpMetrics)) -> &LmpMetrics| -> Vec<f64> {
        let runs: Vec<&Vec<f64>> = pairs
            .iter()
            .map(|p| &pick(p).joint_variation)
            .filter(|v| v.len() == dof)
            .collect();
        (0..dof)
            .map(|j| runs.iter().map(|v| v[j]).sum::<f64>() / runs.len().max(1) as f64)
            .collect()
    };
    let gens = |pick: fn(&(LmpMetrics, LmpMetrics)) -> &LmpMetrics| {
        let (g, n) = pairs.iter().fold((0usize, 0usize), |(g, n), p| {
            let m = pick(p);
            (
                g + m.generations.iter().sum::<usize>(),
                n + m.generations.len(),
            )
        });
        g as f64 / n.max(1) as f64
    };
    let reached = |pick: fn(&(LmpMetrics, LmpMetrics)) -> &LmpMetrics| {
        let (r, n) = pairs
            .iter()
            .fold((0, 0), |(r, n), p| (r + pick(p).reached, n + pick(p).goals));
        100.0 * r as f64 / n.max(1) as f64
    };
    let with = mean_per_joint(|p| &p.0);
    let without = mean_per_joint(|p| &p.1);
    let ratios: Vec<f64> = with.iter().zip(&without).map(|(a, b)| b / a).collect();
    println!(
        "joint variation on {} over {} trials (reuse vs random initial population):",
        scene.name,
        pairs.len()
    );
    println!("  joint   reuse (rad)   random (rad)   ratio");
    for j in 0..dof {
        println!(
            "  {:<7} {:>11.4} {:>14.4} {:>7.2}×",
            j + 1,
            with[j],
            without[j],
            ratios[j]
        );
    }
    let (gw, gr) = (gens(|p| &p.0), gens(|p| &p.1));
    println!(
        "  ratio range {:.2}× – {:.2}× (paper: 4–8×)",
        ratios.iter().copied().fold(f64::INFINITY, f64::min),
        ratios.iter().copied().fold(0.0, f64::max)
    );
    println!(
        "  generations per goal: reuse {gw:.1}, random {gr:.1} (paper: only slightly fewer with reuse)"
    );
    println!(
        "  goals reached: reuse {:.1}%, random {:.1}%",
        reached(|p| &p.0),
        reached(|p| &p.1)
    );
    println!("  wall time {:.1} s", t0.elapsed().as_secs_f64());
    let data = json!({
        "scene": scene.name,
        "trials": args.trials,
        "measured_trials": pairs.len(),
        "seed": args.seed,
        "reuse": with,
        "random": without,
        "ratio": ratios,
        "generations_per_goal": {"reuse": gw, "random": gr},
        "goals_reached_pct": {"reuse": reached(|p| &p.0), "random": reached(|p| &p.1)},
        "rerun": format!("cargo xtask joint-variation --trials {} --seed {}", args.trials, args.seed),
    });
    let out = root()
        .join("target/experiments")
        .join(format!("joint-variation-{}-{}", scene.name, args.seed));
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
