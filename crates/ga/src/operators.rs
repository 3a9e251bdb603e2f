//! The genetic operators: selection, crossover and mutation.
//!
//! Each is an enum with data, so a configuration is plain data and a call is a
//! `match` away from the code that runs. Every operator is public so that it
//! can be tested, or reused by a caller who drives its own loop; none of them
//! allocates.

use std::cmp::Ordering;

use rand::{Rng, RngExt};

use crate::{Domain, GaError};

/// The total order the engine sorts members by: fitness by
/// [`f64::total_cmp`], ties broken by the lower index.
#[inline]
fn better(fitness: &[f64], a: usize, b: usize) -> Ordering {
    fitness[a].total_cmp(&fitness[b]).then(a.cmp(&b))
}

/// Writes into `ranking` the member indices `0..fitness.len()` sorted from
/// fittest (lowest fitness) to least fit.
///
/// The order is total and unique: fitness compared by [`f64::total_cmp`],
/// ties broken by the lower index. That is why an unstable (non-allocating)
/// sort gives the same result on every run. `ranking` is cleared first; keep
/// it between calls to avoid allocation.
pub fn rank_order(fitness: &[f64], ranking: &mut Vec<usize>) {
    ranking.clear();
    ranking.extend(0..fitness.len());
    ranking.sort_unstable_by(|&a, &b| better(fitness, a, b));
}

/// Reusable buffers for [`Selection::select`], so that selection does not
/// allocate once they have grown to the population's size.
#[derive(Debug, Clone, Default)]
pub struct SelectionScratch {
    keys: Vec<u128>,
}

impl SelectionScratch {
    /// Empty buffers; they grow on first use.
    pub fn new() -> Self {
        Self::default()
    }

    /// Writes into `out` the indices of the `count` fittest members (ties by
    /// index), in no particular but deterministic order, in time linear in
    /// the population size.
    pub(crate) fn fittest(&mut self, fitness: &[f64], count: usize, out: &mut Vec<usize>) {
        out.clear();
        let count = count.min(fitness.len());
        if count == 0 {
            return;
        }
        self.fill_keys(fitness);
        if count < self.keys.len() {
            self.keys.select_nth_unstable(count - 1);
        }
        out.extend(self.keys[..count].iter().map(|&key| key_index(key)));
    }

    /// The key buffer's address and capacity, to check that it is reused.
    #[cfg(test)]
    pub(crate) fn key_buffer(&self) -> (*const u128, usize) {
        (self.keys.as_ptr(), self.keys.capacity())
    }

    /// One `u128` per member: the fitness's total-order key above the index.
    /// Integer order on these is the engine's ranking order, and comparing
    /// integers is cheaper than `total_cmp` on two floats and then indices.
    fn fill_keys(&mut self, fitness: &[f64]) {
        self.keys.clear();
        self.keys.extend(
            fitness
                .iter()
                .enumerate()
                .map(|(i, &f)| (u128::from(total_order_key(f)) << 64) | i as u128),
        );
    }
}

/// The member index in the low 64 bits of a key (it came from a `usize`).
#[inline]
fn key_index(key: u128) -> usize {
    key as u64 as usize
}

/// A `u64` whose unsigned order is [`f64::total_cmp`]'s order.
#[inline]
fn total_order_key(f: f64) -> u64 {
    let bits = f.to_bits();
    // Negative numbers: flip all bits (larger magnitude sorts lower).
    // Positive numbers: flip the sign bit (they sort above all negatives).
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | (1 << 63)
    }
}

/// How fitness turns into weights for [`Selection::Roulette`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RouletteWeights {
    /// `w = 1 / (1 + f - f_min)`: the fittest member gets weight 1, and the weight
    /// falls as the fitness gap grows. It depends on the fitness scale: gaps much
    /// smaller than 1 give almost uniform weights (little pressure). An infinite
    /// fitness gets weight 0; if every fitness is infinite, weights are uniform.
    InverseExcess,
    /// Linear ranking: the member of rank `r` (0 = fittest) out of `n` gets
    /// weight `n - r`. Independent of the fitness scale.
    LinearRank,
}

/// How the mating pool is drawn from a population.
///
/// The pool holds `pool_size` member indices (see
/// [`GaConfig::pool_fraction`](crate::GaConfig::pool_fraction)); crossover
/// parents are then drawn uniformly from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Selection {
    /// The `pool_size` fittest members (the paper: the fittest 50%), found in
    /// linear time and listed in no particular (but deterministic) order.
    Truncation,
    /// Each pool entry is the fittest of `size` members drawn uniformly with
    /// replacement. A member can enter the pool more than once.
    Tournament {
        /// Contestants per tournament (at least 1; 1 is uniform random selection).
        size: usize,
    },
    /// Fitness-proportional selection for minimisation, with weights as given.
    ///
    /// It is implemented as stochastic universal sampling (Baker, 1987): one
    /// random offset and `pool_size` equally spaced pointers on the wheel. Each
    /// member's expected number of copies is the same as with `pool_size`
    /// independent spins, but the count never strays more than one from it,
    /// and the wheel is walked once. The pool lists members in wheel order
    /// (rank order for [`RouletteWeights::LinearRank`], index order otherwise).
    Roulette(RouletteWeights),
}

impl Selection {
    /// Checks the operator's parameters.
    pub fn validate(&self) -> Result<(), GaError> {
        match *self {
            Selection::Tournament { size: 0 } => Err(GaError::InvalidTournamentSize),
            _ => Ok(()),
        }
    }

    /// Fills `pool` with `pool_size` member indices (for truncation, at most
    /// the population size) drawn from a population of the given fitness.
    ///
    /// Nothing is drawn when the population is empty or `pool_size` is 0.
    /// `pool` is cleared first; keep it and `scratch` between calls to avoid
    /// allocation.
    pub fn select<R: Rng + ?Sized>(
        &self,
        fitness: &[f64],
        pool_size: usize,
        rng: &mut R,
        scratch: &mut SelectionScratch,
        pool: &mut Vec<usize>,
    ) {
        pool.clear();
        let n = fitness.len();
        if n == 0 || pool_size == 0 {
            return;
        }
        match *self {
            Selection::Truncation => scratch.fittest(fitness, pool_size, pool),
            Selection::Tournament { size } => {
                for _ in 0..pool_size {
                    let mut winner = rng.random_range(0..n);
                    for _ in 1..size {
                        let contestant = rng.random_range(0..n);
                        if better(fitness, contestant, winner) == Ordering::Less {
                            winner = contestant;
                        }
                    }
                    pool.push(winner);
                }
            }
            Selection::Roulette(RouletteWeights::LinearRank) => {
                scratch.fill_keys(fitness);
                scratch.keys.sort_unstable();
                let keys = &scratch.keys;
                // Rank r (0 = fittest) gets weight n - r.
                universal_sampling(
                    n,
                    |rank| (n - rank) as f64,
                    pool_size,
                    rng,
                    |rank| pool.push(key_index(keys[rank])),
                );
                if pool.len() < pool_size {
                    let fittest = key_index(keys[0]);
                    pool.resize(pool_size, fittest);
                }
            }
            Selection::Roulette(RouletteWeights::InverseExcess) => {
                let best = (0..n).min_by(|&a, &b| better(fitness, a, b)).unwrap_or(0);
                let f_min = fitness[best];
                let weight = |i: usize| {
                    if f_min.is_finite() {
                        // An infinite excess gives 1/∞ = 0.
                        1.0 / (1.0 + (fitness[i] - f_min))
                    } else {
                        1.0
                    }
                };
                universal_sampling(n, weight, pool_size, rng, |i| pool.push(i));
                if pool.len() < pool_size {
                    pool.resize(pool_size, best);
                }
            }
        }
    }
}

/// Stochastic universal sampling over `n` slots of the given weights: calls
/// `pick(slot)` once per pointer that falls in the slot, for `count` equally
/// spaced pointers after one random offset.
///
/// Rounding in the running sum can leave the last pointer just past the
/// wheel's end; then fewer than `count` picks are made and the caller pads.
fn universal_sampling<R: Rng + ?Sized>(
    n: usize,
    weight: impl Fn(usize) -> f64,
    count: usize,
    rng: &mut R,
    mut pick: impl FnMut(usize),
) {
    let total: f64 = (0..n).map(&weight).sum();
    let spacing = total / count as f64;
    let offset = rng.random::<f64>() * spacing;
    let mut cumulative = 0.0;
    let mut picked = 0usize;
    for slot in 0..n {
        cumulative += weight(slot);
        while picked < count && offset + picked as f64 * spacing < cumulative {
            pick(slot);
            picked += 1;
        }
    }
}

/// How two parents make two offspring.
///
/// `apply(a, b, child_a, child_b)` writes a child that is `a` with some genes
/// taken from `b`, and its mirror image. Every child gene equals the gene of
/// the same index of one of the parents.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossover {
    /// The paper's operator: one gene index chosen uniformly, and the parents
    /// exchange that one gene.
    SingleGene,
    /// A cut point `c` uniform in `1..d`: `child_a = a[..c] ++ b[c..]`. With one gene the children are copies.
    OnePoint,
    /// Two distinct cut points `i < j` uniform in `0..=d`; the parents exchange the genes `i..j`.
    TwoPoint,
    /// Each gene is exchanged independently with probability 1/2.
    Uniform,
    /// No exchange: the children are copies of the parents (mutation-only search).
    None,
}

impl Crossover {
    /// Writes the two offspring of `a` and `b` into `child_a` and `child_b`.
    ///
    /// All four slices should have the genome's length; if they differ, only
    /// the common prefix is used and the rest of the children is left as it was.
    pub fn apply<R: Rng + ?Sized>(
        &self,
        a: &[f64],
        b: &[f64],
        child_a: &mut [f64],
        child_b: &mut [f64],
        rng: &mut R,
    ) {
        let d = a.len().min(b.len()).min(child_a.len()).min(child_b.len());
        let (a, b) = (&a[..d], &b[..d]);
        let (child_a, child_b) = (&mut child_a[..d], &mut child_b[..d]);
        child_a.copy_from_slice(a);
        child_b.copy_from_slice(b);
        if d == 0 {
            return;
        }
        let mut exchange = |range: std::ops::Range<usize>| {
            child_a[range.clone()].copy_from_slice(&b[range.clone()]);
            child_b[range.clone()].copy_from_slice(&a[range]);
        };
        match *self {
            Crossover::SingleGene => {
                let gene = rng.random_range(0..d);
                exchange(gene..gene + 1);
            }
            Crossover::OnePoint => {
                if d > 1 {
                    let cut = rng.random_range(1..d);
                    exchange(cut..d);
                }
            }
            Crossover::TwoPoint => {
                let i = rng.random_range(0..=d);
                let mut j = rng.random_range(0..d);
                if j >= i {
                    j += 1;
                }
                let (i, j) = (i.min(j), i.max(j));
                exchange(i..j);
            }
            Crossover::Uniform => {
                for gene in 0..d {
                    if rng.random::<bool>() {
                        exchange(gene..gene + 1);
                    }
                }
            }
            Crossover::None => {}
        }
    }
}

/// The Gaussian mutation's standard deviation.
#[derive(Debug, Clone, PartialEq)]
pub enum Sigma {
    /// One standard deviation per gene, in the gene's units.
    PerGene(Vec<f64>),
    /// The same fraction of every gene's domain width (period or `hi - lo`).
    WidthFraction(f64),
}

/// What a Gaussian step does at the wall of an interval domain. Circular
/// domains always wrap around.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Walls {
    /// Clamp onto the wall (piles mass onto the bounds).
    Clamp,
    /// Reflect off the walls, as often as needed (keeps the step's density smooth).
    Reflect,
}

/// What happens to a gene chosen for mutation.
#[derive(Debug, Clone, PartialEq)]
pub enum MutationOperator {
    /// The paper's operator: replace the gene by a uniformly random value of its domain.
    UniformReset,
    /// Add a normal deviate with the given standard deviation, then bring the
    /// value back into the domain (wrap for circular domains; `walls` for intervals).
    Gaussian {
        /// Standard deviation per gene.
        sigma: Sigma,
        /// Boundary rule for interval domains.
        walls: Walls,
    },
}

/// Mutation: each gene `i` of an offspring is mutated independently with
/// probability `rates[i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mutation {
    /// One probability in `[0, 1]` per gene. 0 never changes the gene; 1 always
    /// mutates it. See [`linear_rates`](crate::linear_rates) for the paper's
    /// base-to-distal progression.
    pub rates: Vec<f64>,
    /// What a mutation does to a gene.
    pub operator: MutationOperator,
}

impl Mutation {
    /// The paper's mutation: uniform reset with the given per-gene rates.
    pub fn uniform_reset(rates: Vec<f64>) -> Self {
        Mutation {
            rates,
            operator: MutationOperator::UniformReset,
        }
    }

    /// A Gaussian step with the given sigma, reflecting off interval walls.
    pub fn gaussian(rates: Vec<f64>, sigma: Sigma) -> Self {
        Mutation {
            rates,
            operator: MutationOperator::Gaussian {
                sigma,
                walls: Walls::Reflect,
            },
        }
    }

    /// Checks that there is one rate in `[0, 1]` (and one finite, non-negative
    /// sigma) per domain.
    pub fn validate(&self, domains: &[Domain]) -> Result<(), GaError> {
        let d = domains.len();
        if self.rates.len() != d {
            return Err(GaError::PerGeneLength {
                what: "mutation rates",
                expected: d,
                found: self.rates.len(),
            });
        }
        for (gene, &rate) in self.rates.iter().enumerate() {
            if !(0.0..=1.0).contains(&rate) {
                return Err(GaError::InvalidMutationRate { gene, rate });
            }
        }
        if let MutationOperator::Gaussian { sigma, .. } = &self.operator {
            let bad = |s: f64| !s.is_finite() || s < 0.0;
            match sigma {
                Sigma::PerGene(sigmas) => {
                    if sigmas.len() != d {
                        return Err(GaError::PerGeneLength {
                            what: "Gaussian sigmas",
                            expected: d,
                            found: sigmas.len(),
                        });
                    }
                    if let Some(gene) = sigmas.iter().position(|&s| bad(s)) {
                        return Err(GaError::InvalidSigma {
                            gene,
                            sigma: sigmas[gene],
                        });
                    }
                }
                Sigma::WidthFraction(fraction) => {
                    if bad(*fraction) {
                        return Err(GaError::InvalidSigma {
                            gene: 0,
                            sigma: *fraction,
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// Mutates `genome` in place; each gene ends in its domain if it started there.
    ///
    /// One uniform number `u` is drawn per gene for the decision (mutate iff
    /// `u < rate`), whatever the rate, so the random stream does not depend on
    /// which genes mutate. A uniform reset reuses it: given `u < rate`, `u /
    /// rate` is itself uniform on `[0, 1)`, which saves a draw per mutated
    /// gene (random numbers are a large share of the engine's own cost). If the
    /// lengths of `genome`, `domains` and the rates differ, only the common
    /// prefix is touched.
    pub fn apply<R: Rng + ?Sized>(&self, genome: &mut [f64], domains: &[Domain], rng: &mut R) {
        let genes = genome.iter_mut().zip(domains).zip(&self.rates);
        match &self.operator {
            MutationOperator::UniformReset => {
                for ((value, domain), &rate) in genes {
                    // `random::<f64>()` lies in [0, 1): rate 0 never fires, rate 1 always does.
                    let u: f64 = rng.random();
                    // `u / rate < 1` when `u < rate`, but rounding can reach 1.
                    // (For rate 0 the quotient is ∞ or NaN; `min` maps both to
                    // `ONE_BELOW`, and the value is not used.)
                    let reset = domain.at_fraction((u / rate).min(ONE_BELOW));
                    // The decision is a coin flip for the branch predictor;
                    // a select instead of a branch avoids a misprediction
                    // per gene.
                    *value = std::hint::select_unpredictable(u < rate, reset, *value);
                }
            }
            MutationOperator::Gaussian { sigma, walls } => {
                for (gene, ((value, domain), &rate)) in genes.enumerate() {
                    if rng.random::<f64>() >= rate {
                        continue;
                    }
                    let sigma = match sigma {
                        Sigma::PerGene(sigmas) => sigmas.get(gene).copied().unwrap_or(0.0),
                        Sigma::WidthFraction(fraction) => fraction * domain.width(),
                    };
                    let stepped = *value + sigma * standard_normal(rng);
                    *value = match walls {
                        Walls::Clamp => domain.wrap_or_clamp(stepped),
                        Walls::Reflect => domain.wrap_or_reflect(stepped),
                    };
                }
            }
        }
    }
}

/// The largest `f64` below 1.
const ONE_BELOW: f64 = 1.0 - f64::EPSILON / 2.0;

/// A standard normal deviate, by rand_distr's ziggurat sampler. Box–Muller
/// (a logarithm, a square root and a cosine per draw) took a third of a
/// planning run's time when profiled; the ziggurat needs a table look-up and
/// one comparison in almost every draw.
#[inline]
fn standard_normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    use rand_distr::Distribution;
    rand_distr::StandardNormal.sample(rng)
}

/// The paper's per-gene mutation rates: the arithmetic progression from
/// `base` (first gene, the base joint) to `distal` (last gene), `n` values.
///
/// `linear_rates(0.2, 0.6, 6)` is `[0.2, 0.28, 0.36, 0.44, 0.52, 0.6]` and
/// `linear_rates(0.8, 0.3, 6)` is `[0.8, 0.7, 0.6, 0.5, 0.4, 0.3]` (up to
/// rounding; the ends are exact). One gene gets `base`; zero genes give an
/// empty list. Rates are not checked here; [`Mutation::validate`] does that.
pub fn linear_rates(base: f64, distal: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            if n == 1 || i == 0 {
                base
            } else if i == n - 1 {
                distal
            } else {
                base + (distal - base) * (i as f64 / (n - 1) as f64)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_order_members_as_rank_order_does() {
        let fitness = [
            3.0,
            -0.0,
            0.0,
            f64::INFINITY,
            -1.5,
            3.0,
            f64::NEG_INFINITY,
            1e-300,
            -1e-300,
            0.0,
            f64::MAX,
            -f64::MAX,
        ];
        let mut ranking = Vec::new();
        rank_order(&fitness, &mut ranking);
        assert_eq!(ranking, vec![6, 11, 4, 8, 1, 2, 9, 7, 0, 5, 10, 3]);
        let mut scratch = SelectionScratch::new();
        scratch.fill_keys(&fitness);
        scratch.keys.sort_unstable();
        let by_keys: Vec<usize> = scratch.keys.iter().map(|&k| key_index(k)).collect();
        assert_eq!(by_keys, ranking);
        let mut fittest = Vec::new();
        for count in 0..=fitness.len() + 1 {
            scratch.fittest(&fitness, count, &mut fittest);
            fittest.sort_unstable();
            let mut expected = ranking[..count.min(fitness.len())].to_vec();
            expected.sort_unstable();
            assert_eq!(fittest, expected, "count {count}");
        }
    }
}
