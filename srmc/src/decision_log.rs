//! `srmc sim --decisions FILE.csv`: every decision of an episode, a row per
//! robot and step, so that an evolved rulebase's behaviour can be read rule
//! by rule: where each robot stood, how many rules were active, which fired
//! with what action, and the track it steered by.

use rand_chacha::ChaCha8Rng;
use srm_runtime::{Decision, Percept, Program};
use srm_sim::{Command, Controller, RuleController, TRACK_ATTRS, World};

/// The columns of the file.
pub const HEADER: &str =
    "step,robot,x,y,heading,active,rule,action,params,witness,witness_range,witness_bearing";

/// One decision.
struct Row {
    step: usize,
    robot: usize,
    active: usize,
    decision: Option<Decision>,
    /// The witness track's range and bearing.
    witness_at: Option<(f64, f64)>,
}

/// A [`Controller`] that runs a [`RuleController`] and keeps a row of each
/// of its decisions.
pub struct DecisionLog<'c, 'p> {
    controller: &'c mut RuleController<'p>,
    rows: Vec<Row>,
}

impl<'c, 'p> DecisionLog<'c, 'p> {
    /// A log of `controller`'s decisions, room made for `capacity` of them.
    pub fn new(controller: &'c mut RuleController<'p>, capacity: usize) -> Self {
        DecisionLog {
            controller,
            rows: Vec::with_capacity(capacity),
        }
    }

    /// The log as CSV, [`HEADER`] first: positions in metres and headings in
    /// degrees from `world`'s trace (the pose at the start of the step), rule
    /// and action names from `program`; empty fields where no rule fired or
    /// the rule has no witness.
    pub fn csv(&self, world: &World, program: &Program) -> String {
        let paths: Vec<Vec<srm_sim::Pose>> = (0..world.robots().len())
            .map(|i| world.trajectory(i).collect())
            .collect();
        let actions = &program.signature().actions;
        let mut out = format!("{HEADER}\n");
        for r in &self.rows {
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
    /// Per robot (of `robots`), per step from 0: what `of` makes of its
    /// decision there.
    pub fn by_robot<T: Clone + Default>(
        &self,
        robots: usize,
        of: impl Fn(Option<Decision>, Option<(f64, f64)>) -> T,
    ) -> Vec<Vec<T>> {
        let mut out = vec![Vec::new(); robots];
        for r in &self.rows {
            let steps = &mut out[r.robot];
            steps.resize(steps.len().max(r.step + 1), T::default());
            steps[r.step] = of(r.decision, r.witness_at);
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
        let command = self.controller.decide(robot, t, percept, rng);
        let decision = self.controller.last_decision(robot);
        let attr = |name: &str| TRACK_ATTRS.iter().position(|a| *a == name);
        let witness_at = decision.and_then(|d| d.witness).and_then(|w| {
            let track = percept.track(w);
            Some((track[attr("Range")?], track[attr("Bearing")?]))
        });
        self.rows.push(Row {
            step: t,
            robot,
            active: self.controller.last_active(robot).count(),
            decision,
            witness_at,
        });
        command
    }
}
