//! The learning configuration: a TOML file with documented defaults.
//!
//! Every key is optional; a missing key takes the default shown in
//! `examples/evolve/setup1.toml`, which is also the embedded default
//! ([`DEFAULT_TOML`]). Unknown keys, wrong types and out-of-range values are
//! errors that name the key and its line, reported before any work starts.

use std::ops::Range;

use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::create::{Operator, OperatorRates};

/// The paper's setup 1 configuration, `examples/evolve/setup1.toml`.
pub const DEFAULT_TOML: &str = include_str!("../../examples/evolve/setup1.toml");

/// A validated configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    /// The master seed: every random stream derives from it.
    pub seed: u64,
    /// The Table 1 setup learned on (`"1"` in the paper).
    pub setup: String,
    /// Indices of the setup's scenarios used, in order.
    pub scenarios: Vec<usize>,
    pub ga: GaConfig,
    pub rl: RlConfig,
    /// Relative rates of the mutation operators (`[operators]`).
    pub operators: OperatorRates,
    /// Whether the simulator's noise model is on while learning.
    pub noise: bool,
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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConfig {
    seed: Option<Spanned<u64>>,
    setup: Option<Spanned<String>>,
    scenarios: Option<Spanned<Vec<usize>>>,
    noise: Option<bool>,
    #[serde(default)]
    ga: RawGa,
    #[serde(default)]
    rl: RawRl,
    operators: Option<Spanned<OperatorRates>>,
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
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawRl {
    max_episodes: Option<Spanned<usize>>,
    learning_rate: Option<Spanned<f64>>,
    default_strength: Option<Spanned<f64>>,
}

impl Default for Config {
    /// The defaults documented in `examples/evolve/setup1.toml`.
    fn default() -> Self {
        Config {
            seed: 1,
            setup: "1".to_string(),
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
            },
            rl: RlConfig {
                max_episodes: 4,
                learning_rate: 0.2,
                default_strength: 0.5,
            },
            operators: OperatorRates::default(),
            noise: false,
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

fn at_least<T: PartialOrd + std::fmt::Display>(min: T) -> impl Fn(&T) -> Result<(), String> {
    move |v| {
        if *v >= min {
            Ok(())
        } else {
            Err(format!("must be at least {min} (got {v})"))
        }
    }
}

/// Accepts any value of the type.
fn any<T>(_: &T) -> Result<(), String> {
    Ok(())
}

fn unit_interval(v: &f64) -> Result<(), String> {
    if (0.0..=1.0).contains(v) {
        Ok(())
    } else {
        Err(format!("must be between 0 and 1 (got {v})"))
    }
}

impl Config {
    /// Parses and validates a configuration. `known_setups` lists the setup
    /// ids that exist, with their scenario counts, so that a missing setup or
    /// scenario is reported here, before any work starts.
    pub fn parse(src: &str, known_setups: &[(&str, usize)]) -> Result<Config, Vec<ConfigError>> {
        let raw: RawConfig = toml::from_str(src).map_err(toml_error)?;
        let mut c = Config::default();
        let mut errors = Errors::default();
        errors.take(&mut c.seed, &raw.seed, "seed", any);
        let setup_known = errors.take(&mut c.setup, &raw.setup, "setup", |s: &String| {
            if known_setups.iter().any(|(id, _)| id == s) {
                Ok(())
            } else {
                let ids: Vec<&str> = known_setups.iter().map(|(id, _)| *id).collect();
                Err(format!("no setup `{s}`; the setups are {}", ids.join(", ")))
            }
        });
        let n_scenarios = known_setups
            .iter()
            .find(|(id, _)| *id == c.setup)
            .map_or(0, |(_, n)| *n);
        c.scenarios = (0..n_scenarios).collect();
        // Scenarios are checked against a setup that exists.
        if setup_known {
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
                            "setup {} has scenarios 0 to {} (got {k})",
                            c.setup,
                            n_scenarios.saturating_sub(1)
                        )),
                        None => Ok(()),
                    }
                },
            );
        }
        c.noise = raw.noise.unwrap_or(c.noise);

        let (g, rg) = (&mut c.ga, &raw.ga);
        errors.take(
            &mut g.population,
            &rg.population,
            "ga.population",
            at_least(2),
        );
        errors.take(
            &mut g.generations,
            &rg.generations,
            "ga.generations",
            at_least(1),
        );
        errors.take(
            &mut g.initial_random_rules,
            &rg.initial_random_rules,
            "ga.initial_random_rules",
            any,
        );
        errors.take(
            &mut g.create_per_generation,
            &rg.create_per_generation,
            "ga.create_per_generation",
            any,
        );
        errors.take(
            &mut g.cover_fraction,
            &rg.cover_fraction,
            "ga.cover_fraction",
            unit_interval,
        );
        errors.take(&mut g.max_rules, &rg.max_rules, "ga.max_rules", at_least(1));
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
            any,
        );
        let population = g.population;
        errors.take(&mut g.elitism, &rg.elitism, "ga.elitism", |v: &usize| {
            if *v < population {
                Ok(())
            } else {
                Err(format!(
                    "must be less than ga.population ({population}), got {v}"
                ))
            }
        });
        errors.take(
            &mut g.stop_at_fitness,
            &rg.stop_at_fitness,
            "ga.stop_at_fitness",
            unit_interval,
        );

        let (r, rr) = (&mut c.rl, &raw.rl);
        errors.take(
            &mut r.max_episodes,
            &rr.max_episodes,
            "rl.max_episodes",
            any,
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

        if let Some(ops) = &raw.operators {
            let rates = ops.get_ref();
            let mut total = 0.0;
            for op in Operator::MUTATIONS {
                let v = rates.rate(op);
                let raw_v = rates.written(op);
                if !(raw_v.is_finite() && raw_v >= 0.0) {
                    errors.push(
                        &format!("operators.{}", op.name()),
                        ops.span(),
                        format!("must be a non-negative number (got {raw_v})"),
                    );
                }
                total += v;
            }
            if total <= 0.0 {
                errors.push(
                    "operators",
                    ops.span(),
                    "at least one mutation operator needs a positive rate".to_string(),
                );
            }
            c.operators = rates.clone();
        }
        errors.or_value(c)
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

    #[test]
    fn fingerprints_differ_when_anything_differs() {
        let a = Config::default();
        let mut b = a.clone();
        b.rl.learning_rate = 0.21;
        assert_ne!(a.fingerprint(), b.fingerprint());
        assert_eq!(a.fingerprint(), a.clone().fingerprint());
    }
}
