//! The simulated world of the paper's sections 3 and 5 (placeholder docs,
//! completed below as the modules land).

pub mod error;
pub mod geometry;
pub mod layout;

pub use error::SimError;
pub use layout::{Layout, load_layout, parse_layout};
