//! Property tests of the genetic operators.

use std::f64::consts::TAU;

use ga::{
    Crossover, Domain, Mutation, MutationOperator, RouletteWeights, Selection, SelectionScratch,
    Sigma, Walls, rank_order,
};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn any_crossover() -> impl Strategy<Value = Crossover> {
    prop_oneof![
        Just(Crossover::SingleGene),
        Just(Crossover::OnePoint),
        Just(Crossover::TwoPoint),
        Just(Crossover::Uniform),
        Just(Crossover::None),
    ]
}

fn any_selection() -> impl Strategy<Value = Selection> {
    prop_oneof![
        Just(Selection::Truncation),
        (1usize..6).prop_map(|size| Selection::Tournament { size }),
        Just(Selection::Roulette(RouletteWeights::InverseExcess)),
        Just(Selection::Roulette(RouletteWeights::LinearRank)),
    ]
}

/// Two parents whose genes all differ, so that the origin of every child gene is unambiguous.
fn distinct_parents() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (1usize..12).prop_flat_map(|d| {
        (
            prop::collection::vec(-100.0f64..100.0, d),
            prop::collection::vec(0.5f64..50.0, d),
        )
            .prop_map(|(a, gaps)| {
                let b = a.iter().zip(&gaps).map(|(x, g)| x + g).collect();
                (a, b)
            })
    })
}

/// A domain with a random shape, and a point of it.
fn domain_and_value() -> impl Strategy<Value = (Domain, f64)> {
    prop_oneof![
        (-10.0f64..10.0, 0.01f64..20.0, 0.0f64..1.0).prop_map(|(start, period, u)| {
            let domain = Domain::Circular { start, period };
            (domain, domain.wrap_or_clamp(start + u * period))
        }),
        (-10.0f64..10.0, 0.0f64..20.0, 0.0f64..=1.0).prop_map(|(lo, width, u)| {
            let domain = Domain::Interval { lo, hi: lo + width };
            (domain, (lo + u * width).min(lo + width))
        }),
    ]
}

fn any_operator() -> impl Strategy<Value = MutationOperator> {
    prop_oneof![
        Just(MutationOperator::UniformReset),
        (0.0f64..3.0, any::<bool>()).prop_map(|(fraction, reflect)| MutationOperator::Gaussian {
            sigma: Sigma::WidthFraction(fraction),
            walls: if reflect {
                Walls::Reflect
            } else {
                Walls::Clamp
            },
        }),
    ]
}

proptest! {
    #[test]
    fn every_child_gene_is_the_same_index_gene_of_a_parent(
        (a, b) in distinct_parents(),
        crossover in any_crossover(),
        seed in any::<u64>(),
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (mut child_a, mut child_b) = (vec![f64::NAN; a.len()], vec![f64::NAN; a.len()]);
        crossover.apply(&a, &b, &mut child_a, &mut child_b, &mut rng);
        for i in 0..a.len() {
            prop_assert!(child_a[i] == a[i] || child_a[i] == b[i]);
            // The children are mirror images: together they keep both genes.
            let mut pair = [child_a[i], child_b[i]];
            pair.sort_by(f64::total_cmp);
            prop_assert_eq!(pair, [a[i], b[i]]);
        }
    }

    #[test]
    fn the_papers_crossover_exchanges_exactly_one_gene(
        (a, b) in distinct_parents(),
        seed in any::<u64>(),
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (mut child_a, mut child_b) = (vec![0.0; a.len()], vec![0.0; a.len()]);
        Crossover::SingleGene.apply(&a, &b, &mut child_a, &mut child_b, &mut rng);
        let changed: Vec<usize> = (0..a.len()).filter(|&i| child_a[i] != a[i]).collect();
        prop_assert_eq!(changed.len(), 1);
        let gene = changed[0];
        prop_assert_eq!(child_a[gene], b[gene]);
        prop_assert_eq!(child_b[gene], a[gene]);
        for i in (0..a.len()).filter(|&i| i != gene) {
            prop_assert_eq!(child_b[i], b[i]);
        }
    }

    #[test]
    fn one_and_two_point_crossovers_exchange_one_contiguous_run(
        (a, b) in distinct_parents(),
        two_point in any::<bool>(),
        seed in any::<u64>(),
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let crossover = if two_point { Crossover::TwoPoint } else { Crossover::OnePoint };
        let (mut child_a, mut child_b) = (vec![0.0; a.len()], vec![0.0; a.len()]);
        crossover.apply(&a, &b, &mut child_a, &mut child_b, &mut rng);
        let from_b: Vec<bool> = (0..a.len()).map(|i| child_a[i] == b[i]).collect();
        let switches = from_b.windows(2).filter(|w| w[0] != w[1]).count();
        prop_assert!(switches <= 2);
        if !two_point {
            // The head comes from the first parent, the exchanged part is a tail.
            prop_assert!(!from_b[0]);
            prop_assert!(switches <= 1);
        }
    }

    #[test]
    fn mutation_keeps_every_gene_in_its_domain(
        genes in prop::collection::vec(domain_and_value(), 1..10),
        operator in any_operator(),
        rate in 0.0f64..=1.0,
        seed in any::<u64>(),
    ) {
        let (domains, mut genome): (Vec<Domain>, Vec<f64>) = genes.into_iter().unzip();
        let mutation = Mutation { rates: vec![rate; domains.len()], operator };
        prop_assert!(mutation.validate(&domains).is_ok());
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for _ in 0..20 {
            mutation.apply(&mut genome, &domains, &mut rng);
            for (value, domain) in genome.iter().zip(&domains) {
                prop_assert!(domain.contains(*value), "{} outside {:?}", value, domain);
            }
        }
    }

    #[test]
    fn circular_wrap_lands_in_the_half_open_turn(
        start in -10.0f64..10.0,
        period in 1e-3f64..20.0,
        x in -1e6f64..1e6,
    ) {
        let domain = Domain::Circular { start, period };
        for value in [domain.wrap_or_clamp(x), domain.wrap_or_reflect(x)] {
            prop_assert!(start <= value && value < start + period);
            // Wrapping moves by a whole number of turns.
            let turns = (x - value) / period;
            prop_assert!((turns - turns.round()).abs() < 1e-6 * (1.0 + turns.abs()));
        }
    }

    #[test]
    fn interval_clamp_and_reflect_land_in_the_closed_range(
        lo in -10.0f64..10.0,
        width in 0.0f64..20.0,
        x in -1e6f64..1e6,
    ) {
        let domain = Domain::Interval { lo, hi: lo + width };
        for value in [domain.wrap_or_clamp(x), domain.wrap_or_reflect(x)] {
            prop_assert!(lo <= value && value <= lo + width);
        }
    }

    #[test]
    fn a_rate_of_zero_never_changes_a_gene(
        genes in prop::collection::vec(domain_and_value(), 1..10),
        operator in any_operator(),
        seed in any::<u64>(),
    ) {
        let (domains, original): (Vec<Domain>, Vec<f64>) = genes.into_iter().unzip();
        let mutation = Mutation { rates: vec![0.0; domains.len()], operator };
        let mut genome = original.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for _ in 0..50 {
            mutation.apply(&mut genome, &domains, &mut rng);
        }
        prop_assert_eq!(genome, original);
    }

    #[test]
    fn a_rate_of_one_with_the_papers_operator_redraws_every_gene(
        d in 1usize..10,
        seed in any::<u64>(),
    ) {
        let domains = vec![Domain::ANGLE; d];
        let mutation = Mutation::uniform_reset(vec![1.0; d]);
        let mut genome = vec![1.0; d];
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        mutation.apply(&mut genome, &domains, &mut rng);
        // A redraw from [0, 2π) hits exactly 1.0 with probability zero.
        for value in &genome {
            prop_assert!(*value != 1.0 && (0.0..TAU).contains(value));
        }
    }

    #[test]
    fn selection_pools_hold_only_members(
        fitness in prop::collection::vec(prop_oneof![
            8 => -1e3f64..1e3,
            1 => Just(f64::INFINITY),
            1 => Just(0.0),
        ], 1..60),
        selection in any_selection(),
        pool_size in 1usize..80,
        seed in any::<u64>(),
    ) {
        let mut pool = Vec::new();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        selection.select(&fitness, pool_size, &mut rng, &mut SelectionScratch::new(), &mut pool);
        let expected_len = match selection {
            Selection::Truncation => pool_size.min(fitness.len()),
            _ => pool_size,
        };
        prop_assert_eq!(pool.len(), expected_len);
        prop_assert!(pool.iter().all(|&m| m < fitness.len()));
    }

    #[test]
    fn truncation_returns_exactly_the_fittest_half(
        fitness in prop::collection::vec(-1e3f64..1e3, 2..100),
        seed in any::<u64>(),
    ) {
        let n = fitness.len();
        let mut pool = Vec::new();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut scratch = SelectionScratch::new();
        Selection::Truncation.select(&fitness, n / 2, &mut rng, &mut scratch, &mut pool);
        prop_assert_eq!(pool.len(), n / 2);
        let mut distinct = pool.clone();
        distinct.sort_unstable();
        distinct.dedup();
        prop_assert_eq!(distinct.len(), n / 2);
        // No member outside the pool is fitter than a member inside it.
        let worst_in = pool.iter().map(|&m| fitness[m]).fold(f64::NEG_INFINITY, f64::max);
        for (m, &f) in fitness.iter().enumerate() {
            if !pool.contains(&m) {
                prop_assert!(f >= worst_in);
            }
        }
    }

    #[test]
    fn rank_order_is_sorted_with_ties_by_index(
        fitness in prop::collection::vec(prop_oneof![Just(1.0f64), Just(2.0), -5.0f64..5.0], 0..50),
    ) {
        let mut ranking = vec![99; 3];
        rank_order(&fitness, &mut ranking);
        let mut expected: Vec<usize> = (0..fitness.len()).collect();
        // A stable sort keeps equal fitnesses in index order.
        expected.sort_by(|&a, &b| fitness[a].total_cmp(&fitness[b]));
        prop_assert_eq!(ranking, expected);
    }
}

#[test]
fn uniform_reset_spreads_redraws_over_the_whole_domain() {
    let domains = [Domain::Interval { lo: 2.0, hi: 6.0 }];
    let mutation = Mutation::uniform_reset(vec![1.0]);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut bins = [0u32; 4];
    for _ in 0..4000 {
        let mut genome = [2.0];
        mutation.apply(&mut genome, &domains, &mut rng);
        bins[((genome[0] - 2.0).floor() as usize).min(3)] += 1;
    }
    // 1000 expected per bin; ±150 is over 5 standard deviations.
    assert!(bins.iter().all(|&c| (850..=1150).contains(&c)), "{bins:?}");
}

#[test]
fn partial_rates_mutate_genes_at_their_own_frequencies() {
    let domains = [Domain::ANGLE; 3];
    let mutation = Mutation::uniform_reset(vec![0.1, 0.5, 0.9]);
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut changed = [0u32; 3];
    for _ in 0..4000 {
        let mut genome = [1.0; 3];
        mutation.apply(&mut genome, &domains, &mut rng);
        for (count, value) in changed.iter_mut().zip(genome) {
            *count += u32::from(value != 1.0);
        }
    }
    // Expected 400, 2000, 3600; binomial standard deviations about 19, 32, 19.
    assert!((300..=500).contains(&changed[0]), "{changed:?}");
    assert!((1850..=2150).contains(&changed[1]), "{changed:?}");
    assert!((3500..=3700).contains(&changed[2]), "{changed:?}");
}

#[test]
fn roulette_favours_the_fitter_members() {
    // Shuffled, so that index order and rank order differ.
    let fitness = [4.0, 9.0, 0.0, 7.0, 2.0, 5.0, 1.0, 8.0, 3.0, 6.0];
    let mut scratch = SelectionScratch::new();
    for weights in [RouletteWeights::InverseExcess, RouletteWeights::LinearRank] {
        let mut counts = [0u32; 10];
        let mut pool = Vec::new();
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        for _ in 0..200 {
            Selection::Roulette(weights).select(&fitness, 10, &mut rng, &mut scratch, &mut pool);
            // Count by rank.
            for &m in &pool {
                counts[fitness[m] as usize] += 1;
            }
        }
        assert!(
            counts[0] > counts[4] && counts[4] > counts[9],
            "{weights:?}: {counts:?}"
        );
        // Linear ranking: the best has weight 10 of 55, i.e. 1.82 copies per
        // pool of 10; stochastic universal sampling gives it 1 or 2 every time.
        if weights == RouletteWeights::LinearRank {
            assert!((200..=400).contains(&counts[0]), "{counts:?}");
            // About 364 expected, standard deviation about 5.5.
            assert!((330..=398).contains(&counts[0]), "{counts:?}");
        }
    }
}

#[test]
fn tournaments_of_the_whole_population_size_favour_the_best() {
    let fitness = [5.0, 1.0, 3.0, 4.0];
    let mut pool = Vec::new();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    Selection::Tournament { size: 30 }.select(
        &fitness,
        50,
        &mut rng,
        &mut SelectionScratch::new(),
        &mut pool,
    );
    // Missing member 1 in 30 draws has probability 0.75^30 ≈ 2e-4 per entry.
    let wins = pool.iter().filter(|&&m| m == 1).count();
    assert!(wins >= 45, "{pool:?}");
}
