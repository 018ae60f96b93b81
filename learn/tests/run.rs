//! Learning runs with a stand-in evaluator. The final choice (`choose.rs`):
//! each candidate is scored on the same fresh episodes, the best mean wins
//! (the earliest on a tie), its rule counts come from those episodes, the
//! thread count changes nothing, and a long run keeps a bounded number of
//! candidates. The pick among independent runs (`runs.rs`) scores each
//! run's result on episodes no run chose on. Rule names stay unique whatever
//! the a priori rules are named.

use std::sync::Mutex;

use srm_compiler::ast::Item;
use srm_compiler::check::standard_vocabulary;
use srm_learn::checkpoint::Checkpoint;
use srm_learn::config::Config;
use srm_learn::create::Operator;
use srm_learn::evaluate::{Episode, Evaluate, Evaluation};
use srm_learn::expectations::Expectations;
use srm_learn::learn_rules::{Learner, MAX_CANDIDATES, Progress};
use srm_learn::rulebase::{LearnedRule, Lineage, Rulebase};
use srm_runtime::Program;

/// Rewards the first rule's strength plus a share of the episode key that
/// is the same for every rulebase; records the episodes it was asked for.
struct ByStrength {
    episodes: Mutex<Vec<Episode>>,
}

impl Evaluate for ByStrength {
    fn evaluate(&self, program: &Program, strengths: &[f64], episode: Episode) -> Evaluation {
        self.episodes.lock().unwrap().push(episode);
        let n = program.n_rules();
        Evaluation {
            reward: strengths[0] + (episode.key % 1000) as f64 / 10_000.0,
            active: vec![3; n],
            fired: vec![1; n],
            states: Vec::new(),
            robots: Vec::new(),
        }
    }
}

/// A rulebase of one rule `name` of strength `strength`.
fn rulebase(name: &str, strength: f64) -> Rulebase {
    rulebase_doing(name, strength, "MoveStraight (Speed = 0.5)")
}

/// A rulebase of one rule `name` of strength `strength` doing `action`.
fn rulebase_doing(name: &str, strength: f64, action: &str) -> Rulebase {
    let src = format!("RULE {name} (strength = {strength}) THEN Action = {action}");
    let (file, diags) = srm_compiler::parse(&src);
    assert!(diags.is_empty(), "{diags:?}");
    let Some(Item::Rule(rule)) = file.items.into_iter().next() else {
        panic!("one rule")
    };
    let lineage = Lineage {
        operator: Operator::Apriori,
        parent: None,
        born: 0,
    };
    let rule = LearnedRule::new(rule, &standard_vocabulary(), lineage).unwrap();
    Rulebase {
        rules: vec![rule],
        fitness: Some(0.9),
    }
}

fn config(final_episodes: usize) -> Config {
    let mut c = Config {
        scenarios: vec![0, 1, 2],
        ..Config::default()
    };
    c.ga.final_episodes = final_episodes;
    c
}

/// Runs `job` with a learner over `config` in a pool of `threads` threads;
/// its result and the episodes it asked for, sorted.
fn with_learner<T: Send>(
    config: &Config,
    threads: usize,
    job: impl FnOnce(&Learner) -> T + Send,
) -> (T, Vec<Episode>) {
    with_expectations(config, &Expectations::default(), threads, job)
}

/// [`with_learner`] with expectations.
fn with_expectations<T: Send>(
    config: &Config,
    expects: &Expectations,
    threads: usize,
    job: impl FnOnce(&Learner) -> T + Send,
) -> (T, Vec<Episode>) {
    let evaluator = ByStrength {
        episodes: Mutex::new(Vec::new()),
    };
    let learner = Learner {
        config,
        vocab: standard_vocabulary(),
        apriori: &[],
        expects,
        evaluator: &evaluator,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let result = pool.install(|| job(&learner));
    let mut episodes = evaluator.episodes.into_inner().unwrap();
    episodes.sort_by_key(|e| (e.scenario, e.key));
    (result, episodes)
}

/// Runs the choice among `candidates` in a pool of `threads` threads.
fn choose(
    config: &Config,
    candidates: &[(Rulebase, usize)],
    threads: usize,
) -> (Option<srm_learn::choose::Choice>, Vec<Episode>) {
    with_learner(config, threads, |l| l.choose(candidates, &|_: Progress| {}))
}

#[test]
fn the_best_mean_wins_and_the_earliest_on_a_tie() {
    let c = config(4);
    let candidates = vec![
        (rulebase("Weak", 0.3), 2),
        (rulebase("Strong", 0.7), 5),
        (rulebase("AsStrong", 0.7), 9),
    ];
    let (choice, episodes) = choose(&c, &candidates, 2);
    let choice = choice.expect("a choice");
    assert_eq!(choice.generation, 5, "the earliest of the two best");
    assert_eq!(choice.rulebase.rules[0].name(), "Strong");
    assert_eq!(
        choice.rulebase.fitness,
        Some(0.9),
        "the learning fitness is kept"
    );
    let s = choice.scored;
    assert_eq!((s.candidates, s.episodes), (3, 12));
    // 4 episodes per scenario, each candidate on the same ones.
    assert_eq!(episodes.len(), 3 * 12);
    for scenario in 0..3 {
        let keys: Vec<u64> = episodes
            .iter()
            .filter(|e| e.scenario == scenario)
            .map(|e| e.key)
            .collect();
        assert_eq!(keys.len(), 12);
        for k in keys.chunks(3) {
            assert!(k.iter().all(|&x| x == k[0]), "{keys:?}");
        }
        assert_ne!(keys[0], keys[3], "different episodes within a scenario");
    }
    let noise: f64 = episodes
        .iter()
        .step_by(3)
        .map(|e| (e.key % 1000) as f64 / 10_000.0)
        .sum::<f64>()
        / 12.0;
    assert!((s.mean - (0.7 + noise)).abs() < 1e-12, "{s:?}");
    assert!(s.std > 0.0);
    let stats = choice.rulebase.rules[0].stats;
    assert_eq!((stats.active, stats.fired), (36, 12));
}

/// The expectations of `src`, a file of `EXPECT`s.
fn expectations(src: &str) -> Expectations {
    let (file, diags) = srm_compiler::parse(src);
    assert!(diags.is_empty(), "{diags:?}");
    let written = file
        .items
        .into_iter()
        .filter_map(|i| match i {
            Item::Expect(e) => Some(e),
            _ => None,
        })
        .collect();
    Expectations::new(written, &standard_vocabulary()).unwrap()
}

#[test]
fn the_choice_and_the_pick_take_the_best_that_meets_the_expectations() {
    let c = config(2);
    let candidates = vec![
        (rulebase("Strong", 0.7), 2),
        (
            rulebase_doing("Turner", 0.3, "TurnLeft (Speed = 0, Turn_rate = 30)"),
            5,
        ),
        (
            rulebase_doing("Spinner", 0.2, "TurnLeft (Speed = 0, Turn_rate = 20)"),
            6,
        ),
    ];
    let turn = expectations("EXPECT Turn IF Stall = true THEN Action = TurnLeft");
    let (choice, _) = with_expectations(&c, &turn, 2, |l| l.choose(&candidates, &|_| {}));
    let choice = choice.unwrap();
    assert_eq!(
        choice.rulebase.rules[0].name(),
        "Turner",
        "weaker, but it turns"
    );
    assert_eq!(
        choice.scored.candidates, 3,
        "all scored, only some eligible"
    );
    let (pick, _) = with_expectations(&c, &turn, 1, |l| l.pick(&candidates, &|_| {}));
    assert_eq!(pick.unwrap().run, 1);
    // When none meets them, the best of all.
    let consume = expectations("EXPECT Eat THEN Action = ConsumeTarget");
    let (choice, _) = with_expectations(&c, &consume, 2, |l| l.choose(&candidates, &|_| {}));
    assert_eq!(choice.unwrap().rulebase.rules[0].name(), "Strong");
}

#[test]
fn the_thread_count_changes_nothing() {
    let c = config(3);
    let candidates: Vec<(Rulebase, usize)> = (0..6)
        .map(|i| {
            (
                rulebase(&format!("R{i}"), f64::from(i % 4) / 4.0),
                i as usize + 1,
            )
        })
        .collect();
    let (one, _) = choose(&c, &candidates, 1);
    let (two, _) = choose(&c, &candidates, 2);
    assert_eq!(one, two);
    assert_eq!(one.map(|c| c.generation), Some(4));
}

#[test]
fn no_choice_without_episodes_or_candidates() {
    let candidates = vec![(rulebase("Only", 0.5), 1)];
    assert_eq!(choose(&config(0), &candidates, 1).0, None);
    assert_eq!(choose(&config(2), &[], 1).0, None);
    let (one, episodes) = choose(&config(2), &candidates, 1);
    assert_eq!(one.map(|c| c.generation), Some(1));
    assert_eq!(episodes.len(), 6);
}

#[test]
fn the_pick_among_runs_scores_each_result_on_episodes_of_its_own() {
    let c = config(2);
    let results = vec![
        (rulebase("RunA", 0.4), 7),
        (rulebase("RunB", 0.8), 3),
        (rulebase("RunC", 0.6), 15),
    ];
    let pick = |threads| with_learner(&c, threads, |l| l.pick(&results, &|_: Progress| {}));
    let (one, episodes) = pick(1);
    assert_eq!(pick(2).0, one, "the thread count changes nothing");
    let p = one.expect("a pick");
    assert_eq!((p.run, p.choice.generation), (1, 3));
    assert_eq!(p.choice.rulebase.rules[0].name(), "RunB");
    assert_eq!(p.scores.len(), 3);
    assert_eq!(p.scores[1].mean, p.choice.scored.mean);
    assert_eq!(p.scores[1].n, 6);
    // The same noise for every run: the means differ by the strengths.
    assert!((p.scores[1].mean - p.scores[0].mean - 0.4).abs() < 1e-12);
    assert_eq!(episodes.len(), 3 * 6 + 6, "and the winner once more");
    assert_eq!(p.held_out.n, 6);
    // Every run on the pick's 6 episodes, the winner alone on 6 others.
    let mut times = std::collections::BTreeMap::new();
    for e in &episodes {
        *times.entry(e.key).or_insert(0) += 1;
    }
    let mut counts: Vec<i32> = times.into_values().collect();
    counts.sort();
    assert_eq!(
        counts,
        [1, 1, 1, 1, 1, 1, 3, 3, 3, 3, 3, 3],
        "held out from the pick"
    );
    // Not the episodes the final choice of run 0 (the same seed) ran.
    let (_, chosen_on) = choose(&c, &results[..1], 1);
    let keys = |es: &[Episode]| es.iter().map(|e| e.key).collect::<Vec<_>>();
    assert!(
        keys(&episodes)
            .iter()
            .all(|k| !keys(&chosen_on).contains(k))
    );
    // The fake evaluator's reward is the strength plus the episode's noise:
    // on other episodes, the same rulebase scores otherwise.
    assert_ne!(p.held_out.mean, p.choice.scored.mean);
    assert!((p.held_out.mean - 0.8).abs() < 0.5, "{:?}", p.held_out);

    assert_eq!(
        with_learner(&config(0), 1, |l| l.pick(&results, &|_: Progress| {})).0,
        None,
        "nothing to compare the runs on"
    );
}

#[test]
fn run_k_is_the_configuration_k_seeds_on() {
    let mut c = config(2);
    assert_eq!(srm_learn::runs::run_config(&c, 0), c);
    c.seed = u64::MAX;
    let third = srm_learn::runs::run_config(&c, 2);
    assert_eq!(third.seed, 1);
    assert_eq!(
        Config {
            seed: c.seed,
            ..third
        },
        c
    );
}

/// A learner over `c` starting from `apriori`, run to the end.
fn run_to_the_end(c: &Config, apriori: &[srm_compiler::ast::Rule]) -> Checkpoint {
    run_expecting(c, apriori, &Expectations::default())
}

/// [`run_to_the_end`], holding the rulebases to `expects`.
fn run_expecting(
    c: &Config,
    apriori: &[srm_compiler::ast::Rule],
    expects: &Expectations,
) -> Checkpoint {
    let evaluator = ByStrength {
        episodes: Mutex::new(Vec::new()),
    };
    let learner = Learner {
        config: c,
        vocab: standard_vocabulary(),
        apriori,
        expects,
        evaluator: &evaluator,
    };
    learner
        .run(learner.initial().unwrap(), &|_| {}, &mut |_| {
            Ok::<(), ()>(())
        })
        .unwrap()
}

#[test]
fn rulebases_that_fail_an_expectation_get_a_rule_that_meets_it() {
    let mut c = config(1);
    c.ga.population = 3;
    c.ga.generations = 3;
    c.ga.elitism = 1;
    c.ga.initial_random_rules = 0;
    let src = "EXPECT Consume IF Target_in_gripper = true THEN Action = ConsumeTarget\n\
               EXPECT Unstall IF Stall = true AND Target_in_gripper = false \
               THEN NOT Action = {MoveStraight, ApproachTarget, ApproachOpening}";
    let expects = expectations(src);
    let apriori = vec![rulebase("Go", 0.8).rules.remove(0).rule];
    let vocab = standard_vocabulary();
    let state = run_expecting(&c, &apriori, &expects);
    // Every rulebase scored in the last generation meets them: the elite
    // was made to in an earlier one, the others in this one.
    for rb in &state.population {
        assert!(expects.met_by(rb, &vocab), "{}", rb.to_srm(&[]));
        let made: Vec<&str> = rb
            .rules
            .iter()
            .filter(|r| r.lineage.operator == Operator::Require)
            .filter_map(|r| r.lineage.parent.as_deref())
            .collect();
        for e in ["Consume", "Unstall"] {
            assert!(
                made.iter().filter(|&&m| m == e).count() <= 1,
                "the latest only"
            );
        }
        assert!(made.contains(&"Consume"), "a rule was made to consume");
    }
    let (best, _) = state.result().unwrap();
    assert!(expects.met_by(best, &vocab));
    // The same run without them is the paper's, and fails them.
    let plain = run_to_the_end(&c, &apriori);
    assert!(!expects.met_by(plain.result().unwrap().0, &vocab));
}

#[test]
fn rule_names_stay_unique_when_a_priori_rules_have_the_learners_names() {
    let mut c = config(1);
    c.ga.population = 3;
    c.ga.generations = 4;
    c.ga.create_per_generation = 3;
    c.ga.initial_random_rules = 2;
    // Names this run gives its own rules, as an earlier run's best.srm has.
    let names = [
        "Random_0_0_0",
        "Random_0_0_0_2",
        "Random_0_1_1",
        "Mutant_1_0_0",
        "Cover_1_1_0",
    ];
    let apriori: Vec<_> = names
        .iter()
        .enumerate()
        .map(|(k, n)| rulebase(n, 0.9 - 0.1 * k as f64).rules.remove(0).rule)
        .collect();
    let evaluator = ByStrength {
        episodes: Mutex::new(Vec::new()),
    };
    let learner = Learner {
        config: &c,
        vocab: standard_vocabulary(),
        apriori: &apriori,
        expects: &Expectations::default(),
        evaluator: &evaluator,
    };
    let initial = learner.initial().unwrap();
    let first: Vec<&str> = initial.population[0]
        .rules
        .iter()
        .map(|r| r.name())
        .collect();
    assert_eq!(
        first,
        [
            "Random_0_0_0",
            "Random_0_0_0_2",
            "Random_0_1_1",
            "Mutant_1_0_0",
            "Cover_1_1_0"
        ]
        .into_iter()
        .chain(["Random_0_0_0_3", "Random_0_0_1"])
        .collect::<Vec<_>>()
    );
    let state = run_to_the_end(&c, &apriori);
    let rulebases = initial.population.iter().chain(&state.population);
    for rb in rulebases.chain(state.candidates.iter().map(|(rb, _)| rb)) {
        let mut seen: Vec<&str> = rb.rules.iter().map(|r| r.name()).collect();
        seen.sort_unstable();
        let n = seen.len();
        seen.dedup();
        assert_eq!(seen.len(), n, "a name twice in {seen:?}");
    }
}

#[test]
fn a_long_run_keeps_the_fittest_candidates_only() {
    let mut c = config(1);
    c.ga.population = 2;
    c.ga.generations = MAX_CANDIDATES + 8;
    c.rl.max_episodes = 1;
    let apriori = vec![rulebase("Start", 0.5).rules.remove(0).rule];
    let state = run_to_the_end(&c, &apriori);
    assert_eq!(state.generation, MAX_CANDIDATES + 8);
    assert_eq!(
        state.candidates.len(),
        MAX_CANDIDATES,
        "the cap was reached"
    );
    // In generation order, and none less fit than one left out: the best
    // fitness ever scored is among them.
    assert!(state.candidates.windows(2).all(|w| w[0].1 < w[1].1));
    let best = state.best.as_ref().unwrap().0.fitness;
    assert!(state.candidates.iter().any(|(rb, _)| rb.fitness == best));
    assert!(state.choice.is_some());
}

/// `state` with its wall times left out, which are all that differ
/// between two runs of one configuration.
fn without_times(mut state: Checkpoint) -> Checkpoint {
    state.log.iter_mut().for_each(|r| r.seconds = 0.0);
    state
}

#[test]
fn a_finished_run_continued_for_more_generations_ends_as_a_longer_run() {
    let apriori =
        srm_compiler::parse("RULE Go (strength = 0.5)\nTHEN Action = MoveStraight (Speed = 0.5)\n")
            .0;
    let apriori: Vec<_> = (apriori.items.into_iter())
        .filter_map(|i| match i {
            Item::Rule(r) => Some(r),
            _ => None,
        })
        .collect();
    let mut short = config(2);
    short.ga.population = 4;
    short.ga.generations = 2;
    short.ga.stop_at_fitness = 2.0;
    let mut long = short.clone();
    long.ga.generations = 5;
    let finished = run_to_the_end(&short, &apriori);
    assert!(finished.finished(&short) && finished.choice.is_some());

    let evaluator = ByStrength {
        episodes: Mutex::new(Vec::new()),
    };
    let expects = Expectations::default();
    let learner = |config| Learner {
        config,
        vocab: standard_vocabulary(),
        apriori: &apriori,
        expects: &expects,
        evaluator: &evaluator,
    };
    let longer = learner(&long);
    let extended = longer
        .extended(finished.clone())
        .expect("a shorter run of it");
    assert_eq!(extended.config_fingerprint, longer.fingerprint());
    assert!(!extended.done && extended.choice.is_none());
    let continued = (longer.run(extended, &|_| {}, &mut |_| Ok::<(), ()>(()))).unwrap();
    assert_eq!(
        without_times(continued),
        without_times(run_to_the_end(&long, &apriori))
    );

    // Only a finished, shorter run of the same configuration continues.
    assert_eq!(
        learner(&short).extended(finished.clone()),
        None,
        "as long already"
    );
    let mut other = long.clone();
    other.rl.learning_rate = 0.3;
    assert_eq!(
        learner(&other).extended(finished.clone()),
        None,
        "another configuration"
    );
    let mut unfinished = finished.clone();
    unfinished.done = false;
    assert_eq!(longer.extended(unfinished), None);
    // One whose last generation also reached `stop_at_fitness` stops there
    // in the longer run too: it is that run's end already.
    let mut reached = short.clone();
    reached.ga.generations = 1;
    reached.ga.stop_at_fitness = 0.0;
    let stopped = run_to_the_end(&reached, &apriori);
    let mut reached_long = reached.clone();
    reached_long.ga.generations = 3;
    let same = learner(&reached_long).extended(stopped.clone()).unwrap();
    assert!(same.finished(&reached_long));
    let straight = run_to_the_end(&reached_long, &apriori);
    assert_eq!((straight.generation, straight.choice.is_some()), (1, true));
    assert_eq!(without_times(same), without_times(straight));
}
