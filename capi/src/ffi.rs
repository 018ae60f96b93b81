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

use std::ffi::{CStr, c_char};
use std::io::Read;

use srm_runtime::{FeatureInfo, Signature};

use crate::robot::Robot;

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
            params: std::ptr::null(),
        }
    }
}

/// The largest program file `srm_robot_open` reads.
const MAX_FILE: u64 = 64 << 20;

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
    Some(unsafe { std::slice::from_raw_parts(p, len) })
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
        std::ptr::copy_nonoverlapping(message.as_ptr(), buf.cast::<u8>(), n);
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
            std::ptr::null_mut()
        }
    }
}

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

/// Looks up `name` with `find` on a valid robot and string.
///
/// # Safety
/// As the module's.
unsafe fn look_up(
    robot: *const Robot,
    name: *const c_char,
    find: impl FnOnce(&Robot, &str) -> Option<usize>,
) -> i32 {
    // SAFETY: the caller's pointers.
    let (robot, name) = unsafe { (robot.as_ref(), str_in(name)) };
    id_out(robot.zip(name).and_then(|(r, n)| find(r, n)))
}

/// The id of own sensor `name`, or -1.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_sensor(robot: *const Robot, name: *const c_char) -> i32 {
    // SAFETY: the caller's pointers.
    unsafe { look_up(robot, name, |r, n| r.program().signature().sensor(n)) }
}

/// The id of track attribute `name`, or -1.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_track_attr(robot: *const Robot, name: *const c_char) -> i32 {
    // SAFETY: the caller's pointers.
    unsafe { look_up(robot, name, |r, n| r.program().signature().track_attr(n)) }
}

/// The id of action `name`, or -1.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_action(robot: *const Robot, name: *const c_char) -> i32 {
    // SAFETY: the caller's pointers.
    unsafe { look_up(robot, name, |r, n| r.program().signature().action(n)) }
}

/// The code of value `value` of feature `id` among `features`, or -1.
///
/// # Safety
/// As the module's.
unsafe fn value_code(
    robot: *const Robot,
    features: fn(&Signature) -> &[FeatureInfo],
    id: i32,
    value: *const c_char,
) -> i32 {
    // SAFETY: the caller's pointers.
    unsafe {
        look_up(robot, value, |r, v| {
            let f = features(r.program().signature()).get(id_in(id)?)?;
            f.value(v).map(|c| c as usize)
        })
    }
}

/// The code of value `value` (`true`, or an enum value) of own sensor
/// `sensor`, to pass as its reading; -1 if it has no such value.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_sensor_value(
    robot: *const Robot,
    sensor: i32,
    value: *const c_char,
) -> i32 {
    // SAFETY: the caller's pointers.
    unsafe { value_code(robot, |s| &s.sensors, sensor, value) }
}

/// The code of value `value` of track attribute `attr`, or -1.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_track_value(
    robot: *const Robot,
    attr: i32,
    value: *const c_char,
) -> i32 {
    // SAFETY: the caller's pointers.
    unsafe { value_code(robot, |s| &s.track_attrs, attr, value) }
}

/// A count of the robot's program, by `count`; -1 for a NULL robot.
///
/// # Safety
/// As the module's.
unsafe fn count(robot: *const Robot, count: impl FnOnce(&Robot) -> usize) -> i32 {
    // SAFETY: the caller's pointer.
    id_out(unsafe { robot.as_ref() }.map(count))
}

/// The number of own sensors (a sensor id is below it).
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_n_sensors(robot: *const Robot) -> i32 {
    // SAFETY: the caller's pointer.
    unsafe { count(robot, |r| r.program().n_sensors()) }
}

/// The number of track attributes: the values `srm_push_track` takes.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_n_track_attrs(robot: *const Robot) -> i32 {
    // SAFETY: the caller's pointer.
    unsafe { count(robot, |r| r.program().n_track_attrs()) }
}

/// The number of rules.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_n_rules(robot: *const Robot) -> i32 {
    // SAFETY: the caller's pointer.
    unsafe { count(robot, |r| r.program().n_rules()) }
}

/// The number of actions of the vocabulary.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_n_actions(robot: *const Robot) -> i32 {
    // SAFETY: the caller's pointer.
    unsafe { count(robot, |r| r.program().signature().actions.len()) }
}

/// The number of parameters of action `action`, or -1.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_n_params(robot: *const Robot, action: i32) -> i32 {
    // SAFETY: the caller's pointer.
    let actions = unsafe { robot.as_ref() }.map(|r| &r.program().signature().actions);
    id_out(actions.and_then(|a| Some(a.get(id_in(action)?)?.params.len())))
}

/// The hash of the vocabulary the program was compiled against (0 for a
/// NULL robot).
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_vocab_hash(robot: *const Robot) -> u64 {
    // SAFETY: the caller's pointer.
    unsafe { robot.as_ref() }.map_or(0, |r| r.program().vocab_hash())
}

/// A name of the robot's, by `name`, as a C string; NULL if none.
///
/// # Safety
/// As the module's.
unsafe fn name_out(
    robot: *const Robot,
    name: impl FnOnce(&Robot) -> Option<&std::ffi::CString>,
) -> *const c_char {
    // SAFETY: the caller's pointer; the string lives as long as the robot.
    unsafe { robot.as_ref() }
        .and_then(name)
        .map_or(std::ptr::null(), |s| s.as_ptr())
}

/// Rule `rule`'s name, or NULL.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_rule_name(robot: *const Robot, rule: i32) -> *const c_char {
    // SAFETY: the caller's pointer.
    unsafe { name_out(robot, |r| r.rule_name(id_in(rule)?)) }
}

/// Action `action`'s name, or NULL.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_action_name(robot: *const Robot, action: i32) -> *const c_char {
    // SAFETY: the caller's pointer.
    unsafe { name_out(robot, |r| r.action_name(id_in(action)?)) }
}

/// The name of action `action`'s parameter `param`, or NULL.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_param_name(
    robot: *const Robot,
    action: i32,
    param: i32,
) -> *const c_char {
    // SAFETY: the caller's pointer.
    unsafe { name_out(robot, |r| r.param_name(id_in(action)?, id_in(param)?)) }
}

/// Sets own sensor `sensor`'s reading, in the vocabulary's units (a bool is
/// 0 or 1, an enum value its code). 0, or -1 for no such sensor.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_set_sensor(robot: *mut Robot, sensor: i32, value: f64) -> i32 {
    // SAFETY: the caller's pointer.
    let robot = unsafe { robot.as_mut() };
    status(robot.and_then(|r| r.set_sensor(id_in(sensor)?, value)))
}

/// Removes every track, for the next control step.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_clear_tracks(robot: *mut Robot) {
    // SAFETY: the caller's pointer.
    if let Some(r) = unsafe { robot.as_mut() } {
        r.clear_tracks();
    }
}

/// Appends a track: `n` values, one per track attribute by id. 0, or -1 if
/// `n` is not `srm_n_track_attrs`.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_push_track(robot: *mut Robot, values: *const f64, n: usize) -> i32 {
    // SAFETY: the caller's pointers.
    let (robot, values) = unsafe { (robot.as_mut(), slice_in(values, n)) };
    status(robot.zip(values).and_then(|(r, v)| r.push_track(v)))
}

/// Sorts the tracks by attribute `attr`, ascending and stable: by `Range`
/// puts the nearest first, which the witness rule needs. 0, or -1.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_sort_tracks_by(robot: *mut Robot, attr: i32) -> i32 {
    // SAFETY: the caller's pointer.
    let robot = unsafe { robot.as_mut() };
    status(robot.and_then(|r| r.sort_tracks_by(id_in(attr)?)))
}

/// The number of tracks pushed since the last `srm_clear_tracks`.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_n_tracks(robot: *const Robot) -> i32 {
    // SAFETY: the caller's pointer.
    unsafe { count(robot, Robot::n_tracks) }
}

/// Attribute `attr` of track `track`, in percept order (after sorting, as
/// a decision's witness indexes it); NaN for no such track or attribute.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_track(robot: *const Robot, track: i32, attr: i32) -> f64 {
    // SAFETY: the caller's pointer.
    let robot = unsafe { robot.as_ref() };
    robot
        .and_then(|r| r.track_value(id_in(track)?, id_in(attr)?))
        .unwrap_or(f64::NAN)
}

/// One decision on the percept as filled: 1 when a rule fired (written to
/// `out`), 0 when none matches (stand still), -1 for a NULL argument.
/// Allocates nothing.
///
/// # Safety
/// As the module's; `out` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_decide(robot: *mut Robot, out: *mut SrmDecision) -> i32 {
    // SAFETY: the caller's pointers.
    let (Some(robot), Some(out)) = (unsafe { robot.as_mut() }, unsafe { out.as_mut() }) else {
        return -1;
    };
    let Some(d) = robot.decide() else {
        return 0;
    };
    let params = robot.program().params(d.rule);
    *out = SrmDecision {
        rule: id_out(Some(d.rule)),
        action: id_out(Some(d.action)),
        witness: id_out(d.witness),
        n_params: id_out(Some(params.len())),
        params: params.as_ptr(),
    };
    1
}

/// Whether rule `rule` matched in the last decision (is in A(s)): 1 or 0;
/// -1 for no such rule.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_is_active(robot: *const Robot, rule: i32) -> i32 {
    // SAFETY: the caller's pointer.
    let robot = unsafe { robot.as_ref() };
    robot
        .and_then(|r| r.is_active(id_in(rule)?))
        .map_or(-1, i32::from)
}

/// The strength rule `rule` fires by, or NaN for no such rule.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_strength(robot: *const Robot, rule: i32) -> f64 {
    // SAFETY: the caller's pointer.
    let robot = unsafe { robot.as_ref() };
    robot
        .and_then(|r| r.strengths().get(id_in(rule)?).copied())
        .unwrap_or(f64::NAN)
}

/// Makes decisions fire by `n` new strengths, one per rule (a robot that
/// keeps learning); the program stays as it is. 0, or -1 if `n` is not
/// `srm_n_rules`.
///
/// # Safety
/// As the module's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_set_strengths(
    robot: *mut Robot,
    strengths: *const f64,
    n: usize,
) -> i32 {
    // SAFETY: the caller's pointers.
    let (robot, strengths) = unsafe { (robot.as_mut(), slice_in(strengths, n)) };
    status(robot.zip(strengths).and_then(|(r, s)| r.set_strengths(s)))
}
