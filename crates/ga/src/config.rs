//! A run's configuration.

use crate::{Crossover, Domain, GaError, Mutation, Selection, domain::validate_domains};

/// Which members make up the next generation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Replacement {
    /// The paper's scheme: the selected pool survives unchanged (and keeps its
    /// fitness); offspring of the pool fill the remaining slots and only they
    /// are mutated and evaluated. With truncation selection the best member
    /// always survives, so this scheme is elitist by construction.
    PoolSurvives,
    /// Generational replacement: the `elites` fittest members are copied
    /// unchanged; every other slot is a mutated offspring of the pool.
    /// `elites: 0` turns elitism off (the best member may then be lost).
    Generational {
        /// How many of the fittest members survive unchanged (`< population size`).
        elites: usize,
    },
}

/// Everything that controls a run of [`Population::evolve`](crate::Population::evolve).
///
/// # One generation
///
/// Members are compared by fitness, lowest first, in a total order
/// ([`f64::total_cmp`], ties by the lower index; see
/// [`rank_order`](crate::rank_order)).
///
/// 1. [`selection`](Self::selection) draws the mating pool of
///    `pool_size = max(1, floor(pool_fraction · n))` members.
/// 2. The survivors fill the first slots of the next generation, unchanged
///    and with the fitness they have: the whole pool under
///    [`Replacement::PoolSurvives`], the `elites` fittest under
///    [`Replacement::Generational`].
/// 3. The remaining slots are filled pair by pair: two parents at distinct
///    positions of the pool, drawn uniformly, make two offspring by
///    [`crossover`](Self::crossover) (if only one slot is left, the first child
///    takes it). Each offspring is then mutated by [`mutation`](Self::mutation).
/// 4. The offspring, and only they, are evaluated with one call of
///    [`Problem::fitness_batch`](crate::Problem::fitness_batch).
///
/// With [`GaConfig::paper`] and 100 members, that is: the fittest 50 survive,
/// 25 pairs of parents drawn from them make 50 mutated offspring, and 50
/// fitness evaluations are made per generation.
///
/// The run stops after the first generation whose best fitness is below
/// [`target_fitness`](Self::target_fitness), or after
/// [`max_generations`](Self::max_generations).
#[derive(Debug, Clone, PartialEq)]
pub struct GaConfig {
    /// How the mating pool is drawn. Paper: [`Selection::Truncation`].
    pub selection: Selection,
    /// The pool's share of the population, in `(0, 1]`. Paper: 0.5.
    pub pool_fraction: f64,
    /// How parents make offspring. Paper: [`Crossover::SingleGene`].
    pub crossover: Crossover,
    /// How offspring are mutated. Paper: [`Mutation::uniform_reset`] with a rate per gene.
    pub mutation: Mutation,
    /// Who makes up the next generation. Paper: [`Replacement::PoolSurvives`].
    pub replacement: Replacement,
    /// The most generations one run may take. Paper: 600.
    pub max_generations: usize,
    /// Stop as soon as the best fitness is strictly below this. `None` runs all
    /// generations. Paper: `Some(0.1)`, the distance at which an intermediate
    /// goal counts as reached (with `F = f_collision · D_s`).
    pub target_fitness: Option<f64>,
    /// Record the best fitness of each generation in
    /// [`RunStats::best_per_generation`](crate::RunStats::best_per_generation). Default: off.
    pub record_history: bool,
}

impl GaConfig {
    /// The paper's population size (for [`Population::random`](crate::Population::random)).
    pub const PAPER_POPULATION: usize = 100;
    /// The paper's generation budget per intermediate goal.
    pub const PAPER_MAX_GENERATIONS: usize = 600;
    /// The paper's goal distance: a goal is reached when `D_s < 0.1`.
    pub const PAPER_TARGET_FITNESS: f64 = 0.1;
    /// The paper's pool: the fittest 50%.
    pub const PAPER_POOL_FRACTION: f64 = 0.5;

    /// The paper's configuration (Mesesan et al., after its reference \[1\]):
    /// truncation to the fittest 50%, which survive; single-gene exchange
    /// between two parents drawn uniformly from them; uniform-reset mutation
    /// with `mutation_rates` (one per gene, e.g. from
    /// [`linear_rates`](crate::linear_rates)); at most 600 generations; stop
    /// when the best fitness is below 0.1; no history.
    pub fn paper(mutation_rates: Vec<f64>) -> Self {
        GaConfig {
            selection: Selection::Truncation,
            pool_fraction: Self::PAPER_POOL_FRACTION,
            crossover: Crossover::SingleGene,
            mutation: Mutation::uniform_reset(mutation_rates),
            replacement: Replacement::PoolSurvives,
            max_generations: Self::PAPER_MAX_GENERATIONS,
            target_fitness: Some(Self::PAPER_TARGET_FITNESS),
            record_history: false,
        }
    }

    /// The size of the mating pool for a population of `population_size`:
    /// `max(1, floor(pool_fraction · population_size))`, at most the population.
    pub fn pool_size(&self, population_size: usize) -> usize {
        let raw = (self.pool_fraction * population_size as f64).floor();
        // `as` saturates, and NaN becomes 0; validation rejects both anyway.
        (raw as usize).clamp(1, population_size.max(1))
    }

    /// Checks the configuration against the genome's domains and the population size.
    pub fn validate(&self, domains: &[Domain], population_size: usize) -> Result<(), GaError> {
        validate_domains(domains)?;
        if population_size < 2 {
            return Err(GaError::PopulationTooSmall {
                size: population_size,
                min: 2,
            });
        }
        if !(self.pool_fraction > 0.0 && self.pool_fraction <= 1.0) {
            return Err(GaError::InvalidPoolFraction(self.pool_fraction));
        }
        self.selection.validate()?;
        self.mutation.validate(domains)?;
        if self.target_fitness.is_some_and(f64::is_nan) {
            return Err(GaError::NanTarget);
        }
        match self.replacement {
            Replacement::PoolSurvives => {
                let pool = self.pool_size(population_size);
                if pool >= population_size {
                    return Err(GaError::NoRoomForOffspring {
                        pool,
                        size: population_size,
                    });
                }
            }
            Replacement::Generational { elites } => {
                if elites >= population_size {
                    return Err(GaError::TooManyElites {
                        elites,
                        size: population_size,
                    });
                }
            }
        }
        Ok(())
    }
}
