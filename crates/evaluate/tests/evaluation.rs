//! The evaluation library: trials follow the paper's protocol and are
//! reproducible, outcomes do not depend on the thread count, records and
//! summaries agree with the plans they come from.

use evaluate::summary::Summary;
use evaluate::{
    Contender, Contenders, HierarchicalContender, PlannerContender, Record, TrialOutcome,
    TrialProtocol, run_trials,
};
use planner::{Paper, Planner, Policy, Scene};
use serde_json::{Value, json};

fn scene(name: &str) -> Scene {
    Scene::load(fixtures::scene_file(name)).unwrap()
}

fn untimed(outcomes: &[TrialOutcome], seed: u64) -> Vec<Value> {
    outcomes
        .iter()
        .flat_map(|o| &o.records)
        .map(|r| {
            let mut j = r.to_json(seed);
            j["time_s"] = json!(0);
            j
        })
        .collect()
}

#[test]
fn outcomes_do_not_depend_on_the_thread_count() {
    let s = scene("large-obstacle");
    let planner = Paper::for_scene(&s, Policy::AllClasses).unwrap();
    let protocol = TrialProtocol::new(&planner, 11);
    let ctx = planner.context();
    let certified = |name: &str| {
        let entry = planner::planner_entry(name).unwrap();
        PlannerContender::new((entry.make)(ctx, s.robot(), &Default::default()), None)
    };
    let contender = Contenders::new()
        .with(HierarchicalContender::new(&planner, None))
        .with(certified("hgpp"))
        .with(certified("rrt-connect"));
    assert_eq!(
        contender.planners(),
        ["shortest", "all", "hgpp", "rrt-connect"]
    );
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| run_trials(&protocol, &contender, 0..4, &|| {}).unwrap())
    };
    let one = untimed(&run(1), 11);
    assert_eq!(one.len(), 16);
    assert_eq!(one, untimed(&run(2), 11));
}

#[test]
fn trials_are_valid_reproducible_and_independent_of_each_other() {
    let s = scene("narrow-passage");
    let planner = Paper::for_scene(&s, Policy::AllClasses).unwrap();
    let protocol = TrialProtocol::new(&planner, 5);
    let a = protocol.draw(3).unwrap();
    assert_eq!(a, protocol.draw(3).unwrap());
    assert_ne!(a, protocol.draw(4).unwrap());
    assert_ne!(a, TrialProtocol::new(&planner, 6).draw(3).unwrap());
    for p in [a.base, a.start, a.goal] {
        assert!(s.check_free_point(p).is_ok());
    }
    let reach = s.robot().reach();
    assert!((a.start - a.base).norm() <= reach);
    assert!((a.goal - a.base).norm() <= reach);
}

#[test]
fn records_and_summaries_agree_with_the_plans() {
    let s = scene("narrow-passage");
    let planner = Paper::for_scene(&s, Policy::AllClasses).unwrap();
    let protocol = TrialProtocol::new(&planner, 2);
    let contender = HierarchicalContender::new(&planner, None);
    assert_eq!(contender.planners(), ["shortest", "all"]);
    let outcomes = run_trials(&protocol, &contender, 0..6, &|| {}).unwrap();
    for o in &outcomes {
        // The record of `all` is the plan made directly.
        let robot = o.trial.robot(s.robot());
        let plan = planner
            .plan_query(&robot, &o.trial.query(), o.trial.plan_seed)
            .unwrap();
        let all = &o.records[1];
        assert_eq!(all.planner, "all");
        // The record of `shortest` is the plan read off it.
        let shortest = Record::of_plan(&o.trial, "shortest", Ok(plan.shortest_only()));
        let strip = |r: &Record| {
            let mut j = r.to_json(0);
            j["time_s"] = json!(0);
            j
        };
        assert_eq!(strip(&o.records[0]), strip(&shortest));
        assert_eq!(all.solved, plan.solved());
        assert_eq!(all.configurations, plan.configurations.len());
        assert_eq!(all.evaluations, plan.evaluations);
        // A solved record's configurations end at the goal.
        if plan.solved() {
            let tip = robot.end_effector(plan.configurations.last().unwrap());
            assert!((tip - o.trial.goal).norm() < 0.1);
        }
        // AllClasses solves whatever ShortestOnly solves.
        assert!(!o.records[0].solved || all.solved);
    }
    let records: Vec<&Record> = outcomes.iter().flat_map(|o| &o.records).collect();
    for name in ["shortest", "all"] {
        let summary = Summary::of(name, &records);
        let mine: Vec<&&Record> = records.iter().filter(|r| r.planner == name).collect();
        assert_eq!(summary.trials, 6);
        assert_eq!(summary.solved, mine.iter().filter(|r| r.solved).count());
        let failures: usize = summary.failures.values().sum();
        assert_eq!(failures + summary.solved, summary.trials);
    }
}

#[test]
fn a_rerun_classifies_every_trial_once_and_proves_no_solved_one_infeasible() {
    use evaluate::rerun::{Rerun, unsolved_trials};
    let s = scene("large-obstacle");
    let two = std::time::Duration::from_secs(2);
    let paper = Paper::for_scene(&s, Policy::AllClasses).unwrap();
    let protocol = TrialProtocol::new(&paper, 3);
    let hgpp = planner::Hgpp::for_scene(&s).unwrap();
    let rrt = planner::planner_entry("rrt-connect")
        .unwrap()
        .for_scene(&s)
        .unwrap();
    let contender = Contenders::new()
        .with(PlannerContender::new(Box::new(hgpp.clone()), Some(two)))
        .with(PlannerContender::new(rrt, Some(two)));
    let outcomes = run_trials(&protocol, &contender, 0..6, &|| {}).unwrap();
    let records: Vec<&Record> = outcomes.iter().flat_map(|o| &o.records).collect();
    let unsolved = unsolved_trials(&records, "hgpp");
    let expected: Vec<usize> = outcomes
        .iter()
        .filter(|o| !o.records[0].solved)
        .map(|o| o.trial.index)
        .collect();
    assert_eq!(
        unsolved.iter().map(|t| t.index).collect::<Vec<_>>(),
        expected
    );
    // Every trial, solved or not, through the rerun: a solved trial has a
    // motion, so no proof may rule it out.
    let all: Vec<_> = outcomes.iter().map(|o| o.trial.clone()).collect();
    let rerun = Rerun::new(&hgpp, two, 1.0).unwrap();
    let proofs = rerun.prove(&all);
    for (t, _) in &proofs.proven {
        assert!(expected.contains(&t.index), "trial {} was solved", t.index);
    }
    let long = rerun.rerun(&proofs.unproven);
    let mut classified: Vec<usize> = proofs.proven_indices();
    classified.extend(long.solved());
    classified.extend(long.probably_infeasible().iter().map(|t| t.index));
    classified.sort_unstable();
    assert_eq!(classified, (0..6).collect::<Vec<_>>());
    let summary = rerun.to_json(&proofs, &long);
    assert_eq!(summary["unsolved"], 6);
    assert_eq!(summary["time_limit_s"], 1.0);
    assert_eq!(summary["solved_by_long_run"], json!(long.solved()));
}

/// hgpp tries a quick proof of infeasibility on a coarse grid before its
/// fallback, and after a failed fallback skips its full proof where the
/// search's trees already rule it out (`validity::proof_ruled_out`): the
/// failure of every unsolved trial must still say what the proof itself
/// says. Trials of
/// narrow-passage that hgpp leaves unsolved on seed 1 under the robustness
/// protocol, some proven infeasible, most not.
#[test]
fn an_unsolved_trial_is_labelled_infeasible_exactly_when_the_proof_finds_one() {
    use planner::{HgppConfig, PlanFailure, Problem, Stop, prove_infeasible};
    let s = scene("narrow-passage");
    let paper = evaluate::long_arms::protocol_planner(&s).unwrap();
    let protocol = TrialProtocol::new(&paper, 1);
    let options = evaluate::protocol_options(&s);
    let entry = planner::planner_entry("hgpp").unwrap();
    let hgpp = (entry.make)(paper.context(), s.robot(), &options);
    let tolerance = HgppConfig::for_robot(&s, s.robot())
        .with_options(&options)
        .reach_tolerance();
    let (mut quick, mut proven, mut unproven) = (0, 0, 0);
    // 23, 111 and 156 are proven on the quick grid, 166 and 314 only on
    // the fine one; the rest not at all.
    for index in [23, 40, 50, 54, 70, 111, 129, 156, 166, 314] {
        let trial = protocol.draw(index).unwrap();
        let robot = trial.robot(s.robot());
        let plan = hgpp
            .plan(
                &Problem::from_query(robot.clone(), trial.query()),
                &Stop::never(),
                trial.plan_seed,
            )
            .unwrap();
        if plan.solved() {
            continue;
        }
        let prove = |grid| prove_infeasible(&s, &robot, &trial.query(), None, grid, tolerance);
        match plan.failure() {
            // Proven before the fallback on the quick grid, or after it.
            Some(PlanFailure::Infeasible { grid, components }) => {
                assert!([64, 256].contains(grid), "trial {index}: grid {grid}");
                let proof = prove(*grid).expect("labelled infeasible, so the proof exists");
                assert_eq!(*components, proof.components, "trial {index}");
                // On these trials a quick proof is one on the fine grid too
                // (their cells nest; see `QUICK_PROOF_GRID`).
                assert!(prove(256).is_some(), "trial {index}");
                quick += usize::from(*grid == 64);
                proven += 1;
            }
            Some(PlanFailure::SearchFailed) => {
                assert_eq!(prove(256), None, "trial {index}: the proof exists");
                unproven += 1;
            }
            other => panic!("trial {index}: {other:?}"),
        }
    }
    assert!(
        quick >= 2 && proven > quick && unproven >= 3,
        "{proven} proven ({quick} quickly), {unproven} not"
    );
}
