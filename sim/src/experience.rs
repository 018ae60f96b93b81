//! The experience pool: what the robots lived through in one evaluation
//! (Evaluate, lines 20-27 of the paper's listing), for the learner.
//!
//! Every robot-step's ⟨state, active set⟩ is counted per rule (steps
//! active, times fired), in all and per robot, which is all the strength
//! update needs. The states
//! themselves go into two bounded reservoirs (uniform samples, Algorithm R):
//! one for steps where some rule matched and one, of equal size, for steps
//! where none did. Unmatched states are rare, so they are kept at a far
//! higher rate: they are what rule creation needs most. Everything is
//! allocated when the pool is made; recording a step allocates nothing.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use srm_runtime::Percept;

use crate::streams::{Purpose, stream};

/// One sampled robot-step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Record<'a> {
    pub robot: usize,
    pub t: usize,
    /// Own sensor values, by sensor id.
    pub sensors: &'a [f32],
    /// Track values, row after row, nearest first.
    pub tracks: &'a [f32],
    /// The active set A(s): bit `r` is rule `r`.
    pub active: &'a [u64],
    /// The rule that fired, if any.
    pub fired: Option<usize>,
}

impl Record<'_> {
    /// Writes the recorded state into `percept` (of the same shape).
    pub fn to_percept(&self, percept: &mut Percept) {
        for (dst, &src) in percept.sensors.iter_mut().zip(self.sensors) {
            *dst = f64::from(src);
        }
        percept.clear_tracks();
        let mut row = [0.0; 64];
        let n = percept.stride();
        for t in self.tracks.chunks(n) {
            for (dst, &src) in row.iter_mut().zip(t) {
                *dst = f64::from(src);
            }
            percept.push_track(&row[..n]);
        }
    }
}

/// A fixed-size uniform sample of records.
#[derive(Clone, Debug)]
struct Reservoir {
    capacity: usize,
    /// Records offered so far.
    offered: u64,
    len: usize,
    robot: Vec<u32>,
    t: Vec<u32>,
    /// `state_len` floats per record: sensors, then up to `max_tracks` tracks.
    states: Vec<f32>,
    n_tracks: Vec<u8>,
    active: Vec<u64>,
    fired: Vec<u32>,
}

const NO_RULE: u32 = u32::MAX;

impl Reservoir {
    fn new(capacity: usize, state_len: usize, words: usize) -> Self {
        Reservoir {
            capacity,
            offered: 0,
            len: 0,
            robot: vec![0; capacity],
            t: vec![0; capacity],
            states: vec![0.0; capacity * state_len],
            n_tracks: vec![0; capacity],
            active: vec![0; capacity * words],
            fired: vec![NO_RULE; capacity],
        }
    }

    /// The slot the next offered record goes to, if it is kept.
    fn slot(&mut self, rng: &mut ChaCha8Rng) -> Option<usize> {
        self.offered += 1;
        if self.len < self.capacity {
            self.len += 1;
            return Some(self.len - 1);
        }
        let j = rng.random_range(0..self.offered);
        (j < self.capacity as u64).then_some(j as usize)
    }
}

/// Per-rule counts and sampled states of one or more episodes.
#[derive(Clone, Debug)]
pub struct ExperiencePool {
    n_sensors: usize,
    n_attrs: usize,
    max_tracks: usize,
    words: usize,
    /// Robot-steps in which each rule was in the active set.
    pub active_steps: Vec<u64>,
    /// Robot-steps in which each rule fired.
    pub fired: Vec<u64>,
    /// The same two counts per robot, robot after robot.
    robot_active: Vec<u64>,
    robot_fired: Vec<u64>,
    /// Robot-steps recorded.
    pub steps: u64,
    /// Robot-steps in which no rule matched.
    pub unmatched_steps: u64,
    matched: Reservoir,
    unmatched: Reservoir,
    rng: ChaCha8Rng,
}

impl ExperiencePool {
    /// A pool for a program of `n_rules` rules run by `robots` robots over
    /// percepts of `n_sensors` sensors and tracks of `n_attrs` attributes
    /// (at most `max_tracks` tracks are kept per state), sampling up to
    /// `capacity` states of each kind (matched, unmatched).
    pub fn new(
        n_rules: usize,
        robots: usize,
        n_sensors: usize,
        n_attrs: usize,
        max_tracks: usize,
        capacity: usize,
    ) -> Self {
        let words = n_rules.div_ceil(64).max(1);
        let state_len = n_sensors + max_tracks * n_attrs;
        ExperiencePool {
            n_sensors,
            n_attrs,
            max_tracks: max_tracks.min(u8::MAX as usize),
            words,
            active_steps: vec![0; n_rules],
            fired: vec![0; n_rules],
            robot_active: vec![0; n_rules * robots],
            robot_fired: vec![0; n_rules * robots],
            steps: 0,
            unmatched_steps: 0,
            matched: Reservoir::new(capacity, state_len, words),
            unmatched: Reservoir::new(capacity, state_len, words),
            rng: stream(0, 0, 0, Purpose::Experience),
        }
    }

    /// Empties the pool for episode `episode` of seed `seed`, keeping its
    /// memory.
    pub fn clear(&mut self, seed: u64, episode: u64) {
        self.active_steps.fill(0);
        self.fired.fill(0);
        self.robot_active.fill(0);
        self.robot_fired.fill(0);
        self.steps = 0;
        self.unmatched_steps = 0;
        for r in [&mut self.matched, &mut self.unmatched] {
            r.offered = 0;
            r.len = 0;
        }
        self.rng = stream(seed, episode, 0, Purpose::Experience);
    }

    /// Robot-steps of robot `robot` in which each rule was active (empty
    /// for a robot beyond those the pool was made for).
    pub fn robot_active(&self, robot: usize) -> &[u64] {
        self.of_robot(&self.robot_active, robot)
    }

    /// Robot-steps of robot `robot` in which each rule fired.
    pub fn robot_fired(&self, robot: usize) -> &[u64] {
        self.of_robot(&self.robot_fired, robot)
    }

    fn of_robot<'a>(&self, counts: &'a [u64], robot: usize) -> &'a [u64] {
        let n = self.active_steps.len();
        counts.get(robot * n..(robot + 1) * n).unwrap_or(&[])
    }

    /// Records one robot-step: its percept, active set and fired rule.
    pub fn record(
        &mut self,
        robot: usize,
        t: usize,
        percept: &Percept,
        active: &[u64],
        fired: Option<usize>,
    ) {
        self.steps += 1;
        let n = self.active_steps.len();
        let mine = robot * n..(robot + 1) * n;
        let mut any = false;
        for (w, &word) in active.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let r = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                if let Some(c) = self.active_steps.get_mut(r) {
                    *c += 1;
                    any = true;
                    if let Some(c) = self.robot_active.get_mut(mine.clone()) {
                        c[r] += 1;
                    }
                }
            }
        }
        if let Some(r) = fired.filter(|&r| r < n) {
            self.fired[r] += 1;
            if let Some(c) = self.robot_fired.get_mut(mine) {
                c[r] += 1;
            }
        }
        if !any {
            self.unmatched_steps += 1;
        }
        let res = if any {
            &mut self.matched
        } else {
            &mut self.unmatched
        };
        let Some(slot) = res.slot(&mut self.rng) else {
            return;
        };
        let state_len = self.n_sensors + self.max_tracks * self.n_attrs;
        let state = &mut res.states[slot * state_len..(slot + 1) * state_len];
        for (dst, &src) in state.iter_mut().zip(&percept.sensors) {
            *dst = src as f32;
        }
        let n = percept.n_tracks().min(self.max_tracks);
        let values = &percept.track_values()[..n * self.n_attrs];
        for (dst, &src) in state[self.n_sensors..].iter_mut().zip(values) {
            *dst = src as f32;
        }
        res.n_tracks[slot] = n as u8;
        let words = self.words;
        let dst = &mut res.active[slot * words..(slot + 1) * words];
        dst.fill(0);
        for (d, &s) in dst.iter_mut().zip(active) {
            *d = s;
        }
        res.robot[slot] = robot as u32;
        res.t[slot] = t as u32;
        res.fired[slot] = fired.map_or(NO_RULE, |r| r as u32);
    }

    fn records<'a>(&'a self, res: &'a Reservoir) -> impl Iterator<Item = Record<'a>> + 'a {
        let state_len = self.n_sensors + self.max_tracks * self.n_attrs;
        (0..res.len).map(move |k| {
            let state = &res.states[k * state_len..(k + 1) * state_len];
            Record {
                robot: res.robot[k] as usize,
                t: res.t[k] as usize,
                sensors: &state[..self.n_sensors],
                tracks: &state
                    [self.n_sensors..self.n_sensors + res.n_tracks[k] as usize * self.n_attrs],
                active: &res.active[k * self.words..(k + 1) * self.words],
                fired: (res.fired[k] != NO_RULE).then_some(res.fired[k] as usize),
            }
        })
    }

    /// The sampled states in which some rule matched.
    pub fn matched(&self) -> impl Iterator<Item = Record<'_>> + '_ {
        self.records(&self.matched)
    }

    /// The sampled states in which no rule matched.
    pub fn unmatched(&self) -> impl Iterator<Item = Record<'_>> + '_ {
        self.records(&self.unmatched)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn percept(stall: f64, ranges: &[f64]) -> Percept {
        let mut p = Percept::new(3, 4, 4);
        p.sensors = vec![stall, 0.0, ranges.len() as f64];
        for &r in ranges {
            p.push_track(&[r, 10.0, -20.0, 2.0]);
        }
        p
    }

    #[test]
    fn counts_every_step_and_samples_both_kinds_within_capacity() {
        let mut pool = ExperiencePool::new(70, 2, 3, 4, 2, 8);
        let mut active = [0u64; 2];
        active[0] = 0b101;
        active[1] = 1 << 5; // rule 69
        for t in 0..100 {
            pool.record(t % 3, t, &percept(0.0, &[0.5]), &active, Some(2));
        }
        for t in 0..5 {
            pool.record(1, t, &percept(1.0, &[0.25, 1.5, 3.0]), &[0, 0], None);
        }
        assert_eq!((pool.steps, pool.unmatched_steps), (105, 5));
        assert_eq!(
            (
                pool.active_steps[0],
                pool.active_steps[1],
                pool.active_steps[2],
                pool.active_steps[69]
            ),
            (100, 0, 100, 100)
        );
        assert_eq!(pool.fired[2], 100);
        // Per robot: robot 0 had t = 0, 3, ..., 99; robot 2 is beyond the
        // pool's two, counted in all only.
        assert_eq!(pool.robot_active(0)[..3], [34, 0, 34]);
        assert_eq!((pool.robot_active(1)[69], pool.robot_fired(1)[2]), (33, 33));
        assert_eq!(pool.robot_fired(0)[2], 34);
        assert!(pool.robot_active(2).is_empty() && pool.robot_fired(2).is_empty());
        assert_eq!(pool.matched().count(), 8);
        let unmatched: Vec<_> = pool.unmatched().collect();
        assert_eq!(
            unmatched.len(),
            5,
            "all 5 unmatched steps kept, while 8 of 100 matched ones are"
        );
        let r = unmatched[4];
        assert_eq!((r.robot, r.t, r.fired), (1, 4, None));
        assert_eq!(r.sensors, &[1.0, 0.0, 3.0]);
        assert_eq!(
            r.tracks,
            &[0.25, 10.0, -20.0, 2.0, 1.5, 10.0, -20.0, 2.0],
            "at most 2 tracks kept"
        );
        let mut p = Percept::new(3, 4, 4);
        r.to_percept(&mut p);
        assert_eq!(p.n_tracks(), 2);
        assert_eq!(p.track(1), &[1.5, 10.0, -20.0, 2.0]);
        assert!(
            pool.matched()
                .all(|r| r.active == [0b101, 1 << 5] && r.fired == Some(2))
        );
        pool.clear(1, 1);
        assert_eq!(
            (pool.steps, pool.matched().count(), pool.active_steps[0]),
            (0, 0, 0)
        );
        assert_eq!(pool.robot_active(0)[0] + pool.robot_fired(1)[2], 0);
    }

    #[test]
    fn sampling_is_seeded() {
        let run = |seed| {
            let mut pool = ExperiencePool::new(1, 1, 3, 4, 2, 4);
            pool.clear(seed, 0);
            for t in 0..200 {
                pool.record(0, t, &percept(0.0, &[]), &[1], Some(0));
            }
            pool.matched().map(|r| r.t).collect::<Vec<_>>()
        };
        assert_eq!(run(3), run(3));
        assert_ne!(run(3), run(4));
    }
}
