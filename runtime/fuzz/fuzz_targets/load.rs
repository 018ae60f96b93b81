//! Any bytes: `Program::from_bytes` returns an error or a program, never
//! panics; a program that loads runs a decision without panicking. The
//! header's length and checksum are rewritten to fit the input half of the
//! time, so the fuzzer reaches the payload validation too.

#![no_main]

use libfuzzer_sys::fuzz_target;
use rand::SeedableRng;
use rand::rngs::SmallRng;
use srm_runtime::program::HEADER_LEN;
use srm_runtime::{Percept, Program, Scratch, decide, hash};

fuzz_target!(|data: &[u8]| {
    let mut bytes = data.to_vec();
    if bytes.len() > HEADER_LEN && bytes[0] & 1 == 1 {
        let len = (bytes.len() - HEADER_LEN) as u64;
        let sum = hash(&bytes[HEADER_LEN..]);
        bytes[16..24].copy_from_slice(&len.to_le_bytes());
        bytes[24..32].copy_from_slice(&sum.to_le_bytes());
    }
    let Ok(program) = Program::from_bytes(&bytes, None) else { return };
    let mut percept = Percept::new(program.n_sensors(), program.n_track_attrs(), 2);
    for (i, s) in percept.sensors.iter_mut().enumerate() {
        *s = f64::from(data.get(i).copied().unwrap_or(0)) / 8.0;
    }
    let row: Vec<f64> = (0..program.n_track_attrs()).map(|a| a as f64 - 1.0).collect();
    percept.push_track(&row);
    percept.push_track(&row);
    let mut scratch = Scratch::new(&program);
    let mut rng = SmallRng::seed_from_u64(0);
    let _ = decide(&program, &percept, &mut rng, &mut scratch);
});
