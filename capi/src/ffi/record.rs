//! Recording a decision, for `srmc replay` to run other rules on what the
//! robot perceived.

use core::ffi::c_char;
use core::fmt::{self, Write};

use super::{SrmDecision, id_in};
use crate::robot::Robot;

/// Writes the percept as filled and the decision `d` (NULL: no rule
/// matched) by robot `robot_id` at `step` as one recording line, `\n`
/// included, into the `len` bytes at `buf`, NUL-terminated, as `snprintf`
/// does: returns the line's length without the NUL, and the line is whole
/// only if that is less than `len` (else call again with a larger buffer).
/// -1 for a NULL robot, or a decision that is not one of this robot's rules
/// with its action and a track of the percept. Allocates nothing.
///
/// # Safety
/// As the module's; `buf` is NULL or `len` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn srm_record(
    robot: *const Robot,
    robot_id: u64,
    step: u64,
    d: *const SrmDecision,
    buf: *mut c_char,
    len: usize,
) -> i64 {
    // SAFETY: the caller's pointers.
    let Some(robot) = (unsafe { robot.as_ref() }) else {
        return -1;
    };
    // SAFETY: the caller's pointer.
    let decision = match unsafe { d.as_ref() } {
        None => None,
        Some(d) => {
            let given = (|| {
                let witness = if d.witness < 0 {
                    None
                } else {
                    Some(id_in(d.witness)?)
                };
                robot.decision(id_in(d.rule)?, id_in(d.action)?, witness)
            })();
            match given {
                Some(decision) => Some(decision),
                None => return -1,
            }
        }
    };
    let out: &mut [u8] = if buf.is_null() || len == 0 {
        &mut []
    } else {
        // SAFETY: `len` writable bytes at `buf`, by the caller's contract.
        unsafe { core::slice::from_raw_parts_mut(buf.cast::<u8>(), len) }
    };
    let mut line = Truncating { out, written: 0 };
    robot
        .record(&mut line, robot_id, step, decision.as_ref())
        .and_then(|()| line.write_char('\n'))
        .expect("a truncating writer never fails");
    let Truncating { out, written } = line;
    if let Some(last) = out.len().checked_sub(1) {
        out[written.min(last)] = 0;
    }
    i64::try_from(written).unwrap_or(i64::MAX)
}

/// A writer into a fixed buffer that keeps what fits, leaving a byte for
/// the NUL, and counts everything.
struct Truncating<'a> {
    out: &'a mut [u8],
    written: usize,
}

impl Write for Truncating<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let room = self.out.len().saturating_sub(1);
        let from = self.written.min(room);
        let n = s.len().min(room - from);
        self.out[from..from + n].copy_from_slice(&s.as_bytes()[..n]);
        self.written += s.len();
        Ok(())
    }
}
