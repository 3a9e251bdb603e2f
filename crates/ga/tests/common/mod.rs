//! Test problems shared by the integration tests.
#![allow(dead_code)]

use std::cell::Cell;
use std::f64::consts::TAU;

use ga::{Domain, Problem};

/// `Σ (x_i - c_i)²` over intervals `[-5, 5]`.
#[derive(Debug)]
pub struct Sphere {
    pub domains: Vec<Domain>,
    pub centre: Vec<f64>,
}

impl Sphere {
    pub fn new(dimension: usize) -> Self {
        Self::centred(vec![0.0; dimension])
    }

    pub fn centred(centre: Vec<f64>) -> Self {
        Sphere {
            domains: vec![Domain::Interval { lo: -5.0, hi: 5.0 }; centre.len()],
            centre,
        }
    }
}

impl Problem for Sphere {
    fn domains(&self) -> &[Domain] {
        &self.domains
    }
    fn fitness(&self, genome: &[f64]) -> f64 {
        genome
            .iter()
            .zip(&self.centre)
            .map(|(x, c)| (x - c) * (x - c))
            .sum()
    }
}

/// Rastrigin on `[-5.12, 5.12]^d`: global minimum 0 at the origin, a local
/// minimum near every integer point.
#[derive(Debug)]
pub struct Rastrigin {
    pub domains: Vec<Domain>,
}

impl Rastrigin {
    pub fn new(dimension: usize) -> Self {
        Rastrigin {
            domains: vec![
                Domain::Interval {
                    lo: -5.12,
                    hi: 5.12
                };
                dimension
            ],
        }
    }
}

impl Problem for Rastrigin {
    fn domains(&self) -> &[Domain] {
        &self.domains
    }
    fn fitness(&self, genome: &[f64]) -> f64 {
        10.0 * genome.len() as f64
            + genome
                .iter()
                .map(|x| x * x - 10.0 * (TAU * x).cos())
                .sum::<f64>()
    }
}

/// A planar arm of unit links with its base at the origin; genes are joint
/// angles (each relative to the previous link) in `[0, 2π)`. Fitness is the
/// distance of the end effector from `goal`, as the paper's `D_s` without
/// obstacles.
#[derive(Debug)]
pub struct ArmReach {
    pub domains: Vec<Domain>,
    pub goal: (f64, f64),
}

impl ArmReach {
    pub fn new(joints: usize, goal: (f64, f64)) -> Self {
        ArmReach {
            domains: vec![Domain::ANGLE; joints],
            goal,
        }
    }
}

pub fn end_effector(angles: &[f64]) -> (f64, f64) {
    let (mut x, mut y, mut heading) = (0.0, 0.0, 0.0);
    for angle in angles {
        heading += angle;
        x += heading.cos();
        y += heading.sin();
    }
    (x, y)
}

impl Problem for ArmReach {
    fn domains(&self) -> &[Domain] {
        &self.domains
    }
    fn fitness(&self, genome: &[f64]) -> f64 {
        let (x, y) = end_effector(genome);
        (x - self.goal.0).hypot(y - self.goal.1)
    }
}

/// `1 - cos(θ - aim)` on one circular gene: smooth across the wrap point.
#[derive(Debug)]
pub struct Heading {
    pub domains: Vec<Domain>,
    pub aim: f64,
}

impl Problem for Heading {
    fn domains(&self) -> &[Domain] {
        &self.domains
    }
    fn fitness(&self, genome: &[f64]) -> f64 {
        genome.iter().map(|t| 1.0 - (t - self.aim).cos()).sum()
    }
}

/// Wraps a problem and counts the genomes it is asked to evaluate, by its own
/// bookkeeping (independent of the engine's statistics).
#[derive(Debug)]
pub struct Counting<P> {
    pub inner: P,
    pub evaluated: Cell<u64>,
    pub batches: Cell<u64>,
}

impl<P> Counting<P> {
    pub fn new(inner: P) -> Self {
        Counting {
            inner,
            evaluated: Cell::new(0),
            batches: Cell::new(0),
        }
    }
}

impl<P: Problem> Problem for Counting<P> {
    fn domains(&self) -> &[Domain] {
        self.inner.domains()
    }
    fn fitness(&self, genome: &[f64]) -> f64 {
        self.evaluated.set(self.evaluated.get() + 1);
        self.inner.fitness(genome)
    }
    fn fitness_batch(&self, genomes: &[f64], out: &mut [f64]) {
        self.batches.set(self.batches.get() + 1);
        let d = self.domains().len();
        for (genome, slot) in genomes.chunks_exact(d).zip(out.iter_mut()) {
            *slot = self.fitness(genome);
        }
    }
}
