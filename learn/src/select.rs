//! The GA's population operators (LearnRules lines 15 and 16): fitness
//! proportional selection with elitism, and crossover in which paired
//! rulebases exchange their unique high-strength rules.

use rand::Rng;

use crate::rulebase::Rulebase;

/// The next population: the `elitism` fittest rulebases unchanged (ties by
/// position), then roulette-wheel draws in proportion to fitness (uniform
/// when every fitness is 0). Rulebases without a fitness count as 0.
pub fn select<R: Rng + ?Sized>(pop: &[Rulebase], elitism: usize, rng: &mut R) -> Vec<Rulebase> {
    let fitness: Vec<f64> = pop
        .iter()
        .map(|r| r.fitness.unwrap_or(0.0).max(0.0))
        .collect();
    let mut order: Vec<usize> = (0..pop.len()).collect();
    order.sort_by(|&a, &b| fitness[b].total_cmp(&fitness[a]).then(a.cmp(&b)));
    let mut next: Vec<Rulebase> = order[..elitism.min(pop.len())]
        .iter()
        .map(|&i| pop[i].clone())
        .collect();
    while next.len() < pop.len() {
        let pick = roulette(&fitness, rng).unwrap_or(0);
        next.push(pop[pick].clone());
    }
    next
}

/// An index drawn with probability proportional to `weights` (all
/// non-negative); uniform when they sum to 0; `None` when empty.
pub fn roulette<R: Rng + ?Sized>(weights: &[f64], rng: &mut R) -> Option<usize> {
    if weights.is_empty() {
        return None;
    }
    let total: f64 = weights.iter().sum();
    if total <= 0.0 {
        return Some(rng.random_range(0..weights.len()));
    }
    let mut x = rng.random_range(0.0..total);
    for (i, w) in weights.iter().enumerate() {
        if x < *w {
            return Some(i);
        }
        x -= w;
    }
    Some(weights.len() - 1)
}

/// Pairs the rulebases after the first `skip` (the elites) in order, and
/// gives each of a pair copies of the other's `n` strongest rules that it
/// lacks (by name or by identical logic). Returns the number of rules
/// exchanged.
pub fn crossover(pop: &mut [Rulebase], skip: usize, n: usize) -> usize {
    let mut exchanged = 0;
    let skip = skip.min(pop.len());
    let rest = &mut pop[skip..];
    for pair in rest.chunks_exact_mut(2) {
        let [a, b] = pair else {
            unreachable!("chunks of two")
        };
        let to_b = unique_strongest(a, b, n);
        let to_a = unique_strongest(b, a, n);
        exchanged += to_a.len() + to_b.len();
        a.rules.extend(to_a);
        b.rules.extend(to_b);
        a.fitness = None;
        b.fitness = None;
    }
    exchanged
}

/// Copies of `from`'s `n` strongest rules that `to` lacks.
fn unique_strongest(from: &Rulebase, to: &Rulebase, n: usize) -> Vec<crate::rulebase::LearnedRule> {
    let mut candidates: Vec<_> = from
        .rules
        .iter()
        .filter(|r| !to.has(r.name()) && !to.rules.iter().any(|t| t.same_logic(r)))
        .collect();
    candidates.sort_by(|a, b| {
        b.strength
            .total_cmp(&a.strength)
            .then_with(|| a.name().cmp(b.name()))
    });
    candidates.into_iter().take(n).cloned().collect()
}
