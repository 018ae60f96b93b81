//! The simulated world of the paper's sections 3 and 5 (placeholder docs,
//! completed below as the modules land).

pub mod action;
pub mod control;
pub mod error;
pub mod evaluator;
pub mod experience;
pub mod generate;
pub mod geometry;
pub mod layout;
pub mod noise;
pub mod robot;
pub mod rules;
pub mod scenario;
pub mod sensing;
pub mod spatial;
pub mod streams;
pub mod svg;
pub mod world;

pub use action::{ACTIONS, ActionKind, Command};
pub use control::Controller;
pub use error::SimError;
pub use evaluator::{BASELINE, Outcome, reward};
pub use experience::ExperiencePool;
pub use geometry::{Point, Pose, Vec2};
pub use layout::{Layout, load_layout, parse_layout};
pub use noise::NoiseConfig;
pub use rules::RuleController;
pub use scenario::{Scenario, Setup, builtin_layout, builtin_setup, load_setup, parse_setup};
pub use sensing::{IDENTITIES, SENSORS, TRACK_ATTRS};
pub use world::{SimConfig, World};
