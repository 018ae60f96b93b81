//! Algorithm LearnRules (section 4.3 of the paper):
//!
//! ```text
//! WHILE not done                                   -- the GA loop, one generation
//!   FOR each rulebase r                            -- in parallel, one random stream each
//!     e := Evaluate(r)                             -- line 5
//!     r := CreateAndDeleteRules(r, e)              -- line 6
//!     FOR i in 1..MAX_EPISODES                     -- the RL loop
//!       e := Evaluate(r); r := DistributeReward(r, e)
//!     Evaluate(r)                                  -- line 11: fitness
//!   done := CheckStoppingCondition
//!   p := Crossover(Select(p))
//! ```
//!
//! Choices where the paper is silent: fitness (line 11) is the mean reward
//! over all configured scenarios, from episode keys shared by every
//! rulebase of a generation, so rulebases are compared from identical
//! starts; the other episodes rotate through the scenarios; the result is
//! the final choice (`choose.rs`: each generation's best scored again on
//! fresh episodes; with `ga.final_episodes = 0`, the best rulebase ever
//! scored); selection keeps `elitism` best rulebases unchanged. Every
//! random stream is derived from the master seed and (purpose, generation,
//! rulebase, episode), so results do not depend on the number of threads,
//! and a run resumed from a checkpoint ends exactly as an uninterrupted one.
//!
//! With expectations (`expect` in the configuration; not in the paper),
//! each rulebase that fails one after its RL episodes gets a rule that
//! meets it before its fitness (`Learner::require`), and the final choice
//! takes the best that meets them all.

use std::sync::Arc;
use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use srm_compiler::ast;
use srm_compiler::verify::{self, Verdict};
use srm_compiler::vocab::Vocabulary;

use crate::checkpoint::Checkpoint;
use crate::config::Config;
use crate::create::{self, Operator};
use crate::delete::{DeletePolicy, delete_rules};
use crate::evaluate::{Episode, Evaluate, Evaluation};
use crate::expectations::Expectations;
use crate::report::GenerationRecord;
use crate::rl::{distribute_reward, payoffs};
use crate::rulebase::{LearnedRule, Lineage, RuleStats, Rulebase};
use crate::select::{crossover, roulette, select};

/// What a stream of random numbers is for; part of every derived seed.
#[derive(Clone, Copy)]
#[repr(u64)]
pub(crate) enum Purpose {
    Initial = 1,
    Create = 2,
    Explore = 3,
    Fitness = 4,
    Select = 5,
    /// The final choice's episodes (`choose.rs`).
    Final = 6,
    /// The pick among independent runs' results (`runs.rs`).
    Pick = 7,
    /// The picked result scored once more, on episodes that chose nothing.
    HeldOut = 8,
    /// Rules made to meet the expectations (`Learner::require`).
    Require = 9,
}

/// A seed for one purpose and position, from the master seed.
pub(crate) fn derive(master: u64, purpose: Purpose, parts: &[u64]) -> u64 {
    let mut bytes = Vec::with_capacity(8 * (parts.len() + 2));
    bytes.extend_from_slice(&master.to_le_bytes());
    bytes.extend_from_slice(&(purpose as u64).to_le_bytes());
    for p in parts {
        bytes.extend_from_slice(&p.to_le_bytes());
    }
    srm_runtime::hash(&bytes)
}

fn rng(master: u64, purpose: Purpose, parts: &[u64]) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(derive(master, purpose, parts))
}

/// The most candidates the final choice keeps (`choose.rs`): one per
/// generation up to this many, then the fittest.
pub const MAX_CANDIDATES: usize = 32;

/// What a checkpoint of a run is stored under: its configuration, its a
/// priori rules and its expectations (as printed, so reformatting their
/// files changes nothing) and what its episodes run on
/// (`Evaluate::fingerprint`: the scenarios, so that an edited setup file is
/// another run too), so that a run is never resumed with other ones.
pub fn fingerprint(
    config: &Config,
    apriori: &[ast::Rule],
    expects: &[ast::Expect],
    episodes: u64,
) -> u64 {
    let mut bytes = config.fingerprint().to_le_bytes().to_vec();
    bytes.extend_from_slice(&episodes.to_le_bytes());
    for rule in apriori {
        bytes.extend_from_slice(srm_compiler::print::print_rule(rule).as_bytes());
    }
    if !expects.is_empty() {
        let items = expects.iter().cloned().map(ast::Item::Expect).collect();
        let text = srm_compiler::print::print_file(&ast::File { items });
        bytes.extend_from_slice(text.as_bytes());
    }
    srm_runtime::hash(&bytes)
}

/// Progress reports, sent from worker threads.
#[derive(Clone, Copy, Debug)]
pub enum Progress {
    /// One more episode simulated.
    Episode,
    /// A generation finished.
    Generation {
        generation: usize,
        best: f64,
        mean: f64,
    },
    /// The final choice starts: `episodes` more episodes, over
    /// `candidates` rulebases.
    Choosing { candidates: usize, episodes: usize },
}

/// Everything a run needs besides its state.
pub struct Learner<'a> {
    pub config: &'a Config,
    pub vocab: Arc<Vocabulary>,
    /// The a priori rules every initial rulebase starts from.
    pub apriori: &'a [ast::Rule],
    /// The expectations the result should meet (`choose.rs`).
    pub expects: &'a Expectations,
    pub evaluator: &'a dyn Evaluate,
}

impl Learner<'_> {
    /// Episodes simulated per rulebase per generation (elites: only the
    /// fitness episodes).
    fn episodes_per_rulebase(&self) -> usize {
        1 + self.config.rl.max_episodes + self.config.scenarios.len()
    }

    /// Episodes simulated in generation `g` (1-based).
    pub fn episodes_in_generation(&self, g: usize) -> usize {
        let c = &self.config.ga;
        let elites = if g == 1 { 0 } else { c.elitism };
        elites * self.config.scenarios.len()
            + (c.population - elites) * self.episodes_per_rulebase()
    }

    /// Episodes simulated by a whole run that goes to the last generation,
    /// at most: the final choice scores at most one candidate per
    /// generation, and at most [`MAX_CANDIDATES`].
    pub fn total_episodes(&self) -> usize {
        let generations = self.config.ga.generations;
        (1..=generations)
            .map(|g| self.episodes_in_generation(g))
            .sum::<usize>()
            + generations.min(MAX_CANDIDATES) * self.final_episodes()
    }

    /// What a checkpoint of this run is stored under ([`fingerprint`]).
    pub fn fingerprint(&self) -> u64 {
        fingerprint(
            self.config,
            self.apriori,
            &self.expects.written,
            self.evaluator.fingerprint(),
        )
    }

    /// The state before generation 1: each rulebase holds the a priori rules
    /// and its own random rules (line 2).
    pub fn initial(&self) -> Result<Checkpoint, String> {
        let c = self.config;
        let mut population = Vec::with_capacity(c.ga.population);
        for i in 0..c.ga.population {
            let mut rules = Vec::new();
            for rule in self.apriori {
                let lineage = Lineage {
                    operator: Operator::Apriori,
                    parent: None,
                    born: 0,
                };
                rules.push(LearnedRule::new(rule.clone(), &self.vocab, lineage)?);
            }
            let mut rng = rng(c.seed, Purpose::Initial, &[i as u64]);
            for k in 0..c.ga.initial_random_rules {
                let name = fresh_name(&rules, format!("Random_0_{i}_{k}"));
                let rule = create::random_rule(&self.vocab, &name, c.rl.default_strength, &mut rng);
                let lineage = Lineage {
                    operator: Operator::Random,
                    parent: None,
                    born: 0,
                };
                rules.push(LearnedRule::new(rule, &self.vocab, lineage)?);
            }
            population.push(Rulebase {
                rules,
                fitness: None,
            });
        }
        Ok(Checkpoint {
            config_fingerprint: self.fingerprint(),
            generation: 0,
            population,
            elites: 0,
            best: None,
            candidates: Vec::new(),
            choice: None,
            log: Vec::new(),
            done: false,
        })
    }

    /// Runs generations from `state` until the stopping condition, then the
    /// final choice (`choose.rs`), calling `after_step` with the state after
    /// each generation and after the choice (to checkpoint it); an error
    /// from it stops the run.
    pub fn run<E>(
        &self,
        mut state: Checkpoint,
        progress: &(dyn Fn(Progress) + Sync),
        after_step: &mut dyn FnMut(&Checkpoint) -> Result<(), E>,
    ) -> Result<Checkpoint, E> {
        while !state.done {
            self.generation(&mut state, progress);
            after_step(&state)?;
        }
        if state.choice.is_none() && self.final_episodes() > 0 {
            progress(Progress::Choosing {
                candidates: state.candidates.len(),
                episodes: state.candidates.len() * self.final_episodes(),
            });
            state.choice = self.choose(&state.candidates, progress);
            after_step(&state)?;
        }
        Ok(state)
    }

    /// One generation of the GA loop (lines 4–18).
    pub fn generation(&self, state: &mut Checkpoint, progress: &(dyn Fn(Progress) + Sync)) {
        let started = Instant::now();
        let c = self.config;
        let g = state.generation + 1;
        let results: Vec<(Rulebase, Counts)> = state
            .population
            .par_iter()
            .enumerate()
            .map(|(i, rb)| {
                if i < state.elites {
                    self.rescore(rb.clone(), g, progress)
                } else {
                    self.improve(rb.clone(), g, i, progress)
                }
            })
            .collect();

        let mut counts = Counts::default();
        let mut population = Vec::with_capacity(results.len());
        for (rb, n) in results {
            counts.add(n);
            population.push(rb);
        }
        let fitness: Vec<f64> = population
            .iter()
            .map(|r| r.fitness.unwrap_or(0.0))
            .collect();
        let mut generation_best: Option<&Rulebase> = None;
        for rb in &population {
            let f = rb.fitness.unwrap_or(0.0);
            if state
                .best
                .as_ref()
                .is_none_or(|(b, _)| f > b.fitness.unwrap_or(0.0))
            {
                state.best = Some((rb.clone(), g));
            }
            if generation_best.is_none_or(|b| f > b.fitness.unwrap_or(0.0)) {
                generation_best = Some(rb);
            }
        }
        if let Some(rb) = generation_best {
            add_candidate(state, rb, g);
        }
        let sizes: Vec<usize> = population.iter().map(|r| r.rules.len()).collect();
        let best = fitness.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mean = fitness.iter().sum::<f64>() / fitness.len() as f64;

        // Lines 13–18.
        state.done = g >= c.ga.generations || best >= c.ga.stop_at_fitness;
        let mut exchanged = 0;
        if !state.done {
            (population, exchanged) = self.next_population(&population, g);
            state.elites = c.ga.elitism;
        }
        state.population = population;
        state.generation = g;
        state.log.push(GenerationRecord {
            generation: g,
            best,
            mean,
            worst: fitness.iter().copied().fold(f64::INFINITY, f64::min),
            min_rules: sizes.iter().copied().min().unwrap_or(0),
            mean_rules: sizes.iter().sum::<usize>() as f64 / sizes.len().max(1) as f64,
            max_rules: sizes.iter().copied().max().unwrap_or(0),
            created: counts.created,
            deleted: counts.deleted,
            exchanged,
            episodes: counts.episodes,
            seconds: started.elapsed().as_secs_f64(),
        });
        progress(Progress::Generation {
            generation: g,
            best,
            mean,
        });
    }

    /// Lines 5–11 for rulebase `i` of generation `g`.
    fn improve(
        &self,
        mut rb: Rulebase,
        g: usize,
        i: usize,
        progress: &(dyn Fn(Progress) + Sync),
    ) -> (Rulebase, Counts) {
        let c = self.config;
        let n_scen = c.scenarios.len();
        let mut counts = Counts::default();
        let mut run = |rb: &Rulebase, episode: Episode| {
            counts.episodes += 1;
            let e = self.evaluate(rb, episode);
            progress(Progress::Episode);
            e
        };
        let explore = |k: usize| Episode {
            scenario: (g + i + k) % n_scen,
            key: derive(c.seed, Purpose::Explore, &[g as u64, i as u64, k as u64]),
        };

        // Lines 5 and 6.
        let e = run(&rb, explore(0));
        let mut rng = rng(c.seed, Purpose::Create, &[g as u64, i as u64]);
        let (created, deleted) = self.create_and_delete(&mut rb, &e, g, i, &mut rng);
        counts.created += created;
        counts.deleted += deleted;

        // Lines 7–10.
        for k in 1..=c.rl.max_episodes {
            let e = run(&rb, explore(k));
            let paid = payoffs(&e, c.rl.payoff, c.rl.reward);
            distribute_reward(&mut rb, &paid, c.rl.learning_rate);
        }
        counts.created += self.require(&mut rb, g, i);

        let (rb, fitness_episodes) = self.rescore(rb, g, progress);
        counts.episodes += fitness_episodes.episodes;
        (rb, counts)
    }

    /// `p := Crossover(Select(p))` after generation `g`: the population
    /// selected from `scored` and crossed over, and the rules crossover
    /// exchanged.
    fn next_population(&self, scored: &[Rulebase], g: usize) -> (Vec<Rulebase>, usize) {
        let c = self.config;
        let mut rng = rng(c.seed, Purpose::Select, &[g as u64]);
        let mut population = select(scored, c.ga.elitism, &mut rng);
        let exchanged = crossover(&mut population, c.ga.elitism, c.ga.crossover_rules);
        (population, exchanged)
    }

    /// A run that finished under this configuration with fewer generations
    /// (`ga.generations` its generations done, every other setting alike),
    /// made the state this configuration's run has after as many: the last
    /// generation's selection and crossover done as a longer run does them,
    /// the final choice undone. So continued, it ends exactly as a run of
    /// this many generations from the start. A run that stopped on its
    /// fitness stops there in the longer run too, and is returned as it is.
    /// `None` for any other state.
    pub fn extended(&self, mut state: Checkpoint) -> Option<Checkpoint> {
        let g = state.generation;
        let mut shorter = self.config.clone();
        shorter.ga.generations = g;
        let theirs = fingerprint(
            &shorter,
            self.apriori,
            &self.expects.written,
            self.evaluator.fingerprint(),
        );
        if state.config_fingerprint != theirs || !state.done || g >= self.config.ga.generations {
            return None;
        }
        state.config_fingerprint = self.fingerprint();
        let stopped = (state.log.last()).is_some_and(|r| r.best >= self.config.ga.stop_at_fitness);
        if !stopped {
            let (population, exchanged) = self.next_population(&state.population, g);
            state.population = population;
            state.elites = self.config.ga.elitism;
            if let Some(last) = state.log.last_mut() {
                last.exchanged = exchanged;
            }
            state.done = false;
            state.choice = None;
        }
        Some(state)
    }

    /// Line 11: the fitness, the mean reward over every configured scenario
    /// from episode keys shared by the whole generation, with each rule's
    /// record over those episodes. Elites get only this.
    fn rescore(
        &self,
        mut rb: Rulebase,
        g: usize,
        progress: &(dyn Fn(Progress) + Sync),
    ) -> (Rulebase, Counts) {
        let c = self.config;
        let mut total = 0.0;
        let mut stats = vec![RuleStats::default(); rb.rules.len()];
        for s in 0..c.scenarios.len() {
            let key = derive(c.seed, Purpose::Fitness, &[g as u64, s as u64]);
            let e = self.evaluate(&rb, Episode { scenario: s, key });
            progress(Progress::Episode);
            total += e.reward;
            for (st, (a, f)) in stats.iter_mut().zip(e.active.iter().zip(&e.fired)) {
                st.active += a;
                st.fired += f;
            }
        }
        for (rule, st) in rb.rules.iter_mut().zip(stats) {
            rule.stats = st;
        }
        rb.fitness = Some(total / c.scenarios.len() as f64);
        let counts = Counts {
            episodes: c.scenarios.len(),
            ..Counts::default()
        };
        (rb, counts)
    }

    /// Compiles and runs one episode.
    pub(crate) fn evaluate(&self, rb: &Rulebase, episode: Episode) -> Evaluation {
        let program = srm_compiler::lower::lower(&rb.checked(), &self.vocab);
        self.evaluator.evaluate(&program, &rb.strengths(), episode)
    }

    /// CreateAndDeleteRules (line 6), driven by the experience `e`: covers
    /// states no rule matched and mutates rules that were active, then
    /// deletes. Returns (created, deleted).
    fn create_and_delete(
        &self,
        rb: &mut Rulebase,
        e: &Evaluation,
        g: usize,
        i: usize,
        rng: &mut ChaCha8Rng,
    ) -> (usize, usize) {
        let c = self.config;
        let unmatched: Vec<usize> = (0..e.states.len())
            .filter(|&s| e.states[s].fired.is_none())
            .collect();
        let n_cover = if unmatched.is_empty() {
            0
        } else {
            (c.ga.create_per_generation as f64 * c.ga.cover_fraction).round() as usize
        };
        // A covering rule fills a gap: it starts no stronger than the
        // weakest rule, so it does not override rules that already decide.
        let cover_strength = rb
            .rules
            .iter()
            .map(|r| r.strength)
            .fold(c.rl.default_strength, f64::min);
        let mut created = 0;
        for k in 0..c.ga.create_per_generation {
            let made = if k < n_cover {
                let state = &e.states[unmatched[rng.random_range(0..unmatched.len())]];
                let name = fresh_name(&rb.rules, format!("Cover_{g}_{i}_{k}"));
                let rule = create::cover(&self.vocab, &state.sample(), &name, cover_strength, rng);
                (
                    rule,
                    Lineage {
                        operator: Operator::Cover,
                        parent: None,
                        born: g,
                    },
                )
            } else {
                let Some(parent) = pick_parent(rb, e, rng) else {
                    continue;
                };
                let guides: Vec<usize> = (0..e.states.len())
                    .filter(|&s| e.states[s].is_active(parent))
                    .collect();
                let guide = (!guides.is_empty())
                    .then(|| e.states[guides[rng.random_range(0..guides.len())]].sample());
                let name = fresh_name(&rb.rules, format!("Mutant_{g}_{i}_{k}"));
                let parent_rule = &rb.rules[parent];
                let (rule, operator) = create::mutate_with(
                    &self.vocab,
                    &parent_rule.rule,
                    guide.as_ref(),
                    &name,
                    &c.operators,
                    rng,
                );
                let lineage = Lineage {
                    operator,
                    parent: Some(parent_rule.name().to_string()),
                    born: g,
                };
                (rule, lineage)
            };
            let (rule, lineage) = made;
            let rule = match LearnedRule::new(rule, &self.vocab, lineage) {
                Ok(r) => r,
                // The operators build type-correct rules by construction
                // (property-tested); a rule that still fails is dropped.
                Err(_) => continue,
            };
            if !rb.rules.iter().any(|r| r.same_logic(&rule)) {
                rb.rules.push(rule);
                created += 1;
            }
        }
        let policy = DeletePolicy {
            below: c.ga.delete_below,
            subsumed_within: c.ga.subsumed_within,
            max_rules: c.ga.max_rules,
        };
        // A rule "fired" if it did in the driving episode or in the last
        // fitness evaluation (all scenarios): rare but vital rules, such as
        // consuming a target, must not look idle after one quiet episode.
        let fired: Vec<u64> = rb
            .rules
            .iter()
            .enumerate()
            .map(|(r, rule)| match e.fired.get(r) {
                Some(f) => f + rule.stats.fired,
                None => u64::MAX,
            })
            .collect();
        let deleted = delete_rules(rb, &fired, policy);
        rb.fitness = None;
        (created, deleted)
    }
}

/// Keeps `rb`, the best of generation `g`, as a candidate of the final
/// choice: once per distinct rulebase (with the generation it was first
/// the best of, and the best fitness it was ever scored), and at most
/// [`MAX_CANDIDATES`], the least fit going first (the earliest of
/// equals).
fn add_candidate(state: &mut Checkpoint, rb: &Rulebase, g: usize) {
    let fitness = |rb: &Rulebase| rb.fitness.unwrap_or(0.0);
    if let Some((seen, _)) = state.candidates.iter_mut().find(|(c, _)| c.same_rules(rb)) {
        if fitness(rb) > fitness(seen) {
            seen.fitness = rb.fitness;
        }
        return;
    }
    state.candidates.push((rb.clone(), g));
    if state.candidates.len() > MAX_CANDIDATES {
        let worst = (0..state.candidates.len())
            .min_by(|&a, &b| {
                fitness(&state.candidates[a].0).total_cmp(&fitness(&state.candidates[b].0))
            })
            .expect("candidates");
        state.candidates.remove(worst);
    }
}

/// `base`, or if a rule of `rules` has that name (a priori rules may come
/// from an earlier run, named as this one names its rules), `base_2`,
/// `base_3`, …: rule names stay unique within a rulebase.
fn fresh_name(rules: &[LearnedRule], base: String) -> String {
    let taken = |name: &str| rules.iter().any(|r| r.name() == name);
    if !taken(&base) {
        return base;
    }
    (2..)
        .map(|n| format!("{base}_{n}"))
        .find(|name| !taken(name))
        .expect("a free name")
}

/// How far above the strongest rule doing what an expectation forbids the
/// rule made to meet it starts.
const REQUIRE_MARGIN: f64 = 0.05;

impl Learner<'_> {
    /// Makes `rb` meet each expectation it fails, in order, where a rule
    /// can: one of the expectation's condition and an action it allows
    /// (`create::require`), [`REQUIRE_MARGIN`] stronger than every rule
    /// doing what it forbids (at most 1), in place of the rule an earlier
    /// generation made for it. How many rules were made.
    fn require(&self, rb: &mut Rulebase, g: usize, i: usize) -> usize {
        if self.expects.is_empty() {
            return 0;
        }
        let mut rng = rng(self.config.seed, Purpose::Require, &[g as u64, i as u64]);
        let mut made = 0;
        for e in &self.expects.checked {
            let verdict = verify::verify(&rb.deciding(), e, &self.vocab, verify::DEFAULT_BUDGET);
            if verdict == Verdict::Holds {
                continue;
            }
            let forbidden = rb
                .rules
                .iter()
                .filter(|r| !e.allows_rule(&r.checked))
                .map(|r| r.strength)
                .fold(0.0, f64::max);
            let strength = ((forbidden + REQUIRE_MARGIN).min(1.0) * 1e6).round() / 1e6;
            let name = fresh_name(&rb.rules, format!("Require_{}_{g}_{i}", e.name));
            let Some(rule) = create::require(&self.vocab, e, &name, strength, &mut rng) else {
                continue;
            };
            let lineage = Lineage {
                operator: Operator::Require,
                parent: Some(e.name.clone()),
                born: g,
            };
            let Ok(rule) = LearnedRule::new(rule, &self.vocab, lineage) else {
                continue;
            };
            rb.rules.retain(|r| {
                r.lineage.operator != Operator::Require
                    || r.lineage.parent.as_ref() != Some(&e.name)
            });
            rb.rules.push(rule);
            made += 1;
        }
        made
    }
}

/// A parent for mutation: drawn in proportion to strength among the rules
/// that fired in `e` (all rules if none fired).
fn pick_parent(rb: &Rulebase, e: &Evaluation, rng: &mut ChaCha8Rng) -> Option<usize> {
    let fired: Vec<usize> = (0..rb.rules.len())
        .filter(|&r| e.fired.get(r).is_some_and(|&f| f > 0))
        .collect();
    let pool: Vec<usize> = if fired.is_empty() {
        (0..rb.rules.len()).collect()
    } else {
        fired
    };
    let weights: Vec<f64> = pool
        .iter()
        .map(|&r| rb.rules[r].strength.max(0.0))
        .collect();
    roulette(&weights, rng).map(|k| pool[k])
}

#[derive(Clone, Copy, Default)]
struct Counts {
    created: usize,
    deleted: usize,
    episodes: usize,
}

impl Counts {
    fn add(&mut self, o: Counts) {
        self.created += o.created;
        self.deleted += o.deleted;
        self.episodes += o.episodes;
    }
}
