//! Replays trials of the robustness protocol with one planner, as
//! `cargo xtask robustness` runs them (2 s, the protocol's iteration cap),
//! and prints what each plan did: a tool for profiling a planner on the
//! trials it finds hard.
//!
//! `cargo run --release -p hgpp-evaluate --example replay -- SCENE PLANNER SEED REPEAT TRIAL...`
//!
//! For example, under `perf record --call-graph dwarf`, the trials hgpp left
//! unsolved (read off `records.jsonl`). `TRIAL` may be `..N` (trials 0 to
//! N − 1). With `SPLIT=N` in the environment, the trials are planned as
//! `cargo xtask long-arms` plans them with the scene's arm split into N
//! equal links (no iteration cap). Also from the environment:
//! `ITERATIONS=N` (the c-space searches' cap), `PROVE_FIRST=1` (hgpp's
//! proof before its fallback), `TIME_LIMIT=S` (seconds, 2 by default), and
//! `PROOF=1` to time hgpp's proof of infeasibility alone on each trial
//! (`GRID=N` cells per joint, 256 by default).

use std::time::{Duration, Instant};

use evaluate::TrialProtocol;
use planner::{Planner, PlannerOptions, PlanningContext, Problem, Scene, Stop, parse_planner_name};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    anyhow::ensure!(
        args.len() >= 5,
        "usage: replay SCENE PLANNER SEED REPEAT TRIAL..."
    );
    let scene = Scene::load(&args[0])?;
    let seed: u64 = args[2].parse()?;
    let repeat: usize = args[3].parse()?;
    let trials: Vec<usize> = match args[4].strip_prefix("..") {
        // `..N`: trials 0 to N − 1.
        Some(n) => (0..n.parse()?).collect(),
        None => args[4..]
            .iter()
            .map(|t| t.parse())
            .collect::<Result<_, _>>()?,
    };
    // The protocol's options, as `cargo xtask robustness` plans with them;
    // `ITERATIONS` and `PROVE_FIRST` change the cap and the proof's place.
    let mut options = evaluate::protocol_options(&scene);
    if let Ok(n) = std::env::var("ITERATIONS") {
        options.rrt_iterations = Some(n.parse()?);
    }
    options.prove_before_fallback = std::env::var("PROVE_FIRST").ok().map(|v| v == "1");
    let limit = Duration::from_secs_f64(match std::env::var("TIME_LIMIT") {
        Ok(t) => t.parse()?,
        Err(_) => 2.0,
    });
    let split = match std::env::var("SPLIT") {
        Ok(n) => Some(evaluate::long_arms::split_arm(&scene, n.parse()?)?),
        Err(_) => None,
    };
    // The trials `cargo xtask robustness` draws, on the planner's context.
    let paper = evaluate::long_arms::protocol_planner(&scene)?;
    let ctx = paper.context().clone();
    let protocol = TrialProtocol::new(&paper, seed);
    let entry = parse_planner_name(&args[1])?;
    let (planner, arm) = match &split {
        Some(split) => (
            (entry.make)(
                &PlanningContext::new(split.clone())?,
                split.robot(),
                &PlannerOptions::default(),
            ),
            split.robot(),
        ),
        None => ((entry.make)(&ctx, scene.robot(), &options), scene.robot()),
    };
    // `PROOF=1`: times hgpp's proof of infeasibility alone on each trial.
    let proof_only = std::env::var("PROOF").is_ok_and(|v| v == "1");
    let grid: usize = match std::env::var("GRID") {
        Ok(g) => g.parse()?,
        Err(_) => 256,
    };
    let tolerance = planner::HgppConfig::for_robot(&scene, arm)
        .with_options(&options)
        .reach_tolerance();
    for index in trials {
        let trial = protocol.draw(index)?;
        if proof_only {
            let robot = trial.robot(arm);
            let t0 = Instant::now();
            let mut proof = None;
            for _ in 0..repeat {
                proof = planner::prove_infeasible(
                    &scene,
                    &robot,
                    &trial.query(),
                    None,
                    grid,
                    tolerance,
                );
            }
            println!(
                "trial {index}: proof {:.3} ms, {}",
                t0.elapsed().as_secs_f64() * 1e3 / repeat as f64,
                if proof.is_some() {
                    "proven"
                } else {
                    "not proven"
                }
            );
            continue;
        }
        let problem = Problem::from_query(trial.robot(arm), trial.query());
        // Wall time with the plan's sampled re-check (a report's figure),
        // and the planner's own time without it (what the records hold).
        // (And the least of the planner's own times over the repeats, the
        // figure least disturbed by other work on the machine.)
        let (mut total, mut own, mut best) = (Duration::ZERO, Duration::ZERO, Duration::MAX);
        let mut last = None;
        for _ in 0..repeat {
            let t0 = Instant::now();
            let plan = planner.plan(&problem, &Stop::after(limit), trial.plan_seed);
            total += t0.elapsed();
            if let Ok(plan) = &plan {
                own += plan.time;
                best = best.min(plan.time);
            }
            last = Some(plan);
        }
        let plan = last.expect("repeat ≥ 1")?;
        println!(
            "trial {index}: {:.2} ms, {:?}, planner's own time {:.3} ms (least {:.3} ms)",
            total.as_secs_f64() * 1e3 / repeat as f64,
            plan.outcome,
            own.as_secs_f64() * 1e3 / repeat as f64,
            best.as_secs_f64() * 1e3,
        );
        for a in &plan.attempts {
            println!(
                "  class {} ({:.1} long): goals {}/{}, {:?}, done at {:.2} ms",
                a.class_index,
                a.length,
                a.goals_reached,
                a.goals,
                a.failure,
                a.finished_after.as_secs_f64() * 1e3
            );
        }
    }
    Ok(())
}
