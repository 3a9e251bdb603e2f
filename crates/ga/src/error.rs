//! The one error type of the crate: every bad input to a public function is
//! reported here instead of panicking.

/// Why a domain, population or configuration was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GaError {
    /// A genome needs at least one gene.
    #[error("a genome needs at least one gene (no domains were given)")]
    NoGenes,
    /// A gene's domain is malformed (non-finite bounds, `lo > hi`, or a period that is not positive).
    #[error("gene {gene}: invalid domain ({reason})")]
    InvalidDomain {
        /// Index of the gene.
        gene: usize,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// Selection and crossover need at least two members.
    #[error("a population needs at least {min} members, got {size}")]
    PopulationTooSmall {
        /// The requested size.
        size: usize,
        /// The smallest size accepted.
        min: usize,
    },
    /// A flat genome buffer whose length is not a multiple of the dimension.
    #[error(
        "flat genome buffer of length {len} is not a whole number of genomes of dimension {dimension}"
    )]
    RaggedGenomes {
        /// Length of the flat buffer.
        len: usize,
        /// Number of genes per genome.
        dimension: usize,
    },
    /// A supplied gene lies outside its domain (or is NaN).
    #[error("member {member}, gene {gene}: value {value} lies outside its domain")]
    GeneOutOfDomain {
        /// Index of the member.
        member: usize,
        /// Index of the gene.
        gene: usize,
        /// The offending value.
        value: f64,
    },
    /// The problem's genome length differs from the population's.
    #[error("the problem has {found} genes but the population has {expected}")]
    DimensionMismatch {
        /// The population's dimension.
        expected: usize,
        /// The problem's dimension.
        found: usize,
    },
    /// The problem's domain of a gene differs from the population's.
    #[error("gene {gene}: the problem's domain differs from the population's")]
    DomainMismatch {
        /// Index of the first differing gene.
        gene: usize,
    },
    /// A per-gene parameter list (mutation rates, sigmas) has the wrong length.
    #[error("{what}: expected one value per gene ({expected}), got {found}")]
    PerGeneLength {
        /// Which list.
        what: &'static str,
        /// The dimension.
        expected: usize,
        /// The list's length.
        found: usize,
    },
    /// A mutation rate outside `[0, 1]` (or NaN).
    #[error("gene {gene}: mutation rate {rate} is not in [0, 1]")]
    InvalidMutationRate {
        /// Index of the gene.
        gene: usize,
        /// The offending rate.
        rate: f64,
    },
    /// A Gaussian sigma (or width fraction) that is negative or not finite. A
    /// bad [`Sigma::WidthFraction`](crate::Sigma::WidthFraction) is reported as gene 0.
    #[error("gene {gene}: Gaussian sigma {sigma} must be finite and non-negative")]
    InvalidSigma {
        /// Index of the gene.
        gene: usize,
        /// The offending sigma.
        sigma: f64,
    },
    /// The selected pool fraction is not in `(0, 1]`.
    #[error("pool fraction {0} is not in (0, 1]")]
    InvalidPoolFraction(f64),
    /// A tournament needs at least one contestant.
    #[error("tournament size must be at least 1")]
    InvalidTournamentSize,
    /// Under [`Replacement::PoolSurvives`](crate::Replacement::PoolSurvives) the
    /// pool fills the whole population, leaving no slot for offspring.
    #[error(
        "the surviving pool ({pool}) fills the whole population ({size}); no slot is left for offspring"
    )]
    NoRoomForOffspring {
        /// Size of the surviving pool.
        pool: usize,
        /// Population size.
        size: usize,
    },
    /// More elites than members minus one (at least one offspring per generation is required).
    #[error("{elites} elites leave no slot for offspring in a population of {size}")]
    TooManyElites {
        /// Requested elites.
        elites: usize,
        /// Population size.
        size: usize,
    },
    /// The target fitness is NaN.
    #[error("the target fitness is NaN")]
    NanTarget,
}
