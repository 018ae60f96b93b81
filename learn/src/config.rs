//! The learning configuration: a TOML file with documented defaults.
//!
//! Every key is optional; a missing key takes the default shown in
//! `examples/evolve/setup1.toml`, which is also the embedded default
//! ([`DEFAULT_TOML`]). Unknown keys, wrong types and out-of-range values are
//! errors that name the key and its line, reported before any work starts.
//!
//! Every count has an upper bound besides its lower one (the `MAX_*`
//! constants below), so that no value of the right type makes the learner
//! allocate beyond any memory or run for ever: each is a hundred times the
//! paper's value or more, far beyond what a run that finishes in days uses,
//! and a value above it is an `E802` error like any other.

use std::ops::Range;

use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::create::{Operator, OperatorRates, PerMutation};

/// The paper's setup 1 configuration, `examples/evolve/setup1.toml`.
pub const DEFAULT_TOML: &str = include_str!("../../examples/evolve/setup1.toml");

/// The most rulebases in `ga.population` (the paper: 10). Each is simulated
/// `1 + rl.max_episodes + scenarios` times per generation.
pub const MAX_POPULATION: usize = 10_000;
/// The most `ga.generations` (the paper: 15); the log keeps a row of each.
pub const MAX_GENERATIONS: usize = 10_000;
/// The most `ga.initial_random_rules` (the default: 6): the initial
/// rulebases hold them all until the first deletion.
pub const MAX_INITIAL_RANDOM_RULES: usize = 1_000;
/// The most `ga.create_per_generation` (the default: 4).
pub const MAX_CREATE_PER_GENERATION: usize = 1_000;
/// The largest rule cap `ga.max_rules` (the default: 32): a rulebase of this
/// many rules is compiled and matched on every step of every robot.
pub const MAX_RULE_CAP: usize = 1_000;
/// The most `ga.crossover_rules` (the default: 2); no more than a rulebase
/// can hold.
pub const MAX_CROSSOVER_RULES: usize = MAX_RULE_CAP;
/// The most `rl.max_episodes` (the paper's MAX_EPISODES: 4), simulated per
/// rulebase per generation.
pub const MAX_RL_EPISODES: usize = 1_000;
/// The most `ga.final_episodes` (the default: 5) per scenario, for each of up
/// to `min(ga.generations, learn_rules::MAX_CANDIDATES)` candidates.
pub const MAX_FINAL_EPISODES: usize = 1_000;
/// The most rules the whole population may hold: `ga.population` times the
/// most one rulebase holds (`max(ga.max_rules, ga.initial_random_rules) +
/// ga.create_per_generation`; the default 10 × 36). The counts' own bounds
/// would allow 2 × 10^7 rules, more memory than a machine has.
pub const MAX_RULES_IN_ALL: usize = 1_000_000;
/// The largest `[operators]` rate. Rates are relative, so this allows any
/// ratio that matters, and their sum stays a finite number.
pub const MAX_OPERATOR_RATE: f64 = 1e6;
/// The most robots `[mix]` may put on other rules: as many as a generated
/// scenario holds.
pub const MAX_MIX_ROBOTS: usize = 1_000;

/// A validated configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    /// The master seed: every random stream derives from it.
    pub seed: u64,
    /// The Table 1 setups learned on (`["1"]` in the paper): `setup` in the
    /// file, or `setups` for a learning set of several.
    pub setups: Vec<String>,
    /// Indices of the scenarios used, in order, counted over the setups'
    /// scenarios one setup after another.
    pub scenarios: Vec<usize>,
    pub ga: GaConfig,
    pub rl: RlConfig,
    /// Relative rates of the mutation operators (`[operators]`).
    pub operators: OperatorRates,
    /// Whether the simulator's noise model is on while learning.
    pub noise: bool,
    /// The rule file every initial rulebase starts from, as written
    /// (relative to the configuration's folder); `None`: the built-in
    /// `stdlib/apriori.srm`. `srmc` reads it; the learner gets its rules.
    pub apriori: Option<String>,
    /// Where `apriori` is written in the configuration, to label errors.
    #[serde(skip)]
    pub apriori_span: Option<Range<usize>>,
    /// The file of expectations (`EXPECT`) the result should meet, as
    /// written (relative to the configuration's folder): the final choice
    /// takes the best rulebase that meets them all, if one does. `srmc`
    /// reads it; the learner gets its expectations. Left out of the
    /// serialized form when absent, so that fingerprints of configurations
    /// without it stay as they were.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expect: Option<String>,
    /// Where `expect` is written in the configuration, to label errors.
    #[serde(skip)]
    pub expect_span: Option<Range<usize>>,
    /// Robots of every team that run fixed rules while the rest learn
    /// (`[mix]`): a role learned beside the team's others. `srmc` reads the
    /// rules. Left out of the serialized form when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mix: Option<MixConfig>,
    /// Where `mix.rules` and `mix.robots` are written in the
    /// configuration, to label errors.
    #[serde(skip)]
    pub mix_span: Option<Range<usize>>,
    #[serde(skip)]
    pub mix_robots_span: Option<Range<usize>>,
}

/// `[mix]`: `robots` robots of every team run the rules of the file `rules`
/// (relative to the configuration's folder), spread over the team.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MixConfig {
    pub rules: String,
    pub robots: usize,
}

impl MixConfig {
    /// How reports name a mix: `3 robots of each team running old.srm`.
    pub fn describe(&self) -> String {
        let s = if self.robots == 1 { "" } else { "s" };
        format!(
            "{} robot{s} of each team running {}",
            self.robots, self.rules
        )
    }
}

/// The genetic algorithm's parameters (the GA loop of LearnRules).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaConfig {
    /// Rulebases in the population.
    pub population: usize,
    /// Generations (the paper runs 15).
    pub generations: usize,
    /// Random rules added to each initial rulebase besides the a priori ones.
    pub initial_random_rules: usize,
    /// Rules created per rulebase per generation (CreateAndDeleteRules).
    pub create_per_generation: usize,
    /// Of the created rules, the fraction that cover a state no rule matched
    /// (when the experience pool has such states); the rest are mutants.
    pub cover_fraction: f64,
    /// The rule cap: after creation, the weakest rules are deleted down to it.
    pub max_rules: usize,
    /// Rules whose strength falls below this are deleted.
    pub delete_below: f64,
    /// A rule subsumed by another whose strength is within this distance is
    /// deleted as redundant.
    pub subsumed_within: f64,
    /// Unique high-strength rules each rulebase of a pair gives the other in
    /// crossover.
    pub crossover_rules: usize,
    /// The best rulebases copied unchanged into the next generation.
    pub elitism: usize,
    /// Stop early once a rulebase's fitness reaches this.
    pub stop_at_fitness: f64,
    /// Episodes per scenario on which, after the last generation, the best
    /// rulebase of each generation is scored again to choose the result
    /// (`learn/src/choose.rs`); 0 returns the best fitness ever scored.
    pub final_episodes: usize,
}

/// Reinforcement learning of strengths (the RL loop of LearnRules).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RlConfig {
    /// Evaluate + DistributeReward rounds per rulebase per generation.
    pub max_episodes: usize,
    /// η of equation (1).
    pub learning_rate: f64,
    /// The strength of a rule created without a parent (random or covering).
    pub default_strength: f64,
    /// Which rules equation (1) pays after an episode.
    pub payoff: Payoff,
    /// What it pays them. Left out of the fingerprint when it is the
    /// team's, so that runs checkpointed before there was a choice resume.
    #[serde(default, skip_serializing_if = "Reward::is_team")]
    pub reward: Reward,
}

/// What equation (1) pays a rule after an episode: the paper's team reward,
/// or its robots' own (the "distributed individual payoff schemes" of the
/// paper's future work).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Reward {
    /// Equation (2), the same for every rule paid: the paper's.
    #[default]
    Team,
    /// The team's reward shared among its robots in proportion to their
    /// difference rewards (equation (2) less what it would be without the
    /// robot's part), at most 1 each: robots of equal parts earn the team's
    /// reward. A rule is paid the mean over the robot-steps it is paid for
    /// (`rl.payoff`) of their robots' payoffs ([`crate::rl::payoffs`]).
    Difference,
}

impl Reward {
    fn is_team(&self) -> bool {
        *self == Reward::Team
    }
}

/// Which rules receive an episode's reward as the payoff of equation (1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Payoff {
    /// Every rule that was active (in A(s)) in some step: the paper's
    /// reading of "the rules that were active".
    Active,
    /// Only the rules that fired in some step: a rule that was active but
    /// always overridden did not act, so it is neither credited nor blamed.
    Fired,
}

impl Payoff {
    /// Of a rule's robot-steps `active` and `fired` (per rule), the ones
    /// it is paid for.
    pub fn steps<'a>(self, active: &'a [u64], fired: &'a [u64]) -> &'a [u64] {
        match self {
            Payoff::Active => active,
            Payoff::Fired => fired,
        }
    }
}

/// A configuration error: the key, where it is, and what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError {
    /// The dotted key, such as `ga.population`; empty when the file itself is
    /// not valid TOML.
    pub key: String,
    /// The byte range of the offending text.
    pub span: Option<Range<usize>>,
    pub message: String,
}

#[cfg(test)]
impl ConfigError {
    /// `key: text of its span in src: message`, for tests.
    pub(crate) fn shown(&self, src: &str) -> String {
        let at = self.span.clone().map_or("", |s| &src[s]);
        format!("{}: {at}: {}", self.key, self.message)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConfig {
    seed: Option<Spanned<u64>>,
    setup: Option<Spanned<String>>,
    setups: Option<Spanned<Vec<Spanned<String>>>>,
    scenarios: Option<Spanned<Vec<usize>>>,
    noise: Option<bool>,
    apriori: Option<Spanned<String>>,
    expect: Option<Spanned<String>>,
    mix: Option<RawMix>,
    #[serde(default)]
    ga: RawGa,
    #[serde(default)]
    rl: RawRl,
    operators: Option<Spanned<RawOperators>>,
}

/// `[operators]`, each rate with its span.
type RawOperators = PerMutation<Option<Spanned<f64>>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMix {
    rules: Spanned<String>,
    robots: Spanned<usize>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawGa {
    population: Option<Spanned<usize>>,
    generations: Option<Spanned<usize>>,
    initial_random_rules: Option<Spanned<usize>>,
    create_per_generation: Option<Spanned<usize>>,
    cover_fraction: Option<Spanned<f64>>,
    max_rules: Option<Spanned<usize>>,
    delete_below: Option<Spanned<f64>>,
    subsumed_within: Option<Spanned<f64>>,
    crossover_rules: Option<Spanned<usize>>,
    elitism: Option<Spanned<usize>>,
    stop_at_fitness: Option<Spanned<f64>>,
    final_episodes: Option<Spanned<usize>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawRl {
    max_episodes: Option<Spanned<usize>>,
    learning_rate: Option<Spanned<f64>>,
    default_strength: Option<Spanned<f64>>,
    payoff: Option<Spanned<Payoff>>,
    reward: Option<Spanned<Reward>>,
}

impl Default for Config {
    /// The defaults documented in `examples/evolve/setup1.toml`.
    fn default() -> Self {
        Config {
            seed: 1,
            setups: vec!["1".to_string()],
            scenarios: Vec::new(),
            ga: GaConfig {
                population: 10,
                generations: 15,
                initial_random_rules: 6,
                create_per_generation: 4,
                cover_fraction: 0.5,
                max_rules: 32,
                delete_below: 0.05,
                subsumed_within: 0.05,
                crossover_rules: 2,
                elitism: 1,
                stop_at_fitness: 1.0,
                final_episodes: 5,
            },
            rl: RlConfig {
                max_episodes: 4,
                learning_rate: 0.2,
                default_strength: 0.5,
                payoff: Payoff::Active,
                reward: Reward::Team,
            },
            operators: OperatorRates::default(),
            noise: false,
            apriori: None,
            apriori_span: None,
            expect: None,
            expect_span: None,
            mix: None,
            mix_span: None,
            mix_robots_span: None,
        }
    }
}

/// Collects the errors of a configuration's values, so that all of them are
/// reported at once.
#[derive(Default)]
pub(crate) struct Errors(Vec<ConfigError>);

impl Errors {
    /// An error of key `key` at `span`.
    pub fn push(&mut self, key: &str, span: Range<usize>, message: String) {
        self.0.push(ConfigError {
            key: key.to_string(),
            span: Some(span),
            message,
        });
    }

    /// Takes a value if present after checking it (else keeps the default);
    /// whether it was taken or absent.
    pub fn take<T: Clone>(
        &mut self,
        slot: &mut T,
        raw: &Option<Spanned<T>>,
        key: &str,
        ok: impl Fn(&T) -> Result<(), String>,
    ) -> bool {
        let Some(v) = raw else { return true };
        match ok(v.get_ref()) {
            Ok(()) => {
                *slot = v.get_ref().clone();
                true
            }
            Err(message) => {
                self.push(key, v.span(), message);
                false
            }
        }
    }

    /// `value` if no error was collected, else the errors.
    pub fn or_value<T>(self, value: T) -> Result<T, Vec<ConfigError>> {
        if self.0.is_empty() {
            Ok(value)
        } else {
            Err(self.0)
        }
    }
}

/// The error of a text that does not deserialize: not TOML, an unknown
/// key, or a value of the wrong type.
pub(crate) fn toml_error(e: toml::de::Error) -> Vec<ConfigError> {
    vec![ConfigError {
        key: String::new(),
        span: e.span(),
        message: e.message().trim().to_string(),
    }]
}

/// Whether setups `a` and `b` share scenarios: `3` holds every `3-…`.
fn overlap(a: &str, b: &str) -> bool {
    let part_of_3 = |whole: &str, part: &str| whole == "3" && part.starts_with("3-");
    part_of_3(a, b) || part_of_3(b, a)
}

/// Accepts the values from `min` to `max`.
pub(crate) fn within<T: PartialOrd + std::fmt::Display>(
    min: T,
    max: T,
) -> impl Fn(&T) -> Result<(), String> {
    move |v| {
        if *v < min {
            Err(format!("must be at least {min} (got {v})"))
        } else if *v > max {
            Err(format!("must be at most {max} (got {v})"))
        } else {
            Ok(())
        }
    }
}

/// Accepts any value of the type.
fn any<T>(_: &T) -> Result<(), String> {
    Ok(())
}

/// Setup ids for a message, comma-separated (in the catalogue's order:
/// `1, 2, 3, 3-15, …`).
pub fn setup_list<'a>(ids: impl IntoIterator<Item = &'a str>) -> String {
    ids.into_iter().collect::<Vec<_>>().join(", ")
}

fn unit_interval(v: &f64) -> Result<(), String> {
    if (0.0..=1.0).contains(v) {
        Ok(())
    } else {
        Err(format!("must be between 0 and 1 (got {v})"))
    }
}

/// What the setups a configuration names hold, so that a missing setup or
/// scenario is reported when it is read, before any work starts.
pub trait SetupCounts {
    /// The scenario count of setup `name`, or why it cannot be used (the
    /// message of an `E802` on the name).
    fn scenarios(&self, name: &str) -> Result<usize, String>;
}

/// The setups listed, by id and scenario count; any other is unknown.
impl SetupCounts for [(&str, usize)] {
    fn scenarios(&self, name: &str) -> Result<usize, String> {
        match self.iter().find(|(k, _)| *k == name) {
            Some((_, n)) => Ok(*n),
            None => Err(format!(
                "no setup `{name}`; the setups are {}",
                setup_list(self.iter().map(|(k, _)| *k))
            )),
        }
    }
}

impl<F: Fn(&str) -> Result<usize, String>> SetupCounts for F {
    fn scenarios(&self, name: &str) -> Result<usize, String> {
        self(name)
    }
}

impl Config {
    /// Parses and validates a configuration; `setups` says what the setups
    /// it names hold.
    pub fn parse(
        src: &str,
        setups: &(impl SetupCounts + ?Sized),
    ) -> Result<Config, Vec<ConfigError>> {
        let raw: RawConfig = toml::from_str(src).map_err(toml_error)?;
        let mut c = Config::default();
        let mut errors = Errors::default();
        errors.take(&mut c.seed, &raw.seed, "seed", any);
        let (setups_known, n_scenarios) = c.take_setups(&raw, setups, &mut errors);
        c.scenarios = (0..n_scenarios).collect();
        // Scenarios are checked against setups that exist.
        if setups_known {
            let setup = match (&raw.setup, &raw.setups) {
                (None, None) => format!("{} (the default) has", c.setup_label()),
                (_, Some(_)) if c.setups.len() > 1 => {
                    format!("setups {} have, in all,", c.setups.join(", "))
                }
                _ => format!("{} has", c.setup_label()),
            };
            errors.take(
                &mut c.scenarios,
                &raw.scenarios,
                "scenarios",
                |v: &Vec<usize>| {
                    if v.is_empty() {
                        return Err("must list at least one scenario".to_string());
                    }
                    match v.iter().find(|&&k| k >= n_scenarios) {
                        Some(k) => Err(format!(
                            "{setup} scenarios 0 to {} (got {k})",
                            n_scenarios.saturating_sub(1)
                        )),
                        None => Ok(()),
                    }
                },
            );
        }
        c.noise = raw.noise.unwrap_or(c.noise);
        c.apriori_span = raw.apriori.as_ref().map(Spanned::span);
        if let Some(a) = &raw.apriori {
            if a.get_ref().trim().is_empty() {
                let message = "must name a rule file, such as \"my_rules.srm\"".to_string();
                errors.push("apriori", a.span(), message);
            } else {
                c.apriori = Some(a.get_ref().clone());
            }
        }
        c.expect_span = raw.expect.as_ref().map(Spanned::span);
        if let Some(e) = &raw.expect {
            if e.get_ref().trim().is_empty() {
                let message = "must name a file of expectations, such as \"requirements.srm\"";
                errors.push("expect", e.span(), message.to_string());
            } else {
                c.expect = Some(e.get_ref().clone());
            }
        }

        if let Some(m) = &raw.mix {
            c.mix_span = Some(m.rules.span());
            c.mix_robots_span = Some(m.robots.span());
            let mut robots = 0;
            let robots_ok = errors.take(
                &mut robots,
                &Some(m.robots.clone()),
                "mix.robots",
                within(1, MAX_MIX_ROBOTS),
            );
            if m.rules.get_ref().trim().is_empty() {
                let message = "must name a rule file, such as \"old_rules.srm\"".to_string();
                errors.push("mix.rules", m.rules.span(), message);
            } else if robots_ok {
                let rules = m.rules.get_ref().clone();
                c.mix = Some(MixConfig { rules, robots });
            }
        }

        let (g, rg) = (&mut c.ga, &raw.ga);
        let population_ok = errors.take(
            &mut g.population,
            &rg.population,
            "ga.population",
            within(2, MAX_POPULATION),
        );
        errors.take(
            &mut g.generations,
            &rg.generations,
            "ga.generations",
            within(1, MAX_GENERATIONS),
        );
        let initial_random_rules_ok = errors.take(
            &mut g.initial_random_rules,
            &rg.initial_random_rules,
            "ga.initial_random_rules",
            within(0, MAX_INITIAL_RANDOM_RULES),
        );
        let create_per_generation_ok = errors.take(
            &mut g.create_per_generation,
            &rg.create_per_generation,
            "ga.create_per_generation",
            within(0, MAX_CREATE_PER_GENERATION),
        );
        errors.take(
            &mut g.cover_fraction,
            &rg.cover_fraction,
            "ga.cover_fraction",
            unit_interval,
        );
        let max_rules_ok = errors.take(
            &mut g.max_rules,
            &rg.max_rules,
            "ga.max_rules",
            within(1, MAX_RULE_CAP),
        );
        errors.take(
            &mut g.delete_below,
            &rg.delete_below,
            "ga.delete_below",
            unit_interval,
        );
        errors.take(
            &mut g.subsumed_within,
            &rg.subsumed_within,
            "ga.subsumed_within",
            unit_interval,
        );
        errors.take(
            &mut g.crossover_rules,
            &rg.crossover_rules,
            "ga.crossover_rules",
            within(0, MAX_CROSSOVER_RULES),
        );
        // What the population may hold, once its counts are each valid. The
        // default population holds the largest rulebases, so a population
        // too large is one that is written.
        let held = g.max_rules.max(g.initial_random_rules) + g.create_per_generation;
        let counts_ok =
            population_ok && initial_random_rules_ok && create_per_generation_ok && max_rules_ok;
        if counts_ok && g.population * held > MAX_RULES_IN_ALL {
            let span = rg.population.as_ref().map_or(0..0, Spanned::span);
            errors.push(
                "ga.population",
                span,
                format!(
                    "{} rulebases of up to {held} rules (max(ga.max_rules, \
                     ga.initial_random_rules) + ga.create_per_generation) are more than the \
                     {MAX_RULES_IN_ALL} rules a population may hold: use fewer rulebases or \
                     fewer rules",
                    g.population
                ),
            );
        }
        // Elitism is checked against the population in effect; not at all
        // when the population is itself in error.
        if population_ok {
            let population = g.population;
            let what = match rg.population {
                Some(_) => population.to_string(),
                None => format!("{population}, the default"),
            };
            errors.take(&mut g.elitism, &rg.elitism, "ga.elitism", |v: &usize| {
                if *v < population {
                    Ok(())
                } else {
                    Err(format!("must be less than ga.population ({what}), got {v}"))
                }
            });
        }
        errors.take(
            &mut g.stop_at_fitness,
            &rg.stop_at_fitness,
            "ga.stop_at_fitness",
            unit_interval,
        );
        errors.take(
            &mut g.final_episodes,
            &rg.final_episodes,
            "ga.final_episodes",
            within(0, MAX_FINAL_EPISODES),
        );

        let (r, rr) = (&mut c.rl, &raw.rl);
        errors.take(
            &mut r.max_episodes,
            &rr.max_episodes,
            "rl.max_episodes",
            within(0, MAX_RL_EPISODES),
        );
        errors.take(
            &mut r.learning_rate,
            &rr.learning_rate,
            "rl.learning_rate",
            |v: &f64| {
                if *v > 0.0 && *v <= 1.0 {
                    Ok(())
                } else {
                    Err(format!("must be in (0, 1] (got {v})"))
                }
            },
        );
        errors.take(
            &mut r.default_strength,
            &rr.default_strength,
            "rl.default_strength",
            unit_interval,
        );
        errors.take(&mut r.payoff, &rr.payoff, "rl.payoff", any);
        errors.take(&mut r.reward, &rr.reward, "rl.reward", any);

        if let Some(ops) = &raw.operators {
            let mut all_ok = true;
            for op in Operator::MUTATIONS {
                let slot = c.operators.get_mut(op).expect("a mutation has a rate");
                all_ok &= errors.take(
                    slot,
                    &ops.get_ref().get(op).cloned().flatten(),
                    &format!("operators.{}", op.name()),
                    |v: &f64| {
                        if (0.0..=MAX_OPERATOR_RATE).contains(v) {
                            Ok(())
                        } else {
                            Err(format!(
                                "must be a number from 0 to {MAX_OPERATOR_RATE} (got {v})"
                            ))
                        }
                    },
                );
            }
            // Whether any rate is positive says nothing while one of them
            // is itself in error.
            let total: f64 = Operator::MUTATIONS
                .iter()
                .map(|&op| c.operators.rate(op))
                .sum();
            if all_ok && total <= 0.0 {
                errors.push(
                    "operators",
                    ops.span(),
                    "at least one mutation operator needs a positive rate".to_string(),
                );
            }
        }
        errors.or_value(c)
    }

    /// The setups learned on, for headers: `setup 1`, or `setups 1 + 4b`;
    /// with `[mix]`, `setup 1, 3 robots of each team running old.srm`.
    pub fn setup_label(&self) -> String {
        let s = if self.setups.len() == 1 { "" } else { "s" };
        let setups = format!("setup{s} {}", self.setups.join(" + "));
        match &self.mix {
            None => setups,
            Some(m) => format!("{setups}, {}", m.describe()),
        }
    }

    /// Takes `setup` or `setups`, each setup known and listed once; whether
    /// they are all known, and their scenarios in all.
    fn take_setups(
        &mut self,
        raw: &RawConfig,
        known: &(impl SetupCounts + ?Sized),
        errors: &mut Errors,
    ) -> (bool, usize) {
        let listed: Vec<Spanned<String>> = match (&raw.setup, &raw.setups) {
            (Some(_), Some(list)) => {
                let message = "give `setup` or `setups`, not both".to_string();
                errors.push("setups", list.span(), message);
                return (false, 0);
            }
            (Some(one), None) => vec![one.clone()],
            (None, Some(list)) if list.get_ref().is_empty() => {
                errors.push("setups", list.span(), "must list a setup".to_string());
                return (false, 0);
            }
            (None, Some(list)) => list.get_ref().clone(),
            (None, None) => {
                let n = self
                    .setups
                    .iter()
                    .filter_map(|id| known.scenarios(id).ok())
                    .sum();
                return (true, n);
            }
        };
        let key = if raw.setup.is_some() {
            "setup"
        } else {
            "setups"
        };
        let mut ok = true;
        let mut setups: Vec<String> = Vec::new();
        let mut n = 0;
        for id in &listed {
            let name = id.get_ref();
            let count = match known.scenarios(name) {
                Ok(count) => count,
                Err(message) => {
                    errors.push(key, id.span(), message);
                    ok = false;
                    continue;
                }
            };
            if setups.contains(name) {
                errors.push(key, id.span(), format!("setup `{name}` is listed twice"));
                ok = false;
            } else if let Some(whole) = setups.iter().find(|s| overlap(s, name)) {
                let message = format!("setup `{name}` overlaps `{whole}`, listed before");
                errors.push(key, id.span(), message);
                ok = false;
            } else {
                setups.push(name.clone());
                n += count;
            }
        }
        if !ok {
            return (false, 0);
        }
        self.setups = setups;
        (true, n)
    }

    /// A fingerprint of the configuration, stored in checkpoints so that a
    /// run is never resumed under another configuration.
    pub fn fingerprint(&self) -> u64 {
        srm_runtime::hash(&postcard::to_allocvec(self).expect("a config serializes"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SETUPS: &[(&str, usize)] = &[("1", 6), ("5c", 2)];

    #[test]
    fn the_default_file_gives_the_documented_defaults() {
        let c = Config::parse(DEFAULT_TOML, SETUPS).unwrap();
        let expected = Config {
            scenarios: (0..6).collect(),
            ..Config::default()
        };
        assert_eq!(c, expected);
    }

    #[test]
    fn an_empty_file_is_all_defaults() {
        assert_eq!(Config::parse("", SETUPS).unwrap().ga.generations, 15);
    }

    /// The first error's key, and `c.toml:line:column: message`.
    fn error(src: &str) -> (String, String) {
        let e = &Config::parse(src, SETUPS).unwrap_err()[0];
        let before = &src[..e.span.clone().unwrap().start];
        let line = before.matches('\n').count() + 1;
        let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
        (e.key.clone(), format!("c.toml:{line}:{col}: {}", e.message))
    }

    #[test]
    fn unknown_keys_are_named_with_their_line() {
        let (_, text) = error("seed = 3\n[ga]\npopulaton = 4\n");
        assert!(text.starts_with("c.toml:3:1:"), "{text}");
        assert!(text.contains("populaton"), "{text}");
    }

    #[test]
    fn wrong_types_are_named() {
        let (_, text) = error("[rl]\nlearning_rate = \"fast\"\n");
        assert!(text.starts_with("c.toml:2:"), "{text}");
    }

    #[test]
    fn out_of_range_values_name_the_key_and_line() {
        let (key, text) = error("[ga]\npopulation = 1\n");
        assert_eq!(key, "ga.population");
        assert!(text.starts_with("c.toml:2:14:"), "{text}");
        assert!(text.contains("at least 2"), "{text}");
        let (key, _) = error("[rl]\nlearning_rate = 0\n");
        assert_eq!(key, "rl.learning_rate");
        let (key, _) = error("[ga]\npopulation = 4\nelitism = 4\n");
        assert_eq!(key, "ga.elitism");
    }

    #[test]
    fn operator_rates_are_read_and_checked() {
        let c = Config::parse("[operators]\nchange_action = 3\n", SETUPS).unwrap();
        assert_eq!(c.operators.change_action, 3.0);
        assert_eq!(c.operators.widen_interval, 1.0);
        let (key, text) = error("[operators]\nadd_exist = -1\n");
        assert_eq!(key, "operators.add_exist");
        assert!(text.starts_with("c.toml:"), "{text}");
        let (_, text) = error("[operators]\nflip = 1\n");
        assert!(text.contains("flip"), "{text}");
    }

    #[test]
    fn a_setup_or_scenario_that_does_not_exist_is_an_error() {
        let (key, text) = error("setup = \"7\"\n");
        assert_eq!(key, "setup");
        assert!(text.contains("1, 5c"), "{text}");
        let (key, text) = error("setup = \"5c\"\nscenarios = [0, 2]\n");
        assert_eq!(key, "scenarios");
        assert!(text.contains("0 to 1"), "{text}");
    }

    /// Every error as `key: text of its span: message`.
    fn errors(src: &str) -> Vec<String> {
        let errors = Config::parse(src, SETUPS).unwrap_err();
        errors.iter().map(|e| e.shown(src)).collect()
    }

    #[test]
    fn huge_counts_are_errors_on_their_values_all_at_once() {
        let huge = 100_000_000_000usize;
        let src = format!(
            "[ga]\npopulation = {huge}\ngenerations = {huge}\ninitial_random_rules = {huge}\n\
             create_per_generation = {huge}\nmax_rules = {huge}\ncrossover_rules = {huge}\n\
             [rl]\nmax_episodes = {huge}\nlearning_rate = 0\n"
        );
        let at_most =
            |key: &str, max: usize| format!("{key}: {huge}: must be at most {max} (got {huge})");
        assert_eq!(
            errors(&src),
            [
                at_most("ga.population", MAX_POPULATION),
                at_most("ga.generations", MAX_GENERATIONS),
                at_most("ga.initial_random_rules", MAX_INITIAL_RANDOM_RULES),
                at_most("ga.create_per_generation", MAX_CREATE_PER_GENERATION),
                at_most("ga.max_rules", MAX_RULE_CAP),
                at_most("ga.crossover_rules", MAX_CROSSOVER_RULES),
                at_most("rl.max_episodes", MAX_RL_EPISODES),
                "rl.learning_rate: 0: must be in (0, 1] (got 0)".to_string(),
            ]
        );
        // The bounds themselves are allowed, within the population's total.
        let src = format!(
            "[ga]\npopulation = {MAX_POPULATION}\ngenerations = {MAX_GENERATIONS}\n\
             [rl]\nmax_episodes = {MAX_RL_EPISODES}\n[operators]\nadd_exist = {MAX_OPERATOR_RATE}\n"
        );
        let c = Config::parse(&src, SETUPS).unwrap();
        assert_eq!(c.ga.population, MAX_POPULATION);
        assert_eq!(c.rl.max_episodes, MAX_RL_EPISODES);
        assert_eq!(c.operators.add_exist, MAX_OPERATOR_RATE);
        let src = format!(
            "[ga]\ninitial_random_rules = {MAX_INITIAL_RANDOM_RULES}\n\
             create_per_generation = {MAX_CREATE_PER_GENERATION}\nmax_rules = {MAX_RULE_CAP}\n\
             crossover_rules = {MAX_CROSSOVER_RULES}\n"
        );
        assert_eq!(
            Config::parse(&src, SETUPS).unwrap().ga.max_rules,
            MAX_RULE_CAP
        );
    }

    #[test]
    fn a_learning_set_of_several_setups_counts_their_scenarios_in_order() {
        let c = Config::parse("setups = [\"1\", \"5c\"]\n", SETUPS).unwrap();
        assert_eq!(c.setups, ["1", "5c"]);
        assert_eq!(c.scenarios, (0..8).collect::<Vec<_>>());
        assert_eq!(c.setup_label(), "setups 1 + 5c");
        let c = Config::parse("setups = [\"5c\"]\nscenarios = [1]\n", SETUPS).unwrap();
        assert_eq!((c.setups, c.scenarios), (vec!["5c".to_string()], vec![1]));
        assert_eq!(Config::default().setup_label(), "setup 1");
        assert_eq!(
            errors("setups = [\"1\", \"5c\"]\nscenarios = [8]\n"),
            ["scenarios: [8]: setups 1, 5c have, in all, scenarios 0 to 7 (got 8)"]
        );
        let ids = "1, 5c";
        assert_eq!(
            errors("setups = [\"1\", \"9\", \"1\"]\n"),
            [
                format!("setups: \"9\": no setup `9`; the setups are {ids}"),
                "setups: \"1\": setup `1` is listed twice".to_string(),
            ]
        );
        assert_eq!(
            errors("setup = \"1\"\nsetups = [\"5c\"]\n"),
            ["setups: [\"5c\"]: give `setup` or `setups`, not both"]
        );
        assert_eq!(errors("setups = []\n"), ["setups: []: must list a setup"]);
        let three = [("1", 6), ("3", 30), ("3-15", 6)];
        let e = Config::parse("setups = [\"3\", \"3-15\"]\n", &three[..]).unwrap_err();
        assert_eq!(e[0].message, "setup `3-15` overlaps `3`, listed before");
    }

    #[test]
    fn the_a_priori_file_is_named_with_its_place() {
        assert_eq!(Config::parse("", SETUPS).unwrap().apriori, None);
        let src = "apriori = \"rules/mine.srm\"\n";
        let c = Config::parse(src, SETUPS).unwrap();
        assert_eq!(c.apriori.as_deref(), Some("rules/mine.srm"));
        assert_eq!(c.apriori_span.map(|s| &src[s]), Some("\"rules/mine.srm\""));
        assert_eq!(
            errors("apriori = \"\"\n"),
            ["apriori: \"\": must name a rule file, such as \"my_rules.srm\""]
        );
    }

    #[test]
    fn the_population_may_hold_a_million_rules() {
        // 501 rulebases of up to 2000 rules; a million is allowed.
        let src = "[ga]\npopulation = 501\nmax_rules = 1000\ncreate_per_generation = 1000\n";
        let [e] = &errors(src)[..] else {
            panic!("{:?}", errors(src))
        };
        assert!(
            e.starts_with("ga.population: 501: 501 rulebases of up to 2000 rules"),
            "{e}"
        );
        assert!(Config::parse(&src.replace("501", "500"), SETUPS).is_ok());
        // The default population of 10 holds even the largest rulebases, so
        // the error always has a written population to label.
        let defaults = "[ga]\ninitial_random_rules = 1000\ncreate_per_generation = 1000\n\
                        max_rules = 1000\n";
        assert!(Config::parse(defaults, SETUPS).is_ok());
        let big = "[ga]\npopulation = 10000\nmax_rules = 97\n";
        assert!(errors(big)[0].contains("10000 rulebases of up to 101 rules"));
        assert!(Config::parse(&big.replace("97", "96"), SETUPS).is_ok());
        // Not checked while one of its counts is itself in error.
        let wrong = "[ga]\npopulation = 10000\ncreate_per_generation = 97\nmax_rules = 5000\n";
        let [e] = &errors(wrong)[..] else {
            panic!("{:?}", errors(wrong))
        };
        assert!(e.starts_with("ga.max_rules: 5000: must be at most"), "{e}");
    }

    #[test]
    fn operator_errors_label_the_value() {
        assert_eq!(
            errors("[operators]\nadd_exist = 2\nwiden_interval = -1.0\ndrop_exist = nan\n"),
            [
                "operators.widen_interval: -1.0: must be a number from 0 to 1000000 (got -1)",
                "operators.drop_exist: nan: must be a number from 0 to 1000000 (got NaN)",
            ]
        );
        // All rates zero is the table's error, but not while a rate is
        // itself wrong.
        let zeros = "widen_interval = 0\nnarrow_interval = 0\nadd_predicate = 0\n\
                     drop_predicate = 0\nadd_exist = 0\ndrop_exist = 0\nchange_action = 0\n";
        assert_eq!(
            errors(&format!("[operators]\n{zeros}mutate_params = 0\n")),
            ["operators: [operators]: at least one mutation operator needs a positive rate"]
        );
        assert_eq!(
            errors(&format!("[operators]\n{zeros}mutate_params = -2\n")),
            ["operators.mutate_params: -2: must be a number from 0 to 1000000 (got -2)"]
        );
    }

    #[test]
    fn elitism_is_checked_against_the_population_in_effect() {
        assert_eq!(
            errors("[ga]\npopulation = 0\nelitism = 11\n"),
            ["ga.population: 0: must be at least 2 (got 0)"],
            "no consequence of the population's own error"
        );
        assert_eq!(
            errors("[ga]\npopulation = 4\nelitism = 4\n"),
            ["ga.elitism: 4: must be less than ga.population (4), got 4"]
        );
        assert_eq!(
            errors("[ga]\nelitism = 10\n"),
            ["ga.elitism: 10: must be less than ga.population (10, the default), got 10"]
        );
        assert_eq!(
            Config::parse("[ga]\npopulation = 40\nelitism = 12\n", SETUPS)
                .unwrap()
                .ga
                .elitism,
            12
        );
        assert_eq!(
            errors("scenarios = [6]\n"),
            ["scenarios: [6]: setup 1 (the default) has scenarios 0 to 5 (got 6)"]
        );
    }

    #[test]
    fn setup_lists_follow_the_catalogue() {
        let catalogue = crate::sim_eval::setup_catalogue();
        let list = setup_list(catalogue.iter().map(|(id, _)| id.as_str()));
        assert!(list.starts_with("1, 2, 3, 3-15, 3-20, "), "{list}");
        assert!(list.ends_with(", 5c, 6"), "{list}");
        let setups = [("1", 6), ("3", 30), ("3-15", 6), ("6", 5)];
        let e = &Config::parse("setup = \"7\"\n", &setups[..]).unwrap_err()[0];
        assert_eq!(e.message, "no setup `7`; the setups are 1, 3, 3-15, 6");
    }

    #[test]
    fn fingerprints_differ_when_anything_differs() {
        let a = Config::default();
        let mut b = a.clone();
        b.rl.learning_rate = 0.21;
        assert_ne!(a.fingerprint(), b.fingerprint());
        assert_eq!(a.fingerprint(), a.clone().fingerprint());
        let mut c = a.clone();
        c.rl.payoff = Payoff::Fired;
        assert_ne!(a.fingerprint(), c.fingerprint());
        let mut d = a.clone();
        d.rl.reward = Reward::Difference;
        assert_ne!(a.fingerprint(), d.fingerprint());
    }

    #[test]
    fn a_mix_names_its_rules_and_robots() {
        let src = "[mix]\nrules = \"old.srm\"\nrobots = 3\n";
        let c = Config::parse(src, SETUPS).unwrap();
        let mix = c.mix.clone().unwrap();
        assert_eq!((mix.rules.as_str(), mix.robots), ("old.srm", 3));
        assert_eq!(c.mix_span.clone().map(|s| &src[s]), Some("\"old.srm\""));
        assert_eq!(
            c.setup_label(),
            "setup 1, 3 robots of each team running old.srm"
        );
        assert_ne!(c.fingerprint(), Config::default().fingerprint());
        assert_eq!(
            errors("[mix]\nrules = \"\"\nrobots = 0\n"),
            [
                "mix.robots: 0: must be at least 1 (got 0)",
                "mix.rules: \"\": must name a rule file, such as \"old_rules.srm\"",
            ]
        );
        let e = &Config::parse("[mix]\nrules = \"old.srm\"\n", SETUPS).unwrap_err()[0];
        assert!(
            e.message.contains("missing field `robots`"),
            "{}",
            e.message
        );
    }

    /// The default configuration's fingerprint as it was before `rl.reward`
    /// was a choice: runs checkpointed then still resume.
    #[test]
    fn the_team_reward_leaves_the_fingerprint_as_it_was() {
        assert_eq!(Config::default().fingerprint(), 0xf0e5_fc13_8a3b_d7b4);
    }

    #[test]
    fn the_reward_is_the_team_s_unless_told_the_robots_differences() {
        assert_eq!(Config::parse("", SETUPS).unwrap().rl.reward, Reward::Team);
        let d = Config::parse("[rl]\nreward = \"difference\"\n", SETUPS).unwrap();
        assert_eq!(d.rl.reward, Reward::Difference);
        let src = "[rl]\nreward = \"local\"\n";
        let e = &Config::parse(src, SETUPS).unwrap_err()[0];
        assert_eq!(&src[e.span.clone().unwrap()], "\"local\"");
        assert!(
            e.message.contains("expected `team` or `difference`"),
            "{}",
            e.message
        );
    }

    #[test]
    fn the_payoff_is_the_active_rules_unless_told_the_fired_ones() {
        assert_eq!(Config::parse("", SETUPS).unwrap().rl.payoff, Payoff::Active);
        let fired = Config::parse("[rl]\npayoff = \"fired\"\n", SETUPS).unwrap();
        assert_eq!(fired.rl.payoff, Payoff::Fired);
        let e = &Config::parse("[rl]\npayoff = \"all\"\n", SETUPS).unwrap_err()[0];
        assert!(e.message.contains("unknown variant `all`"), "{}", e.message);
        assert!(
            e.message.contains("expected `active` or `fired`"),
            "{}",
            e.message
        );
    }
}
