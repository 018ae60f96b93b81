//! The simulated world of the paper's sections 3 and 5 (placeholder docs,
//! completed below as the modules land).

pub mod error;
pub mod generate;
pub mod geometry;
pub mod layout;
pub mod robot;
pub mod scenario;

pub use error::SimError;
pub use geometry::{Point, Pose, Vec2};
pub use layout::{Layout, load_layout, parse_layout};
pub use scenario::{Scenario, Setup, builtin_layout, builtin_setup, load_setup, parse_setup};
