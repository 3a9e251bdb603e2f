//! A generic, seeded evolutionary engine that minimises a fitness over
//! real-valued genomes.
//!
//! It exists for the planner's local motion planner, which solves the inverse
//! kinematics of a redundant planar arm (genes: joint angles on circular
//! domains) for one intermediate goal after another, and reuses the final
//! population of one goal as the initial population of the next: the
//! "non-random initial population" of the paper's Fig. 6. Hence the caller owns
//! the [`Population`] and calls [`Population::evolve`] on it again with a new
//! [`Problem`] of the same domains; the population is re-evaluated first.
//!
//! The paper's algorithm is [`GaConfig::paper`]: truncation to the fittest
//! 50%, which survive unchanged; two parents drawn from them exchange one
//! gene, giving two offspring; each offspring gene is replaced by a uniformly
//! random value with a per-gene rate ([`linear_rates`]); at most 600
//! generations, stopping when the best fitness drops below 0.1. Tournament and
//! roulette selection, one-point, two-point and uniform crossover, Gaussian
//! mutation and generational replacement with or without elites are the
//! alternatives.
//!
//! Design points:
//! - **Deterministic.** The caller passes the random generator (normally a
//!   seeded `rand_chacha::ChaCha8Rng`); the same seed gives the same run bit
//!   for bit on a given platform. Members are ranked by a total order
//!   ([`f64::total_cmp`], ties by index), and nothing iterates a hash map.
//! - **Batch evaluation.** The engine evaluates each generation's offspring
//!   with one call of [`Problem::fitness_batch`] on a flat buffer, so a problem
//!   can vectorise its forward kinematics.
//! - **No allocation in steady state.** All buffers are sized when the
//!   population is built and reused by every generation.
//!
//! ```
//! use ga::{Domain, GaConfig, Population, Problem, linear_rates};
//! use rand::SeedableRng;
//! use rand_chacha::ChaCha8Rng;
//!
//! /// Reach the angle 1.0 with the sum of three angles (mod 2π).
//! struct SumOfAngles([Domain; 3]);
//! impl Problem for SumOfAngles {
//!     fn domains(&self) -> &[Domain] {
//!         &self.0
//!     }
//!     fn fitness(&self, genome: &[f64]) -> f64 {
//!         let sum: f64 = genome.iter().sum();
//!         (sum - 1.0).sin().abs() + (1.0 - (sum - 1.0).cos())
//!     }
//! }
//!
//! let problem = SumOfAngles([Domain::ANGLE; 3]);
//! let mut rng = ChaCha8Rng::seed_from_u64(42);
//! let mut population = Population::random(problem.domains(), 100, &mut rng)?;
//! let config = GaConfig::paper(linear_rates(0.4, 0.9, 3));
//! let stats = population.evolve(&problem, &config, &mut rng)?;
//! assert!(stats.reached_target);
//! let (_genome, fitness) = population.best().expect("evaluated");
//! assert!(fitness < 0.1);
//! # Ok::<(), ga::GaError>(())
//! ```

mod config;
mod domain;
mod error;
mod operators;
mod population;
mod problem;

pub use config::{GaConfig, Replacement};
pub use domain::Domain;
pub use error::GaError;
pub use operators::{
    Crossover, Mutation, MutationOperator, RouletteWeights, Selection, SelectionScratch, Sigma,
    Walls, linear_rates, rank_order,
};
pub use population::{Population, RunStats};
pub use problem::Problem;
