//! The population the caller owns, and the evolution loop.

use rand::Rng;

use crate::{
    Domain, GaConfig, GaError, Problem, Replacement, SelectionScratch, domain::validate_domains,
};

/// What one call of [`Population::evolve`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunStats {
    /// Generations run (0 if the re-evaluated population already met the target).
    pub generations: usize,
    /// Calls of the fitness, counted per genome: the re-evaluation of the whole
    /// population at the start plus every offspring evaluated since.
    pub evaluations: u64,
    /// The best fitness in the final population (under
    /// `Replacement::Generational { elites: 0 }` an earlier generation may have
    /// had a better one).
    pub best_fitness: f64,
    /// Whether `best_fitness` is below the configured target.
    pub reached_target: bool,
    /// With [`GaConfig::record_history`]: the best fitness after the initial
    /// re-evaluation (entry 0) and after each generation (entry `g`), so
    /// `generations + 1` entries. `None` when not recorded.
    pub best_per_generation: Option<Vec<f64>>,
}

/// A population of genomes, owned by the caller and evolved again and again.
///
/// Genomes are stored flat (`genomes[i * d..(i + 1) * d]` is member `i`), next
/// to one fitness per member. The fitness belongs to the problem of the last
/// [`evolve`](Population::evolve) call; a fresh population has none.
///
/// Besides the genomes the population keeps a spare genome and fitness
/// buffer, the selection's scratch space, and pool and elite index buffers.
/// Each generation writes the next generation into the spare buffers and swaps
/// them in, so after the first generation a run allocates nothing (only the
/// optional history grows). The reason is speed: the planner runs hundreds of
/// short runs per path, a generation of the paper's scheme costs a few
/// microseconds of engine work plus the evaluations, and the target is at
/// least 10 million evaluations per second per core; an allocation and free
/// per generation would be a visible share of that, and its cost varies with
/// the allocator's state.
#[derive(Debug, Clone)]
pub struct Population {
    domains: Vec<Domain>,
    size: usize,
    genomes: Vec<f64>,
    fitness: Vec<f64>,
    evaluated: bool,
    best: usize,
    // Reused between generations (see the type's documentation).
    next_genomes: Vec<f64>,
    next_fitness: Vec<f64>,
    selection: SelectionScratch,
    pool: Vec<usize>,
    elites: Vec<usize>,
    spare_child: Vec<f64>,
}

impl Population {
    /// `size` members with every gene drawn uniformly from its domain.
    ///
    /// `domains` is usually `problem.domains()`. Fails on malformed domains,
    /// no domains, or fewer than two members.
    pub fn random<R: Rng + ?Sized>(
        domains: &[Domain],
        size: usize,
        rng: &mut R,
    ) -> Result<Self, GaError> {
        validate_domains(domains)?;
        check_size(size)?;
        let mut genomes = Vec::with_capacity(size * domains.len());
        for _ in 0..size {
            genomes.extend(domains.iter().map(|domain| domain.sample(rng)));
        }
        Ok(Self::from_valid(domains, genomes))
    }

    /// A population made of the given flat genomes (`genomes.len()` a multiple
    /// of `domains.len()`), e.g. to seed a run with known configurations.
    ///
    /// Every gene must already lie in its domain (see [`Domain::contains`];
    /// [`Domain::wrap_or_clamp`] brings a value there).
    pub fn from_genomes(domains: &[Domain], genomes: Vec<f64>) -> Result<Self, GaError> {
        validate_domains(domains)?;
        let d = domains.len();
        if !genomes.len().is_multiple_of(d) {
            return Err(GaError::RaggedGenomes {
                len: genomes.len(),
                dimension: d,
            });
        }
        check_size(genomes.len() / d)?;
        for (member, genome) in genomes.chunks_exact(d).enumerate() {
            for (gene, (&value, domain)) in genome.iter().zip(domains).enumerate() {
                if !domain.contains(value) {
                    return Err(GaError::GeneOutOfDomain {
                        member,
                        gene,
                        value,
                    });
                }
            }
        }
        Ok(Self::from_valid(domains, genomes))
    }

    fn from_valid(domains: &[Domain], genomes: Vec<f64>) -> Self {
        let d = domains.len();
        let size = genomes.len() / d;
        Population {
            domains: domains.to_vec(),
            size,
            next_genomes: vec![0.0; genomes.len()],
            genomes,
            fitness: vec![f64::INFINITY; size],
            evaluated: false,
            best: 0,
            next_fitness: vec![f64::INFINITY; size],
            selection: SelectionScratch::new(),
            pool: Vec::with_capacity(size),
            elites: Vec::with_capacity(size),
            spare_child: vec![0.0; d],
        }
    }

    /// The number of members.
    pub fn len(&self) -> usize {
        self.size
    }

    /// Always `false`: a population has at least two members.
    pub fn is_empty(&self) -> bool {
        self.size == 0
    }

    /// Genes per genome.
    pub fn dimension(&self) -> usize {
        self.domains.len()
    }

    /// The domain of each gene.
    pub fn domains(&self) -> &[Domain] {
        &self.domains
    }

    /// All genomes, flat (stride [`dimension`](Self::dimension)).
    pub fn as_flat(&self) -> &[f64] {
        &self.genomes
    }

    /// The genomes, one slice per member.
    pub fn genomes(&self) -> std::slice::ChunksExact<'_, f64> {
        self.genomes.chunks_exact(self.domains.len())
    }

    /// Member `i`'s genome, if there is such a member.
    pub fn genome(&self, i: usize) -> Option<&[f64]> {
        let d = self.domains.len();
        self.genomes.get(i * d..(i + 1) * d)
    }

    /// Each member's fitness under the problem of the last `evolve` call
    /// (NaN recorded as `+∞`), or `None` before the first call.
    pub fn fitness(&self) -> Option<&[f64]> {
        self.evaluated.then_some(&self.fitness[..])
    }

    /// The fittest member and its fitness (the first of equals), or `None`
    /// before the first `evolve` call.
    pub fn best(&self) -> Option<(&[f64], f64)> {
        if !self.evaluated {
            return None;
        }
        Some((self.genome(self.best)?, self.fitness[self.best]))
    }

    /// Evolves the population against `problem` until the target or the
    /// generation budget is reached.
    ///
    /// The problem may differ from the last call's (a new intermediate goal);
    /// it must have the same domains. The population is first re-evaluated
    /// against it (those evaluations count in [`RunStats::evaluations`]) and is
    /// then the first generation of this run: the paper's non-random initial
    /// population. See [`GaConfig`] for what a generation does.
    pub fn evolve<P, R>(
        &mut self,
        problem: &P,
        config: &GaConfig,
        rng: &mut R,
    ) -> Result<RunStats, GaError>
    where
        P: Problem + ?Sized,
        R: Rng + ?Sized,
    {
        self.evolve_while(problem, config, rng, &mut || true)
    }

    /// [`Self::evolve`], also stopping before any generation at which
    /// `go_on()` is false (a deadline): the generations run before are the
    /// same as `evolve`'s, so a run cut short is a prefix of the full one.
    pub fn evolve_while<P, R>(
        &mut self,
        problem: &P,
        config: &GaConfig,
        rng: &mut R,
        go_on: &mut dyn FnMut() -> bool,
    ) -> Result<RunStats, GaError>
    where
        P: Problem + ?Sized,
        R: Rng + ?Sized,
    {
        self.check_problem(problem.domains())?;
        config.validate(&self.domains, self.size)?;

        problem.fitness_batch(&self.genomes, &mut self.fitness);
        sanitise(&mut self.fitness);
        self.evaluated = true;
        self.best = argmin(&self.fitness);
        let mut evaluations = self.size as u64;

        let mut history = config.record_history.then(|| {
            let mut history = Vec::with_capacity(config.max_generations.min(1 << 16) + 1);
            history.push(self.fitness[self.best]);
            history
        });
        let below_target = |best: f64| config.target_fitness.is_some_and(|target| best < target);

        let mut generations = 0;
        while generations < config.max_generations
            && !below_target(self.fitness[self.best])
            && go_on()
        {
            evaluations += self.generation(problem, config, rng) as u64;
            generations += 1;
            if let Some(history) = history.as_mut() {
                history.push(self.fitness[self.best]);
            }
        }

        let best_fitness = self.fitness[self.best];
        Ok(RunStats {
            generations,
            evaluations,
            best_fitness,
            reached_target: below_target(best_fitness),
            best_per_generation: history,
        })
    }

    fn check_problem(&self, domains: &[Domain]) -> Result<(), GaError> {
        if domains.len() != self.domains.len() {
            return Err(GaError::DimensionMismatch {
                expected: self.domains.len(),
                found: domains.len(),
            });
        }
        match domains.iter().zip(&self.domains).position(|(a, b)| a != b) {
            Some(gene) => Err(GaError::DomainMismatch { gene }),
            None => Ok(()),
        }
    }

    /// One generation (see [`GaConfig`]); returns the number of evaluations.
    /// The configuration has been validated against this population.
    fn generation<P, R>(&mut self, problem: &P, config: &GaConfig, rng: &mut R) -> usize
    where
        P: Problem + ?Sized,
        R: Rng + ?Sized,
    {
        let Population {
            domains,
            size,
            genomes,
            fitness,
            best,
            next_genomes,
            next_fitness,
            selection,
            pool,
            elites,
            spare_child,
            ..
        } = self;
        let (n, d) = (*size, domains.len());

        config
            .selection
            .select(fitness, config.pool_size(n), rng, selection, pool);
        let survivors: &[usize] = match config.replacement {
            Replacement::PoolSurvives => pool,
            Replacement::Generational { elites: count } => {
                selection.fittest(fitness, count, elites);
                elites
            }
        };
        for (slot, &member) in survivors.iter().enumerate() {
            next_genomes[slot * d..(slot + 1) * d]
                .copy_from_slice(&genomes[member * d..(member + 1) * d]);
            next_fitness[slot] = fitness[member];
        }
        let first_offspring = survivors.len();

        let mut slot = first_offspring;
        while slot < n {
            let (a, b) = two_positions(pool.len(), rng);
            let (a, b) = (pool[a], pool[b]);
            let parent_a = &genomes[a * d..(a + 1) * d];
            let parent_b = &genomes[b * d..(b + 1) * d];
            if slot + 1 < n {
                let (child_a, child_b) = next_genomes[slot * d..(slot + 2) * d].split_at_mut(d);
                config
                    .crossover
                    .apply(parent_a, parent_b, child_a, child_b, rng);
                config.mutation.apply(child_a, domains, rng);
                config.mutation.apply(child_b, domains, rng);
                slot += 2;
            } else {
                let child_a = &mut next_genomes[slot * d..(slot + 1) * d];
                config
                    .crossover
                    .apply(parent_a, parent_b, child_a, spare_child, rng);
                config.mutation.apply(child_a, domains, rng);
                slot += 1;
            }
        }

        problem.fitness_batch(
            &next_genomes[first_offspring * d..],
            &mut next_fitness[first_offspring..],
        );
        sanitise(&mut next_fitness[first_offspring..]);

        std::mem::swap(genomes, next_genomes);
        std::mem::swap(fitness, next_fitness);
        *best = argmin(fitness);
        n - first_offspring
    }
}

fn check_size(size: usize) -> Result<(), GaError> {
    if size < 2 {
        Err(GaError::PopulationTooSmall { size, min: 2 })
    } else {
        Ok(())
    }
}

/// NaN is recorded as the worst fitness, so that it can never rank first.
fn sanitise(fitness: &mut [f64]) {
    for f in fitness {
        if f.is_nan() {
            *f = f64::INFINITY;
        }
    }
}

/// The index of the lowest fitness, the first of equals.
fn argmin(fitness: &[f64]) -> usize {
    let mut best = 0;
    for (i, f) in fitness.iter().enumerate().skip(1) {
        if f.total_cmp(&fitness[best]).is_lt() {
            best = i;
        }
    }
    best
}

/// Two positions in `0..len` drawn uniformly, distinct when `len >= 2`.
fn two_positions<R: Rng + ?Sized>(len: usize, rng: &mut R) -> (usize, usize) {
    use rand::RngExt;
    if len < 2 {
        return (0, 0);
    }
    let a = rng.random_range(0..len);
    let mut b = rng.random_range(0..len - 1);
    if b >= a {
        b += 1;
    }
    (a, b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    struct Sphere(Vec<Domain>);
    impl Problem for Sphere {
        fn domains(&self) -> &[Domain] {
            &self.0
        }
        fn fitness(&self, genome: &[f64]) -> f64 {
            genome.iter().map(|x| x * x).sum()
        }
    }

    #[test]
    fn steady_state_generations_reuse_their_buffers() {
        use crate::{RouletteWeights, Selection};
        let problem = Sphere(vec![Domain::Interval { lo: -1.0, hi: 1.0 }; 6]);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for selection in [
            Selection::Truncation,
            Selection::Tournament { size: 3 },
            Selection::Roulette(RouletteWeights::LinearRank),
            Selection::Roulette(RouletteWeights::InverseExcess),
        ] {
            for replacement in [
                Replacement::PoolSurvives,
                Replacement::Generational { elites: 3 },
            ] {
                let mut population = Population::random(problem.domains(), 101, &mut rng).unwrap();
                let mut config = GaConfig::paper(vec![0.3; 6]);
                config.selection = selection;
                config.replacement = replacement;
                config.target_fitness = None;
                config.max_generations = 1;
                // The first generation may size the selection buffers; after
                // that, every buffer must keep its address and capacity.
                population.evolve(&problem, &config, &mut rng).unwrap();
                let snapshot = |p: &Population| {
                    let mut genome_buffers = [p.genomes.as_ptr(), p.next_genomes.as_ptr()];
                    genome_buffers.sort();
                    let mut fitness_buffers = [p.fitness.as_ptr(), p.next_fitness.as_ptr()];
                    fitness_buffers.sort();
                    (
                        genome_buffers,
                        fitness_buffers,
                        p.selection.key_buffer(),
                        (p.pool.as_ptr(), p.pool.capacity()),
                        (p.elites.as_ptr(), p.elites.capacity()),
                        p.spare_child.as_ptr(),
                    )
                };
                let before = snapshot(&population);
                config.max_generations = 50;
                population.evolve(&problem, &config, &mut rng).unwrap();
                assert_eq!(
                    snapshot(&population),
                    before,
                    "{selection:?} {replacement:?}"
                );
            }
        }
    }

    #[test]
    fn argmin_prefers_the_first_of_equals_and_skips_nan_after_sanitising() {
        let mut fitness = vec![3.0, f64::NAN, 1.0, 1.0];
        sanitise(&mut fitness);
        assert_eq!(fitness[1], f64::INFINITY);
        assert_eq!(argmin(&fitness), 2);
    }

    #[test]
    fn two_positions_are_distinct() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for len in 2..10 {
            for _ in 0..100 {
                let (a, b) = two_positions(len, &mut rng);
                assert!(a < len && b < len && a != b);
            }
        }
    }
}
