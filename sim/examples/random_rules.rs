//! Writes a random rulebase over the standard vocabulary as `.srm` text:
//! the kind of rules the paper's learner starts from besides the a priori
//! ones. Each rule has a random action with random parameters, a random
//! strength, sometimes an own-sensor test, and usually an `EXIST` group of
//! one or two track tests (always naming the identity an action `NEEDS`).
//!
//! `cargo run -p srm-sim --example random_rules -- SEED RULES > FILE.srm`

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn main() {
    let mut args = std::env::args().skip(1);
    let seed: u64 = args
        .next()
        .map_or(1, |s| s.parse().expect("SEED is a number"));
    let n: usize = args
        .next()
        .map_or(10, |s| s.parse().expect("RULES is a number"));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    println!("// A random rulebase: `cargo run -p srm-sim --example random_rules -- {seed} {n}`.");
    println!("USE Pioneer3AT");
    let identities = ["Robot", "Target", "Obstacle", "Opening"];
    for k in 0..n {
        let action = rng.random_range(0..7);
        let speed = (rng.random_range(0.0..0.7f64) * 10.0).round() / 10.0;
        let turn = rng.random_range(0..=30);
        let (name, params, needs) = match action {
            0 => ("ConsumeTarget", String::new(), None),
            1 => (
                "AvoidObstacle",
                format!(" (Speed = {speed}, Turn_rate = {turn})"),
                None,
            ),
            2 => (
                "ApproachTarget",
                format!(" (Speed = {speed})"),
                Some("Target"),
            ),
            3 => (
                "ApproachOpening",
                format!(" (Speed = {speed})"),
                Some("Opening"),
            ),
            4 => (
                "TurnLeft",
                format!(" (Speed = {speed}, Turn_rate = {turn})"),
                None,
            ),
            5 => (
                "TurnRight",
                format!(" (Speed = {speed}, Turn_rate = {turn})"),
                None,
            ),
            _ => ("MoveStraight", format!(" (Speed = {speed})"), None),
        };
        let mut tests: Vec<String> = Vec::new();
        if rng.random_bool(0.5) {
            tests.push(match rng.random_range(0..3) {
                0 => format!("Stall = {}", rng.random_bool(0.5)),
                1 => format!("Target_in_gripper = {}", rng.random_bool(0.5)),
                _ => format!("No_of_tracks > {}", rng.random_range(0..8)),
            });
        }
        if needs.is_some() || rng.random_bool(0.7) {
            let mut group: Vec<String> = Vec::new();
            let identity = needs.unwrap_or(identities[rng.random_range(0..4)]);
            group.push(format!("Identity = {identity}"));
            if rng.random_bool(0.6) {
                group.push(format!("Range < {:.1}", rng.random_range(0.4..4.0f64)));
            }
            if rng.random_bool(0.5) {
                let lo = rng.random_range(-90..60);
                group.push(format!(
                    "Bearing = [{lo}, {}]",
                    rng.random_range(lo + 10..=90)
                ));
            }
            group.rotate_left(1);
            tests.push(format!("EXIST ({})", group.join(" AND ")));
        }
        let strength = (rng.random_range(0.05..0.95f64) * 100.0).round() / 100.0;
        println!("\nRULE Random{} (strength = {strength})", k + 1);
        if !tests.is_empty() {
            println!("IF    {}", tests.join(" AND "));
        }
        println!("THEN  Action = {name}{params}");
    }
}
