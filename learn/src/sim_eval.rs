//! Evaluate on the simulator: one episode of a scenario with every robot
//! running its own copy of the rule engine, experience pooled over all
//! robots and steps (LearnRules lines 20–27). With companions, some of the
//! robots run other, fixed rules, and the experience is the rest's.

use srm_compiler::vocab::Vocabulary;
use srm_runtime::Program;
use srm_sim::experience::Record;
use srm_sim::mixed::{Mixed, spread};
use srm_sim::rules::RuleController;
use srm_sim::{Controller, NoiseConfig, Outcome, Scenario, Setup, SimConfig, World};

use crate::config::Config;
use crate::evaluate::{Episode, Evaluate, Evaluation, RobotShare, State};

/// States sampled per episode, of each kind (some rule matched / none did).
const SAMPLED_STATES: usize = 256;

/// The built-in setups and their scenario counts, for validating configs.
pub fn setup_catalogue() -> Vec<(String, usize)> {
    srm_sim::scenario::builtin_setup_ids()
        .filter_map(|id| {
            let setup = srm_sim::builtin_setup(id).ok()?;
            Some((id.to_string(), setup.scenarios.len()))
        })
        .collect()
}

/// Runs episodes of the configured setups' scenarios.
pub struct SimEvaluator {
    scenarios: Vec<Scenario>,
    sim: SimConfig,
    seed: u64,
    companions: Option<Companions>,
}

/// Fixed rules that some robots of every team run: a mixed team.
struct Companions {
    program: Program,
    strengths: Vec<f64>,
    /// How many robots of each scenario run them ([`spread`] says which).
    robots: usize,
}

impl SimEvaluator {
    /// The evaluator for a learning configuration: its setups' selected
    /// scenarios, noise on or off; `load` gives each setup it names
    /// ([`builtin`] for the built-in ones only).
    pub fn new(
        config: &Config,
        load: &dyn Fn(&str) -> Result<Setup, String>,
        vocab: &Vocabulary,
    ) -> Result<Self, String> {
        let setups = config
            .setups
            .iter()
            .map(|name| load(name))
            .collect::<Result<Vec<_>, _>>()?;
        Self::from_setups(
            &setups,
            Some(&config.scenarios),
            config.noise.then(NoiseConfig::default),
            config.seed,
            vocab,
        )
    }

    /// The evaluator for built-in setup `setup`: the scenarios listed (all
    /// when `None`), with `noise` or none, random streams keyed by `seed` and each
    /// episode's key. Fails if the setup cannot be loaded or if `vocab` is
    /// not what the simulator fills in.
    pub fn for_setup(
        setup: &str,
        scenarios: Option<&[usize]>,
        noise: Option<NoiseConfig>,
        seed: u64,
        vocab: &Vocabulary,
    ) -> Result<Self, String> {
        Self::from_setups(&[builtin(setup)?], scenarios, noise, seed, vocab)
    }

    /// The evaluator over `setups`: their scenarios one setup after another,
    /// `scenarios` indexing that list (all when `None`), as
    /// [`SimEvaluator::for_setup`].
    pub fn from_setups(
        setups: &[Setup],
        scenarios: Option<&[usize]>,
        noise: Option<NoiseConfig>,
        seed: u64,
        vocab: &Vocabulary,
    ) -> Result<Self, String> {
        let all: Vec<Scenario> = setups.iter().flat_map(|s| s.scenarios.clone()).collect();
        let names = || {
            let ids: Vec<&str> = setups.iter().map(|s| s.id.as_str()).collect();
            ids.join(", ")
        };
        let scenarios = match scenarios {
            None => all,
            Some(list) => list
                .iter()
                .map(|&k| {
                    all.get(k)
                        .cloned()
                        .ok_or_else(|| format!("setups {} have no scenario {k}", names()))
                })
                .collect::<Result<_, _>>()?,
        };
        let empty = srm_compiler::lower::lower(&[], vocab);
        srm_sim::rules::check_signature(empty.signature())?;
        let sim = SimConfig {
            noise,
            ..SimConfig::default()
        };
        Ok(SimEvaluator {
            scenarios,
            sim,
            seed,
            companions: None,
        })
    }

    /// The evaluator with `robots` robots of every team running `program`
    /// (at its own strengths) instead of the rules evaluated, spread over
    /// the team ([`spread`]). Fails if the simulator cannot run `program`,
    /// or if some scenario has no robot left for the rules evaluated.
    pub fn with_companions(mut self, program: Program, robots: usize) -> Result<Self, String> {
        srm_sim::rules::check_signature(program.signature())?;
        if let Some(s) = (self.scenarios.iter()).find(|s| s.robots.len() <= robots) {
            return Err(format!(
                "{} has {} robots: {robots} running other rules leave none",
                s.name,
                s.robots.len()
            ));
        }
        let strengths = program.strengths().to_vec();
        self.companions = Some(Companions {
            program,
            strengths,
            robots,
        });
        Ok(self)
    }

    /// Which robots of scenario `scenario` run the companions' rules (none
    /// without companions).
    pub fn companions_of(&self, scenario: usize) -> Vec<bool> {
        let robots = self.scenarios[scenario].robots.len();
        spread(robots, self.companions.as_ref().map_or(0, |c| c.robots))
    }

    /// The fewest robots a scenario has (0 with no scenario).
    pub fn fewest_robots(&self) -> usize {
        (self.scenarios.iter())
            .map(|s| s.robots.len())
            .min()
            .unwrap_or(0)
    }

    /// The number of scenarios.
    pub fn n_scenarios(&self) -> usize {
        self.scenarios.len()
    }

    /// The most robot-steps the rules evaluated decide in an episode of
    /// scenario `scenario`: their robots (the team's less its companions)
    /// times its `t_max`.
    pub fn most_robot_steps(&self, scenario: usize) -> u64 {
        let s = &self.scenarios[scenario];
        let companions = self.companions.as_ref().map_or(0, |c| c.robots);
        (s.robots.len().saturating_sub(companions) * s.max_steps) as u64
    }

    /// Runs `world`'s episode (of scenario `scenario`) to its end, `team`
    /// deciding for the rules evaluated and, with companions, their rules
    /// for their robots.
    pub fn run(&self, world: &mut World, scenario: usize, team: &mut dyn Controller) -> Outcome {
        let Some(c) = &self.companions else {
            return world.run_episode(team);
        };
        let robots = world.robots().len();
        let mut others = RuleController::new(&c.program, &c.strengths, robots)
            .expect("the companions were checked against the simulator");
        let is_other = self.companions_of(scenario);
        world.run_episode(&mut Mixed::new(team, &mut others, &is_other))
    }

    /// The world of `episode`, at its start.
    pub fn world(&self, episode: Episode) -> World {
        let mut world = World::new(&self.scenarios[episode.scenario], &self.sim);
        world.reset(self.seed, episode.key);
        world
    }
}

/// Built-in setup `id` (Table 1), or why there is none.
pub fn builtin(id: &str) -> Result<Setup, String> {
    srm_sim::builtin_setup(id).map_err(|e| e.to_string())
}

impl Evaluate for SimEvaluator {
    /// The scenarios' digests, in order (`Scenario::digest`), and the
    /// companions' program and count if there are any.
    fn fingerprint(&self) -> u64 {
        let scenarios = srm_sim::scenario::digest_of(&self.scenarios);
        match &self.companions {
            None => scenarios,
            Some(c) => {
                let mut key = c.program.to_bytes();
                key.extend(scenarios.to_le_bytes());
                key.extend((c.robots as u64).to_le_bytes());
                srm_runtime::hash(&key)
            }
        }
    }

    fn evaluate(&self, program: &Program, strengths: &[f64], episode: Episode) -> Evaluation {
        let mut world = self.world(episode);
        let controller = RuleController::new(program, strengths, world.robots().len())
            .expect("the vocabulary was checked against the simulator when the evaluator was made");
        let mut pool = controller.new_pool(SAMPLED_STATES);
        pool.clear(self.seed, episode.key);
        let mut controller = controller.with_pool(pool);
        let outcome = self.run(&mut world, episode.scenario, &mut controller);
        let pool = controller.take_pool().expect("the pool was attached");
        let states = pool.matched().chain(pool.unmatched()).map(owned).collect();
        let robots = (world.robot_parts().iter().enumerate())
            .map(|(i, part)| RobotShare {
                difference: part.difference,
                active: pool.robot_active(i).to_vec(),
                fired: pool.robot_fired(i).to_vec(),
            })
            .collect();
        Evaluation {
            reward: outcome.reward,
            active: pool.active_steps.clone(),
            fired: pool.fired.clone(),
            states,
            robots,
        }
    }
}

fn owned(r: Record) -> State {
    State {
        sensors: r.sensors.iter().map(|&v| f64::from(v)).collect(),
        tracks: r.tracks.iter().map(|&v| f64::from(v)).collect(),
        active: r.active.to_vec(),
        fired: r.fired,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fingerprint(setup: &str, scenarios: Option<&[usize]>) -> u64 {
        let vocab = srm_compiler::check::standard_vocabulary();
        SimEvaluator::for_setup(setup, scenarios, None, 1, &vocab)
            .unwrap()
            .fingerprint()
    }

    #[test]
    fn the_fingerprint_is_of_the_scenarios_run() {
        assert_eq!(fingerprint("1", None), fingerprint("1", None));
        assert_ne!(fingerprint("1", None), fingerprint("2", None));
        assert_ne!(fingerprint("1", None), fingerprint("1", Some(&[0, 1])));
        assert_ne!(
            fingerprint("1", Some(&[1, 0])),
            fingerprint("1", Some(&[0, 1])),
            "in order"
        );
    }
}

#[cfg(test)]
mod companion_tests {
    use super::*;

    fn program(path: &str) -> Program {
        let text =
            std::fs::read_to_string(format!("{}/../{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
        let (_, checked) = srm_compiler::check::check_source(&text, &|p| Err(p.to_string()));
        srm_compiler::lower::lower(&checked.rules, &checked.vocab)
    }

    fn setup_1() -> SimEvaluator {
        let vocab = srm_compiler::check::standard_vocabulary();
        SimEvaluator::for_setup("1", Some(&[0]), None, 1, &vocab).unwrap()
    }

    /// Companions running the rules evaluated change nothing the team
    /// does; only their robots' experience is left out.
    #[test]
    fn companions_of_the_same_rules_are_the_same_team() {
        let apriori = program("stdlib/apriori.srm");
        let episode = Episode {
            scenario: 0,
            key: 3,
        };
        let alone = setup_1().evaluate(&apriori, apriori.strengths(), episode);
        let mixed = setup_1().with_companions(apriori.clone(), 4).unwrap();
        let is_other = mixed.companions_of(0);
        assert_eq!(is_other.iter().filter(|&&o| o).count(), 4);
        let e = mixed.evaluate(&apriori, apriori.strengths(), episode);
        assert_eq!(e.reward, alone.reward);
        for (share, &other) in e.robots.iter().zip(&is_other) {
            assert_eq!(share.active.iter().sum::<u64>() == 0, other, "{share:?}");
        }
        assert!(e.active.iter().sum::<u64>() < alone.active.iter().sum::<u64>());
        assert_ne!(mixed.fingerprint(), setup_1().fingerprint());
    }

    #[test]
    fn companions_of_other_rules_change_the_outcome() {
        let apriori = program("stdlib/apriori.srm");
        let random = program("examples/random_rulebase.srm");
        let rewards = |eval: &SimEvaluator| -> Vec<f64> {
            (0..4)
                .map(|key| {
                    let episode = Episode { scenario: 0, key };
                    eval.evaluate(&apriori, apriori.strengths(), episode).reward
                })
                .collect()
        };
        let mixed = setup_1().with_companions(random, 5).unwrap();
        assert_ne!(rewards(&mixed), rewards(&setup_1()));
    }

    #[test]
    fn companions_must_leave_the_team_a_robot() {
        let apriori = program("stdlib/apriori.srm");
        let e = setup_1()
            .with_companions(apriori.clone(), 10)
            .err()
            .unwrap();
        assert!(e.contains("has 10 robots"), "{e}");
        assert!(setup_1().with_companions(apriori, 9).is_ok());
    }
}
