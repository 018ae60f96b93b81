//! Rule files a configuration names: the a priori rules a learning run
//! starts from (the built-in `stdlib/apriori.srm`, or the file a learning
//! configuration names in `apriori`), the expectations its result should
//! meet (`expect`), the rules some robots run while the rest learn
//! (`mix.rules`), and the rules an experiment protocol tests instead of
//! learning (`rules`); read and checked as `srmc check` would.

use std::ops::Range;
use std::path::Path;

use srm_compiler::ast;
use srm_compiler::check::{Checked, standard_vocabulary};
use srm_compiler::render;
use srm_learn::config::{Config, ConfigError};
use srm_learn::expectations::Expectations;

use crate::cmd::build::check_reported;
use crate::cmd::check::Color;
use crate::learning::{Failure, config_failure};
use crate::load::{LoadError, Source};

/// The rules of a rule file.
pub struct RuleFile {
    pub rules: Vec<ast::Rule>,
    /// How reports name them: `` `stdlib/apriori.srm` ``, or the file as the
    /// configuration names it.
    pub name: String,
}

impl RuleFile {
    /// The rules as `.srm` text, to test them.
    pub fn source(&self) -> String {
        let items = self.rules.iter().cloned().map(ast::Item::Rule).collect();
        srm_compiler::print::print_file(&ast::File { items })
    }
}

/// The a priori rules of `config`: the file its `apriori` names, relative to
/// `dir` (the configuration's folder), as [`read`]; or the built-in
/// `stdlib/apriori.srm`. `name` and `src` are the configuration's.
pub fn apriori(config: &Config, dir: &Path, name: &str, src: &str) -> Result<RuleFile, Failure> {
    match &config.apriori {
        Some(rel) => read(rel, dir, "apriori", config.apriori_span.clone(), name, src),
        None => Ok(RuleFile {
            rules: srm_learn::apriori_rules().map_err(Failure::Input)?,
            name: "`stdlib/apriori.srm`".to_string(),
        }),
    }
}

/// The program of the rules `config`'s `[mix]` puts robots on (relative to
/// `dir`), checked for the simulated robots as [`read`], if `mix.robots`
/// leaves every team a robot of its own; none without `[mix]`. `name` and
/// `src` are the configuration's.
pub fn mix(
    config: &Config,
    dir: &Path,
    name: &str,
    src: &str,
) -> Result<Option<srm_runtime::Program>, Failure> {
    let Some(mix) = &config.mix else {
        return Ok(None);
    };
    let fewest =
        crate::learning::evaluator(config, dir, &standard_vocabulary(), None)?.fewest_robots();
    if mix.robots >= fewest {
        let e = ConfigError {
            key: "mix.robots".to_string(),
            span: config.mix_robots_span.clone(),
            message: format!(
                "a scenario learned on has {fewest} robots: {} on other rules leave it none \
                 to learn with",
                mix.robots
            ),
        };
        return Err(config_failure(&[e], name, src));
    }
    let span = config.mix_span.clone();
    let (source, checked) = checked_file(&mix.rules, dir, "mix.rules", span, name, src)?;
    let program = crate::program_file::simulated(&source, &checked, Color::Auto)
        .map_err(Failure::Reported)?;
    Ok(Some(program))
}

/// The expectations of the file `config` names in `expect` (relative to
/// `dir`), checked, of the standard vocabulary the learner uses, with how
/// reports name the file; none without `expect`. `name` and `src` are the
/// configuration's.
pub fn expectations(
    config: &Config,
    dir: &Path,
    name: &str,
    src: &str,
) -> Result<(Expectations, String), Failure> {
    let Some(rel) = &config.expect else {
        return Ok((Expectations::default(), String::new()));
    };
    let fail = |message: String| {
        let e = ConfigError {
            key: "expect".to_string(),
            span: config.expect_span.clone(),
            message,
        };
        config_failure(&[e], name, src)
    };
    let (source, checked) =
        checked_file(rel, dir, "expect", config.expect_span.clone(), name, src)?;
    let vocab = standard_vocabulary();
    if checked.vocab.hash() != vocab.hash() {
        return Err(fail(format!(
            "{rel} is of vocabulary `{}`; the learner's is `{}`",
            checked.vocab.platform, vocab.platform
        )));
    }
    let written: Vec<ast::Expect> = source
        .tree()
        .items
        .into_iter()
        .filter_map(|item| match item {
            ast::Item::Expect(e) => Some(e),
            _ => None,
        })
        .collect();
    if written.is_empty() {
        return Err(fail(format!("{rel} has no EXPECT")));
    }
    // The file checked without error: its expectations, checked, are these.
    let expects = Expectations {
        written,
        checked: checked.expects,
    };
    Ok((expects, format!("`{rel}`")))
}

/// The rule file `rel`, relative to `dir`, that configuration `name` (text
/// `src`) names in `key` (at `span`): checked for the simulated robots with
/// every diagnostic reported. A file that cannot be read is an error of the
/// configuration's value.
pub fn read(
    rel: &str,
    dir: &Path,
    key: &str,
    span: Option<Range<usize>>,
    name: &str,
    src: &str,
) -> Result<RuleFile, Failure> {
    let (source, checked) = checked_file(rel, dir, key, span, name, src)?;
    crate::program_file::simulated(&source, &checked, Color::Auto).map_err(Failure::Reported)?;
    let rules = source
        .tree()
        .items
        .into_iter()
        .filter_map(|item| match item {
            ast::Item::Rule(rule) => Some(rule),
            _ => None,
        })
        .collect();
    Ok(RuleFile {
        rules,
        name: format!("`{rel}`"),
    })
}

/// The file `rel` of [`read`], read and checked with every diagnostic
/// reported.
fn checked_file(
    rel: &str,
    dir: &Path,
    key: &str,
    span: Option<Range<usize>>,
    name: &str,
    src: &str,
) -> Result<(Source, Checked), Failure> {
    let path = dir.join(rel).display().to_string();
    let color = Color::Auto;
    let source = match crate::program_file::read_rules(&path) {
        Ok(source) => source,
        Err(LoadError::Diagnosed { source, diagnostic }) => {
            let text = render::to_text(&[diagnostic], &source.name, &source.text, color.enabled());
            return Err(Failure::Report(text));
        }
        Err(LoadError::Io { error, .. }) => {
            let e = ConfigError {
                key: key.to_string(),
                span,
                message: format!("cannot read the rule file {path}: {error}"),
            };
            return Err(config_failure(&[e], name, src));
        }
    };
    let checked = check_reported(&source, color).map_err(Failure::Reported)?;
    Ok((source, checked))
}
