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
//! Built without its default feature `std` (`--no-default-features`), the
//! library needs no operating system: for a microcontroller's firmware,
//! which compiles the program in (`srmc build rules.srm -o rules.h`) and
//! loads it from memory, `srm_robot_load` (there is no `srm_robot_open`).
//! It then takes its memory from the C heap and ends a panic in `abort`
//! (`src/bare.rs`).
//!
//! - [`robot`]: one robot's engine, percept and tie-break stream, in Rust;
//! - [`ffi`]: the C functions, which check every pointer and id.

#![cfg_attr(not(feature = "std"), no_std)]

extern crate alloc;

#[cfg(any(test, not(feature = "std")))]
pub mod bare;
pub mod ffi;
pub mod robot;

pub use ffi::SrmDecision;
pub use robot::Robot;
