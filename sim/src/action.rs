//! The actions of section 5 and what each does to the robot.
//!
//! Parameters are in the vocabulary's units (Speed m/s, Turn_rate deg/s)
//! and are clamped to the robot's limits. Steering to a track uses its
//! bearing in the percept the decision was made on:
//!
//! - `ConsumeTarget`: stands still and clears the nearest target in the
//!   gripper, if there is one.
//! - `AvoidObstacle(Speed, Turn_rate)`: turns away from the witness track
//!   (or the nearest track when there is no witness) at `Turn_rate` (to the
//!   right if the track is ahead or to the left, to the left if it is to the
//!   right) while moving at `Speed`; with no track at all, moves straight.
//!   A robot that avoided in the previous step keeps turning the same way,
//!   so that facing a corner it does not dither between two walls.
//! - `ApproachTarget(Speed)`, `ApproachOpening(Speed)`: steer towards the
//!   witness track (else the nearest track of that identity): the turn rate
//!   that would cancel the bearing in one step, limited to 30 deg/s, and a
//!   forward speed of `Speed · max(0, cos(bearing))`, so the robot turns
//!   before it drives towards something beside it. With no such track the
//!   robot stands still.
//! - `TurnLeft(Speed, Turn_rate)`, `TurnRight(Speed, Turn_rate)`: an arc at
//!   `Speed`, turning at `Turn_rate` to that side.
//! - `MoveStraight(Speed)`: straight ahead at `Speed`.
//!
//! A robot whose rule engine fires no rule stands still for the step.

use srm_runtime::Percept;

use crate::robot::{MAX_SPEED, MAX_TURN_RATE_DEG, Motion};
use crate::sensing::{ATTR_BEARING, ATTR_IDENTITY, ID_OPENING, ID_TARGET};

/// The actions of the standard vocabulary, in its declaration order.
pub const ACTIONS: [&str; 7] = [
    "ConsumeTarget",
    "AvoidObstacle",
    "ApproachTarget",
    "ApproachOpening",
    "TurnLeft",
    "TurnRight",
    "MoveStraight",
];

/// An action with its parameters (m/s and deg/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ActionKind {
    ConsumeTarget,
    AvoidObstacle { speed: f64, turn_rate: f64 },
    ApproachTarget { speed: f64 },
    ApproachOpening { speed: f64 },
    TurnLeft { speed: f64, turn_rate: f64 },
    TurnRight { speed: f64, turn_rate: f64 },
    MoveStraight { speed: f64 },
}

/// What a controller tells a robot to do this step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    pub action: ActionKind,
    /// The index in the percept of the track the action refers to.
    pub witness: Option<usize>,
}

impl ActionKind {
    /// The action called `name` with its parameters in the vocabulary's
    /// order (`Speed`, then `Turn_rate`); `None` for an unknown name or the
    /// wrong number of parameters.
    pub fn from_name(name: &str, params: &[f64]) -> Option<ActionKind> {
        use ActionKind::*;
        Some(match (name, params) {
            ("ConsumeTarget", []) => ConsumeTarget,
            ("AvoidObstacle", &[speed, turn_rate]) => AvoidObstacle { speed, turn_rate },
            ("ApproachTarget", &[speed]) => ApproachTarget { speed },
            ("ApproachOpening", &[speed]) => ApproachOpening { speed },
            ("TurnLeft", &[speed, turn_rate]) => TurnLeft { speed, turn_rate },
            ("TurnRight", &[speed, turn_rate]) => TurnRight { speed, turn_rate },
            ("MoveStraight", &[speed]) => MoveStraight { speed },
            _ => return None,
        })
    }

    /// The action's name in the vocabulary.
    pub fn name(&self) -> &'static str {
        use ActionKind::*;
        ACTIONS[match self {
            ConsumeTarget => 0,
            AvoidObstacle { .. } => 1,
            ApproachTarget { .. } => 2,
            ApproachOpening { .. } => 3,
            TurnLeft { .. } => 4,
            TurnRight { .. } => 5,
            MoveStraight { .. } => 6,
        }]
    }
}

fn speed(v: f64) -> f64 {
    if v.is_nan() {
        0.0
    } else {
        v.clamp(0.0, MAX_SPEED)
    }
}

fn rate(deg_per_s: f64) -> f64 {
    if deg_per_s.is_nan() {
        0.0
    } else {
        deg_per_s.clamp(0.0, MAX_TURN_RATE_DEG).to_radians()
    }
}

/// The witness track's index, else the nearest track passing `want`.
fn track_or_nearest(
    percept: &Percept,
    witness: Option<usize>,
    want: impl Fn(&[f64]) -> bool,
) -> Option<usize> {
    match witness {
        Some(w) if w < percept.n_tracks() => Some(w),
        _ => (0..percept.n_tracks()).find(|&i| want(percept.track(i))),
    }
}

/// Steering towards a track at `bearing` (rad) at up to `v` m/s, `dt` s a step.
fn steer(bearing: f64, v: f64, dt: f64) -> Motion {
    let max = MAX_TURN_RATE_DEG.to_radians();
    Motion {
        speed: speed(v) * bearing.cos().max(0.0),
        turn: (bearing / dt).clamp(-max, max),
        consume: false,
    }
}

impl Command {
    /// The index in `percept` of the track this command steers by: for
    /// `AvoidObstacle`, `ApproachTarget` and `ApproachOpening` the witness
    /// track, else the nearest track they take; `None` for the other
    /// actions, or when there is no such track.
    pub fn steers_by(&self, percept: &Percept) -> Option<usize> {
        let is = |id: f64| move |t: &[f64]| t[ATTR_IDENTITY] == id;
        match self.action {
            ActionKind::AvoidObstacle { .. } => track_or_nearest(percept, self.witness, |_| true),
            ActionKind::ApproachTarget { .. } => {
                track_or_nearest(percept, self.witness, is(ID_TARGET))
            }
            ActionKind::ApproachOpening { .. } => {
                track_or_nearest(percept, self.witness, is(ID_OPENING))
            }
            _ => None,
        }
    }

    /// Whether this command and `other`, decided on `percept`, ask for the
    /// same thing: the same action and parameters, steering by the same
    /// track (the witness track of an action that steers by none does not
    /// matter).
    pub fn does_as(&self, other: &Command, percept: &Percept) -> bool {
        self.action == other.action && self.steers_by(percept) == other.steers_by(percept)
    }

    /// The motion this command asks for, given the percept it was decided on,
    /// the step length `dt` in seconds, and the sign of the robot's avoiding
    /// turn in the previous step (0 if it did not avoid).
    pub fn resolve(&self, percept: &Percept, dt: f64, avoiding: f64) -> Motion {
        use ActionKind::*;
        let track = self.steers_by(percept).map(|i| percept.track(i));
        let bearing = |t: &[f64]| t[ATTR_BEARING].to_radians();
        match self.action {
            ConsumeTarget => Motion {
                speed: 0.0,
                turn: 0.0,
                consume: true,
            },
            AvoidObstacle {
                speed: v,
                turn_rate,
            } => {
                let turn = match track {
                    _ if avoiding != 0.0 => avoiding.signum() * rate(turn_rate),
                    Some(t) if bearing(t) >= 0.0 => -rate(turn_rate),
                    Some(_) => rate(turn_rate),
                    None => 0.0,
                };
                Motion {
                    speed: speed(v),
                    turn,
                    consume: false,
                }
            }
            ApproachTarget { speed: v } | ApproachOpening { speed: v } => match track {
                Some(t) => steer(bearing(t), v, dt),
                None => Motion::default(),
            },
            TurnLeft {
                speed: v,
                turn_rate,
            } => Motion {
                speed: speed(v),
                turn: rate(turn_rate),
                consume: false,
            },
            TurnRight {
                speed: v,
                turn_rate,
            } => Motion {
                speed: speed(v),
                turn: -rate(turn_rate),
                consume: false,
            },
            MoveStraight { speed: v } => Motion {
                speed: speed(v),
                turn: 0.0,
                consume: false,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensing::{ID_OBSTACLE, ID_ROBOT};

    fn percept(tracks: &[[f64; 4]]) -> Percept {
        let mut p = Percept::new(3, 4, 8);
        for t in tracks {
            p.push_track(t);
        }
        p
    }

    fn cmd(action: ActionKind, witness: Option<usize>) -> Command {
        Command { action, witness }
    }

    #[test]
    fn names_and_parameters_map_to_actions() {
        for name in ACTIONS {
            let n = match name {
                "ConsumeTarget" => 0,
                "ApproachTarget" | "ApproachOpening" | "MoveStraight" => 1,
                _ => 2,
            };
            let a = ActionKind::from_name(name, &[0.5, 10.0][..n]).unwrap();
            assert_eq!(a.name(), name);
            assert_eq!(
                ActionKind::from_name(name, &[0.5, 10.0, 1.0][..n + 1]),
                None
            );
        }
        assert_eq!(ActionKind::from_name("Fly", &[]), None);
    }

    #[test]
    fn turns_and_moves_are_clamped_to_the_robot_limits() {
        let p = percept(&[]);
        let m = cmd(
            ActionKind::TurnLeft {
                speed: 2.0,
                turn_rate: 90.0,
            },
            None,
        )
        .resolve(&p, 0.1, 0.0);
        assert_eq!(
            m,
            Motion {
                speed: 0.7,
                turn: 30f64.to_radians(),
                consume: false
            }
        );
        let m = cmd(
            ActionKind::TurnRight {
                speed: 0.2,
                turn_rate: 10.0,
            },
            None,
        )
        .resolve(&p, 0.1, 0.0);
        assert_eq!(
            m,
            Motion {
                speed: 0.2,
                turn: -10f64.to_radians(),
                consume: false
            }
        );
        let m = cmd(ActionKind::MoveStraight { speed: f64::NAN }, None).resolve(&p, 0.1, 0.0);
        assert_eq!(m, Motion::default());
        assert!(
            cmd(ActionKind::ConsumeTarget, None)
                .resolve(&p, 0.1, 0.0)
                .consume
        );
    }

    #[test]
    fn commands_do_alike_when_they_steer_by_the_same_track() {
        let p = percept(&[[0.5, 20.0, 0.0, ID_OBSTACLE], [1.0, -40.0, 0.0, ID_TARGET]]);
        let approach = ActionKind::ApproachTarget { speed: 0.4 };
        assert_eq!(
            cmd(approach, None).steers_by(&p),
            Some(1),
            "the nearest target"
        );
        assert!(cmd(approach, None).does_as(&cmd(approach, Some(1)), &p));
        assert!(!cmd(approach, Some(0)).does_as(&cmd(approach, Some(1)), &p));
        let faster = ActionKind::ApproachTarget { speed: 0.5 };
        assert!(!cmd(approach, None).does_as(&cmd(faster, None), &p));
        let straight = ActionKind::MoveStraight { speed: 0.3 };
        assert_eq!(cmd(straight, Some(0)).steers_by(&p), None);
        assert!(
            cmd(straight, Some(0)).does_as(&cmd(straight, None), &p),
            "moving straight steers by no track"
        );
        let avoid = ActionKind::AvoidObstacle {
            speed: 0.1,
            turn_rate: 30.0,
        };
        assert!(cmd(avoid, None).does_as(&cmd(avoid, Some(0)), &p));
        assert!(!cmd(avoid, None).does_as(&cmd(avoid, Some(1)), &p));
    }

    #[test]
    fn avoiding_turns_away_from_the_witness_or_the_nearest_track() {
        let p = percept(&[[0.5, 20.0, 0.0, ID_OBSTACLE], [1.0, -40.0, 0.0, ID_ROBOT]]);
        let avoid = ActionKind::AvoidObstacle {
            speed: 0.1,
            turn_rate: 30.0,
        };
        assert!(
            cmd(avoid, None).resolve(&p, 0.1, 0.0).turn < 0.0,
            "nearest is on the left: turn right"
        );
        assert!(
            cmd(avoid, Some(1)).resolve(&p, 0.1, 0.0).turn > 0.0,
            "witness on the right: turn left"
        );
        assert_eq!(cmd(avoid, None).resolve(&percept(&[]), 0.1, 0.0).turn, 0.0);
        assert!(
            cmd(avoid, None).resolve(&p, 0.1, 1.0).turn > 0.0,
            "keeps turning left"
        );
    }

    #[test]
    fn approaching_steers_to_the_track_and_slows_when_it_is_aside() {
        let p = percept(&[
            [0.5, 60.0, 0.0, ID_OBSTACLE],
            [1.0, 1.0, 0.0, ID_TARGET],
            [2.0, -20.0, 0.0, ID_OPENING],
        ]);
        let m = cmd(ActionKind::ApproachTarget { speed: 0.6 }, None).resolve(&p, 0.1, 0.0);
        assert!(
            (m.turn - 10f64.to_radians()).abs() < 1e-12,
            "1 degree in 0.1 s"
        );
        assert!((m.speed - 0.6 * 1f64.to_radians().cos()).abs() < 1e-12);
        let m = cmd(ActionKind::ApproachOpening { speed: 0.6 }, Some(2)).resolve(&p, 0.1, 0.0);
        assert!(
            (m.turn + 30f64.to_radians()).abs() < 1e-12,
            "limited to 30 deg/s"
        );
        let m = cmd(ActionKind::ApproachTarget { speed: 0.6 }, Some(0)).resolve(&p, 0.1, 0.0);
        assert!((m.speed - 0.3).abs() < 1e-12, "cos 60 = 0.5");
        let none =
            cmd(ActionKind::ApproachOpening { speed: 0.6 }, None).resolve(&percept(&[]), 0.1, 0.0);
        assert_eq!(none, Motion::default());
    }
}
