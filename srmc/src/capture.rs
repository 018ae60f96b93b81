//! `srmc sim --state-at ROBOT:STEP FILE`: a robot's percept at a step of the
//! episode, kept as the rule engine saw it, for a state file that
//! `srmc explain` reads (`crate::state::to_toml`).

use rand_chacha::ChaCha8Rng;
use srm_runtime::Percept;
use srm_sim::{Command, Controller};

/// A robot and a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Moment {
    pub robot: usize,
    pub step: usize,
}

impl std::str::FromStr for Moment {
    type Err = String;

    /// `ROBOT:STEP`, both from 0.
    fn from_str(s: &str) -> Result<Moment, String> {
        let (robot, step) = s
            .split_once(':')
            .ok_or_else(|| format!("`{s}` is not ROBOT:STEP (such as 3:412)"))?;
        let number = |what: &str, n: &str| {
            n.parse::<usize>()
                .map_err(|_| format!("`{n}` in `{s}` is not a {what} number"))
        };
        Ok(Moment {
            robot: number("robot", robot)?,
            step: number("step", step)?,
        })
    }
}

/// A [`Controller`] that lets `inner` decide and keeps the percept of each
/// wanted moment.
pub struct Capture<'c> {
    inner: &'c mut dyn Controller,
    wanted: &'c [Moment],
    /// Per wanted moment, its percept once seen.
    pub seen: Vec<Option<Percept>>,
}

impl<'c> Capture<'c> {
    pub fn new(inner: &'c mut dyn Controller, wanted: &'c [Moment]) -> Self {
        Capture {
            inner,
            wanted,
            seen: vec![None; wanted.len()],
        }
    }
}

impl Controller for Capture<'_> {
    fn decide(
        &mut self,
        robot: usize,
        t: usize,
        percept: &Percept,
        rng: &mut ChaCha8Rng,
    ) -> Option<Command> {
        let now = Moment { robot, step: t };
        for (wanted, seen) in self.wanted.iter().zip(&mut self.seen) {
            if *wanted == now {
                *seen = Some(percept.clone());
            }
        }
        self.inner.decide(robot, t, percept, rng)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        /// Any text is a moment or a message, never a panic; a moment reads
        /// back from `ROBOT:STEP`.
        #[test]
        fn any_text_is_a_moment_or_refused(text in "\\PC{0,12}", robot in any::<usize>(), step in any::<usize>()) {
            if let Ok(m) = text.parse::<Moment>() {
                prop_assert_eq!(format!("{}:{}", m.robot, m.step).parse::<Moment>(), Ok(m));
            }
            prop_assert_eq!(format!("{robot}:{step}").parse::<Moment>(), Ok(Moment { robot, step }));
        }
    }

    #[test]
    fn moments_read_as_robot_colon_step() {
        assert_eq!(
            "3:412".parse(),
            Ok(Moment {
                robot: 3,
                step: 412
            })
        );
        for bad in ["3", "3:", ":4", "a:1", "1:-2", "1:2:3"] {
            assert!(bad.parse::<Moment>().is_err(), "{bad}");
        }
    }
}
