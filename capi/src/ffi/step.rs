//! A control step: sensors, tracks, the decision, and the strengths it
//! fires by.

use super::{SrmDecision, count, id_in, id_out, slice_in, status};
use crate::robot::Robot;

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
