//! What the engine optimises.

use crate::Domain;

/// A minimisation problem over a real-valued genome.
///
/// The genome has one gene per entry of [`domains`](Problem::domains). The
/// fitness is minimised and must be a deterministic function of the genome for
/// a given problem value: members that survive a generation unchanged keep the
/// fitness computed for them instead of being evaluated again. A NaN fitness
/// is treated as `+∞` (the worst possible).
pub trait Problem {
    /// The domain of each gene; its length is the genome's dimension.
    fn domains(&self) -> &[Domain];

    /// The fitness of one genome (`genome.len() == self.domains().len()`); lower is better.
    fn fitness(&self, genome: &[f64]) -> f64;

    /// The fitness of many genomes at once.
    ///
    /// `genomes` is flat: genome `i` is `genomes[i * d..(i + 1) * d]` with
    /// `d = self.domains().len()`, and `out[i]` receives its fitness
    /// (`out.len() == genomes.len() / d`). The engine calls only this method,
    /// once per generation on all new offspring, so an implementation can
    /// vectorise the work (e.g. the forward kinematics of a whole population).
    /// The default loops over [`fitness`](Problem::fitness).
    fn fitness_batch(&self, genomes: &[f64], out: &mut [f64]) {
        let dimension = self.domains().len();
        if dimension == 0 {
            return;
        }
        for (genome, slot) in genomes.chunks_exact(dimension).zip(out.iter_mut()) {
            *slot = self.fitness(genome);
        }
    }
}

impl<P: Problem + ?Sized> Problem for &P {
    fn domains(&self) -> &[Domain] {
        (**self).domains()
    }

    fn fitness(&self, genome: &[f64]) -> f64 {
        (**self).fitness(genome)
    }

    fn fitness_batch(&self, genomes: &[f64], out: &mut [f64]) {
        (**self).fitness_batch(genomes, out)
    }
}
