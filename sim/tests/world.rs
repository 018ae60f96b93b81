//! The world's invariants: collisions, kinematics, sensing geometry,
//! clearing targets, determinism.

use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;

use srm_sim::action::{ActionKind, Command};
use srm_sim::control::{Constant, Controller, RandomActions};
use srm_sim::robot::{MAX_SPEED, MAX_TURN_RATE_DEG, RADIUS};
use srm_sim::sensing::{ATTR_IDENTITY, ID_OBSTACLE, ID_OPENING, ID_ROBOT, ID_TARGET};
use srm_sim::{NoiseConfig, Point, Pose, Scenario, SimConfig, World, builtin_setup, parse_layout};

/// An 11 m x 5 m hall (cells 0.5 m) split by a wall at x = 4.5..5.0 with a
/// doorway at y = 1.5..2.5.
const HALL: &str = "name = \"hall\"\ncell = 0.5\nplan = '''
######################
#SSSSSSSS#...........#
#........#...........#
#........#...........#
#........#...........#
#........D...........#
#........D...........#
#........#...........#
#........#...........#
######################
'''
";

fn hall(robots: &[Pose], targets: &[Point]) -> Scenario {
    Scenario {
        name: "hall".into(),
        layout: Arc::new(parse_layout("hall.toml", HALL).unwrap()),
        robots: robots.to_vec(),
        targets: targets.to_vec(),
        max_steps: 400,
    }
}

fn tracks_of(world: &mut World, i: usize, id: f64) -> Vec<Vec<f64>> {
    let p = world.percept_of(i);
    (0..p.n_tracks())
        .map(|k| p.track(k).to_vec())
        .filter(|t| t[ATTR_IDENTITY] == id)
        .collect()
}

fn check_invariants(world: &World, before: &[Pose], dt: f64) {
    let layout = &world.scenario().layout;
    let robots = world.robots();
    for (i, r) in robots.iter().enumerate() {
        assert!(
            !layout.disc_hits_wall(r.pose.position, RADIUS),
            "robot {i} in a wall at step {}",
            world.t()
        );
        for (k, o) in robots.iter().enumerate().skip(i + 1) {
            let d = (r.pose.position - o.pose.position).norm();
            assert!(
                d >= 2.0 * RADIUS,
                "robots {i} and {k} overlap ({d} m) at step {}",
                world.t()
            );
        }
        let moved = (r.pose.position - before[i].position).norm();
        assert!(
            moved <= MAX_SPEED * dt + 1e-12,
            "robot {i} jumped {moved} m"
        );
        let turned = srm_sim::geometry::wrap(r.pose.heading - before[i].heading).abs();
        assert!(
            turned <= 1.5 * MAX_TURN_RATE_DEG.to_radians() * dt + 1e-12,
            "robot {i} turned {turned} rad"
        );
    }
}

#[test]
fn random_actions_never_pass_through_walls_or_robots() {
    // The crowded 35-robot scenario of setup 3 and the 30-room layout, with
    // and without noise.
    for (id, noise) in [("3-35", None), ("5c", Some(NoiseConfig::default()))] {
        let scenario = builtin_setup(id).unwrap().scenarios[0].clone();
        let config = SimConfig {
            noise,
            ..SimConfig::default()
        };
        let mut world = World::new(&scenario, &config);
        world.reset(7, 0);
        let mut stalls = 0;
        while !world.done() {
            let before: Vec<Pose> = world.robots().iter().map(|r| r.pose).collect();
            world.step(&mut RandomActions);
            check_invariants(&world, &before, config.dt);
            stalls += world.robots().iter().filter(|r| r.stalled).count();
        }
        assert!(stalls > 0, "random driving in a crowd collides sometimes");
    }
}

#[test]
fn a_blocked_advance_is_reverted_and_sets_stall() {
    // Facing the west wall (face at x = 0.5) from 0.05 m away.
    let s = hall(
        &[Pose::new(0.85, 2.5, std::f64::consts::PI)],
        &[Point::new(8.0, 2.5)],
    );
    let mut world = World::new(&s, &SimConfig::default());
    let mut drive = Constant(Some(ActionKind::MoveStraight { speed: 0.7 }));
    world.step(&mut drive);
    assert!(world.robots()[0].stalled);
    assert_eq!(world.robots()[0].pose.position, Point::new(0.85, 2.5));
    assert_eq!(world.percept_of(0).sensors[0], 1.0, "Stall is sensed");
    // Standing still clears it.
    world.step(&mut Constant(None));
    assert!(!world.robots()[0].stalled);
    // Two robots driving head-on stop short of each other.
    let s = hall(
        &[
            Pose::new(2.0, 1.5, 0.0),
            Pose::new(3.0, 1.5, std::f64::consts::PI),
        ],
        &[Point::new(8.0, 2.5)],
    );
    let mut world = World::new(&s, &SimConfig::default());
    for _ in 0..10 {
        world.step(&mut drive);
    }
    let d = (world.robots()[0].pose.position - world.robots()[1].pose.position).norm();
    assert!((2.0 * RADIUS..2.0 * RADIUS + 0.2).contains(&d), "{d}");
    assert!(world.robots().iter().all(|r| r.stalled));
}

#[test]
fn unicycle_kinematics_follow_the_commanded_speed_and_turn() {
    let s = hall(&[Pose::new(2.0, 2.5, 0.0)], &[Point::new(8.0, 2.5)]);
    let config = SimConfig::default();
    let mut world = World::new(&s, &config);
    world.step(&mut Constant(Some(ActionKind::MoveStraight { speed: 0.4 })));
    let p = world.robots()[0].pose;
    assert!((p.position.x - (2.0 + 0.4 * config.dt)).abs() < 1e-12);
    world.step(&mut Constant(Some(ActionKind::TurnLeft {
        speed: 0.0,
        turn_rate: 20.0,
    })));
    assert!((world.robots()[0].pose.heading - 20f64.to_radians() * config.dt).abs() < 1e-12);
    assert_eq!(
        world.robots()[0].pose.position,
        p.position,
        "turning on the spot"
    );
}

#[test]
fn the_fiducial_sees_robots_and_targets_within_2_m_in_front_and_in_sight() {
    // Robot 0 at (2, 2.5) facing east. Targets: 1.9 m ahead (seen), 2.1 m
    // ahead (too far), 1 m at bearing 85 deg (seen) and 95 deg (behind the
    // field of view), and one behind the partition wall.
    let at = |r: f64, deg: f64| {
        Point::new(
            2.0 + r * deg.to_radians().cos(),
            2.5 + r * deg.to_radians().sin(),
        )
    };
    let targets = [at(1.9, 0.0), at(2.1, 0.0), at(1.0, 85.0), at(1.0, -95.0)];
    let s = hall(
        &[
            Pose::new(2.0, 2.5, 0.0),
            Pose::new(3.5, 1.5, FRAC_PI_2),
            Pose::new(6.0, 1.3, 0.0),
        ],
        &targets,
    );
    let mut world = World::new(&s, &SimConfig::default());
    let seen = tracks_of(&mut world, 0, ID_TARGET);
    let ranges: Vec<f64> = seen.iter().map(|t| (t[0] * 1e6).round() / 1e6).collect();
    assert_eq!(ranges, vec![1.0, 1.9]);
    assert!((seen[0][1] - 85.0).abs() < 1e-9 && seen[0][2] == 0.0);
    // Robot 1 is seen (1.8 m at about -34 deg, facing north: +90 relative);
    // robot 2 is behind the partition (its centre is 4.0 m away).
    let robots = tracks_of(&mut world, 0, ID_ROBOT);
    assert_eq!(robots.len(), 1);
    assert!(
        (robots[0][0] - 1.8028).abs() < 1e-4
            && (robots[0][1] + 33.69).abs() < 0.01
            && (robots[0][2] - 90.0).abs() < 1e-9
    );
    // A robot facing the partition with a target on its other side.
    let s = hall(&[Pose::new(4.1, 3.7, 0.0)], &[Point::new(5.6, 3.7)]);
    let mut world = World::new(&s, &SimConfig::default());
    assert!(
        tracks_of(&mut world, 0, ID_TARGET).is_empty(),
        "the partition hides it"
    );
    let s = hall(&[Pose::new(4.1, 2.0, 0.0)], &[Point::new(5.6, 2.0)]);
    let mut world = World::new(&s, &SimConfig::default());
    assert_eq!(
        tracks_of(&mut world, 0, ID_TARGET).len(),
        1,
        "seen through the doorway"
    );
}

#[test]
fn the_laser_reports_the_nearest_wall_per_sector_and_the_doorways_in_sight() {
    // Facing north 1.5 m below the north wall (face at y = 4.5); the west
    // wall's face is 1.0 m to the left.
    let s = hall(&[Pose::new(1.5, 3.0, FRAC_PI_2)], &[Point::new(8.0, 2.5)]);
    let mut world = World::new(&s, &SimConfig::default());
    let walls = tracks_of(&mut world, 0, ID_OBSTACLE);
    assert!(walls.iter().all(|t| t[0] <= 4.0 && t[1].abs() <= 90.0));
    let front = walls.iter().find(|t| t[1].abs() < 18.0).unwrap();
    // The middle ray of the middle sector points straight at the wall.
    assert!((front[0] - 1.5).abs() < 1e-9, "{front:?}");
    assert!((front[2].abs() - 180.0).abs() < 1e-9, "faced head-on");
    let left = walls.iter().find(|t| t[1] > 54.0).unwrap();
    assert!(
        (left[2] + 90.0).abs() < 1e-9,
        "the west wall's normal points east: to our right"
    );
    // The doorway (centre (4.75, 2.0)) from (2.0, 2.0) facing east: ahead,
    // its axis points away from us.
    let s = hall(&[Pose::new(2.0, 2.0, 0.0)], &[Point::new(8.0, 2.5)]);
    let mut world = World::new(&s, &SimConfig::default());
    let doors = tracks_of(&mut world, 0, ID_OPENING);
    assert_eq!(doors.len(), 1);
    assert!(
        (doors[0][0] - 2.75).abs() < 1e-9 && doors[0][1].abs() < 1e-9 && doors[0][2].abs() < 1e-9
    );
    // Facing west, the doorway is behind us.
    let s = hall(
        &[Pose::new(2.0, 2.0, std::f64::consts::PI)],
        &[Point::new(8.0, 2.5)],
    );
    let mut world = World::new(&s, &SimConfig::default());
    assert!(tracks_of(&mut world, 0, ID_OPENING).is_empty());
    // Tracks come nearest first.
    let p = world.percept_of(0);
    let ranges: Vec<f64> = (0..p.n_tracks()).map(|k| p.track(k)[0]).collect();
    assert!(ranges.windows(2).all(|w| w[0] <= w[1]), "{ranges:?}");
    assert_eq!(p.sensors[2], ranges.len() as f64);
}

/// Drives straight to the target and consumes it once it is in the gripper.
struct Fetch;

impl Controller for Fetch {
    fn decide(
        &mut self,
        _: usize,
        _: usize,
        p: &srm_runtime::Percept,
        _: &mut rand_chacha::ChaCha8Rng,
    ) -> Option<Command> {
        let action = if p.sensors[1] == 1.0 {
            ActionKind::ConsumeTarget
        } else if (0..p.n_tracks()).any(|k| p.track(k)[ATTR_IDENTITY] == ID_TARGET) {
            ActionKind::ApproachTarget { speed: 0.5 }
        } else {
            ActionKind::TurnLeft {
                speed: 0.0,
                turn_rate: 30.0,
            }
        };
        Some(Command {
            action,
            witness: None,
        })
    }
}

#[test]
fn consuming_a_target_in_the_gripper_clears_it_and_ends_the_episode() {
    let s = hall(&[Pose::new(2.0, 2.5, FRAC_PI_2)], &[Point::new(3.5, 2.0)]);
    let mut world = World::new(&s, &SimConfig::default());
    assert_eq!(world.percept_of(0).sensors[1], 0.0);
    let out = world.run_episode(&mut Fetch);
    assert_eq!((out.cleared, out.detected, out.total), (1, 1, 1));
    assert!(out.steps < 200 && out.steps == world.t());
    assert_eq!(out.reward, 1.0, "cleared within half of t_max");
    // Consuming with an empty gripper does nothing.
    let mut world = World::new(&s, &SimConfig::default());
    let out = world.run_episode(&mut Constant(Some(ActionKind::ConsumeTarget)));
    assert_eq!((out.cleared, out.detected, out.steps), (0, 0, 400));
    assert_eq!(out.reward, 0.0);
}

fn trace_bytes(seed: u64, episode: u64, noise: Option<NoiseConfig>) -> Vec<u8> {
    let scenario = builtin_setup("1").unwrap().scenarios[2].clone();
    let config = SimConfig {
        noise,
        trace: true,
        ..SimConfig::default()
    };
    let mut world = World::new(&scenario, &config);
    world.reset(seed, episode);
    let out = world.run_episode(&mut RandomActions);
    let mut bytes = Vec::new();
    for i in 0..scenario.robots.len() {
        for p in world.trajectory(i) {
            for v in [p.position.x, p.position.y, p.heading] {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    bytes.extend_from_slice(&out.reward.to_le_bytes());
    bytes
}

#[test]
fn the_same_seed_gives_the_same_trajectories_byte_for_byte() {
    let a = trace_bytes(11, 3, None);
    assert_eq!(a.len(), 10 * 1001 * 24 + 8);
    assert_eq!(a, trace_bytes(11, 3, None));
    assert_ne!(a, trace_bytes(11, 4, None));
    assert_ne!(a, trace_bytes(12, 3, None));
    let noisy = trace_bytes(11, 3, Some(NoiseConfig::default()));
    assert_eq!(noisy, trace_bytes(11, 3, Some(NoiseConfig::default())));
    assert_ne!(noisy, a);
    // A reset world replays the episode exactly.
    let scenario = builtin_setup("1").unwrap().scenarios[2].clone();
    let mut world = World::new(&scenario, &SimConfig::default());
    world.reset(5, 1);
    let first = world.run_episode(&mut RandomActions);
    world.reset(5, 2);
    world.run_episode(&mut RandomActions);
    world.reset(5, 1);
    assert_eq!(world.run_episode(&mut RandomActions), first);
}
