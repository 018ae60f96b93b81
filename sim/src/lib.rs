//! The simulated world of the paper (sections 3, 4.4 and 5): a low-fidelity,
//! noiseless-by-default, fast and deterministic 2-D world of rooms and
//! doors, a team of Pioneer 3AT-like robots with no localization and no
//! communication, and targets to find and clear. Each robot runs its own copy
//! of the rule engine on the common rulebase ([`RuleController`]).
//!
//! | module | what it does |
//! | --- | --- |
//! | [`layout`] | the layout file (an ASCII plan in TOML), the wall grid, ray walking (DDA), disc collision |
//! | [`scenario`], [`generate`] | setup files and their loader; the Table 1 setups, generated from seeds and kept as files |
//! | [`robot`] | disc of radius 0.3 m, unicycle kinematics, move-collide-revert-stall |
//! | [`sensing`] | laser (4 m, 180°) and fiducial (2 m) processed into the `stdlib/pioneer3at.srm` percept |
//! | [`action`] | what each action of section 5 does |
//! | [`world`] | a scenario stepped in time: sense, decide, act; reset for the next episode |
//! | [`evaluator`] | detection, clearing, equation (2), [`BASELINE`] |
//! | [`experience`] | the experience pool the learner reads |
//! | [`rules`], [`control`] | controllers: a compiled rulebase, or scripted ones for tests |
//! | [`shadow`] | one rulebase drives, another is asked what it would do, decisions tallied |
//! | [`mixed`] | mixed teams: some robots run other rules than the rest |
//! | [`noise`], [`streams`] | the seeded noise model; random streams keyed by (seed, episode, robot) |
//! | [`spatial`] | buckets so that sensing and collisions cost what is near, not the team size |
//! | [`svg`], [`animation`] | drawing an episode; playing it as an animated SVG |
//!
//! Choices (see each module for details):
//! - A step is 0.1 s (Stage's 10 Hz, [`world::DEFAULT_DT`]); speeds and turn
//!   rates are limited to the vocabulary's ranges (0.7 m/s, 30 deg/s).
//! - Each step, every robot senses the world as it stood at the start of the
//!   step and decides; then the robots act in index order. A blocked advance
//!   is reverted and sets `Stall`; nothing ever overlaps a wall or a robot.
//! - A robot whose controller returns `None` (no rule matched) stands still.
//! - Ranges are from the robot's centre; every track is in the 180° field of
//!   view; walls hide everything behind them. Targets do not block motion.
//! - A target is detected when a fiducial reports it (or when it is
//!   consumed), cleared when consumed; an episode ends when every target is
//!   cleared or at `t_max`.
//! - The same seed gives the same episode byte for byte: there is no global
//!   or clock seed anywhere, and a step allocates nothing.

pub mod action;
pub mod animation;
pub mod control;
pub mod error;
pub mod evaluator;
pub mod experience;
pub mod generate;
pub mod geometry;
pub mod layout;
pub mod mixed;
pub mod noise;
pub mod robot;
pub mod rules;
pub mod scenario;
pub mod sensing;
pub mod shadow;
pub mod spatial;
pub mod streams;
pub mod svg;
pub mod world;

pub use action::{ACTIONS, ActionKind, Command};
pub use control::Controller;
pub use error::SimError;
pub use evaluator::{BASELINE, Outcome, RobotPart, reward};
pub use experience::ExperiencePool;
pub use geometry::{Point, Pose, Vec2};
pub use layout::{Layout, load_layout, parse_layout};
pub use noise::NoiseConfig;
pub use rules::RuleController;
pub use scenario::{Scenario, Setup, builtin_layout, builtin_setup, load_setup, parse_setup};
pub use sensing::{IDENTITIES, SENSORS, TRACK_ATTRS};
pub use world::{SimConfig, World};
