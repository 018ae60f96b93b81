//! What a robot perceives: the laser and fiducial detections processed into
//! the standard vocabulary's percept (`stdlib/pioneer3at.srm`).
//!
//! All ranges are from the robot's centre, bearings and orientations in
//! degrees, positive to the left. Every track lies in the 180° field of view
//! in front of the robot (|bearing| ≤ 90°), and nothing behind a wall is
//! seen:
//!
//! - **Obstacle** (laser, 4 m): the field of view is split into sectors
//!   (5 of 36° by default), each swept by a few rays walked through the wall
//!   grid; a sector whose nearest hit is within range gives one track at
//!   that hit. Its `Orientation` is the direction of the wall face's outward
//!   normal relative to the robot's heading (180 for a wall faced head-on).
//!   The laser reports walls only: robots and targets are the fiducial's.
//! - **Opening** (laser, 4 m): each doorway whose middle is within range, in
//!   view and in line of sight. `Orientation` is the direction through the
//!   doorway, away from the robot, relative to its heading (0 when the robot
//!   faces straight through it).
//! - **Robot** (fiducial, 2 m): another robot's centre in range, in view and
//!   in line of sight (Stage's single ray). `Orientation` is its heading
//!   relative to ours.
//! - **Target** (fiducial, 2 m): an uncleared target in range, in view and in
//!   line of sight; sensing it marks it detected. Targets have no heading:
//!   `Orientation` is 0.
//!
//! Tracks are sorted nearest first and at most `max_tracks` are kept (the
//! vocabulary's `No_of_tracks` goes to 32). `Stall` is whether the robot's
//! last advance was blocked, `Target_in_gripper` whether an uncleared target
//! is within `gripper_reach` of its front (centre within `RADIUS +
//! gripper_reach` and within `gripper_angle` of straight ahead), and
//! `No_of_tracks` the number of tracks.

use rand_chacha::ChaCha8Rng;
use srm_runtime::Percept;

use crate::geometry::{Point, Vec2, wrap};
use crate::layout::Layout;
use crate::noise::NoiseConfig;
use crate::robot::{RADIUS, Robot};
use crate::spatial::Buckets;

/// The own sensors the percept holds, in order (ids 0, 1, 2).
pub const SENSORS: [&str; 3] = ["Stall", "Target_in_gripper", "No_of_tracks"];
/// The track attributes, in order.
pub const TRACK_ATTRS: [&str; 4] = ["Range", "Bearing", "Orientation", "Identity"];
/// The values of `Identity`, in order.
pub const IDENTITIES: [&str; 4] = ["Robot", "Target", "Obstacle", "Opening"];

pub const SENSOR_STALL: usize = 0;
pub const SENSOR_GRIPPER: usize = 1;
pub const SENSOR_TRACKS: usize = 2;
pub const ATTR_RANGE: usize = 0;
pub const ATTR_BEARING: usize = 1;
pub const ATTR_ORIENTATION: usize = 2;
pub const ATTR_IDENTITY: usize = 3;
pub const ID_ROBOT: f64 = 0.0;
pub const ID_TARGET: f64 = 1.0;
pub const ID_OBSTACLE: f64 = 2.0;
pub const ID_OPENING: f64 = 3.0;

/// The sensors' geometry.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorConfig {
    /// Laser range, m.
    pub laser_range: f64,
    /// Fiducial range, m.
    pub fiducial_range: f64,
    /// Obstacle sectors across the 180° field of view.
    pub sectors: usize,
    /// Laser rays per sector.
    pub rays_per_sector: usize,
    /// How far beyond the robot's rim the gripper reaches, m.
    pub gripper_reach: f64,
    /// The gripper's half-angle, deg.
    pub gripper_angle: f64,
    /// The most tracks a percept holds.
    pub max_tracks: usize,
}

impl Default for SensorConfig {
    fn default() -> Self {
        SensorConfig {
            laser_range: 4.0,
            fiducial_range: 2.0,
            sectors: 5,
            rays_per_sector: 3,
            gripper_reach: 0.2,
            gripper_angle: 30.0,
            max_tracks: 32,
        }
    }
}

/// The direction of an axis-aligned unit vector (a wall face's normal, a
/// doorway's axis) relative to `heading`, deg: no `atan2` needed.
fn face_angle(normal: Vec2, heading: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    let world = if normal.x > 0.5 {
        0.0
    } else if normal.x < -0.5 {
        PI
    } else if normal.y > 0.0 {
        FRAC_PI_2
    } else {
        -FRAC_PI_2
    };
    wrap(world - heading).to_degrees()
}

/// The sensors, ready to sense: the config and the laser's ray directions.
#[derive(Clone, Debug)]
pub struct Sensors {
    pub config: SensorConfig,
    /// Per ray: cos and sin of its angle to the heading, and the angle, deg.
    rays: Vec<(f64, f64, f64)>,
}

/// The world as a robot's sensors see it.
pub(crate) struct Surroundings<'a> {
    pub layout: &'a Layout,
    pub robots: &'a [Robot],
    pub robot_index: &'a Buckets,
    pub targets: &'a [Point],
    pub cleared: &'a [bool],
    pub target_index: &'a Buckets,
    pub opening_index: &'a Buckets,
}

/// What sensing tells the world besides the percept.
pub(crate) struct Sensed {
    /// The nearest uncleared target in the gripper.
    pub gripper: Option<usize>,
}

impl Sensors {
    pub fn new(config: SensorConfig) -> Self {
        let n = config.sectors * config.rays_per_sector;
        let rays = (0..n)
            .map(|k| {
                let deg = -90.0 + (k as f64 + 0.5) * 180.0 / n as f64;
                let a = deg.to_radians();
                (a.cos(), a.sin(), deg)
            })
            .collect();
        Sensors { config, rays }
    }

    /// Fills `percept` with what robot `me` senses; calls `detect` with every
    /// target its fiducial reports. `tracks` is scratch space.
    pub(crate) fn sense(
        &self,
        world: &Surroundings,
        me: usize,
        mut noise: Option<(&NoiseConfig, &mut ChaCha8Rng)>,
        tracks: &mut Vec<[f64; 4]>,
        percept: &mut Percept,
        mut detect: impl FnMut(usize),
    ) -> Sensed {
        let c = &self.config;
        let robot = &world.robots[me];
        let pose = robot.pose;
        let pos = pose.position;
        let (hc, hs) = (pose.heading.cos(), pose.heading.sin());
        tracks.clear();
        let mut push = |mut t: [f64; 4], max: f64, tracks: &mut Vec<[f64; 4]>| -> bool {
            if let Some((n, rng)) = noise.as_mut()
                && !n.track(rng, &mut t, max)
            {
                return false;
            }
            tracks.push(t);
            true
        };
        let forward = Vec2::new(hc, hs);
        // In range and in the field of view (|bearing| <= 90 deg), tested
        // before any trigonometry.
        let in_view = |p: Point, range: f64| {
            let d = p - pos;
            d.norm_squared() <= range * range && d.dot(&forward) >= 0.0
        };

        // Laser: the nearest wall hit per sector.
        for sector in self.rays.chunks(c.rays_per_sector) {
            let mut best: Option<(f64, f64, Vec2)> = None;
            for &(rc, rs, deg) in sector {
                let dir = Vec2::new(hc * rc - hs * rs, hs * rc + hc * rs);
                // Only a nearer hit than the sector's best so far matters.
                let reach = best.map_or(c.laser_range, |(bd, _, _)| bd);
                if let Some((d, normal)) = world.layout.cast(pos, dir, reach)
                    && best.is_none_or(|(bd, _, _)| d < bd)
                {
                    best = Some((d, deg, normal));
                }
            }
            if let Some((d, deg, normal)) = best {
                push(
                    [d, deg, face_angle(normal, pose.heading), ID_OBSTACLE],
                    c.laser_range,
                    tracks,
                );
            }
        }
        // Laser: doorways.
        world.opening_index.for_each_near(pos, c.laser_range, |k| {
            let o = &world.layout.openings[k];
            if in_view(o.center, c.laser_range) && world.layout.line_of_sight(pos, o.center) {
                let (r, b) = pose.range_bearing(o.center);
                let through = if o.axis.dot(&(o.center - pos)) >= 0.0 {
                    o.axis
                } else {
                    -o.axis
                };
                push(
                    [
                        r,
                        b.to_degrees(),
                        face_angle(through, pose.heading),
                        ID_OPENING,
                    ],
                    c.laser_range,
                    tracks,
                );
            }
        });
        // Fiducial: robots.
        world.robot_index.for_each_near(pos, c.fiducial_range, |k| {
            if k == me {
                return;
            }
            let other = &world.robots[k].pose;
            if in_view(other.position, c.fiducial_range)
                && world.layout.line_of_sight(pos, other.position)
            {
                let (r, b) = pose.range_bearing(other.position);
                let orientation = wrap(other.heading - pose.heading).to_degrees();
                push(
                    [r, b.to_degrees(), orientation, ID_ROBOT],
                    c.fiducial_range,
                    tracks,
                );
            }
        });
        // Fiducial: targets; and the gripper.
        let mut gripper: Option<(f64, usize)> = None;
        let reach = RADIUS + c.gripper_reach;
        let grip_angle = c.gripper_angle.to_radians();
        world
            .target_index
            .for_each_near(pos, c.fiducial_range.max(reach), |k| {
                if world.cleared[k] {
                    return;
                }
                let p = world.targets[k];
                if !in_view(p, c.fiducial_range.max(reach)) {
                    return;
                }
                let (r, b) = pose.range_bearing(p);
                if r <= reach && b.abs() <= grip_angle && gripper.is_none_or(|(gr, _)| r < gr) {
                    gripper = Some((r, k));
                }
                if r <= c.fiducial_range && world.layout.line_of_sight(pos, p) {
                    let kept = push(
                        [r, b.to_degrees(), 0.0, ID_TARGET],
                        c.fiducial_range,
                        tracks,
                    );
                    if kept {
                        detect(k);
                    }
                }
            });
        if let Some((n, rng)) = noise.as_mut()
            && let Some(t) = n.false_track(rng, c.fiducial_range, c.laser_range)
        {
            tracks.push(t);
        }

        // Nearest first (insertion sort: few tracks, no allocation; ties keep
        // the order above), at most `max_tracks`.
        for i in 1..tracks.len() {
            let mut j = i;
            while j > 0 && tracks[j - 1][ATTR_RANGE] > tracks[j][ATTR_RANGE] {
                tracks.swap(j - 1, j);
                j -= 1;
            }
        }
        percept.clear_tracks();
        for t in tracks.iter().take(c.max_tracks) {
            percept.push_track(t);
        }
        percept.sensors[SENSOR_STALL] = f64::from(u8::from(robot.stalled));
        percept.sensors[SENSOR_GRIPPER] = f64::from(u8::from(gripper.is_some()));
        percept.sensors[SENSOR_TRACKS] = percept.n_tracks() as f64;
        Sensed {
            gripper: gripper.map(|(_, k)| k),
        }
    }
}
