//! Driving robots with a compiled rulebase: every robot runs its own copy of
//! the rule engine (its own [`Scratch`]) on the common program, and every
//! decision is recorded into an [`ExperiencePool`] if one is attached.

use rand_chacha::ChaCha8Rng;
use srm_runtime::{Decision, Percept, Program, Scratch, Signature, decide};

use crate::action::{ActionKind, Command};
use crate::control::Controller;
use crate::experience::ExperiencePool;
use crate::sensing::{IDENTITIES, SENSORS, TRACK_ATTRS};

/// Checks that a program was compiled against the vocabulary the world
/// fills in: the sensors and track attributes in the world's order, the
/// identities in its order, and only actions the world can carry out.
pub fn check_signature(sig: &Signature) -> Result<(), String> {
    let names =
        |f: &[srm_runtime::FeatureInfo]| f.iter().map(|f| f.name.clone()).collect::<Vec<_>>();
    if names(&sig.sensors) != SENSORS {
        return Err(format!(
            "the simulator fills the sensors {SENSORS:?}, the program has {:?}",
            names(&sig.sensors)
        ));
    }
    if names(&sig.track_attrs) != TRACK_ATTRS {
        return Err(format!(
            "the simulator fills the track attributes {TRACK_ATTRS:?}, the program has {:?}",
            names(&sig.track_attrs)
        ));
    }
    if sig.track_attrs[3].values != IDENTITIES {
        return Err(format!(
            "the simulator's identities are {IDENTITIES:?}, the program's {:?}",
            sig.track_attrs[3].values
        ));
    }
    for a in &sig.actions {
        if action_kind(&a.name, &a.params, &vec![0.0; a.params.len()]).is_none() {
            return Err(format!(
                "the simulator cannot carry out action {} {:?}",
                a.name, a.params
            ));
        }
    }
    Ok(())
}

/// The action `name` with `values` for the parameters named `params`.
fn action_kind(name: &str, params: &[String], values: &[f64]) -> Option<ActionKind> {
    let get = |p: &str| params.iter().position(|n| n == p).map(|i| values[i]);
    let ordered: Vec<f64> = match params.len() {
        0 => vec![],
        1 => vec![get("Speed")?],
        2 => vec![get("Speed")?, get("Turn_rate")?],
        _ => return None,
    };
    ActionKind::from_name(name, &ordered)
}

/// A [`Controller`] running a compiled rulebase with the given strengths.
pub struct RuleController<'a> {
    program: &'a Program,
    /// One per robot, each holding the strengths.
    scratch: Vec<Scratch>,
    /// Each rule's action with its parameters.
    actions: Vec<ActionKind>,
    /// Each robot's last decision.
    last: Vec<Option<Decision>>,
    pool: Option<ExperiencePool>,
}

impl<'a> RuleController<'a> {
    /// A controller for `robots` robots. Fails if the program was not
    /// compiled against the standard vocabulary's sensors and actions, or
    /// `strengths` does not have one entry per rule.
    pub fn new(program: &'a Program, strengths: &[f64], robots: usize) -> Result<Self, String> {
        check_signature(program.signature())?;
        if strengths.len() != program.n_rules() {
            return Err(format!(
                "{} strengths for {} rules",
                strengths.len(),
                program.n_rules()
            ));
        }
        let sig = program.signature();
        let actions = (0..program.n_rules())
            .map(|r| {
                let a = &sig.actions[program.action(r)];
                action_kind(&a.name, &a.params, program.params(r))
                    .ok_or(format!("rule {} has a bad action", program.rule_name(r)))
            })
            .collect::<Result<_, _>>()?;
        // One scratch each, made afresh: a clone would not keep the
        // reserved capacity, and the first decisions would allocate.
        let scratch = (0..robots)
            .map(|_| {
                let mut s = Scratch::new(program);
                s.set_strengths(strengths);
                s
            })
            .collect();
        Ok(RuleController {
            program,
            scratch,
            actions,
            last: vec![None; robots],
            pool: None,
        })
    }

    /// Records every decision into `pool` from now on.
    pub fn with_pool(mut self, pool: ExperiencePool) -> Self {
        self.pool = Some(pool);
        self
    }

    /// A pool sized for this controller's program and the standard percept.
    pub fn new_pool(&self, capacity: usize) -> ExperiencePool {
        ExperiencePool::new(
            self.program.n_rules(),
            self.scratch.len(),
            SENSORS.len(),
            TRACK_ATTRS.len(),
            32,
            capacity,
        )
    }

    /// The number of rules of the program.
    pub fn n_rules(&self) -> usize {
        self.program.n_rules()
    }

    /// The program it runs.
    pub fn program(&self) -> &'a Program {
        self.program
    }

    /// Robot `robot`'s last decision: the rule that fired, its action and
    /// its witness track (`None` if no rule was active).
    pub fn last_decision(&self, robot: usize) -> Option<Decision> {
        self.last[robot]
    }

    /// The rules active in robot `robot`'s last decision, A(s).
    pub fn last_active(&self, robot: usize) -> impl Iterator<Item = usize> + '_ {
        self.scratch[robot].active_rules()
    }

    pub fn pool(&self) -> Option<&ExperiencePool> {
        self.pool.as_ref()
    }

    pub fn pool_mut(&mut self) -> Option<&mut ExperiencePool> {
        self.pool.as_mut()
    }

    /// The pool, detached.
    pub fn take_pool(&mut self) -> Option<ExperiencePool> {
        self.pool.take()
    }
}

impl Controller for RuleController<'_> {
    fn decide(
        &mut self,
        robot: usize,
        t: usize,
        percept: &Percept,
        rng: &mut ChaCha8Rng,
    ) -> Option<Command> {
        let scratch = &mut self.scratch[robot];
        let d = decide(self.program, percept, rng, scratch);
        self.last[robot] = d;
        if let Some(pool) = &mut self.pool {
            pool.record(robot, t, percept, scratch.active(), d.map(|d| d.rule));
        }
        d.map(|d| Command {
            action: self.actions[d.rule],
            witness: d.witness,
        })
    }
}
