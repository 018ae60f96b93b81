//! Loading a robot from a program file: only in the library built with the
//! standard library (the default), since a microcontroller has no files.

use std::ffi::c_char;
use std::io::Read;

use super::{robot_out, str_in};
use crate::robot::Robot;

/// The largest program file `srm_robot_open` reads.
const MAX_FILE: u64 = 64 << 20;

/// Loads the program file at `path` (as `srmc build` writes it).
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_robot_open(
    path: *const c_char,
    seed: u64,
    error: *mut c_char,
    error_len: usize,
) -> *mut Robot {
    // SAFETY: the caller's string.
    let result = match unsafe { str_in(path) } {
        Some(path) => read_file(path).and_then(|bytes| Robot::load(&bytes, seed)),
        None => Err("no path (NULL, or not UTF-8)".to_string()),
    };
    // SAFETY: the caller's buffer.
    unsafe { robot_out(result, error, error_len) }
}

fn read_file(path: &str) -> Result<Vec<u8>, String> {
    let cannot = |e: std::io::Error| format!("cannot read `{path}`: {e}");
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(cannot)?
        .take(MAX_FILE + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() as u64 > MAX_FILE {
        return Err(format!(
            "`{path}` is larger than {} MiB: not a program",
            MAX_FILE >> 20
        ));
    }
    Ok(bytes)
}
