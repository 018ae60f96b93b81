//! A control step through the C interface allocates nothing: setting the
//! sensors, refilling up to 64 tracks, sorting them, deciding, recording
//! the decision, and new strengths.

#[path = "../../tests/support/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations;
use srm::SrmDecision;
use srm::ffi::*;
use srm_compiler::check::check_source;
use srm_compiler::lower::lower;

#[test]
fn a_control_step_allocates_nothing() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../stdlib/apriori.srm"
    ))
    .unwrap();
    let (_, checked) = check_source(&text, &|p| Err(format!("no file {p}")));
    let bytes = lower(&checked.rules, &checked.vocab).to_bytes();
    let mut d = SrmDecision::default();
    // SAFETY: valid slices and buffers; the robot is freed once, at the end.
    unsafe {
        let robot = srm_robot_load(bytes.as_ptr(), bytes.len(), 1, std::ptr::null_mut(), 0);
        assert!(!robot.is_null());
        let strengths = [0.5; 8];
        let mut fired = 0;
        let (mut line, mut recorded) = ([0 as std::ffi::c_char; 8192], 0);
        let n = allocations(|| {
            for step in 0..200 {
                srm_set_sensor(robot, 0, (step % 7 == 0) as i32 as f64);
                srm_set_sensor(robot, 2, (step % 65) as f64);
                srm_clear_tracks(robot);
                for t in 0..step % 65 {
                    let track = [
                        4.0 - t as f64 * 0.06,
                        (t * 7 % 180) as f64 - 90.0,
                        0.0,
                        (t % 4) as f64,
                    ];
                    srm_push_track(robot, track.as_ptr(), 4);
                }
                srm_sort_tracks_by(robot, 0);
                if step == 100 {
                    srm_set_strengths(robot, strengths.as_ptr(), strengths.len());
                }
                fired += srm_decide(robot, &mut d);
                let n = srm_record(robot, 0, step, &d, line.as_mut_ptr(), line.len());
                recorded += usize::from(n > 0 && (n as usize) < line.len());
            }
        });
        assert_eq!(n, 0, "allocations in 200 control steps");
        assert_eq!(fired, 200);
        assert_eq!(recorded, 200);
        srm_robot_free(robot);
    }
}
