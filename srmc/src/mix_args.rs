//! `--mix FILE:COUNT`, as `srmc sim` and `srmc assess` take it: COUNT
//! robots of every team run FILE's rules instead, spread over the team
//! (`srm_sim::mixed::spread`), as in a fleet part way through an update.

use std::process::ExitCode;

use srm_learn::config::MixConfig;
use srm_learn::sim_eval::SimEvaluator;
use srm_runtime::Program;

use crate::cmd::check::Color;
use crate::program_file::rulebase;

/// The mix flag.
#[derive(clap::Args, Clone, Debug)]
pub struct MixArgs {
    /// Put COUNT robots of every team on the rules of FILE (a rule file or
    /// a compiled `.srmb`) instead, spread over the team (3 of 10 are
    /// robots 3, 6 and 9): how the rules do beside robots running others,
    /// as in a fleet part way through an update, or a team of two roles.
    #[arg(long, value_name = "FILE:COUNT", value_parser = parse)]
    pub mix: Option<Mix>,
}

impl MixArgs {
    /// `eval` with the mix's robots on its rules, if there is a mix; a mix
    /// of rules that do not load, or that leaves a scenario no robot of its
    /// own, is reported (exit code 2, or the rules' diagnostics).
    pub fn apply(&self, eval: SimEvaluator, color: Color) -> Result<SimEvaluator, ExitCode> {
        let Some(mix) = &self.mix else {
            return Ok(eval);
        };
        let program = mix.program(color)?;
        eval.with_companions(program, mix.robots).map_err(|e| {
            eprintln!("error: --mix {}:{}: {e}", mix.file, mix.robots);
            ExitCode::from(2)
        })
    }

    /// How reports add it to the setup's name: `, 3 robots of each team
    /// running old.srm`, or nothing.
    pub fn suffix(&self) -> String {
        (self.mix.as_ref()).map_or(String::new(), |m| format!(", {}", m.describe()))
    }
}

/// Which rules the mixed-in robots run, and how many of each team do.
#[derive(Clone, Debug, PartialEq)]
pub struct Mix {
    pub file: String,
    pub robots: usize,
}

impl Mix {
    /// The mixed-in rules, for the simulated robots; diagnostics reported,
    /// the error is the exit code.
    pub fn program(&self, color: Color) -> Result<Program, ExitCode> {
        rulebase(&self.file, color).map(|(program, _)| program)
    }

    /// How reports say it: `3 robots of each team running old.srm`.
    pub fn describe(&self) -> String {
        let mix = MixConfig {
            rules: self.file.clone(),
            robots: self.robots,
        };
        mix.describe()
    }
}

/// `FILE:COUNT`, COUNT at least 1; FILE not standard input, which the
/// rules assessed may need.
fn parse(s: &str) -> Result<Mix, String> {
    let (file, count) = s
        .rsplit_once(':')
        .ok_or("give the rules and how many robots run them, as FILE:COUNT")?;
    let robots: usize = count
        .parse()
        .map_err(|_| format!("`{count}` is not a count of robots"))?;
    if robots == 0 {
        return Err("at least one robot runs the mixed-in rules".to_string());
    }
    if file.is_empty() || file == "-" {
        return Err("give the mixed-in rules as a file".to_string());
    }
    Ok(Mix {
        file: file.to_string(),
        robots,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_file_is_all_before_the_last_colon() {
        let m = parse("rules/v2:old.srm:3").unwrap();
        assert_eq!((m.file.as_str(), m.robots), ("rules/v2:old.srm", 3));
        assert_eq!(
            m.describe(),
            "3 robots of each team running rules/v2:old.srm"
        );
        let one = parse("a.srm:1").unwrap().describe();
        assert_eq!(one, "1 robot of each team running a.srm");
    }

    #[test]
    fn bad_mixes_say_what_is_wrong() {
        for (arg, says) in [
            ("old.srm", "as FILE:COUNT"),
            ("old.srm:three", "`three` is not a count"),
            ("old.srm:-1", "`-1` is not a count"),
            ("old.srm:0", "at least one robot"),
            ("-:2", "as a file"),
            (":2", "as a file"),
        ] {
            let e = parse(arg).unwrap_err();
            assert!(e.contains(says), "{arg}: {e}");
        }
    }
}
