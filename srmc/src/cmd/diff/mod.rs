//! `srmc diff OLD.srm NEW.srm [--setup ID]`: what changed between two
//! rulebases, rule by rule (alike, renamed, of another strength, changed,
//! removed, added; `srm_compiler::diff`), and with `--setup` what that does
//! to the robots: each rulebase drives the simulated team in turn while the
//! other is asked what it would have done (`srm_learn::compare`), and the
//! rewards are compared as `srmc assess` compares them. With `--expect
//! SPEC.srm`, whether each of SPEC's expectations holds on either side
//! (`expected`).

mod decisions;
mod expected;
mod json;
mod rules;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use srm_compiler::ast::{File, Item, Rule};
use srm_compiler::check::Checked;
use srm_compiler::diff::{RuleDiff, decide_alike};
use srm_learn::compare::{Comparison, Rules, compare};
use srm_learn::experiment::protocol::MAX_SEEDS;
use srm_learn::sim_eval::SimEvaluator;
use srm_runtime::Program;

use self::decisions::Episodes;
use crate::cmd::assess::ASSESS_SEED;
use crate::cmd::build::checked_rules;
use crate::cmd::check::{Color, Format};
use crate::load::Source;
use crate::mix_args::MixArgs;
use crate::noise_args::NoiseArgs;
use crate::program_file::simulated;
use crate::world_files;

/// Compare two rulebases: rules alike, changed, removed and added, and with
/// --setup how often they decide alike on the simulated robots.
#[derive(clap::Args)]
pub struct Args {
    /// The rule file compared from (`-` reads standard input), or a compiled
    /// `.srmb` of the standard vocabulary, as the rules it reads back as.
    old: String,
    /// The rule file compared to (`-` reads standard input, or a `.srmb`), over the same
    /// vocabulary.
    new: String,
    /// Also run both on this setup (as `srmc assess --setup`), each driving
    /// in turn: how often the other would have done otherwise, where, and
    /// their rewards on the same episodes.
    #[arg(long, value_name = "ID")]
    setup: Option<String>,
    /// With --setup: write, for each pair of rules listed, the state where
    /// it first happened into this folder (`old-drives-1.toml`, ...), for
    /// `srmc explain`.
    #[arg(long, value_name = "DIR", requires = "setup")]
    states: Option<PathBuf>,
    /// With --setup: episodes per scenario (seeds 1..=N), at most 10000.
    #[arg(long, default_value_t = 5, requires = "setup",
          value_parser = clap::value_parser!(u64).range(1..=MAX_SEEDS))]
    seeds: u64,
    #[command(flatten)]
    noise: NoiseArgs,
    #[command(flatten)]
    mix: MixArgs,
    /// Also say, for each expectation (`EXPECT`) of this file, whether it
    /// holds for the old rules and for the new ones.
    #[arg(long, value_name = "SPEC.srm")]
    expect: Option<String>,
    /// Exit with 1 when the rulebases may decide some state otherwise (as
    /// `git diff --exit-code`); 0 when they choose among the same actions in
    /// every state.
    #[arg(long)]
    exit_code: bool,
    /// The report as text, or as one JSON object (for scripts; the rules
    /// named, every difference listed).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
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
    source: Source,
}

impl Side {
    /// Reads and checks rule file `file`, reporting its diagnostics.
    fn read(file: &str, color: Color) -> Result<Side, ExitCode> {
        let (source, checked) = checked_rules(file, color)?;
        let ast = source.tree();
        Ok(Side {
            name: source.name.clone(),
            written: written_rules(&ast, &checked),
            checked,
            source,
        })
    }

    /// The program the simulated robots run; `E805` if they cannot.
    fn program(&self, color: Color) -> Result<Program, ExitCode> {
        simulated(&self.source, &self.checked, color)
    }
}

/// The syntax tree of each checked rule, found by its name's span.
fn written_rules(ast: &File, checked: &Checked) -> Vec<Rule> {
    let by_span: std::collections::HashMap<_, &Rule> = ast
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Rule(r) => Some(((r.name.span.start, r.name.span.end), r)),
            _ => None,
        })
        .collect();
    checked
        .rules
        .iter()
        .map(|c| {
            let at = (c.name_span.start, c.name_span.end);
            (*by_span
                .get(&at)
                .expect("a checked rule is a rule of its file"))
            .clone()
        })
        .collect()
}

pub fn run(args: Args) -> ExitCode {
    if args.old == "-" && args.new == "-" {
        eprintln!("error: standard input (`-`) can be read only once");
        return ExitCode::from(2);
    }
    if args.setup.is_none() && args.noise.config().is_some() {
        eprintln!("error: --noise and --noise-scale need --setup: without it nothing is simulated");
        return ExitCode::from(2);
    }
    if args.setup.is_none() && args.mix.mix.is_some() {
        eprintln!("error: --mix needs --setup: without it nothing is simulated");
        return ExitCode::from(2);
    }
    let (old, new) = match Side::read(&args.old, args.color)
        .and_then(|old| Side::read(&args.new, args.color).map(|new| (old, new)))
    {
        Ok(sides) => sides,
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
    let alike = decide_alike(&old.checked.rules, &new.checked.rules);
    let expected = match &args.expect {
        None => None,
        Some(path) => {
            let (source, checked) = match checked_rules(path, args.color) {
                Ok(spec) => spec,
                Err(code) => return code,
            };
            if checked.vocab.hash() != old.checked.vocab.hash() {
                eprintln!(
                    "error: the expectations of `{path}` are of vocabulary `{}`, the rules of `{}`",
                    checked.vocab.platform, old.checked.vocab.platform
                );
                return ExitCode::from(1);
            }
            if checked.expects.is_empty() {
                eprintln!("error: {path} has no EXPECT (--expect)");
                return ExitCode::from(2);
            }
            Some(expected::Expected::of(source.name, checked, &old, &new))
        }
    };
    if args.format == Format::Text {
        print!("{}", rules::report(&old, &new, &diff, alike));
        if let Some(e) = &expected {
            print!("{}", e.text(&old, &new));
        }
    }
    let simulated = match &args.setup {
        Some(setup) => match simulate(&args, setup, &old, &new) {
            Ok(s) => Some(s),
            Err(code) => return code,
        },
        None => None,
    };
    let states = args.states.as_deref();
    match (args.format, &simulated) {
        (Format::Text, Some((c, episodes))) => {
            let report = decisions::report(&old, &new, c, episodes, states);
            if let Some(dir) = states
                && let Err(code) = write_states(dir, &report.states)
            {
                return code;
            }
            print!("\n{}", report.text);
        }
        (Format::Text, None) => {}
        (Format::Json, _) => {
            if let (Some(dir), Some((c, episodes))) = (states, &simulated) {
                let report = decisions::report(&old, &new, c, episodes, states);
                if let Err(code) = write_states(dir, &report.states) {
                    return code;
                }
            }
            let sim = simulated.as_ref().map(|(c, e)| (c, e, states));
            let mut report = json::report(&old, &new, &diff, alike, sim);
            if let Some(e) = &expected {
                report["expectations"] = e.json();
            }
            println!("{report:#}");
        }
    }
    if args.exit_code && !alike {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

/// Writes each state file into `dir`, replacing those an earlier `srmc
/// diff --states` left there.
fn write_states(dir: &Path, states: &[(PathBuf, String)]) -> Result<(), ExitCode> {
    crate::state::write_files(dir, states, decisions::is_state_name)
}

/// Runs both rulebases on `setup`, each driving in turn: the comparison
/// and the episodes it ran.
fn simulate(
    args: &Args,
    setup: &str,
    old: &Side,
    new: &Side,
) -> Result<(Comparison, Episodes), ExitCode> {
    let (p, q) = (old.program(args.color)?, new.program(args.color)?);
    let setup_file = world_files::setup(setup, Path::new("")).map_err(|f| f.report(args.color))?;
    let eval = SimEvaluator::from_setups(
        &[setup_file],
        None,
        args.noise.config(),
        ASSESS_SEED,
        &old.checked.vocab,
    )
    .map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    })?;
    let eval = args.mix.apply(eval, args.color)?;
    let seeds: Vec<u64> = (1..=args.seeds).collect();
    let total = (2 * eval.n_scenarios() * seeds.len()) as u64;
    let bar = crate::learning::episode_bar(total, "episodes", false);
    let c = compare(&eval, Rules::of(&p), Rules::of(&q), &seeds, &|| bar.inc(1));
    bar.finish_and_clear();
    let on = format!(
        "setup {setup}{}{}",
        args.noise
            .name()
            .map_or(String::new(), |n| format!(" with {n}")),
        args.mix.suffix()
    );
    let episodes = Episodes {
        on,
        scenarios: eval.n_scenarios(),
        per: seeds.len(),
    };
    Ok((c, episodes))
}
