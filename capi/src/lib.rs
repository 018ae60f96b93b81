//! The rule engine for robot controllers written in C, C++ or Python: a C
//! interface (`include/srm.h`) to [`srm_runtime`], built as `libsrm.a` and
//! `libsrm.so` by `cargo build --release -p srm-capi`.
//!
//! A controller opens the program `srmc build` compiled
//! (`srm_robot_open`), binds its sensors, track attributes, values and
//! actions by name once (`srm_sensor`, `srm_track_value`, `srm_action`...;
//! -1 for a name the rules' vocabulary lacks, so a mismatch shows at start),
//! and at each control step sets its sensors, pushes its tracks, sorts them
//! nearest first and decides (`srm_decide`): the rule that fired, its action
//! and parameters, and the track it steers by. The decisions are the Rust
//! engine's, tie breaks included (a ChaCha8 stream of the seed given at
//! load). `examples/robot.c` is a complete controller step;
//! `include/srm.hpp` wraps the library for C++ and `python/srm_robot.py`
//! for Python (`ctypes`), each with its example.
//!
//! - [`robot`]: one robot's engine, percept and tie-break stream, in Rust;
//! - [`ffi`]: the C functions, which check every pointer and id.

pub mod ffi;
pub mod robot;

pub use ffi::SrmDecision;
pub use robot::Robot;
