//! Scores the a priori rules and random rulebases on a setup:
//! `cargo run --release -p srm-learn --example baselines [SETUP] [SEEDS]`.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::check::{check_rule, standard_vocabulary};
use srm_compiler::cond::CheckedRule;
use srm_learn::assess::{Summary, rewards};
use srm_learn::sim_eval::SimEvaluator;

fn main() {
    let mut args = std::env::args().skip(1);
    let setup = args.next().unwrap_or_else(|| "1".to_string());
    let n_seeds: u64 = args
        .next()
        .map_or(5, |s| s.parse().expect("SEEDS is a number"));
    let seeds: Vec<u64> = (1..=n_seeds).collect();
    let vocab = standard_vocabulary();
    let eval = SimEvaluator::for_setup(&setup, None, None, 0xA55E55, &vocab).expect("setup");
    // The rewards of checked rules over every scenario and seed.
    let score = |rules: &[CheckedRule]| {
        let program = srm_compiler::lower::lower(rules, &vocab);
        let strengths: Vec<f64> = rules.iter().map(|r| r.strength).collect();
        rewards(
            &eval,
            eval.n_scenarios(),
            &program,
            &strengths,
            &seeds,
            &|| {},
        )
        .0
    };

    let apriori = srm_learn::apriori_rules().expect("apriori checks");
    let checked: Vec<_> = apriori
        .iter()
        .map(|r| check_rule(r, &vocab).unwrap())
        .collect();
    let r = score(&checked);
    println!("apriori on setup {setup}: {}", Summary::of(&r));

    let mut all = Vec::new();
    for k in 0..20 {
        let mut rng = ChaCha8Rng::seed_from_u64(k);
        let rules: Vec<_> = (0..8)
            .map(|i| {
                let rule = srm_learn::create::random_rule(&vocab, &format!("R{i}"), 0.5, &mut rng);
                check_rule(&rule, &vocab).unwrap()
            })
            .collect();
        all.extend(score(&rules));
    }
    println!(
        "20 random rulebases of 8 rules on setup {setup}: {}",
        Summary::of(&all)
    );
}
