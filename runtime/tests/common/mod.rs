//! Helpers shared by the runtime's tests and benchmarks: a Pioneer-like
//! signature, test constructors, random rules and percepts, and a naive
//! evaluator of rule specs to check the engine against.

#![allow(dead_code)] // each test binary uses a different part

use rand::Rng;
use srm_runtime::{
    ActionInfo, FeatureInfo, GroupSpec, Percept, RuleSpec, Set, Signature, TestSpec,
};

/// Stall, Target_in_gripper: bool; No_of_tracks: int [0, 32].
/// Tracks: Range [0, 4], Bearing [-90, 90], Orientation [-180, 180], Identity enum of 4.
pub fn signature() -> Signature {
    let num = |n: &str| FeatureInfo {
        name: n.into(),
        values: vec![],
    };
    let boolean = |n: &str| FeatureInfo {
        name: n.into(),
        values: vec!["false".into(), "true".into()],
    };
    let action = |n: &str, ps: &[&str]| ActionInfo {
        name: n.into(),
        params: ps.iter().map(|p| p.to_string()).collect(),
    };
    Signature {
        sensors: vec![
            boolean("Stall"),
            boolean("Target_in_gripper"),
            num("No_of_tracks"),
        ],
        track_attrs: vec![
            num("Range"),
            num("Bearing"),
            num("Orientation"),
            FeatureInfo {
                name: "Identity".into(),
                values: ["Robot", "Target", "Obstacle", "Opening"]
                    .map(String::from)
                    .to_vec(),
            },
        ],
        actions: vec![
            action("ConsumeTarget", &[]),
            action("ApproachTarget", &["Speed"]),
            action("TurnLeft", &["Speed", "Turn_rate"]),
        ],
    }
}

/// The declared range of each number feature (sensors, then tracks).
pub const SENSOR_RANGES: [(f64, f64); 3] = [(0.0, 1.0), (0.0, 1.0), (0.0, 32.0)];
pub const TRACK_RANGES: [(f64, f64); 4] = [(0.0, 4.0), (-90.0, 90.0), (-180.0, 180.0), (0.0, 3.0)];

pub fn lt(hi: f64) -> Set {
    Set::Range {
        lo: f64::NEG_INFINITY,
        lo_closed: false,
        hi,
        hi_closed: false,
    }
}
pub fn gt(lo: f64) -> Set {
    Set::Range {
        lo,
        lo_closed: false,
        hi: f64::INFINITY,
        hi_closed: false,
    }
}
pub fn closed(lo: f64, hi: f64) -> Set {
    Set::Range {
        lo,
        lo_closed: true,
        hi,
        hi_closed: true,
    }
}
pub fn test(feature: usize, set: Set) -> TestSpec {
    TestSpec { feature, set }
}
pub fn exist(tests: Vec<TestSpec>) -> GroupSpec {
    GroupSpec {
        negated: false,
        tests,
    }
}
pub fn not_exist(tests: Vec<TestSpec>) -> GroupSpec {
    GroupSpec {
        negated: true,
        tests,
    }
}

/// A rule firing `TurnLeft (0, 30)`; its witness is its first `EXIST`.
pub fn rule(name: &str, strength: f64, own: Vec<TestSpec>, groups: Vec<GroupSpec>) -> RuleSpec {
    let witness = groups.iter().position(|g| !g.negated);
    RuleSpec {
        name: name.into(),
        strength,
        action: 2,
        params: vec![0.0, 30.0],
        own,
        groups,
        witness,
    }
}

pub fn contains(set: &Set, v: f64) -> bool {
    match *set {
        Set::Range {
            lo,
            lo_closed,
            hi,
            hi_closed,
        } => (v > lo || (lo_closed && v == lo)) && (v < hi || (hi_closed && v == hi)),
        Set::Members(m) => (0.0..64.0).contains(&v) && v.fract() == 0.0 && m & (1 << v as u32) != 0,
    }
}

fn conj_holds(tests: &[TestSpec], values: &[f64]) -> bool {
    tests.iter().all(|t| contains(&t.set, values[t.feature]))
}

/// Whether `rule` holds in `percept`, straight from its specs.
pub fn naive_holds(rule: &RuleSpec, percept: &Percept) -> bool {
    conj_holds(&rule.own, &percept.sensors)
        && rule.groups.iter().all(|g| {
            (0..percept.n_tracks()).any(|t| conj_holds(&g.tests, percept.track(t))) != g.negated
        })
}

/// The naive witness: the first track satisfying the witness group.
pub fn naive_witness(rule: &RuleSpec, percept: &Percept) -> Option<usize> {
    let g = &rule.groups[rule.witness?];
    (0..percept.n_tracks()).find(|&t| conj_holds(&g.tests, percept.track(t)))
}

/// A value of a feature with declared range `(lo, hi)`: often an edge, or
/// a multiple of 1/4 (as the random tests' end points are), else anything
/// inside.
pub fn value<R: Rng>(rng: &mut R, (lo, hi): (f64, f64), integer: bool) -> f64 {
    match rng.random_range(0..10) {
        0 => lo,
        1 => hi,
        _ if integer => rng.random_range(lo as i64..=hi as i64) as f64,
        2..=5 => (rng.random_range(lo..=hi) * 4.0).round() / 4.0,
        _ => rng.random_range(lo..=hi),
    }
}

/// A random set for a feature with declared `range`, or `n_values` values.
fn random_set<R: Rng>(rng: &mut R, range: (f64, f64), n_values: usize) -> Set {
    if n_values > 0 {
        let m = rng.random_range(1..(1u64 << n_values));
        return Set::Members(m);
    }
    let (lo, hi) = range;
    let mut x = || (rng.random_range(lo..=hi) * 4.0).round() / 4.0;
    let (a, b) = (x(), x());
    let (a, b) = (a.min(b), a.max(b));
    match rng.random_range(0..5) {
        0 => lt(b),
        1 => gt(a),
        2 => closed(a, b),
        3 => Set::Range {
            lo: f64::NEG_INFINITY,
            lo_closed: false,
            hi: b,
            hi_closed: true,
        },
        _ => Set::Range {
            lo: a,
            lo_closed: true,
            hi: f64::INFINITY,
            hi_closed: false,
        },
    }
}

/// A random rule in the shape of the paper's: up to two own tests, up to two
/// track groups of one to three tests (Identity first, most often).
pub fn random_rule<R: Rng>(rng: &mut R, name: String) -> RuleSpec {
    let sensor_values = [2, 2, 0];
    let mut own = Vec::new();
    for f in 0..3 {
        if rng.random_bool(0.35) {
            own.push(test(f, random_set(rng, SENSOR_RANGES[f], sensor_values[f])));
        }
    }
    let mut groups = Vec::new();
    for _ in 0..rng.random_range(0..=2) {
        let mut tests = Vec::new();
        for a in [3, 0, 1, 2] {
            let p = if a == 3 { 0.8 } else { 0.45 };
            if rng.random_bool(p) {
                tests.push(test(
                    a,
                    random_set(rng, TRACK_RANGES[a], if a == 3 { 4 } else { 0 }),
                ));
            }
        }
        tests.sort_by_key(|t| t.feature);
        groups.push(GroupSpec {
            negated: rng.random_bool(0.2),
            tests,
        });
    }
    let strength = f64::from(rng.random_range(1..=8u8)) / 8.0;
    let mut r = rule(&name, strength, own, groups);
    if r.witness.is_none() {
        (r.action, r.params) = (0, vec![]);
    }
    r
}

/// A random percept with `n_tracks` tracks, nearest first.
pub fn random_percept<R: Rng>(rng: &mut R, n_tracks: usize) -> Percept {
    let mut p = Percept::new(3, 4, n_tracks);
    for (f, s) in p.sensors.iter_mut().enumerate() {
        *s = value(rng, SENSOR_RANGES[f], true);
    }
    for _ in 0..n_tracks {
        let row: Vec<f64> = (0..4)
            .map(|a| value(rng, TRACK_RANGES[a], a == 3))
            .collect();
        p.push_track(&row);
    }
    p.sort_tracks_by(0);
    p
}
