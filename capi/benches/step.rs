//! A whole control step (set the sensors, refill the tracks, sort them by
//! range, decide) through the C functions against the same step on
//! `srm-runtime` directly: what the C interface costs; and the step with its
//! decision recorded (`srm_record`): what recording costs. Random rulebases of
//! 8 and 64 rules of the standard vocabulary, 10 tracks, each iteration on
//! the next of 1024 different percepts. `cargo bench -p srm-capi`.

#[path = "../../compiler/benches/support/rulegen.rs"]
mod rulegen;

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm::SrmDecision;
use srm::ffi::*;
use srm_compiler::check::standard_vocabulary;
use srm_runtime::{Percept, Scratch, decide};

const PERCEPTS: usize = 1024;
const TRACKS: usize = 10;

fn steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("control step");
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2));
    let vocab = standard_vocabulary();
    let range = vocab.track("Range").unwrap();
    for n in [8, 64] {
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        let program = rulegen::program(&mut rng, &vocab, n);
        let views: Vec<Percept> = (0..PERCEPTS)
            .map(|_| rulegen::robot_percept(&mut rng, &vocab, TRACKS))
            .collect();

        let mut percept = Percept::new(program.n_sensors(), program.n_track_attrs(), 64);
        let mut scratch = Scratch::new(&program);
        let mut ties = ChaCha8Rng::seed_from_u64(1);
        let mut i = 0;
        group.bench_function(BenchmarkId::new("srm-runtime", format!("{n} rules")), |b| {
            b.iter(|| {
                i = (i + 1) % PERCEPTS;
                let view = black_box(&views[i]);
                percept.sensors.copy_from_slice(&view.sensors);
                percept.clear_tracks();
                for t in 0..view.n_tracks() {
                    percept.push_track(view.track(t));
                }
                percept.sort_tracks_by(range);
                black_box(decide(&program, &percept, &mut ties, &mut scratch))
            })
        });

        let bytes = program.to_bytes();
        let mut d = SrmDecision::default();
        // SAFETY: valid slices and buffers; the robot is freed once, below.
        unsafe {
            let robot = srm_robot_load(bytes.as_ptr(), bytes.len(), 1, std::ptr::null_mut(), 0);
            assert!(!robot.is_null());
            group.bench_function(BenchmarkId::new("C interface", format!("{n} rules")), |b| {
                b.iter(|| {
                    i = (i + 1) % PERCEPTS;
                    fill(robot, black_box(&views[i]), range);
                    black_box(srm_decide(robot, &mut d))
                })
            });
            // The same step, its decision recorded as well (`srm_record`).
            let mut line = [0 as std::ffi::c_char; 4096];
            let name = BenchmarkId::new("C interface, recorded", format!("{n} rules"));
            group.bench_function(name, |b| {
                b.iter(|| {
                    i = (i + 1) % PERCEPTS;
                    fill(robot, black_box(&views[i]), range);
                    let fired = srm_decide(robot, &mut d) == 1;
                    let decision = if fired {
                        &d as *const _
                    } else {
                        std::ptr::null()
                    };
                    black_box(srm_record(
                        robot,
                        0,
                        i as u64,
                        decision,
                        line.as_mut_ptr(),
                        line.len(),
                    ))
                })
            });
            srm_robot_free(robot);
        }
    }
    group.finish();
}

/// One step's percept through the C functions: the sensors set, the
/// tracks refilled and sorted by `range`.
///
/// # Safety
/// `robot` is a live robot of the vocabulary `view` is of.
unsafe fn fill(robot: *mut srm::Robot, view: &Percept, range: usize) {
    // SAFETY: the caller's robot; the slices are the view's own.
    unsafe {
        for (s, &v) in view.sensors.iter().enumerate() {
            srm_set_sensor(robot, s as i32, v);
        }
        srm_clear_tracks(robot);
        for t in 0..view.n_tracks() {
            srm_push_track(robot, view.track(t).as_ptr(), view.stride());
        }
        srm_sort_tracks_by(robot, range as i32);
    }
}

criterion_group!(benches, steps);
criterion_main!(benches);
