//! Loading and freeing a robot.

use alloc::boxed::Box;
use alloc::string::ToString;
use core::ffi::c_char;

use super::{robot_out, slice_in};
use crate::robot::Robot;

/// Loads a program from the `len` bytes at `bytes`; ties break by a stream
/// seeded with `seed`. NULL on failure, with the reason in `error`.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_robot_load(
    bytes: *const u8,
    len: usize,
    seed: u64,
    error: *mut c_char,
    error_len: usize,
) -> *mut Robot {
    // SAFETY: the caller's pointers.
    let result = match unsafe { slice_in(bytes, len) } {
        Some(bytes) => Robot::load(bytes, seed),
        None => Err("no program bytes (NULL)".to_string()),
    };
    // SAFETY: the caller's buffer.
    unsafe { robot_out(result, error, error_len) }
}

/// Frees a robot (NULL is ignored).
///
/// # Safety
/// As the module's; the robot is not used again.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_robot_free(robot: *mut Robot) {
    if !robot.is_null() {
        // SAFETY: made by `Box::into_raw` in `robot_out`, freed once.
        drop(unsafe { Box::from_raw(robot) });
    }
}
