//! The GA experiments of the paper's §III.B: the mutation-rate sweep
//! (Fig. 10) and population reuse against random initial populations
//! (Fig. 11).
//!
//! Both draw random trials exactly as the robustness runs do (same seed,
//! same trials), let the planner prepare each (its start solved with the
//! planner's start-IK settings, its classes found), and then follow the
//! shortest class with the local planner under every configuration compared,
//! from that same start and population. Every intermediate goal is
//! attempted: early failure and the swept-region check are off, because the
//! criteria are measured per goal.

use planner::{LmpConfig, MutationKind, Paper, PreparedQuery};
use rayon::prelude::*;

use crate::trials::{Trial, TrialError, TrialProtocol};

/// A trial made ready for the local planner: its start solved, its classes
/// found (at least one).
#[derive(Clone, Debug)]
pub struct PreparedTrial {
    /// The trial.
    pub trial: Trial,
    prepared: PreparedQuery,
}

/// Draws trials `0..n` of `protocol` and prepares them with its planner, in
/// parallel; keeps those whose start is solved and whose graph has a path.
pub fn prepare_trials(
    protocol: &TrialProtocol<'_>,
    n: usize,
) -> Result<Vec<PreparedTrial>, TrialError> {
    let planner = protocol.planner();
    let robot = planner.scene().robot();
    let all: Vec<Option<PreparedTrial>> = (0..n)
        .into_par_iter()
        .map(|i| {
            let trial = protocol.draw(i)?;
            let prepared = planner
                .prepare(&trial.robot(robot), &trial.query(), trial.plan_seed)
                .map_err(|source| TrialError::Refused { index: i, source })?;
            let has_path = prepared
                .classes
                .as_ref()
                .is_some_and(|c| !c.classes.is_empty());
            Ok(has_path.then_some(PreparedTrial { trial, prepared }))
        })
        .collect::<Result<_, TrialError>>()?;
    Ok(all.into_iter().flatten().collect())
}

/// What following one trial's shortest class measured.
#[derive(Clone, Debug, PartialEq)]
pub struct LmpMetrics {
    /// Intermediate goals on the path.
    pub goals: usize,
    /// Goals reached within the tolerance.
    pub reached: usize,
    /// Generations per goal.
    pub generations: Vec<usize>,
    /// Mean joint variation per goal, per joint.
    pub joint_variation: Vec<f64>,
}

/// Follows `trial`'s shortest class with `lmp`, attempting every goal.
pub fn follow_shortest(planner: &Paper, trial: &PreparedTrial, lmp: &LmpConfig) -> LmpMetrics {
    let mut lmp = lmp.clone();
    lmp.fail_factor = f64::INFINITY;
    lmp.swept_region_check = false;
    let run = planner
        .follow_class(&trial.prepared, 0, &lmp)
        .expect("prepared trials have a class");
    LmpMetrics {
        goals: run.goals.len(),
        reached: run.goals_reached,
        joint_variation: run.joint_variation(),
        generations: run.generations_per_goal,
    }
}

/// One cell of the mutation sweep: averages over the trials.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepCell {
    /// Mutation rate of the base joint.
    pub base: f64,
    /// Mutation rate of the distal joint.
    pub distal: f64,
    /// Intermediate goals reached, percent.
    pub reached_pct: f64,
    /// Generations per goal.
    pub generations_per_goal: f64,
    /// Mean joint variation per goal, averaged over the joints (radians).
    pub joint_variation: f64,
    /// Trials measured.
    pub runs: usize,
}

impl SweepCell {
    /// Measures the rates (`base`, `distal`) with mutation `kind` on every
    /// prepared trial, in parallel.
    pub fn measure(
        planner: &Paper,
        trials: &[PreparedTrial],
        (base, distal): (f64, f64),
        kind: MutationKind,
    ) -> SweepCell {
        let lmp = LmpConfig::paper(planner.scene(), base, distal, kind);
        let metrics: Vec<LmpMetrics> = trials
            .par_iter()
            .map(|t| follow_shortest(planner, t, &lmp))
            .collect();
        let goals: usize = metrics.iter().map(|m| m.goals).sum();
        let reached: usize = metrics.iter().map(|m| m.reached).sum();
        let gens: usize = metrics.iter().flat_map(|m| m.generations.iter()).sum();
        let jv: Vec<f64> = metrics
            .iter()
            .filter(|m| !m.joint_variation.is_empty())
            .map(|m| m.joint_variation.iter().sum::<f64>() / m.joint_variation.len() as f64)
            .collect();
        SweepCell {
            base,
            distal,
            reached_pct: 100.0 * reached as f64 / goals.max(1) as f64,
            generations_per_goal: gens as f64 / goals.max(1) as f64,
            joint_variation: jv.iter().sum::<f64>() / jv.len().max(1) as f64,
            runs: metrics.len(),
        }
    }
}

/// The rate grid of the paper's sweep (Fig. 10), for both joints: 0.01,
/// then 0.1 to 0.9.
pub const RATES: [f64; 10] = [0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9];

/// The cells as CSV, a header line and one line per cell.
pub fn sweep_csv(cells: &[SweepCell]) -> String {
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

/// The cells of a CSV written by [`sweep_csv`]; lines that are not a cell
/// are skipped.
pub fn parse_sweep_csv(text: &str) -> Vec<SweepCell> {
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let v: Vec<f64> = l.split(',').filter_map(|x| x.parse().ok()).collect();
            (v.len() == 6).then(|| SweepCell {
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

/// One criterion of the cells over the [`RATES`] grid, base rate by row and
/// distal rate by column; NaN where no cell has the pair.
pub fn sweep_grid(cells: &[SweepCell], key: fn(&SweepCell) -> f64) -> Vec<Vec<f64>> {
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
}

/// The cells ranked best first by the sum of their ranks over the three
/// criteria (more goals reached, fewer generations, less joint variation);
/// each with that sum. Ties go to the lower rates.
pub fn rank_cells(cells: &[SweepCell]) -> Vec<(usize, SweepCell)> {
    let rank = |c: &SweepCell, key: fn(&SweepCell) -> f64, higher: bool| {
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
    let mut ranked: Vec<(usize, SweepCell)> = cells
        .iter()
        .map(|c| {
            let r = rank(c, |x| x.reached_pct, true)
                + rank(c, |x| x.generations_per_goal, false)
                + rank(c, |x| x.joint_variation, false);
            (r, *c)
        })
        .collect();
    ranked.sort_by_key(|(r, c)| (*r, (c.base * 100.0) as i64, (c.distal * 100.0) as i64));
    ranked
}

/// Population reuse against random initial populations (Fig. 11), on the
/// same trials.
#[derive(Clone, Debug, PartialEq)]
pub struct ReuseComparison {
    /// Trials measured.
    pub trials: usize,
    /// Mean joint variation per goal of each joint, with population reuse.
    pub reuse: Vec<f64>,
    /// The same with a random initial population at every goal.
    pub random: Vec<f64>,
    /// `random / reuse`, per joint.
    pub ratio: Vec<f64>,
    /// Generations per goal: (reuse, random).
    pub generations_per_goal: (f64, f64),
    /// Goals reached, percent: (reuse, random).
    pub goals_reached_pct: (f64, f64),
}

impl ReuseComparison {
    /// Follows every prepared trial with the paper's LMP configuration for the scene,
    /// once with population reuse and once without, in parallel.
    pub fn measure(planner: &Paper, trials: &[PreparedTrial]) -> ReuseComparison {
        let reuse = LmpConfig::default_for(planner.scene());
        let mut random = reuse.clone();
        random.reuse_population = false;
        let pairs: Vec<(LmpMetrics, LmpMetrics)> = trials
            .par_iter()
            .map(|t| {
                (
                    follow_shortest(planner, t, &reuse),
                    follow_shortest(planner, t, &random),
                )
            })
            .collect();
        let dof = planner.scene().robot().dof();
        let side = |pick: fn(&(LmpMetrics, LmpMetrics)) -> &LmpMetrics| {
            let runs: Vec<&Vec<f64>> = pairs
                .iter()
                .map(|p| &pick(p).joint_variation)
                .filter(|v| v.len() == dof)
                .collect();
            let per_joint: Vec<f64> = (0..dof)
                .map(|j| runs.iter().map(|v| v[j]).sum::<f64>() / runs.len().max(1) as f64)
                .collect();
            let (gens, goals, reached) = pairs.iter().fold((0, 0, 0), |(g, n, r), p| {
                let m = pick(p);
                (
                    g + m.generations.iter().sum::<usize>(),
                    n + m.goals,
                    r + m.reached,
                )
            });
            let goals_processed: usize = pairs.iter().map(|p| pick(p).generations.len()).sum();
            (
                per_joint,
                gens as f64 / goals_processed.max(1) as f64,
                100.0 * reached as f64 / goals.max(1) as f64,
            )
        };
        let (with, gw, rw) = side(|p| &p.0);
        let (without, gr, rr) = side(|p| &p.1);
        ReuseComparison {
            trials: pairs.len(),
            ratio: with.iter().zip(&without).map(|(a, b)| b / a).collect(),
            reuse: with,
            random: without,
            generations_per_goal: (gw, gr),
            goals_reached_pct: (rw, rr),
        }
    }
}
