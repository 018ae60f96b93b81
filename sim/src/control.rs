//! Controllers: what decides each robot's command every step.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use srm_runtime::Percept;

use crate::action::{ActionKind, Command};

/// Decides one robot's command from its percept. `rng` is the robot's own
/// decision stream for this episode (see [`crate::streams`]). `None` means
/// no rule matched: the robot stands still for the step.
pub trait Controller {
    fn decide(
        &mut self,
        robot: usize,
        t: usize,
        percept: &Percept,
        rng: &mut ChaCha8Rng,
    ) -> Option<Command>;
}

/// Every robot does the same thing every step.
#[derive(Clone, Copy, Debug)]
pub struct Constant(pub Option<ActionKind>);

impl Controller for Constant {
    fn decide(&mut self, _: usize, _: usize, _: &Percept, _: &mut ChaCha8Rng) -> Option<Command> {
        self.0.map(|action| Command {
            action,
            witness: None,
        })
    }
}

/// A random action with random parameters every step, sometimes none:
/// the harshest test of the collision invariants.
#[derive(Clone, Copy, Debug, Default)]
pub struct RandomActions;

impl Controller for RandomActions {
    fn decide(
        &mut self,
        _: usize,
        _: usize,
        percept: &Percept,
        rng: &mut ChaCha8Rng,
    ) -> Option<Command> {
        let speed = rng.random_range(0.0..=0.7);
        let turn_rate = rng.random_range(0.0..=30.0);
        let action = match rng.random_range(0..8) {
            0 => ActionKind::ConsumeTarget,
            1 => ActionKind::AvoidObstacle { speed, turn_rate },
            2 => ActionKind::ApproachTarget { speed },
            3 => ActionKind::ApproachOpening { speed },
            4 => ActionKind::TurnLeft { speed, turn_rate },
            5 => ActionKind::TurnRight { speed, turn_rate },
            6 => ActionKind::MoveStraight { speed },
            _ => return None,
        };
        let n = percept.n_tracks();
        let witness = if n > 0 && rng.random::<bool>() {
            Some(rng.random_range(0..n))
        } else {
            None
        };
        Some(Command { action, witness })
    }
}
