//! One robot's rule engine behind the C interface: a loaded program, the
//! percept the controller fills each step, the engine's working memory, the
//! tie-break stream, and the names as C strings.

use alloc::ffi::CString;
use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::fmt;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_runtime::{Decision, Percept, Program, Scratch, decide};

/// Tracks a percept holds before it grows (the standard vocabulary's
/// `No_of_tracks` goes to 32).
const TRACK_CAPACITY: usize = 64;

/// A program and everything one robot needs to decide by it.
pub struct Robot {
    program: Program,
    percept: Percept,
    scratch: Scratch,
    ties: ChaCha8Rng,
    names: Names,
}

/// The program's names as NUL-terminated strings, made once at load so
/// that the C side can hold on to them until the robot is freed.
struct Names {
    rules: Vec<CString>,
    actions: Vec<CString>,
    params: Vec<Vec<CString>>,
}

impl Names {
    fn of(program: &Program) -> Result<Names, String> {
        let c = |name: &str| {
            CString::new(name).map_err(|_| format!("the program's name {name:?} holds a NUL byte"))
        };
        let sig = program.signature();
        Ok(Names {
            rules: (0..program.n_rules())
                .map(|r| c(program.rule_name(r)))
                .collect::<Result<_, _>>()?,
            actions: sig
                .actions
                .iter()
                .map(|a| c(&a.name))
                .collect::<Result<_, _>>()?,
            params: sig
                .actions
                .iter()
                .map(|a| a.params.iter().map(|p| c(p)).collect())
                .collect::<Result<_, _>>()?,
        })
    }
}

impl Robot {
    /// Loads and validates a program file's bytes (as `srmc build` writes
    /// them); ties are broken by a ChaCha8 stream seeded with `seed`.
    pub fn load(bytes: &[u8], seed: u64) -> Result<Robot, String> {
        let program = Program::from_bytes(bytes, None).map_err(|e| e.to_string())?;
        let names = Names::of(&program)?;
        Ok(Robot {
            percept: Percept::new(program.n_sensors(), program.n_track_attrs(), TRACK_CAPACITY),
            scratch: Scratch::new(&program),
            ties: ChaCha8Rng::seed_from_u64(seed),
            names,
            program,
        })
    }

    /// The program.
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// Sets own sensor `sensor`'s reading; `None` if there is no such sensor.
    pub fn set_sensor(&mut self, sensor: usize, value: f64) -> Option<()> {
        *self.percept.sensors.get_mut(sensor)? = value;
        Some(())
    }

    /// Removes every track (keeping the memory), for the next step.
    pub fn clear_tracks(&mut self) {
        self.percept.clear_tracks();
    }

    /// Appends a track, one value per track attribute; `None` if `values`
    /// has another length.
    pub fn push_track(&mut self, values: &[f64]) -> Option<()> {
        (values.len() == self.percept.stride()).then(|| self.percept.push_track(values))
    }

    /// Sorts the tracks by attribute `attr` ascending (stable); `None` if
    /// there is no such attribute.
    pub fn sort_tracks_by(&mut self, attr: usize) -> Option<()> {
        (attr < self.percept.stride()).then(|| self.percept.sort_tracks_by(attr))
    }

    /// The number of tracks pushed since they were last cleared.
    pub fn n_tracks(&self) -> usize {
        self.percept.n_tracks()
    }

    /// Attribute `attr` of track `track`, in percept order.
    pub fn track_value(&self, track: usize, attr: usize) -> Option<f64> {
        let p = &self.percept;
        (track < p.n_tracks() && attr < p.stride()).then(|| p.track(track)[attr])
    }

    /// One decision on the percept as filled; `None` when no rule matches.
    pub fn decide(&mut self) -> Option<Decision> {
        decide(
            &self.program,
            &self.percept,
            &mut self.ties,
            &mut self.scratch,
        )
    }

    /// Whether rule `rule` was in the last decision's active set A(s);
    /// `None` if there is no such rule.
    pub fn is_active(&self, rule: usize) -> Option<bool> {
        (rule < self.program.n_rules()).then(|| self.scratch.is_active(rule))
    }

    /// The strengths decisions fire by, one per rule.
    pub fn strengths(&self) -> &[f64] {
        self.scratch.strengths()
    }

    /// Makes decisions fire by `strengths`; `None` unless there is one per rule.
    pub fn set_strengths(&mut self, strengths: &[f64]) -> Option<()> {
        (strengths.len() == self.program.n_rules()).then(|| self.scratch.set_strengths(strengths))
    }

    /// The decision a caller hands back: `None` unless `rule` is a rule,
    /// `action` its action and `witness` none or one of the percept's tracks.
    pub fn decision(&self, rule: usize, action: usize, witness: Option<usize>) -> Option<Decision> {
        let fits = rule < self.program.n_rules()
            && self.program.action(rule) == action
            && witness.is_none_or(|t| t < self.percept.n_tracks());
        fits.then_some(Decision {
            rule,
            action,
            witness,
        })
    }

    /// Writes the recording line (`srm_runtime::record`) of `decision`
    /// (`None`: no rule matched) on the percept as filled, by robot `id` at
    /// `step`, without the line break.
    pub fn record(
        &self,
        out: &mut impl fmt::Write,
        id: u64,
        step: u64,
        decision: Option<&Decision>,
    ) -> fmt::Result {
        srm_runtime::record::write_line(out, &self.program, id, step, &self.percept, decision)
    }

    /// Rule `rule`'s name.
    pub fn rule_name(&self, rule: usize) -> Option<&CString> {
        self.names.rules.get(rule)
    }

    /// Action `action`'s name.
    pub fn action_name(&self, action: usize) -> Option<&CString> {
        self.names.actions.get(action)
    }

    /// The name of action `action`'s parameter `param`.
    pub fn param_name(&self, action: usize, param: usize) -> Option<&CString> {
        self.names.params.get(action)?.get(param)
    }
}
