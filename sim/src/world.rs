//! The world: a scenario's layout, robots and targets, stepped in time.
//!
//! A step has two phases. First every robot, in index order, senses the
//! world as it stood at the start of the step and its controller decides a
//! command, resolved at once into a motion against that percept. Then every
//! robot, in index order, acts: a consume clears the target in its gripper
//! (if another robot has not just cleared it), and a motion turns and
//! advances the robot unless the advance would collide (see
//! [`crate::robot`]). Nothing allocates during a step.

use rand_chacha::ChaCha8Rng;
use srm_runtime::Percept;

use crate::action::ActionKind;
use crate::control::Controller;
use crate::evaluator::{Evaluator, Outcome, RobotPart};
use crate::geometry::{Point, Pose, wrap};
use crate::noise::NoiseConfig;
use crate::robot::{MAX_SPEED, MAX_TURN_RATE_DEG, Motion, RADIUS, Robot};
use crate::scenario::Scenario;
use crate::sensing::{SENSORS, SensorConfig, Sensors, Surroundings, TRACK_ATTRS};
use crate::spatial::Buckets;
use crate::streams::{Purpose, stream};

/// How the world is simulated.
#[derive(Clone, Debug, PartialEq)]
pub struct SimConfig {
    /// Seconds per step, in (0, 0.4] so that a step moves less than a
    /// robot's radius.
    pub dt: f64,
    pub sensors: SensorConfig,
    /// The noise model; `None` (the default) for the noiseless world.
    pub noise: Option<NoiseConfig>,
    /// Record every robot's pose at every step (for drawing).
    pub trace: bool,
}

/// The default step, Stage's 10 Hz. With the vocabulary's limits (0.7 m/s,
/// 30 deg/s) and 1000 steps, setup 1 is neither trivial nor impossible:
/// `stdlib/apriori.srm` scores 0.51 ± 0.23 over its scenarios, a random
/// rulebase far less, and clearing every target within 500 steps (reward 1)
/// is possible.
pub const DEFAULT_DT: f64 = 0.1;

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            dt: DEFAULT_DT,
            sensors: SensorConfig::default(),
            noise: None,
            trace: false,
        }
    }
}

/// A running episode of one scenario.
pub struct World {
    scenario: Scenario,
    config: SimConfig,
    sensors: Sensors,
    robots: Vec<Robot>,
    decide_rngs: Vec<ChaCha8Rng>,
    noise_rngs: Vec<ChaCha8Rng>,
    evaluator: Evaluator,
    robot_index: Buckets,
    target_index: Buckets,
    opening_index: Buckets,
    percept: Percept,
    tracks: Vec<[f64; 4]>,
    /// The targets one robot's fiducial reported this step.
    seen: Vec<usize>,
    motions: Vec<Motion>,
    grippers: Vec<Option<usize>>,
    t: usize,
    /// Every robot's pose after each step (step 0 is the start), when traced.
    trace: Vec<Pose>,
}

impl World {
    /// A world for `scenario`, ready to run (as after `reset(0, 0)`).
    ///
    /// # Panics
    /// If `config.dt` is not in (0, 0.4].
    pub fn new(scenario: &Scenario, config: &SimConfig) -> World {
        assert!(
            config.dt > 0.0 && MAX_SPEED * config.dt < RADIUS,
            "dt must be in (0, 0.4] s"
        );
        let layout = &scenario.layout;
        let (w, h) = layout.size();
        let n = scenario.robots.len();
        let fid = config.sensors.fiducial_range;
        let mut target_index = Buckets::new(w, h, fid, scenario.targets.len());
        for (k, p) in scenario.targets.iter().enumerate() {
            target_index.insert(k, *p);
        }
        let laser = config.sensors.laser_range;
        let mut opening_index = Buckets::new(w, h, laser, layout.openings.len());
        for (k, o) in layout.openings.iter().enumerate() {
            opening_index.insert(k, o.center);
        }
        // The most tracks one robot can sense, so the buffer never grows.
        let track_room =
            config.sensors.sectors + layout.openings.len() + n + scenario.targets.len() + 1;
        let mut world = World {
            scenario: scenario.clone(),
            config: config.clone(),
            sensors: Sensors::new(config.sensors.clone()),
            robots: scenario
                .robots
                .iter()
                .map(|&pose| Robot::new(pose))
                .collect(),
            decide_rngs: (0..n).map(|i| stream(0, 0, i, Purpose::Decide)).collect(),
            noise_rngs: (0..n).map(|i| stream(0, 0, i, Purpose::Noise)).collect(),
            evaluator: Evaluator::new(scenario.targets.len()),
            robot_index: Buckets::new(w, h, fid.max(2.0 * RADIUS + MAX_SPEED * config.dt), n),
            target_index,
            opening_index,
            percept: Percept::new(SENSORS.len(), TRACK_ATTRS.len(), config.sensors.max_tracks),
            tracks: Vec::with_capacity(track_room),
            seen: Vec::with_capacity(scenario.targets.len()),
            motions: vec![Motion::default(); n],
            grippers: vec![None; n],
            t: 0,
            trace: Vec::new(),
        };
        world.reset(0, 0);
        world
    }

    /// Back to the scenario's start for episode `episode` of seed `seed`:
    /// every random stream is keyed by (seed, episode, robot).
    pub fn reset(&mut self, seed: u64, episode: u64) {
        for (i, (r, start)) in self
            .robots
            .iter_mut()
            .zip(&self.scenario.robots)
            .enumerate()
        {
            *r = Robot::new(*start);
            self.decide_rngs[i] = stream(seed, episode, i, Purpose::Decide);
            self.noise_rngs[i] = stream(seed, episode, i, Purpose::Noise);
        }
        self.evaluator.reset();
        self.t = 0;
        self.trace.clear();
        if self.config.trace {
            self.trace
                .reserve((self.scenario.max_steps + 1) * self.robots.len());
            self.trace.extend(self.robots.iter().map(|r| r.pose));
        }
    }

    /// Whether the episode is over: every target cleared, or `t_max` reached.
    pub fn done(&self) -> bool {
        self.t >= self.scenario.max_steps || self.evaluator.all_cleared()
    }

    /// Runs one step (see the module docs).
    pub fn step(&mut self, controller: &mut dyn Controller) {
        self.robot_index.clear();
        for (i, r) in self.robots.iter().enumerate() {
            self.robot_index.insert(i, r.pose.position);
        }
        let dt = self.config.dt;
        for i in 0..self.robots.len() {
            let noise = self
                .config
                .noise
                .as_ref()
                .map(|n| (n, &mut self.noise_rngs[i]));
            let seen = &mut self.seen;
            seen.clear();
            let sensed = self.sensors.sense(
                &surroundings(
                    &self.scenario,
                    &self.robots,
                    &self.robot_index,
                    &self.evaluator,
                    &self.target_index,
                    &self.opening_index,
                ),
                i,
                noise,
                &mut self.tracks,
                &mut self.percept,
                |k| seen.push(k),
            );
            for &k in &self.seen {
                self.evaluator.detect(k, i, self.t);
            }
            self.grippers[i] = sensed.gripper;
            let command = controller.decide(i, self.t, &self.percept, &mut self.decide_rngs[i]);
            let robot = &mut self.robots[i];
            self.motions[i] = command.map_or(Motion::default(), |c| {
                c.resolve(&self.percept, dt, robot.avoiding)
            });
            let avoided =
                command.is_some_and(|c| matches!(c.action, ActionKind::AvoidObstacle { .. }));
            robot.avoiding = if avoided {
                self.motions[i].turn.signum()
            } else {
                0.0
            };
        }
        for i in 0..self.robots.len() {
            let mut m = self.motions[i];
            if let Some(n) = &self.config.noise {
                m = n.motion(&mut self.noise_rngs[i], m);
            }
            if m.consume
                && let Some(k) = self.grippers[i]
            {
                self.evaluator.clear(k, i, self.t);
            }
            self.advance(i, m);
        }
        self.t += 1;
        if self.config.trace {
            self.trace.extend(self.robots.iter().map(|r| r.pose));
        }
    }

    /// Turns robot `i`, then advances it unless that would collide.
    fn advance(&mut self, i: usize, m: Motion) {
        let dt = self.config.dt;
        let max_turn = MAX_TURN_RATE_DEG.to_radians() * 1.5;
        let pose = &mut self.robots[i].pose;
        pose.heading = wrap(pose.heading + m.turn.clamp(-max_turn, max_turn) * dt);
        let step = m.speed.clamp(0.0, MAX_SPEED) * dt;
        if step <= 0.0 {
            self.robots[i].stalled = false;
            return;
        }
        let to: Point = pose.position + pose.forward() * step;
        let blocked =
            self.scenario.layout.disc_hits_wall(to, RADIUS) || self.robot_in_the_way(i, to);
        let r = &mut self.robots[i];
        r.stalled = blocked;
        if !blocked {
            r.pose.position = to;
        }
    }

    fn robot_in_the_way(&self, me: usize, to: Point) -> bool {
        let mut hit = false;
        let reach = 2.0 * RADIUS + MAX_SPEED * self.config.dt;
        self.robot_index.for_each_near(to, reach, |k| {
            if k != me && (self.robots[k].pose.position - to).norm_squared() < 4.0 * RADIUS * RADIUS
            {
                hit = true;
            }
        });
        hit
    }

    /// Runs the episode to its end and scores it.
    pub fn run_episode(&mut self, controller: &mut dyn Controller) -> Outcome {
        while !self.done() {
            self.step(controller);
        }
        self.outcome()
    }

    /// The score so far (final once [`World::done`]).
    pub fn outcome(&self) -> Outcome {
        let e = &self.evaluator;
        Outcome::new(
            e.n_cleared(),
            e.n_detected(),
            e.cleared.len(),
            self.t,
            self.scenario.max_steps,
        )
    }

    /// What each robot did so far (final once [`World::done`]): targets
    /// cleared and detected, and its difference reward
    /// ([`Evaluator::robot_parts`]).
    pub fn robot_parts(&self) -> Vec<RobotPart> {
        let (robots, t_max) = (self.robots.len(), self.scenario.max_steps);
        self.evaluator.robot_parts(robots, self.t, t_max)
    }

    /// Steps taken so far.
    pub fn t(&self) -> usize {
        self.t
    }

    pub fn robots(&self) -> &[Robot] {
        &self.robots
    }

    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Which targets are detected and cleared.
    pub fn evaluator(&self) -> &Evaluator {
        &self.evaluator
    }

    /// The evaluator, to stage what a drawing shows in tests.
    #[cfg(test)]
    pub(crate) fn evaluator_mut(&mut self) -> &mut Evaluator {
        &mut self.evaluator
    }

    /// With `trace` on: robot `i`'s pose after every step, the start first.
    pub fn trajectory(&self, i: usize) -> impl Iterator<Item = Pose> + '_ {
        let n = self.robots.len();
        self.trace.iter().skip(i).step_by(n.max(1)).copied()
    }

    /// The percept robot `i` would sense now, for inspection and tests (the
    /// detections it makes are not counted).
    pub fn percept_of(&mut self, i: usize) -> &Percept {
        self.robot_index.clear();
        for (k, r) in self.robots.iter().enumerate() {
            self.robot_index.insert(k, r.pose.position);
        }
        let world = surroundings(
            &self.scenario,
            &self.robots,
            &self.robot_index,
            &self.evaluator,
            &self.target_index,
            &self.opening_index,
        );
        self.sensors
            .sense(&world, i, None, &mut self.tracks, &mut self.percept, |_| {});
        &self.percept
    }
}

fn surroundings<'a>(
    scenario: &'a Scenario,
    robots: &'a [Robot],
    robot_index: &'a Buckets,
    evaluator: &'a Evaluator,
    target_index: &'a Buckets,
    opening_index: &'a Buckets,
) -> Surroundings<'a> {
    Surroundings {
        layout: &scenario.layout,
        robots,
        robot_index,
        targets: &scenario.targets,
        cleared: &evaluator.cleared,
        target_index,
        opening_index,
    }
}
