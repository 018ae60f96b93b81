//! `srmc sim --decisions FILE.csv`: every decision of an episode, a row per
//! robot and step, so that an evolved rulebase's behaviour can be read rule
//! by rule: where each robot stood, how many rules were active, which fired
//! with what action, and the track it steered by. `srmc sim --record
//! FILE.jsonl`: every decision with the percept it was made on, as a
//! recording (`srm_runtime::record`) that `srmc replay` reads.

use std::io::Write as _;

use rand_chacha::ChaCha8Rng;
use srm_runtime::{Decision, Percept, Program};
use srm_sim::{Command, Controller, RuleController, TRACK_ATTRS, World};

use crate::fsutil::AtomicFile;

/// The columns of the file.
pub const HEADER: &str =
    "step,robot,x,y,heading,active,rule,action,params,witness,witness_range,witness_bearing";

/// One decision.
struct Row {
    step: usize,
    robot: usize,
    /// Whether the robot runs the mixed-in rules.
    other: bool,
    active: usize,
    decision: Option<Decision>,
    /// The witness track's range and bearing.
    witness_at: Option<(f64, f64)>,
}

/// A [`Controller`] that runs a [`RuleController`] (and, for a mixed team,
/// another for the robots mixed in) and keeps a row of each of its
/// decisions, or records each, or both.
pub struct DecisionLog<'c, 'p> {
    controller: &'c mut RuleController<'p>,
    /// The mixed-in robots' controller, and which robots they are.
    others: Option<(&'c mut RuleController<'p>, &'c [bool])>,
    /// Whether rows are kept.
    keep_rows: bool,
    rows: Vec<Row>,
    recorder: Option<Recorder>,
}

/// Where the decisions are recorded, the line being written, and the first
/// error writing it (the episode goes on; the file is then not kept).
struct Recorder {
    file: AtomicFile,
    line: String,
    error: Option<std::io::Error>,
}

impl<'c, 'p> DecisionLog<'c, 'p> {
    /// A log of `controller`'s decisions, keeping rows if `capacity` is
    /// `Some`, room made for that many.
    pub fn new(controller: &'c mut RuleController<'p>, capacity: Option<usize>) -> Self {
        DecisionLog {
            controller,
            others: None,
            keep_rows: capacity.is_some(),
            rows: Vec::with_capacity(capacity.unwrap_or(0)),
            recorder: None,
        }
    }

    /// Asks `others` for the robots `is_other` marks (`srm_sim::mixed`).
    pub fn mixed(mut self, others: &'c mut RuleController<'p>, is_other: &'c [bool]) -> Self {
        self.others = Some((others, is_other));
        self
    }

    /// Whether robot `robot` runs the mixed-in rules.
    fn is_other(&self, robot: usize) -> bool {
        (self.others.as_ref()).is_some_and(|(_, marks)| marks.get(robot) == Some(&true))
    }

    /// The controller of robot `robot`.
    fn of_robot(&mut self, robot: usize) -> &mut RuleController<'p> {
        let other = self.is_other(robot);
        match &mut self.others {
            Some((others, _)) if other => others,
            _ => self.controller,
        }
    }

    /// The program of the team's robots, or of the mixed-in ones.
    fn program(&self, other: bool) -> &'p Program {
        match &self.others {
            Some((others, _)) if other => others.program(),
            _ => self.controller.program(),
        }
    }

    /// Every rule's name, the team's first, then the mixed-in robots',
    /// marked so: what [`DecisionLog::fired`] indexes.
    pub fn rule_names(&self) -> Vec<String> {
        let names = |p: &Program, mark: &str| -> Vec<String> {
            (0..p.n_rules())
                .map(|r| format!("{}{mark}", p.rule_name(r)))
                .collect()
        };
        let mut all = names(self.controller.program(), "");
        if self.others.is_some() {
            all.extend(names(self.program(true), " (mixed in)"));
        }
        all
    }

    /// Per robot (of `robots`), per step from 0: the rule that fired, as
    /// [`DecisionLog::rule_names`] indexes them.
    pub fn fired(&self, robots: usize) -> Vec<Vec<Option<usize>>> {
        let team = self.controller.program().n_rules();
        self.by_robot(robots, |r| {
            let offset = if r.other { team } else { 0 };
            r.decision.map(|d| d.rule + offset)
        })
    }

    /// Per robot (of `robots`), per step from 0: the witness track's range
    /// and bearing.
    pub fn witnesses(&self, robots: usize) -> Vec<Vec<Option<(f64, f64)>>> {
        self.by_robot(robots, |r| r.witness_at)
    }

    /// Records every decision, as a line of `file`, besides.
    pub fn recording(mut self, file: AtomicFile) -> Self {
        self.recorder = Some(Recorder {
            file,
            line: String::new(),
            error: None,
        });
        self
    }

    /// Puts the recording in place, if there is one: the first error
    /// writing it, if any.
    pub fn finish_recording(&mut self) -> std::io::Result<()> {
        match self.recorder.take() {
            None => Ok(()),
            Some(Recorder { error: Some(e), .. }) => Err(e),
            Some(r) => r.file.commit(),
        }
    }

    /// The log as CSV, [`HEADER`] first: positions in metres and headings in
    /// degrees from `world`'s trace (the pose at the start of the step), rule
    /// and action names from the robot's program; empty fields where no rule
    /// fired or the rule has no witness.
    pub fn csv(&self, world: &World) -> String {
        let paths: Vec<Vec<srm_sim::Pose>> = (0..world.robots().len())
            .map(|i| world.trajectory(i).collect())
            .collect();
        let mut out = format!("{HEADER}\n");
        for r in &self.rows {
            let program = self.program(r.other);
            let actions = &program.signature().actions;
            let pose = paths[r.robot][r.step];
            out.push_str(&format!(
                "{},{},{:.3},{:.3},{:.1},{},",
                r.step,
                r.robot,
                pose.position.x,
                pose.position.y,
                pose.heading.to_degrees(),
                r.active
            ));
            if let Some(d) = r.decision {
                let action = &actions[d.action];
                let params: Vec<String> = action
                    .params
                    .iter()
                    .zip(program.params(d.rule))
                    .map(|(name, v)| format!("{name}={v}"))
                    .collect();
                out.push_str(&format!(
                    "{},{},{},",
                    program.rule_name(d.rule),
                    action.name,
                    params.join(" ")
                ));
            } else {
                out.push_str(",,,");
            }
            match (r.decision.and_then(|d| d.witness), r.witness_at) {
                (Some(w), Some((range, bearing))) => {
                    out.push_str(&format!("{w},{range:.3},{bearing:.1}\n"));
                }
                _ => out.push_str(",,\n"),
            }
        }
        out
    }
}

impl DecisionLog<'_, '_> {
    /// Per robot (of `robots`), per step from 0: what `of` makes of its row
    /// there.
    fn by_robot<T: Clone + Default>(&self, robots: usize, of: impl Fn(&Row) -> T) -> Vec<Vec<T>> {
        let mut out = vec![Vec::new(); robots];
        for r in &self.rows {
            let steps = &mut out[r.robot];
            steps.resize(steps.len().max(r.step + 1), T::default());
            steps[r.step] = of(r);
        }
        out
    }
}

impl Controller for DecisionLog<'_, '_> {
    fn decide(
        &mut self,
        robot: usize,
        t: usize,
        percept: &Percept,
        rng: &mut ChaCha8Rng,
    ) -> Option<Command> {
        let other = self.is_other(robot);
        let controller = self.of_robot(robot);
        let command = controller.decide(robot, t, percept, rng);
        let decision = controller.last_decision(robot);
        let program = self.program(other);
        if let Some(r) = &mut self.recorder
            && r.error.is_none()
        {
            r.line.clear();
            srm_runtime::record::write_line(
                &mut r.line,
                program,
                robot as u64,
                t as u64,
                percept,
                decision.as_ref(),
            )
            .expect("writing to a String");
            r.line.push('\n');
            r.error = r.file.write_all(r.line.as_bytes()).err();
        }
        if !self.keep_rows {
            return command;
        }
        let active = self.of_robot(robot).last_active(robot).count();
        let attr = |name: &str| TRACK_ATTRS.iter().position(|a| *a == name);
        let witness_at = decision.and_then(|d| d.witness).and_then(|w| {
            let track = percept.track(w);
            Some((track[attr("Range")?], track[attr("Bearing")?]))
        });
        self.rows.push(Row {
            step: t,
            robot,
            other,
            active,
            decision,
            witness_at,
        });
        command
    }
}
