//! The rules' decisions on recordings, line after line: how often each
//! rule fires and matches, how many lines are decided as recorded, and
//! the pairs of decisions that differ, each with its first line.

use std::collections::BTreeMap;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::vocab::Vocabulary;
use srm_learn::assess::Usage;
use srm_runtime::{Decision, Percept, Program, Scratch, decide};

use super::alike::Judge;
use crate::recording::{Fired, Line, Logged};

/// The decisions so far.
pub struct Tally<'p> {
    pub judge: Judge<'p>,
    scratch: Scratch,
    rng: ChaCha8Rng,
    pub usage: Usage,
    /// Lines that say what the robot did, and of those the ones decided so.
    pub recorded: u64,
    pub same: u64,
    /// Per (recorded, replayed) pair of decisions that differ, as the
    /// report names them: how often, and the first line.
    differ: BTreeMap<(String, String), Difference>,
    /// Per recording (by index), per robot, its first and last step.
    pub robots: Vec<BTreeMap<u64, (u64, u64)>>,
}

/// A pair of decisions that differ: on how many lines, and the first.
pub struct Difference {
    pub lines: u64,
    /// The recording (by index) and line of the first.
    pub file: usize,
    pub line: usize,
    pub robot: Option<u64>,
    pub step: Option<u64>,
    pub percept: Percept,
    /// What the robot did there (`None`: nothing matched).
    pub recorded: Option<Fired>,
    /// What the rules would have done there.
    pub replayed: Option<Decision>,
    /// Whether the two differ in the track steered by alone.
    pub by_track: bool,
}

impl<'p> Tally<'p> {
    /// An empty tally of `program`'s decisions, whose ties are drawn from a
    /// stream seeded with `seed`.
    pub fn new(program: &'p Program, vocab: &'p Vocabulary, seed: u64) -> Self {
        Tally {
            judge: Judge { program, vocab },
            scratch: Scratch::new(program),
            rng: ChaCha8Rng::seed_from_u64(seed),
            usage: Usage {
                fired: vec![0; program.n_rules()],
                active: vec![0; program.n_rules()],
            },
            recorded: 0,
            same: 0,
            differ: BTreeMap::new(),
            robots: Vec::new(),
        }
    }

    /// Decides `line` of recording `file` (indexes from 0, in order) and
    /// counts the decision: the decision, and whether it is as recorded
    /// (`None`: the line does not say what the robot did).
    pub fn line(&mut self, file: usize, line: &Line) -> (Option<Decision>, Option<bool>) {
        let (program, percept) = (self.judge.program, &line.percept);
        let decision = decide(program, percept, &mut self.rng, &mut self.scratch);
        for r in self.scratch.active_rules() {
            self.usage.active[r] += 1;
        }
        if let Some(d) = &decision {
            self.usage.fired[d.rule] += 1;
        }
        if self.robots.len() <= file {
            self.robots.resize_with(file + 1, BTreeMap::new);
        }
        if let (Some(robot), Some(step)) = (line.robot, line.step) {
            let (lo, hi) = self.robots[file].entry(robot).or_insert((step, step));
            (*lo, *hi) = ((*lo).min(step), (*hi).max(step));
        }
        let Some(logged) = &line.decision else {
            return (decision, None);
        };
        self.recorded += 1;
        if self
            .judge
            .could_decide(&self.scratch, decision.as_ref(), logged, percept)
        {
            self.same += 1;
            return (decision, Some(true));
        }
        let by_track = self.judge.same_call(logged, decision.as_ref());
        let mut would = self.judge.decision_text(decision.as_ref(), false);
        if by_track {
            would.push_str(", by another track");
        }
        let key = (self.judge.logged_text(logged, false), would);
        self.differ
            .entry(key)
            .or_insert_with(|| Difference {
                lines: 0,
                file,
                line: line.number,
                robot: line.robot,
                step: line.step,
                percept: line.percept.clone(),
                recorded: match logged {
                    Logged::Nothing => None,
                    Logged::Fired(f) => Some(f.clone()),
                },
                replayed: decision,
                by_track,
            })
            .lines += 1;
        (decision, Some(false))
    }

    /// The pairs of decisions that differ, named as the report names them,
    /// most lines first (ties by the first line).
    pub fn differences(&self) -> Vec<(&(String, String), &Difference)> {
        let mut rows: Vec<_> = self.differ.iter().collect();
        rows.sort_by_key(|(_, d)| (std::cmp::Reverse(d.lines), d.file, d.line));
        rows
    }
}
