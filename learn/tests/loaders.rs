//! The evolve configuration and the experiment protocol never panic,
//! whatever the text: they give a value, or errors located in the text (a
//! byte range inside it, which the diagnostic labels), every wrong value
//! at once.

use proptest::prelude::*;
use srm_learn::config::{
    Config, ConfigError, MAX_CREATE_PER_GENERATION, MAX_CROSSOVER_RULES, MAX_FINAL_EPISODES,
    MAX_GENERATIONS, MAX_INITIAL_RANDOM_RULES, MAX_MIX_ROBOTS, MAX_OPERATOR_RATE, MAX_POPULATION,
    MAX_RL_EPISODES, MAX_RULE_CAP, MAX_RULES_IN_ALL,
};
use srm_learn::create::Operator;
use srm_learn::experiment::Protocol;
use srm_learn::experiment::protocol::MAX_SEEDS;

const SETUPS: &[(&str, usize)] = &[("1", 6), ("3-15", 6), ("5c", 2)];

/// Lines of configuration and protocol files, right and wrong.
const PIECES: &[&str] = &[
    "seed = 1\n",
    "seed = -1\n",
    "seed = 0xA55E55\n",
    "setup = \"1\"\n",
    "setup = \"9\"\n",
    "setup = 1\n",
    "noise = true\n",
    "scenarios = [0, 1]\n",
    "scenarios = []\n",
    "scenarios = [7]\n",
    "[ga]\n",
    "[rl]\n",
    "[operators]\n",
    "[ga.x]\n",
    "population = 10\n",
    "population = 0\n",
    "generations = 15\n",
    "generations = 99999999999999999999\n",
    "population = 100000000000\n",
    "initial_random_rules = 100000000000\n",
    "max_rules = 100000000000\n",
    "max_episodes = 100000000000\n",
    "max_rules = 1\n",
    "delete_below = 0.05\n",
    "delete_below = nan\n",
    "cover_fraction = 1.5\n",
    "elitism = 11\n",
    "stop_at_fitness = inf\n",
    "max_episodes = 4\n",
    "learning_rate = -0.2\n",
    "default_strength = 0.5\n",
    "widen_interval = 1.0\n",
    "drop_exist = -1\n",
    "change_action = 0\n",
    "seeds = 10\n",
    "seeds = 0\n",
    "seeds = 100000000000\n",
    "setups = [\"1\", \"3-15\"]\n",
    "setups = [\"nope\"]\n",
    "noisy = [\"5c\"]\n",
    "apriori = false\n",
    "rules = \"best.srm\"\n",
    "rules = \" \"\n",
    "setup = \"mine.toml\"\n",
    "apriori = \"mine.srm\"\n",
    "apriori = \"\"\n",
    "reward = \"difference\"\n",
    "reward = \"local\"\n",
    "[mix]\n",
    "robots = 3\n",
    "robots = 0\n",
    "robots = 100000000000\n",
    "mix = { rules = \"old.srm\", robots = 2 }\n",
    "mix = { rules = \"\", robots = 2 }\n",
    "final_episodes = 5\n",
    "final_episodes = 100000000000\n",
    "add_exist = 1e300\n",
    "alpha = 0.05\n",
    "alpha = 1\n",
    "learning = \"best.srm\"\n",
    "populaton = 4\n",
    "= 3\n",
    "[\n",
    "\"\n",
    "'''\n",
    "é",
    "\r\n",
    "\n",
    " ",
];

/// Errors, each located inside `src` (a toml syntax error may point just
/// past its end: at the end of the file).
fn located(errors: &[ConfigError], src: &str) -> bool {
    !errors.is_empty()
        && errors.iter().all(|e| {
            e.span
                .as_ref()
                .is_some_and(|s| s.start <= s.end && s.end <= src.len() + 1)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(600))]

    #[test]
    fn configurations_load_or_fail_with_a_location(
        pieces in prop::collection::vec(prop::sample::select(PIECES), 0..24),
    ) {
        let src = pieces.concat();
        match Config::parse(&src, SETUPS) {
            Ok(c) => {
                prop_assert!(c.ga.population >= 1 && c.ga.elitism < c.ga.population, "{c:?}");
                // Every count is within its bound.
                let g = &c.ga;
                prop_assert!(g.population <= MAX_POPULATION && g.generations <= MAX_GENERATIONS);
                prop_assert!(g.initial_random_rules <= MAX_INITIAL_RANDOM_RULES);
                prop_assert!(g.create_per_generation <= MAX_CREATE_PER_GENERATION);
                prop_assert!(g.max_rules <= MAX_RULE_CAP && g.crossover_rules <= MAX_CROSSOVER_RULES);
                prop_assert!(c.rl.max_episodes <= MAX_RL_EPISODES);
                prop_assert!(g.final_episodes <= MAX_FINAL_EPISODES);
                let held = g.max_rules.max(g.initial_random_rules) + g.create_per_generation;
                prop_assert!(g.population * held <= MAX_RULES_IN_ALL);
                let rates = Operator::MUTATIONS.iter().map(|&op| c.operators.rate(op));
                prop_assert!(rates.clone().all(|r| (0.0..=MAX_OPERATOR_RATE).contains(&r)));
                prop_assert!(rates.sum::<f64>() > 0.0);
                prop_assert!(c.apriori.as_ref().is_none_or(|a| !a.trim().is_empty()));
                prop_assert!(!c.scenarios.is_empty());
                let mix_ok = |m: &srm_learn::config::MixConfig| {
                    (1..=MAX_MIX_ROBOTS).contains(&m.robots) && !m.rules.trim().is_empty()
                };
                prop_assert!(c.mix.as_ref().is_none_or(mix_ok), "{:?}", c.mix);
            }
            Err(e) => prop_assert!(located(&e, &src), "{e:?} in\n{src}"),
        }
    }

    #[test]
    fn protocols_load_or_fail_with_a_location(
        pieces in prop::collection::vec(prop::sample::select(PIECES), 0..24),
    ) {
        let src = pieces.concat();
        match Protocol::parse(&src, SETUPS) {
            Ok(p) => prop_assert!(
                (1..=MAX_SEEDS).contains(&p.seeds) && p.alpha > 0.0 && p.alpha < 1.0,
                "{p:?}"
            ),
            Err(e) => prop_assert!(located(&e, &src), "{e:?} in\n{src}"),
        }
    }

    #[test]
    fn arbitrary_text_never_panics(src in "\\PC{0,200}") {
        if let Err(e) = Config::parse(&src, SETUPS) {
            prop_assert!(located(&e, &src), "{e:?}");
        }
        if let Err(e) = Protocol::parse(&src, SETUPS) {
            prop_assert!(located(&e, &src), "{e:?}");
        }
    }
}

#[test]
fn every_wrong_value_is_reported_at_once() {
    let src = "setup = \"9\"\nscenarios = [7]\n[ga]\npopulation = 0\ngenerations = 0\n[rl]\nlearning_rate = 2\n";
    let errors = Config::parse(src, SETUPS).unwrap_err();
    let keys: Vec<&str> = errors.iter().map(|e| e.key.as_str()).collect();
    // `scenarios` is not checked against a setup that does not exist.
    assert_eq!(
        keys,
        [
            "setup",
            "ga.population",
            "ga.generations",
            "rl.learning_rate"
        ]
    );
    let src = "seeds = 0\nalpha = 2\nsetups = [\"nope\", \"1\", \"1\"]\n";
    let errors = Protocol::parse(src, SETUPS).unwrap_err();
    let messages: Vec<String> = errors
        .iter()
        .map(|e| format!("{}: {}", e.key, e.message))
        .collect();
    assert_eq!(
        messages,
        [
            "seeds: must be at least 1 (got 0)",
            "alpha: must be between 0 and 1 (got 2)",
            "setups: no setup `nope`; the setups are 1, 3-15, 5c",
            "setups: setup `1` is listed twice",
        ]
    );
}
