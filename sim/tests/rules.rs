//! Robots driven by compiled rulebases: `stdlib/apriori.srm` checks clean,
//! runs, records experience, and beats a random rulebase on setup 1.

use srm_compiler::check::check_source;
use srm_compiler::lower::lower;
use srm_runtime::Program;
use srm_sim::{RuleController, Scenario, SimConfig, World, builtin_setup};

/// Compiles a rule file of the repository; `clean`: not even a warning.
fn compile(path: &str, clean: bool) -> Program {
    let text =
        std::fs::read_to_string(format!("{}/../{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let (_, checked) = check_source(&text, &|p| Err(format!("no file {p}")));
    assert!(!checked.has_errors(), "{path}: {:?}", checked.diagnostics);
    assert!(
        !clean || checked.diagnostics.is_empty(),
        "{path} must check clean: {:?}",
        checked.diagnostics
    );
    lower(&checked.rules, &checked.vocab)
}

fn mean_reward(program: &Program) -> f64 {
    let setup = builtin_setup("1").unwrap();
    let strengths = program.strengths().to_vec();
    let mut sum = 0.0;
    for s in &setup.scenarios {
        let mut world = World::new(s, &SimConfig::default());
        let mut c = RuleController::new(program, &strengths, s.robots.len()).unwrap();
        sum += world.run_episode(&mut c).reward;
    }
    sum / setup.scenarios.len() as f64
}

#[test]
fn the_a_priori_rules_beat_a_random_rulebase_on_setup_1() {
    let apriori = compile("stdlib/apriori.srm", true);
    let random = compile("examples/random_rulebase.srm", false);
    let (a, r) = (mean_reward(&apriori), mean_reward(&random));
    assert!(a > r + 0.2, "a priori {a:.3} vs random {r:.3}");
}

/// A controller of `program` recording into a pool of `capacity` states,
/// and the world of `s`.
fn pooled<'p>(program: &'p Program, s: &Scenario, capacity: usize) -> (RuleController<'p>, World) {
    let strengths = program.strengths().to_vec();
    let c = RuleController::new(program, &strengths, s.robots.len()).unwrap();
    let pool = c.new_pool(capacity);
    (c.with_pool(pool), World::new(s, &SimConfig::default()))
}

#[test]
fn every_decision_is_recorded_in_the_experience_pool() {
    let program = compile("stdlib/apriori.srm", true);
    let s = &builtin_setup("6").unwrap().scenarios[0];
    let (mut c, mut world) = pooled(&program, s, 256);
    world.reset(3, 0);
    for _ in 0..200 {
        world.step(&mut c);
    }
    let pool = c.take_pool().unwrap();
    assert_eq!(pool.steps, 200 * s.robots.len() as u64);
    // `Wander` has no condition: some rule always matches and fires.
    assert_eq!(pool.unmatched_steps, 0);
    assert_eq!(pool.fired.iter().sum::<u64>(), pool.steps);
    let wander = program.rule_index("Wander").unwrap();
    assert_eq!(pool.active_steps[wander], pool.steps);
    assert!(
        pool.active_steps
            .iter()
            .zip(&pool.fired)
            .all(|(a, f)| a >= f)
    );
    assert_eq!(pool.matched().count(), 256);
    for r in pool.matched() {
        let fired = r.fired.unwrap();
        assert!(
            r.active[fired / 64] & (1 << (fired % 64)) != 0,
            "the fired rule is active"
        );
        assert_eq!(
            r.sensors[2] as usize * 4,
            r.tracks.len(),
            "No_of_tracks matches the tracks kept"
        );
    }
}

#[test]
fn programs_for_another_vocabulary_are_refused() {
    let text = "SENSOR Battery : real [0, 1]\nTRACK Range : real [0, 4]\nACTION Stop\nRULE R (strength = 0.5) THEN Action = Stop\n";
    let (_, checked) = check_source(text, &|p| Err(format!("no file {p}")));
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    let program = lower(&checked.rules, &checked.vocab);
    let strengths = program.strengths().to_vec();
    let e = RuleController::new(&program, &strengths, 1).err().unwrap();
    assert!(e.starts_with("the simulator fills the sensors"), "{e}");
}

/// Scenario 4 of setup 1, cleared by the a priori rules before its end:
/// the animation's targets change colour in the steps the evaluator
/// recorded, and every target cleared ends green.
#[test]
fn an_animated_episode_shows_each_target_cleared_when_it_was() {
    let program = compile("stdlib/apriori.srm", true);
    let strengths = program.strengths().to_vec();
    let scenario = builtin_setup("1").unwrap().scenarios[4].clone();
    let config = SimConfig {
        trace: true,
        ..SimConfig::default()
    };
    let mut world = World::new(&scenario, &config);
    let mut c = RuleController::new(&program, &strengths, scenario.robots.len()).unwrap();
    let out = world.run_episode(&mut c);
    assert_eq!(out.cleared, out.total, "scenario 4 is cleared");
    let svg = srm_sim::animation::animate(&world, None, 10.0);
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let targets: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("animate") && n.attribute("attributeName") == Some("fill"))
        .filter(|n| {
            n.attribute("values")
                .is_some_and(|v| v.starts_with("none;"))
        })
        .collect();
    assert_eq!(targets.len(), out.total, "every target changes colour");
    let e = world.evaluator();
    for (k, a) in targets.iter().enumerate() {
        let at = |step: usize| format!("{:.4}", ((step + 1) as f64 / out.steps as f64).min(1.0));
        let times: Vec<&str> = a.attribute("keyTimes").unwrap().split(';').collect();
        let cleared = e.cleared_at[k].unwrap();
        assert_eq!(
            times.last().copied(),
            Some(at(cleared).as_str()),
            "target {k}"
        );
        assert!(
            a.attribute("values").unwrap().ends_with("#2a9d4b"),
            "target {k} ends cleared"
        );
        if e.detected_at[k] != e.cleared_at[k] {
            assert_eq!(times[1], at(e.detected_at[k].unwrap()), "target {k}");
        }
    }
}

/// Each robot's part of an episode: its counts add up to the pool's, and
/// its difference reward lies in [0, r], positive for some robot when the
/// team cleared anything (the a priori rules clear targets of setup 1).
#[test]
fn each_robot_s_part_adds_up_to_the_team_s() {
    let program = compile("stdlib/apriori.srm", true);
    let s = &builtin_setup("1").unwrap().scenarios[0];
    let (mut c, mut world) = pooled(&program, s, 16);
    let out = world.run_episode(&mut c);
    let pool = c.take_pool().unwrap();
    let robots = s.robots.len();
    for r in 0..program.n_rules() {
        let active: u64 = (0..robots).map(|i| pool.robot_active(i)[r]).sum();
        let fired: u64 = (0..robots).map(|i| pool.robot_fired(i)[r]).sum();
        assert_eq!((active, fired), (pool.active_steps[r], pool.fired[r]));
    }
    for i in 0..robots {
        let steps: u64 = pool.robot_fired(i).iter().sum();
        assert_eq!(steps, out.steps as u64, "robot {i} fired a rule every step");
    }
    assert!(out.cleared > 0, "{out:?}");
    let d: Vec<f64> = world.robot_parts().iter().map(|p| p.difference).collect();
    assert_eq!(d.len(), robots);
    assert!(d.iter().all(|&d| (0.0..=out.reward).contains(&d)), "{d:?}");
    assert!(d.iter().any(|&d| d > 0.0), "{d:?}");
}
