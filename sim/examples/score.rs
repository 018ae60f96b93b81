//! Scores a rule file on a built-in setup: every scenario, mean ± std.
//!
//! `cargo run --release -p srm-sim --example score -- RULES.srm [SETUP] [SEEDS] [DT]`

use srm_compiler::check::check_source;
use srm_compiler::lower::lower;
use srm_sim::{RuleController, SimConfig, World, builtin_setup};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args
        .first()
        .expect("usage: score RULES.srm [SETUP] [SEEDS] [DT]");
    let setup = args.get(1).map_or("1", String::as_str);
    let seeds: u64 = args.get(2).map_or(1, |s| s.parse().unwrap());
    let mut config = SimConfig {
        trace: std::env::var_os("SCORE_SVG").is_some(),
        ..SimConfig::default()
    };
    if let Some(dt) = args.get(3) {
        config.dt = dt.parse().unwrap();
    }
    let text = std::fs::read_to_string(path).unwrap();
    let (_, checked) = check_source(&text, &|p| Err(format!("cannot read {p}")));
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    let program = lower(&checked.rules, &checked.vocab);
    let strengths = program.strengths().to_vec();
    let setup = builtin_setup(setup).unwrap();
    let mut rewards = Vec::new();
    for s in &setup.scenarios {
        let mut world = World::new(s, &config);
        for seed in 0..seeds {
            let mut c = RuleController::new(&program, &strengths, s.robots.len()).unwrap();
            world.reset(seed, 0);
            let o = world.run_episode(&mut c);
            if let Ok(dir) = std::env::var("SCORE_SVG") {
                let file = format!("{dir}/{}.svg", s.name.replace(' ', "_"));
                std::fs::write(file, srm_sim::svg::render(&world)).unwrap();
            }
            println!(
                "{}: seed {seed}: cleared {} detected {} of {} in {} steps: {:.3}",
                s.name, o.cleared, o.detected, o.total, o.steps, o.reward
            );
            rewards.push(o.reward);
        }
    }
    let n = rewards.len() as f64;
    let mean = rewards.iter().sum::<f64>() / n;
    let sd = (rewards.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
    println!("mean {mean:.3} ± {sd:.3} over {} episodes", rewards.len());
}
