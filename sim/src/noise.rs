//! The noise model: off by default, seeded per robot. It stands in for the
//! paper's hardware transfer test (setup 6): the same rules, run on a world
//! that is less tidy than the one they were learned in.
//!
//! Per step and robot, in this order: each sensed track is missed with
//! probability `miss`; a kept track gets Gaussian range and bearing errors
//! (clamped into the sensor's range and field of view); a false detection
//! (a spurious robot, target or obstacle anywhere in view) appears with
//! probability `false_detection`. The motion then gets a Gaussian speed error
//! proportional to the speed and a Gaussian turn-rate error, and slips with
//! probability `slip` (the robot covers only a uniform fraction of the
//! distance). A false target never counts as detected.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::robot::Motion;
use crate::sensing::{ID_OBSTACLE, ID_ROBOT, ID_TARGET};

/// How noisy sensing and acting are.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseConfig {
    /// Standard deviation of range errors, m.
    pub range_sd: f64,
    /// Standard deviation of bearing errors, deg.
    pub bearing_sd: f64,
    /// Probability that a track is not reported in a step.
    pub miss: f64,
    /// Probability of one false detection per robot and step.
    pub false_detection: f64,
    /// Standard deviation of the speed error, as a fraction of the speed.
    pub speed_sd: f64,
    /// Standard deviation of the turn-rate error, deg/s.
    pub turn_sd: f64,
    /// Probability that the wheels slip in a step.
    pub slip: f64,
}

impl Default for NoiseConfig {
    /// Rough figures for a Pioneer 3AT with a SICK laser and reflective
    /// fiducial strips.
    fn default() -> Self {
        NoiseConfig {
            range_sd: 0.03,
            bearing_sd: 1.0,
            miss: 0.05,
            false_detection: 0.02,
            speed_sd: 0.1,
            turn_sd: 2.0,
            slip: 0.05,
        }
    }
}

fn gauss(rng: &mut ChaCha8Rng, sd: f64) -> f64 {
    if sd > 0.0 {
        rng.sample::<f64, _>(StandardNormal) * sd
    } else {
        0.0
    }
}

impl NoiseConfig {
    /// This noise `factor` times as strong: every standard deviation times
    /// `factor`, every probability too (at most 1). Factor 0 is no noise.
    pub fn scaled(&self, factor: f64) -> NoiseConfig {
        let p = |x: f64| (x * factor).clamp(0.0, 1.0);
        NoiseConfig {
            range_sd: self.range_sd * factor,
            bearing_sd: self.bearing_sd * factor,
            miss: p(self.miss),
            false_detection: p(self.false_detection),
            speed_sd: self.speed_sd * factor,
            turn_sd: self.turn_sd * factor,
            slip: p(self.slip),
        }
    }

    /// Perturbs one track (`Range`, `Bearing`, `Orientation`, `Identity`)
    /// sensed up to `max_range`; `false` if the track is missed.
    pub(crate) fn track(&self, rng: &mut ChaCha8Rng, track: &mut [f64; 4], max_range: f64) -> bool {
        if self.miss > 0.0 && rng.random::<f64>() < self.miss {
            return false;
        }
        track[0] = (track[0] + gauss(rng, self.range_sd)).clamp(0.0, max_range);
        track[1] = (track[1] + gauss(rng, self.bearing_sd)).clamp(-90.0, 90.0);
        true
    }

    /// A false detection for this step, if one happens: a robot or target
    /// within the fiducial's range, or an obstacle within the laser's.
    pub(crate) fn false_track(
        &self,
        rng: &mut ChaCha8Rng,
        fiducial: f64,
        laser: f64,
    ) -> Option<[f64; 4]> {
        if !(self.false_detection > 0.0 && rng.random::<f64>() < self.false_detection) {
            return None;
        }
        let id = [ID_ROBOT, ID_TARGET, ID_OBSTACLE][rng.random_range(0..3)];
        let max = if id == ID_OBSTACLE { laser } else { fiducial };
        Some([
            rng.random_range(0.0..max),
            rng.random_range(-90.0..90.0),
            rng.random_range(-180.0..180.0),
            id,
        ])
    }

    /// The motion as the wheels deliver it.
    pub(crate) fn motion(&self, rng: &mut ChaCha8Rng, m: Motion) -> Motion {
        let mut speed = (m.speed * (1.0 + gauss(rng, self.speed_sd))).max(0.0);
        let turn = m.turn + gauss(rng, self.turn_sd).to_radians();
        if self.slip > 0.0 && rng.random::<f64>() < self.slip {
            speed *= rng.random::<f64>();
        }
        Motion {
            speed,
            turn,
            consume: m.consume,
        }
    }
}
