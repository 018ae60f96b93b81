//! A Pioneer 3AT as simulated: a disc with unicycle kinematics.
//!
//! Each step a robot turns by `ω·dt` (a disc turning in place never
//! collides), then tries to advance `v·dt` along its new heading. If the
//! advanced disc would overlap a wall or another robot, the advance is
//! reverted and `Stall` is set for the next percept (Stage's move, collide,
//! revert, flag). Steps are far shorter than a robot's radius or a wall's
//! thickness, so testing the end position is enough: nothing ever passes
//! through a wall or a robot.

use crate::geometry::Pose;

/// The robot's radius in metres (a Pioneer 3AT is about 0.5 m x 0.6 m).
pub const RADIUS: f64 = 0.3;
/// The fastest forward speed, m/s (the vocabulary's `Speed` range).
pub const MAX_SPEED: f64 = 0.7;
/// The fastest turn, deg/s (the vocabulary's `Turn_rate` range).
pub const MAX_TURN_RATE_DEG: f64 = 30.0;

/// One robot's state.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub pose: Pose,
    /// The last attempted advance was blocked.
    pub stalled: bool,
    /// The sign of the last step's `AvoidObstacle` turn, 0 if the last step
    /// was another action.
    pub avoiding: f64,
}

impl Robot {
    pub fn new(pose: Pose) -> Self {
        Robot {
            pose,
            stalled: false,
            avoiding: 0.0,
        }
    }
}

/// What a robot does in one step, resolved from its command and percept.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Forward speed, m/s, within `[0, MAX_SPEED]`.
    pub speed: f64,
    /// Turn rate, rad/s, positive to the left, within ±`MAX_TURN_RATE_DEG`.
    pub turn: f64,
    /// Try to consume the target in the gripper.
    pub consume: bool,
}
