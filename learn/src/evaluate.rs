//! Evaluate (LearnRules lines 20–27) as the learner sees it: run one episode
//! of a compiled rulebase and return the team reward with the pooled
//! experience. The simulator's implementation is [`crate::sim_eval`]; tests
//! use small fake ones.

use srm_runtime::Program;

use crate::create::StateSample;

/// Which episode to run: a scenario of the setup and the key of its random
/// streams. Episodes with equal keys start identically, whatever rulebase
/// runs them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Episode {
    /// Index into the configured scenarios.
    pub scenario: usize,
    /// The episode's random-stream key (robots' streams derive from it).
    pub key: u64,
}

impl Episode {
    /// Every (scenario, seed) episode of `n_scenarios` scenarios, keyed by
    /// the seeds, scenario-major.
    pub fn all(n_scenarios: usize, seeds: &[u64]) -> Vec<Episode> {
        (0..n_scenarios)
            .flat_map(|scenario| seeds.iter().map(move |&key| Episode { scenario, key }))
            .collect()
    }
}

/// One recorded robot-step of the experience pool, owned.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    pub sensors: Vec<f64>,
    /// Rows of track attribute values, nearest first.
    pub tracks: Vec<f64>,
    /// The active set A(s) as a bit set over the rulebase's rules.
    pub active: Vec<u64>,
    /// The rule that fired, if any did.
    pub fired: Option<usize>,
}

impl State {
    /// The state as the creation operators take it.
    pub fn sample(&self) -> StateSample<'_> {
        StateSample {
            sensors: &self.sensors,
            tracks: &self.tracks,
            active: &self.active,
            fired: self.fired,
        }
    }

    /// Whether rule `r` was active.
    pub fn is_active(&self, r: usize) -> bool {
        self.active
            .get(r / 64)
            .is_some_and(|w| w >> (r % 64) & 1 == 1)
    }
}

/// What one episode gives the learner: the reward of equation (2) and the
/// experience pooled over all robots and steps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Evaluation {
    pub reward: f64,
    /// Per rule: robot-steps in which it was active.
    pub active: Vec<u64>,
    /// Per rule: robot-steps in which it fired.
    pub fired: Vec<u64>,
    /// A bounded sample of recorded states, including states that no rule
    /// matched when there were any.
    pub states: Vec<State>,
    /// Each robot's part, for payoffs of its own (`rl.reward =
    /// "difference"`); an evaluator that has no robots leaves it empty.
    pub robots: Vec<RobotShare>,
}

/// One robot's part in an episode.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RobotShare {
    /// Its difference reward: equation (2) less what it would be without
    /// the robot's part (`srm_sim::evaluator::Evaluator::robot_parts`).
    pub difference: f64,
    /// Per rule: this robot's steps in which it was active.
    pub active: Vec<u64>,
    /// Per rule: this robot's steps in which it fired.
    pub fired: Vec<u64>,
}

/// Runs episodes. Implementations must be deterministic in
/// `(program, strengths, episode)` and safe to call from several threads.
pub trait Evaluate: Sync {
    /// Runs one episode of the rulebase compiled into `program`.
    fn evaluate(&self, program: &Program, strengths: &[f64], episode: Episode) -> Evaluation;

    /// A hash of what the episodes run on (the simulator's scenarios), part
    /// of a learning checkpoint's key; a stand-in evaluator may leave it 0.
    fn fingerprint(&self) -> u64 {
        0
    }
}
