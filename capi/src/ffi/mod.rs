//! The C functions, declared in `include/srm.h`: thin wrappers of
//! [`Robot`] that check every pointer and id, so that no argument makes them
//! panic or read out of bounds.
//!
//! Ids (sensors, track attributes, values, actions, rules) are `int32_t`:
//! a look-up returns -1 for an unknown name, and a function given an id out
//! of range returns -1 (or NULL, or NaN) and changes nothing. Strings
//! returned live as long as the robot.
//!
//! # Safety
//!
//! Every pointer argument is NULL or valid for what it points to: a robot
//! from `srm_robot_load` or `srm_robot_open` not yet freed, a NUL-terminated
//! string, or `len` readable (or writable, for the error buffer) elements. A
//! robot is used by one thread at a time.

use alloc::boxed::Box;
use alloc::string::String;
use core::ffi::{CStr, c_char};

use crate::robot::Robot;

mod load;
mod names;
#[cfg(feature = "std")]
mod open;
mod record;
mod step;

pub use load::*;
pub use names::*;
#[cfg(feature = "std")]
pub use open::*;
pub use record::*;
pub use step::*;

/// What `srm_decide` returns when a rule fired (C `srm_decision`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SrmDecision {
    /// The rule that fired.
    pub rule: i32,
    /// Its action's id.
    pub action: i32,
    /// The percept index of the track the action steers by, or -1.
    pub witness: i32,
    /// The number of action parameters.
    pub n_params: i32,
    /// The action parameters, `n_params` of them, owned by the robot.
    pub params: *const f64,
}

impl Default for SrmDecision {
    /// Nothing fired yet: every id -1, no parameters.
    fn default() -> Self {
        SrmDecision {
            rule: -1,
            action: -1,
            witness: -1,
            n_params: 0,
            params: core::ptr::null(),
        }
    }
}

/// An id as C sees it: -1 for none (or one too large for `int32_t`).
fn id_out(id: Option<usize>) -> i32 {
    id.and_then(|i| i32::try_from(i).ok()).unwrap_or(-1)
}

fn id_in(id: i32) -> Option<usize> {
    usize::try_from(id).ok()
}

/// -1 for a `None`, 0 otherwise.
fn status(done: Option<()>) -> i32 {
    if done.is_some() { 0 } else { -1 }
}

/// # Safety
/// As the module's.
unsafe fn str_in<'a>(s: *const c_char) -> Option<&'a str> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated, by the caller's contract.
    unsafe { CStr::from_ptr(s) }.to_str().ok()
}

/// # Safety
/// As the module's.
unsafe fn slice_in<'a, T>(p: *const T, len: usize) -> Option<&'a [T]> {
    if p.is_null() {
        return (len == 0).then_some(&[]);
    }
    // SAFETY: `len` readable elements at `p`, by the caller's contract.
    Some(unsafe { core::slice::from_raw_parts(p, len) })
}

/// Writes `message` into the caller's buffer, cut at a character boundary to
/// fit, NUL-terminated; nothing if the buffer is NULL or empty.
///
/// # Safety
/// As the module's.
unsafe fn write_error(buf: *mut c_char, len: usize, message: &str) {
    if buf.is_null() || len == 0 {
        return;
    }
    let mut n = message.len().min(len - 1);
    while !message.is_char_boundary(n) {
        n -= 1;
    }
    // SAFETY: `len` writable bytes at `buf`, and `n < len`.
    unsafe {
        core::ptr::copy_nonoverlapping(message.as_ptr(), buf.cast::<u8>(), n);
        *buf.add(n) = 0;
    }
}

/// A new robot for `result`, or NULL with the error in the buffer.
///
/// # Safety
/// As the module's.
unsafe fn robot_out(result: Result<Robot, String>, error: *mut c_char, len: usize) -> *mut Robot {
    match result {
        Ok(robot) => Box::into_raw(Box::new(robot)),
        Err(message) => {
            // SAFETY: the caller's buffer.
            unsafe { write_error(error, len, &message) };
            core::ptr::null_mut()
        }
    }
}

/// A count of the robot's program, by `count`; -1 for a NULL robot.
///
/// # Safety
/// As the module's.
unsafe fn count(robot: *const Robot, count: impl FnOnce(&Robot) -> usize) -> i32 {
    // SAFETY: the caller's pointer.
    id_out(unsafe { robot.as_ref() }.map(count))
}
