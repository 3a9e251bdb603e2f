//! What a certificate of the backbone's motions would cost if the joints
//! near the base did not move: a measurement for the layout that would keep
//! the links behind the tip in place (docs/performance.md, "Long arms").
//!
//! `cargo run --release -p hgpp-evaluate --example freeze_probe -- SCENE SHARE TRIAL...`
//!
//! Plans each trial as `cargo xtask long-arms` does with the scene's arm
//! split into 48 links, takes the backbone's motions of the plans, and
//! certifies each again with its first `SHARE` of the joints held at their
//! start angles (0: the motion itself). It prints how many such motions
//! have a free end and certify, and their mean advancement steps; under
//! callgrind with `--toggle-collect` on `certify_motion_between_free`, the
//! instructions of a run with `SHARE` 0 against another give the cost
//! (less those of the planning itself, which both runs share).

use std::time::Duration;

use evaluate::TrialProtocol;
use planner::{
    PlannerOptions, PlanningContext, Problem, Scene, Stage, Stop, parse_planner_name, validity,
};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    anyhow::ensure!(args.len() >= 3, "usage: freeze_probe SCENE SHARE TRIAL...");
    let scene = Scene::load(&args[0])?;
    let share: f64 = args[1].parse()?;
    let trials: Vec<usize> = args[2..]
        .iter()
        .map(|t| t.parse())
        .collect::<Result<_, _>>()?;
    let split = evaluate::long_arms::split_arm(&scene, 48)?;
    let paper = evaluate::long_arms::protocol_planner(&scene)?;
    let protocol = TrialProtocol::new(&paper, 1);
    let entry = parse_planner_name("hgpp")?;
    let planner = (entry.make)(
        &PlanningContext::new(split.clone())?,
        split.robot(),
        &PlannerOptions::default(),
    );
    let mut motions = Vec::new();
    for index in trials {
        let trial = protocol.draw(index)?;
        let robot = trial.robot(split.robot());
        let problem = Problem::from_query(robot.clone(), trial.query());
        let plan = planner.plan(
            &problem,
            &Stop::after(Duration::from_secs(2)),
            trial.plan_seed,
        )?;
        for (w, m) in plan.configurations.windows(2).zip(&plan.motions) {
            if m.stage == Stage::Backbone {
                motions.push((robot.clone(), w[0].clone(), w[1].clone()));
            }
        }
    }
    let (mut free, mut certified, mut steps) = (0, 0, 0);
    for (robot, a, b) in &motions {
        let checker = validity::CollisionChecker::for_robot(&split, robot, Default::default());
        let held = (share * a.len() as f64) as usize;
        let mut end = b.clone();
        end[..held].copy_from_slice(&a[..held]);
        if checker.collides(&robot.joint_points(&end)) {
            continue;
        }
        free += 1;
        let certificate = validity::certify_motion_between_free(robot, &checker, a, &end);
        certified += usize::from(certificate.certified);
        steps += certificate.steps;
    }
    println!(
        "share {share}: {} backbone motions, {free} with a free end, {certified} certified, {:.2} steps on average",
        motions.len(),
        steps as f64 / free.max(1) as f64
    );
    Ok(())
}
