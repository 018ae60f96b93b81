//! The CPU time of the calling thread, for measuring on a loaded machine:
//! wall time counts the time other processes hold the core, this does not.
//! Linux only (`/proc/thread-self/schedstat`); the kernel updates it at
//! scheduler ticks (a few milliseconds), so time runs of a second or more.
//! Shared by `examples/decide_probe.rs` and the compiler's engine benchmark.

#![allow(dead_code)] // each user takes a part

/// The nanoseconds this thread has run on a CPU.
pub fn thread_cpu_ns() -> u64 {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat")
        .expect("Linux with schedstat: /proc/thread-self/schedstat");
    stat.split_whitespace()
        .next()
        .and_then(|t| t.parse().ok())
        .expect("schedstat starts with the run time in ns")
}

/// The CPU nanoseconds per call of `f`, calling it in batches until at
/// least `seconds` of CPU time have passed.
pub fn cpu_ns_per_call(seconds: f64, mut f: impl FnMut()) -> f64 {
    let start = thread_cpu_ns();
    let budget = (seconds * 1e9) as u64;
    let mut calls = 0u64;
    let mut batch = 1u64;
    loop {
        for _ in 0..batch {
            f();
        }
        calls += batch;
        let spent = thread_cpu_ns() - start;
        if spent >= budget {
            return spent as f64 / calls as f64;
        }
        batch = batch.saturating_mul(2);
    }
}
