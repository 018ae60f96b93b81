//! `srmc diff OLD.srm NEW.srm [--setup ID]`: what changed between two
//! rulebases, rule by rule (alike, renamed, of another strength, changed,
//! removed, added; `srm_compiler::diff`), and with `--setup` what that does
//! to the robots: each rulebase drives the simulated team in turn while the
//! other is asked what it would have done (`srm_learn::compare`), and the
//! rewards are compared as `srmc assess` compares them.

mod decisions;
mod rules;

use std::path::Path;
use std::process::ExitCode;

use srm_compiler::ast::{File, Item, Rule};
use srm_compiler::check::Checked;
use srm_compiler::diff::{RuleDiff, decide_alike};
use srm_learn::compare::{Rules, compare};
use srm_learn::experiment::protocol::MAX_SEEDS;
use srm_learn::sim_eval::SimEvaluator;

use crate::cmd::assess::ASSESS_SEED;
use crate::cmd::build::checked_rules;
use crate::cmd::check::Color;
use crate::noise_args::NoiseArgs;
use crate::program_file::simulated;
use crate::world_files;

/// Compare two rulebases: rules alike, changed, removed and added, and with
/// --setup how often they decide alike on the simulated robots.
#[derive(clap::Args)]
pub struct Args {
    /// The rule file compared from (`-` reads standard input).
    old: String,
    /// The rule file compared to (`-` reads standard input), over the same
    /// vocabulary.
    new: String,
    /// Also run both on this setup (as `srmc assess --setup`), each driving
    /// in turn: how often the other would have done otherwise, where, and
    /// their rewards on the same episodes.
    #[arg(long, value_name = "ID")]
    setup: Option<String>,
    /// With --setup: episodes per scenario (seeds 1..=N), at most 10000.
    #[arg(long, default_value_t = 5, requires = "setup",
          value_parser = clap::value_parser!(u64).range(1..=MAX_SEEDS))]
    seeds: u64,
    #[command(flatten)]
    noise: NoiseArgs,
    /// Exit with 1 when the rulebases may decide some state otherwise (as
    /// `git diff --exit-code`); 0 when they choose among the same actions in
    /// every state.
    #[arg(long)]
    exit_code: bool,
    /// Colour in diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

/// A checked rule file: its name, its rules as written and as checked, in
/// the same order.
pub struct Side {
    name: String,
    written: Vec<Rule>,
    checked: Checked,
}

impl Side {
    fn read(file: &str, color: Color) -> Result<(Side, crate::load::Source), ExitCode> {
        let (source, checked) = checked_rules(file, color)?;
        let (ast, _) = source.check();
        let side = Side {
            name: source.name.clone(),
            written: written_rules(&ast, &checked),
            checked,
        };
        Ok((side, source))
    }
}

/// The syntax tree of each checked rule, found by its name's span.
fn written_rules(ast: &File, checked: &Checked) -> Vec<Rule> {
    checked
        .rules
        .iter()
        .filter_map(|c| {
            ast.items.iter().find_map(|i| match i {
                Item::Rule(r) if r.name.span == c.name_span => Some(r.clone()),
                _ => None,
            })
        })
        .collect()
}

pub fn run(args: Args) -> ExitCode {
    if args.old == "-" && args.new == "-" {
        eprintln!("error: standard input (`-`) can be read only once");
        return ExitCode::from(2);
    }
    let (old, old_source) = match Side::read(&args.old, args.color) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let (new, new_source) = match Side::read(&args.new, args.color) {
        Ok(s) => s,
        Err(code) => return code,
    };
    if old.checked.vocab.hash() != new.checked.vocab.hash() {
        eprintln!(
            "error: `{}` and `{}` are over different vocabularies: only rules over one can be compared",
            old.name, new.name
        );
        return ExitCode::from(2);
    }
    let diff = RuleDiff::of(&old.checked.rules, &new.checked.rules);
    print!("{}", rules::report(&old, &new, &diff));
    if let Some(setup) = &args.setup {
        let programs = simulated(&old_source, &old.checked, args.color)
            .and_then(|p| simulated(&new_source, &new.checked, args.color).map(|q| (p, q)));
        let (p, q) = match programs {
            Ok(pq) => pq,
            Err(code) => return code,
        };
        let setup_file = match world_files::setup(setup, Path::new("")) {
            Ok(s) => s,
            Err(f) => return f.report(args.color),
        };
        let eval = match SimEvaluator::from_setups(
            &[setup_file],
            None,
            args.noise.config(),
            ASSESS_SEED,
            &old.checked.vocab,
        ) {
            Ok(e) => e,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        };
        let seeds: Vec<u64> = (1..=args.seeds).collect();
        let total = (2 * eval.n_scenarios() * seeds.len()) as u64;
        let bar = crate::learning::episode_bar(total, "episodes", false);
        let c = compare(&eval, Rules::of(&p), Rules::of(&q), &seeds, &|| bar.inc(1));
        bar.finish_and_clear();
        let on = format!(
            "setup {setup}{}",
            args.noise
                .name()
                .map_or(String::new(), |n| format!(" with {n}"))
        );
        print!(
            "\n{}",
            decisions::report(&old, &new, &c, &on, eval.n_scenarios(), seeds.len())
        );
    }
    let differ = !decide_alike(&old.checked.rules, &new.checked.rules);
    if args.exit_code && differ {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
