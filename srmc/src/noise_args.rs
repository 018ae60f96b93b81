//! `--noise` and `--noise-scale`, as `srmc sim`, `srmc assess` and
//! `srmc prune` take them: the simulator's noise model, off, on, or on at
//! another strength.

use srm_sim::NoiseConfig;

/// The noise flags.
#[derive(clap::Args, Clone, Copy, Debug)]
pub struct NoiseArgs {
    /// Turn on the simulator's noise model, the stand-in for real hardware:
    /// range and bearing errors, missed and false detections, speed and
    /// turn errors, wheel slip.
    #[arg(long)]
    pub noise: bool,
    /// The noise model this many times as strong, from 0 to 10 (implies
    /// --noise): every error's deviation and every probability scaled, to
    /// see how the rules degrade as sensing and motion get worse.
    #[arg(long, value_name = "FACTOR", value_parser = crate::number_arg::between(0.0, 10.0), allow_negative_numbers = true)]
    pub noise_scale: Option<f64>,
}

impl NoiseArgs {
    /// The noise model the flags ask for, if any.
    pub fn config(&self) -> Option<NoiseConfig> {
        match (self.noise, self.noise_scale) {
            (_, Some(f)) => Some(NoiseConfig::default().scaled(f)),
            (true, None) => Some(NoiseConfig::default()),
            (false, None) => None,
        }
    }

    /// How outputs name it: `noise`, `noise x2`; `None` without noise.
    pub fn name(&self) -> Option<String> {
        match (self.noise, self.noise_scale) {
            (_, Some(f)) => Some(format!("noise x{f}")),
            (true, None) => Some("noise".to_string()),
            (false, None) => None,
        }
    }
}
