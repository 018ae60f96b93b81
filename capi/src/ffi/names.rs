//! The vocabulary and the rules, by name and by id.

use core::ffi::c_char;

use srm_runtime::{FeatureInfo, Signature};

use super::{count, id_in, id_out, str_in};
use crate::robot::Robot;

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
    name: impl FnOnce(&Robot) -> Option<&alloc::ffi::CString>,
) -> *const c_char {
    // SAFETY: the caller's pointer; the string lives as long as the robot.
    unsafe { robot.as_ref() }
        .and_then(name)
        .map_or(core::ptr::null(), |s| s.as_ptr())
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
