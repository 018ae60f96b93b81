//! The C functions called from Rust: a loaded robot names its vocabulary and
//! rules, bad pointers, ids and lengths are refused without a change, and no
//! byte string makes loading panic; the error buffer is always a
//! NUL-terminated, possibly cut, message.

use std::ffi::{CStr, CString, c_char};
use std::ptr::{null, null_mut};

use proptest::prelude::*;
use srm::ffi::*;
use srm::{Robot, SrmDecision};
use srm_compiler::check::check_source;
use srm_compiler::lower::lower;

const RULES: &str = "
RULE Approach (strength = 0.7)
IF    Stall = false AND
EXIST ( Identity = Target AND Range < 2 )
THEN  Action = ApproachTarget (Speed = 0.5)

RULE Wander (strength = 0.1)
THEN  Action = MoveStraight (Speed = 0.7)
";

fn program_bytes() -> Vec<u8> {
    let (_, checked) = check_source(RULES, &|p| Err(format!("no file {p}")));
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    lower(&checked.rules, &checked.vocab).to_bytes()
}

/// Loads `bytes`: the robot, or the error message.
fn load(bytes: &[u8], error_len: usize) -> Result<*mut Robot, String> {
    let mut error = vec![b'x' as c_char; error_len.max(1)];
    // SAFETY: valid slices.
    let robot = unsafe {
        srm_robot_load(
            bytes.as_ptr(),
            bytes.len(),
            1,
            error.as_mut_ptr(),
            error_len,
        )
    };
    if robot.is_null() {
        // SAFETY: the buffer is NUL-terminated by contract; that is tested here.
        let message = unsafe { CStr::from_ptr(error.as_ptr()) };
        return Err(message
            .to_str()
            .expect("an error message is UTF-8")
            .to_owned());
    }
    Ok(robot)
}

fn c(s: &str) -> CString {
    CString::new(s).unwrap()
}

/// # Safety
/// `s` is NULL or a NUL-terminated string.
unsafe fn text(s: *const c_char) -> Option<String> {
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_str().unwrap().to_owned())
}

#[test]
fn a_robot_names_its_vocabulary_and_decides() {
    let robot = load(&program_bytes(), 256).unwrap();
    // SAFETY: a live robot, valid strings and buffers throughout.
    unsafe {
        assert_eq!(srm_n_rules(robot), 2);
        assert_eq!(srm_n_sensors(robot), 3);
        assert_eq!(srm_n_track_attrs(robot), 4);
        assert_eq!(srm_n_actions(robot), 7);
        let stall = srm_sensor(robot, c("Stall").as_ptr());
        let identity = srm_track_attr(robot, c("Identity").as_ptr());
        let range = srm_track_attr(robot, c("Range").as_ptr());
        assert_eq!(srm_sensor_value(robot, stall, c("true").as_ptr()), 1);
        let target = srm_track_value(robot, identity, c("Target").as_ptr());
        assert_eq!(target, 1);
        let approach = srm_action(robot, c("ApproachTarget").as_ptr());
        assert_eq!(
            text(srm_action_name(robot, approach)).unwrap(),
            "ApproachTarget"
        );
        assert_eq!(srm_n_params(robot, approach), 1);
        assert_eq!(text(srm_param_name(robot, approach, 0)).unwrap(), "Speed");
        assert_eq!(text(srm_rule_name(robot, 0)).unwrap(), "Approach");
        assert_eq!(srm_strength(robot, 1), 0.1);
        assert_ne!(srm_vocab_hash(robot), 0);

        // Nothing seen: wander. A target 1 m away, behind a farther robot
        // pushed first: approach it, the nearest first after sorting.
        let mut d = SrmDecision::default();
        assert_eq!(srm_decide(robot, &mut d), 1);
        assert_eq!((d.rule, d.witness), (1, -1));
        assert_eq!(srm_is_active(robot, 0), 0);
        let mut track = [0.0; 4];
        (track[range as usize], track[identity as usize]) = (3.0, 0.0);
        assert_eq!(srm_push_track(robot, track.as_ptr(), 4), 0);
        (track[range as usize], track[identity as usize]) = (1.0, target as f64);
        assert_eq!(srm_push_track(robot, track.as_ptr(), 4), 0);
        assert_eq!(srm_sort_tracks_by(robot, range), 0);
        assert_eq!(srm_track(robot, 0, range), 1.0);
        assert_eq!(srm_decide(robot, &mut d), 1);
        assert_eq!(
            (d.rule, d.action, d.witness, d.n_params),
            (0, approach, 0, 1)
        );
        assert_eq!(std::slice::from_raw_parts(d.params, 1), [0.5]);
        assert_eq!((srm_is_active(robot, 0), srm_is_active(robot, 1)), (1, 1));

        // Stalled, the approach no longer matches; new strengths reorder.
        assert_eq!(srm_set_sensor(robot, stall, 1.0), 0);
        assert_eq!(srm_decide(robot, &mut d), 1);
        assert_eq!(d.rule, 1);
        assert_eq!(srm_set_sensor(robot, stall, 0.0), 0);
        assert_eq!(srm_set_strengths(robot, [0.1, 0.9].as_ptr(), 2), 0);
        assert_eq!(srm_decide(robot, &mut d), 1);
        assert_eq!(d.rule, 1);
        assert_eq!(srm_strength(robot, 1), 0.9);

        // Tracks cleared, nothing for the approach.
        assert_eq!(srm_n_tracks(robot), 2);
        srm_clear_tracks(robot);
        assert_eq!(srm_n_tracks(robot), 0);
        assert!(srm_track(robot, 0, range).is_nan());
        srm_robot_free(robot);
    }
}

#[test]
fn bad_pointers_ids_and_lengths_are_refused_and_change_nothing() {
    let robot = load(&program_bytes(), 256).unwrap();
    let name = c("Stall");
    // SAFETY: a live robot or NULL, valid strings and buffers throughout.
    unsafe {
        let none = null_mut::<Robot>();
        assert_eq!(srm_sensor(none, name.as_ptr()), -1);
        assert_eq!(srm_sensor(robot, null()), -1);
        assert_eq!(srm_sensor(robot, c("Stal").as_ptr()), -1);
        assert_eq!(srm_track_attr(robot, name.as_ptr()), -1);
        assert_eq!(srm_sensor_value(robot, 0, c("maybe").as_ptr()), -1);
        assert_eq!(srm_sensor_value(robot, 2, c("true").as_ptr()), -1); // an int sensor
        assert_eq!(srm_track_value(robot, -1, c("Target").as_ptr()), -1);
        assert_eq!(srm_n_rules(none), -1);
        assert_eq!(srm_n_params(robot, 7), -1);
        assert_eq!(srm_vocab_hash(none), 0);
        assert!(srm_rule_name(robot, 2).is_null());
        assert!(srm_rule_name(robot, -1).is_null());
        assert!(srm_action_name(robot, 99).is_null());
        assert!(srm_param_name(robot, 0, 0).is_null()); // ConsumeTarget has none
        assert!(srm_strength(robot, 2).is_nan());

        assert_eq!(srm_set_sensor(robot, 3, 1.0), -1);
        assert_eq!(srm_set_sensor(robot, -1, 1.0), -1);
        assert_eq!(srm_set_sensor(none, 0, 1.0), -1);
        assert_eq!(srm_push_track(robot, [1.0; 3].as_ptr(), 3), -1);
        assert_eq!(srm_push_track(robot, null(), 4), -1);
        assert_eq!(srm_sort_tracks_by(robot, 4), -1);
        assert_eq!(srm_set_strengths(robot, [1.0].as_ptr(), 1), -1);
        assert_eq!(srm_set_strengths(robot, null(), 2), -1);
        assert_eq!(srm_is_active(robot, 2), -1);
        srm_clear_tracks(none);
        assert_eq!(srm_decide(robot, null_mut()), -1);
        let mut d = SrmDecision::default();
        assert_eq!(srm_decide(none, &mut d), -1);
        // Nothing changed: no track was pushed, the strengths are the program's.
        assert_eq!(srm_decide(robot, &mut d), 1);
        assert_eq!((d.rule, d.witness), (1, -1));
        assert_eq!(srm_strength(robot, 0), 0.7);
        srm_robot_free(robot);
        srm_robot_free(none);
    }
}

#[test]
fn loading_reports_why_in_the_buffer_cut_to_fit() {
    let bytes = program_bytes();
    assert_eq!(
        load(&bytes[..bytes.len() - 1], 256).unwrap_err(),
        format!(
            "the program is truncated: the header announces {} payload bytes, the file holds {}",
            bytes.len() - 32,
            bytes.len() - 33
        )
    );
    assert_eq!(
        load(b"SRMB", 256).unwrap_err(),
        "not an srm program: the file is 4 bytes long, shorter than the 32-byte header"
    );
    assert_eq!(load(b"#!/bin/sh", 12).unwrap_err(), "not an srm ");
    assert_eq!(load(b"", 1).unwrap_err(), "");
    // No buffer at all: still NULL, nothing written.
    // SAFETY: a valid slice; NULL buffer allowed.
    assert!(unsafe { srm_robot_load(b"x".as_ptr(), 1, 0, null_mut(), 99) }.is_null());
    // SAFETY: NULL bytes of length 0 are an empty file; of length 5, refused.
    assert!(unsafe { srm_robot_load(null(), 0, 0, null_mut(), 0) }.is_null());
    assert_eq!(
        {
            let mut e = [0 as c_char; 64];
            // SAFETY: a valid buffer.
            unsafe { srm_robot_load(null(), 5, 0, e.as_mut_ptr(), 64) };
            // SAFETY: NUL-terminated by contract.
            unsafe { CStr::from_ptr(e.as_ptr()) }
                .to_str()
                .unwrap()
                .to_owned()
        },
        "no program bytes (NULL)"
    );
    let mut e = [0 as c_char; 128];
    let path = c("/no/such/rules.srmb");
    // SAFETY: valid strings and buffer.
    let robot = unsafe { srm_robot_open(path.as_ptr(), 0, e.as_mut_ptr(), e.len()) };
    assert!(robot.is_null());
    // SAFETY: NUL-terminated by contract.
    let message = unsafe { CStr::from_ptr(e.as_ptr()) }.to_str().unwrap();
    assert!(
        message.starts_with("cannot read `/no/such/rules.srmb`: "),
        "{message}"
    );
}

#[test]
fn a_message_is_cut_at_a_character_boundary() {
    let path = c("/no/such/règles/éé.srmb");
    let open = |len: usize| {
        let mut e = vec![b'x' as c_char; len.max(1)];
        // SAFETY: valid strings and buffer of `len` bytes.
        let robot = unsafe { srm_robot_open(path.as_ptr(), 0, e.as_mut_ptr(), len) };
        assert!(robot.is_null());
        // SAFETY: NUL-terminated by contract.
        let message = unsafe { CStr::from_ptr(e.as_ptr()) };
        message.to_str().expect("cut at a boundary").to_owned()
    };
    let full = open(512);
    assert!(
        full.starts_with("cannot read `/no/such/règles/éé.srmb`: "),
        "{full}"
    );
    for len in 1..full.len() + 2 {
        let cut = open(len);
        assert!(full.starts_with(&cut) && cut.len() < len, "{len}: {cut}");
        assert!(
            cut.len() + 2 >= len.min(full.len() + 1),
            "{len}: cut too short: {cut}"
        );
    }
}

#[test]
fn a_name_with_a_nul_byte_cannot_be_a_c_string() {
    use srm_runtime::{ActionInfo, Program, RuleSpec, Signature};
    let signature = Signature {
        sensors: vec![],
        track_attrs: vec![],
        actions: vec![ActionInfo {
            name: "Go".into(),
            params: vec![],
        }],
    };
    let rule = RuleSpec {
        name: "Bad\0Name".into(),
        strength: 0.5,
        action: 0,
        params: vec![],
        own: vec![],
        groups: vec![],
        witness: None,
    };
    let bytes = Program::build(1, signature, &[rule]).unwrap().to_bytes();
    assert_eq!(
        load(&bytes, 256).unwrap_err(),
        "the program's name \"Bad\\0Name\" holds a NUL byte"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Any bytes, and any valid program cut or with one byte changed, load
    /// or fail with a message; a loaded one decides.
    #[test]
    fn no_bytes_make_loading_panic(
        noise in proptest::collection::vec(any::<u8>(), 0..200),
        cut in any::<prop::sample::Index>(),
        flip in any::<prop::sample::Index>(),
        byte in any::<u8>(),
    ) {
        let good = program_bytes();
        let mut flipped = good.clone();
        flipped[flip.index(good.len())] = byte;
        for bytes in [&noise[..], &good[..cut.index(good.len())], &flipped[..]] {
            match load(bytes, 200) {
                Ok(robot) => {
                    let mut d = SrmDecision::default();
                    // SAFETY: a live robot, freed once.
                    unsafe {
                        prop_assert!(srm_decide(robot, &mut d) >= 0);
                        srm_robot_free(robot);
                    }
                }
                Err(message) => prop_assert!(!message.is_empty()),
            }
        }
    }
}

#[test]
fn a_decision_is_recorded_as_snprintf_writes_and_a_foreign_one_is_refused() {
    let robot = load(&program_bytes(), 256).unwrap();
    // SAFETY: a live robot or NULL, valid buffers of the lengths given.
    unsafe {
        let mut track = [0.0; 4];
        (track[0], track[3]) = (1.5, 1.0); // a target 1.5 m away
        assert_eq!(srm_push_track(robot, track.as_ptr(), 4), 0);
        let mut d = SrmDecision::default();
        assert_eq!(srm_decide(robot, &mut d), 1);
        let want = "{\"robot\":2,\"step\":9,\"decision\":{\"rule\":\"Approach\",\"action\":\
                    \"ApproachTarget\",\"params\":{\"Speed\":0.5},\"track\":0},\"state\":{\
                    \"Stall\":false,\"Target_in_gripper\":false,\"No_of_tracks\":0,\"tracks\":[{\
                    \"Range\":1.5,\"Bearing\":0,\"Orientation\":0,\"Identity\":\"Target\"}]}}\n";
        let record = |d: *const SrmDecision, len: usize| {
            let mut buf = vec![b'x' as c_char; len.max(1)];
            let n = srm_record(robot, 2, 9, d, buf.as_mut_ptr(), len);
            let text = (len > 0).then(|| CStr::from_ptr(buf.as_ptr()).to_str().unwrap().to_owned());
            (n, text)
        };
        assert_eq!(
            record(&d, 4096),
            (want.len() as i64, Some(want.to_string()))
        );
        // Cut to fit, NUL-terminated, the full length returned; nothing
        // written into no buffer.
        assert_eq!(
            record(&d, 11),
            (want.len() as i64, Some(want[..10].to_string()))
        );
        assert_eq!(record(&d, want.len()).1.unwrap(), want[..want.len() - 1]);
        assert_eq!(record(&d, 0), (want.len() as i64, None));
        let (n, nothing) = record(null(), 4096);
        assert!(nothing.unwrap().contains("\"decision\":null,"));
        assert!(n > 0);
        // Not this robot's: another rule's action, a track it lacks, no rule.
        for bad in [
            SrmDecision { action: 6, ..d },
            SrmDecision { witness: 1, ..d },
            SrmDecision { rule: 2, ..d },
            SrmDecision { rule: -1, ..d },
        ] {
            assert_eq!(record(&bad, 4096).0, -1, "{bad:?}");
        }
        assert_eq!(srm_record(null_mut::<Robot>(), 0, 0, &d, null_mut(), 0), -1);
        srm_robot_free(robot);
    }
}
