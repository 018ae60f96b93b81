//! The protocol configuration (`examples/experiments/paper.toml`), its jobs,
//! their results as serde data, and the split of the jobs into shards.

use std::ops::Range;
use std::time::Instant;

use serde::{Deserialize, Serialize};
use srm_compiler::vocab::Vocabulary;
use srm_runtime::Program;
use srm_sim::Setup;
use toml::Spanned;

use crate::assess::rewards;
use crate::config::{ConfigError, Errors, SetupCounts, toml_error, within};
use crate::rulebase::Rulebase;
use crate::sim_eval::SimEvaluator;

/// The default protocol, `examples/experiments/paper.toml`.
pub const PAPER_TOML: &str = include_str!("../../../examples/experiments/paper.toml");

/// The version of the job-file format; part of every job key.
const FORMAT: &str = "srm-experiment-job/2";

/// The setups of the paper's Table 1, in its order.
pub const TABLE1_SETUPS: &[&str] = &[
    "1", "2", "3-15", "3-20", "3-25", "3-30", "3-35", "4a", "4b", "4c", "5a", "5b", "5c", "6",
];

/// The most `seeds` of a protocol, and of `srmc assess --seeds` (the
/// default: 10): every test simulates each scenario this many times, and a
/// job's result file holds a reward per scenario and seed; the spread of the
/// mean is long settled by then.
pub const MAX_SEEDS: u64 = 10_000;

/// A validated protocol.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Protocol {
    /// The learning configuration's path as written (relative to the protocol
    /// file); `None` for the built-in setup 1 configuration.
    pub learning: Option<String>,
    /// Where `learning` stands in the protocol's text, for errors about the
    /// file it names.
    #[serde(skip)]
    pub learning_span: Option<Range<usize>>,
    /// A rule file to test in the learned rules' place (relative to the
    /// protocol file), such as an evolved `best.srm`: nothing is learned.
    pub rules: Option<String>,
    /// Where `rules` stands in the protocol's text.
    #[serde(skip)]
    pub rules_span: Option<Range<usize>>,
    /// The master seed of the test episodes' random streams.
    pub seed: u64,
    /// Episodes per scenario: seeds `1..=seeds`.
    pub seeds: u64,
    /// What is tested, in report order.
    pub tests: Vec<Test>,
    /// Whether the a priori rules are tested beside the learned ones.
    pub apriori: bool,
    /// The significance level of the statements in the report.
    pub alpha: f64,
}

/// One test condition: a built-in setup, with the noise model on or off.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Test {
    pub setup: String,
    pub noise: bool,
}

impl Test {
    /// `2`, `6-noise`: the test's part of file names and CSV rows.
    pub fn id(&self) -> String {
        if self.noise {
            format!("{}-noise", self.setup)
        } else {
            self.setup.clone()
        }
    }
}

/// Which rulebase a job tests.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Rules {
    /// The rulebase the learning run returned.
    Learned,
    /// The a priori rules learning started from (`stdlib/apriori.srm`
    /// unless the learning configuration names others).
    Apriori,
}

impl Rules {
    /// `learned` or `apriori`.
    pub fn name(self) -> &'static str {
        match self {
            Rules::Learned => "learned",
            Rules::Apriori => "apriori",
        }
    }

    /// `learned` or `a priori`, for people.
    pub fn label(self) -> &'static str {
        match self {
            Rules::Learned => "learned",
            Rules::Apriori => "a priori",
        }
    }
}

/// One unit of work: a rulebase on a test.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Job {
    pub rules: Rules,
    pub test: Test,
}

impl Job {
    /// `learned-2`, `apriori-6-noise`.
    pub fn id(&self) -> String {
        format!("{}-{}", self.rules.name(), self.test.id())
    }

    /// The name of the job's result file: its id, where a setup file's
    /// name holds characters other than letters, digits, `.`, `-` and `_`
    /// (a folder, `setups/home.toml`), those as `_` and a hash of the id, so
    /// that it stays one file of the jobs folder and distinct.
    pub fn file_name(&self) -> String {
        let id = self.id();
        let plain = |c: char| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_');
        if id.chars().all(plain) {
            return format!("{id}.json");
        }
        let safe: String = id.chars().map(|c| if plain(c) { c } else { '_' }).collect();
        let hash = srm_runtime::hash(id.as_bytes()) as u32;
        format!("{safe}-{hash:08x}.json")
    }

    /// The key a valid result of this job carries: it changes with anything
    /// that changes the rewards (the rules, the setup and its scenarios,
    /// noise, the seeds, the robots mixed in). Without a mix it is what it
    /// was before mixes, so earlier experiments' job files stay valid.
    pub fn key(
        &self,
        protocol: &Protocol,
        rules_hash: u64,
        scenarios: u64,
        mix: Option<&TestedMix>,
    ) -> u64 {
        let parts = (
            FORMAT,
            self.rules.name(),
            &self.test.setup,
            self.test.noise,
            protocol.seed,
            protocol.seeds,
            rules_hash,
            scenarios,
        );
        let bytes = match mix {
            None => postcard::to_allocvec(&parts),
            Some(m) => postcard::to_allocvec(&(parts, m.hash, m.robots)),
        };
        srm_runtime::hash(&bytes.expect("a tuple serializes"))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProtocol {
    learning: Option<Spanned<String>>,
    rules: Option<Spanned<String>>,
    seed: Option<u64>,
    seeds: Option<Spanned<u64>>,
    setups: Option<Spanned<Vec<Spanned<String>>>>,
    noisy: Option<Spanned<Vec<Spanned<String>>>>,
    apriori: Option<bool>,
    alpha: Option<Spanned<f64>>,
}

impl Protocol {
    /// Parses and validates a protocol. `known_setups` says what the setups
    /// it names hold (the built-in ones, as
    /// [`crate::sim_eval::setup_catalogue`] gives them, and any setup files);
    /// `3` stands for its five robot counts.
    pub fn parse(
        src: &str,
        known_setups: &(impl SetupCounts + ?Sized),
    ) -> Result<Protocol, Vec<ConfigError>> {
        let raw: RawProtocol = toml::from_str(src).map_err(toml_error)?;
        let mut errors = Errors::default();
        let mut seeds = 10;
        errors.take(&mut seeds, &raw.seeds, "seeds", within(1, MAX_SEEDS));
        let mut alpha = 0.05;
        errors.take(&mut alpha, &raw.alpha, "alpha", |&v| {
            if v > 0.0 && v < 1.0 {
                Ok(())
            } else {
                Err(format!("must be between 0 and 1 (got {v})"))
            }
        });
        // The setups of a list, `3` expanded, each listed once; an error
        // labels the element at fault.
        let expand = |errors: &mut Errors, key: &str, list: &Spanned<Vec<Spanned<String>>>| {
            let mut out = Vec::new();
            for element in list.get_ref() {
                let id = element.get_ref();
                if let Err(message) = known_setups.scenarios(id) {
                    errors.push(key, element.span(), message);
                    continue;
                }
                let ids: Vec<String> = if id == "3" {
                    TABLE1_SETUPS
                        .iter()
                        .filter(|s| s.starts_with("3-"))
                        .map(|s| s.to_string())
                        .collect()
                } else {
                    vec![id.clone()]
                };
                for id in ids {
                    if out.contains(&id) {
                        errors.push(key, element.span(), format!("setup `{id}` is listed twice"));
                    } else {
                        out.push(id);
                    }
                }
            }
            out
        };
        let setups = match &raw.setups {
            Some(list) => {
                let setups = expand(&mut errors, "setups", list);
                if list.get_ref().is_empty() {
                    errors.push(
                        "setups",
                        list.span(),
                        "must list at least one setup".to_string(),
                    );
                }
                setups
            }
            None => TABLE1_SETUPS.iter().map(|s| s.to_string()).collect(),
        };
        let noisy = match &raw.noisy {
            Some(list) => expand(&mut errors, "noisy", list),
            None => vec!["6".to_string()],
        };
        let mut tests: Vec<Test> = setups
            .iter()
            .map(|s| Test {
                setup: s.clone(),
                noise: false,
            })
            .collect();
        for setup in noisy {
            // A noisy test follows the noiseless test of the same setup.
            let at = tests
                .iter()
                .position(|t| t.setup == setup)
                .map_or(tests.len(), |i| i + 1);
            tests.insert(at, Test { setup, noise: true });
        }
        if let Some(r) = raw.rules.as_ref().filter(|r| r.get_ref().trim().is_empty()) {
            let message = "must name a rule file, such as \"best.srm\"".to_string();
            errors.push("rules", r.span(), message);
        }
        errors.or_value(Protocol {
            learning_span: raw.learning.as_ref().map(Spanned::span),
            learning: raw.learning.map(|l| l.into_inner()),
            rules_span: raw.rules.as_ref().map(Spanned::span),
            rules: raw.rules.map(|r| r.into_inner()),
            seed: raw.seed.unwrap_or(DEFAULT_SEED),
            seeds,
            tests,
            apriori: raw.apriori.unwrap_or(true),
            alpha,
        })
    }

    /// The seeds of every scenario's episodes.
    pub fn seed_list(&self) -> Vec<u64> {
        (1..=self.seeds).collect()
    }

    /// The rulebases tested.
    pub fn rules(&self) -> Vec<Rules> {
        let mut r = vec![Rules::Learned];
        if self.apriori {
            r.push(Rules::Apriori);
        }
        r
    }

    /// Every job, test by test.
    pub fn jobs(&self) -> Vec<Job> {
        self.tests
            .iter()
            .flat_map(|t| {
                self.rules().into_iter().map(|rules| Job {
                    rules,
                    test: t.clone(),
                })
            })
            .collect()
    }
}

/// The master seed of test episodes when the protocol names none: the one
/// `srmc assess` uses, so that `srmc assess learned.srm --setup ID --seeds N`
/// reproduces a row of the report.
pub const DEFAULT_SEED: u64 = 0xA55E55;

/// What the report needs to know about a setup (Table 1's columns).
#[derive(Clone, Debug, PartialEq)]
pub struct SetupInfo {
    pub id: String,
    pub purpose: String,
    /// The layout's name, such as `8 rooms, narrow doors`.
    pub layout: String,
    /// The building's footprint, m².
    pub area: f64,
    /// Robots and targets of the first scenario (Table 1 has one value per
    /// setup; the built-in scenarios of a setup all share them).
    pub robots: usize,
    pub targets: usize,
    pub max_steps: usize,
    pub scenarios: usize,
    /// A hash of the scenarios (`srm_sim::scenario::digest_of`), part of
    /// the job keys, so that an edited setup file is another job.
    pub digest: u64,
}

impl SetupInfo {
    /// The information of built-in setup `id`.
    pub fn of(id: &str) -> Result<SetupInfo, String> {
        Self::from_setup(&srm_sim::builtin_setup(id).map_err(|e| e.to_string())?)
    }

    /// The information of `setup`.
    pub fn from_setup(setup: &Setup) -> Result<SetupInfo, String> {
        let first = setup
            .scenarios
            .first()
            .ok_or_else(|| format!("setup {} has no scenarios", setup.id))?;
        Ok(SetupInfo {
            digest: srm_sim::scenario::digest_of(&setup.scenarios),
            id: setup.id.clone(),
            purpose: setup.purpose.clone(),
            layout: first.layout.name.clone(),
            area: first.layout.area(),
            robots: first.robots.len(),
            targets: first.targets.len(),
            max_steps: first.max_steps,
            scenarios: setup.scenarios.len(),
        })
    }

    /// The number of rooms, from the layout's name (`8 rooms` → 8).
    pub fn rooms(&self) -> Option<usize> {
        self.layout.split_whitespace().next()?.parse().ok()
    }

    /// The paper's x-axis label `[rooms, robots]`, with the layout's
    /// qualifier if it has one: `[8, 10] narrow doors`.
    pub fn label(&self) -> String {
        let rooms = self
            .rooms()
            .map_or_else(|| self.layout.clone(), |r| r.to_string());
        match self.layout.split_once(", ") {
            Some((_, qualifier)) => format!("[{rooms}, {}] {qualifier}", self.robots),
            None => format!("[{rooms}, {}]", self.robots),
        }
    }

    /// Robot-steps of one episode of every scenario at most: the cost of a
    /// seed of this setup.
    pub fn cost(&self) -> u64 {
        (self.robots * self.max_steps * self.scenarios) as u64
    }
}

/// A rulebase compiled for testing.
pub struct TestedRules {
    pub rules: Rules,
    /// The rules as `.srm` text: what is tested, exactly.
    pub source: String,
    pub program: Program,
    pub strengths: Vec<f64>,
    /// A hash of what runs (the compiled program and the strengths), part
    /// of the job keys: reformatting the source does not change it.
    pub hash: u64,
    pub vocab: std::sync::Arc<Vocabulary>,
}

impl TestedRules {
    /// Checks and compiles `source`, which must not `USE` files.
    pub fn compile(rules: Rules, source: String) -> Result<TestedRules, String> {
        let (_, checked) = srm_compiler::check::check_source(&source, &|p| {
            Err(format!("the {} rules cannot USE {p}", rules.label()))
        });
        if let Some(d) = checked.diagnostics.iter().find(|d| d.is_error()) {
            return Err(format!(
                "the {} rules: {}: {}",
                rules.label(),
                d.code.as_str(),
                d.message
            ));
        }
        let program = srm_compiler::lower::lower(&checked.rules, &checked.vocab);
        let strengths: Vec<f64> = checked.rules.iter().map(|r| r.strength).collect();
        let mut bytes = program.to_bytes();
        bytes.extend(strengths.iter().flat_map(|s| s.to_bits().to_le_bytes()));
        Ok(TestedRules {
            rules,
            hash: srm_runtime::hash(&bytes),
            strengths,
            program,
            source,
            vocab: checked.vocab,
        })
    }

    /// The learned rulebase as printed (without a header), compiled back:
    /// the file a user gets behaves exactly as what was tested.
    pub fn learned(best: &Rulebase) -> Result<TestedRules, String> {
        TestedRules::compile(Rules::Learned, best.to_srm(&[]))
    }

    /// The a priori rules learning started from, as `.srm` text.
    pub fn apriori(source: String) -> Result<TestedRules, String> {
        TestedRules::compile(Rules::Apriori, source)
    }
}

/// The fixed rules that some robots of every tested team run instead (the
/// learning configuration's `[mix]`), as `srmc assess --mix` puts them.
pub struct TestedMix {
    pub program: Program,
    pub robots: usize,
    /// A hash of the program (its strengths included), part of the job keys.
    pub hash: u64,
}

impl TestedMix {
    /// `robots` robots of every team on `program`.
    pub fn new(program: Program, robots: usize) -> TestedMix {
        let hash = srm_runtime::hash(&program.to_bytes());
        TestedMix {
            program,
            robots,
            hash,
        }
    }
}

/// The rewards of one job: one row per scenario, one value per seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JobResult {
    pub format: String,
    /// [`Job::key`] of the job under the protocol it ran in.
    pub key: u64,
    pub rules: Rules,
    pub test: Test,
    pub seed: u64,
    pub seeds: Vec<u64>,
    /// Rewards of equation (2), `rewards[scenario][seed]`.
    pub rewards: Vec<Vec<f64>>,
    /// A checksum of `key` and `rewards` ([`JobResult::checksum`]), so that
    /// a damaged or edited file is refused.
    pub checksum: u64,
    /// Wall time of the job: kept for timings, never part of the report.
    pub seconds: f64,
}

/// Why a job file was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum JobError {
    /// Not JSON of the job-file format: serde's message, and where it
    /// stopped (1-based line and column).
    Undecodable {
        message: String,
        line: usize,
        column: usize,
    },
    /// The result of another job, or of this job under another protocol.
    Foreign,
    /// Well-formed JSON whose `field` is wrong: another format version, rows
    /// or columns missing, a reward that is not a number, a checksum that
    /// does not match.
    Malformed {
        field: &'static str,
        message: String,
    },
}

impl JobError {
    fn malformed(field: &'static str, message: impl Into<String>) -> JobError {
        JobError::Malformed {
            field,
            message: message.into(),
        }
    }

    /// The bytes of `text`, the refused file, at fault: where decoding
    /// stopped, or the name of the field that is wrong (the whole text if
    /// it has no such field).
    pub fn span(&self, text: &str) -> Range<usize> {
        let field = match self {
            JobError::Undecodable { line, column, .. } => {
                let start = position(text, *line, *column);
                let end = text[start..]
                    .chars()
                    .next()
                    .map_or(start, |c| start + c.len_utf8());
                return start..end;
            }
            JobError::Foreign => "key",
            JobError::Malformed { field, .. } => field,
        };
        let name = format!("\"{field}\"");
        text.find(&name)
            .map_or(0..text.len(), |at| at..at + name.len())
    }
}

/// The byte offset of 1-based `line` and `column` (in bytes, as serde_json
/// counts) in `text`, clamped to the text and to a character boundary.
fn position(text: &str, line: usize, column: usize) -> usize {
    let start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let mut at = (start + column.saturating_sub(1)).min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

impl std::fmt::Display for JobError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            JobError::Undecodable { message, .. } => write!(f, "not a job result: {message}"),
            JobError::Foreign => write!(
                f,
                "computed under another configuration (rules, seeds or setup differ)"
            ),
            JobError::Malformed { message, .. } => write!(f, "malformed job result: {message}"),
        }
    }
}

impl std::error::Error for JobError {}

impl JobResult {
    /// Runs `job` with `rules` under `protocol` on `setup` (the one the
    /// job's test names), beside the robots of `mix` if any, in parallel
    /// over scenarios and seeds; the rewards do not depend on the thread
    /// count.
    pub fn run(
        job: &Job,
        protocol: &Protocol,
        rules: &TestedRules,
        setup: &Setup,
        mix: Option<&TestedMix>,
    ) -> Result<JobResult, String> {
        let started = Instant::now();
        let mut eval = SimEvaluator::from_setups(
            std::slice::from_ref(setup),
            None,
            job.test.noise.then(srm_sim::NoiseConfig::default),
            protocol.seed,
            &rules.vocab,
        )?;
        if let Some(m) = mix {
            eval = eval.with_companions(m.program.clone(), m.robots)?;
        }
        let seeds = protocol.seed_list();
        let (all, _) = rewards(
            &eval,
            eval.n_scenarios(),
            &rules.program,
            &rules.strengths,
            &seeds,
            &|| {},
        );
        let key = job.key(
            protocol,
            rules.hash,
            srm_sim::scenario::digest_of(&setup.scenarios),
            mix,
        );
        let rewards: Vec<Vec<f64>> = all.chunks(seeds.len()).map(<[f64]>::to_vec).collect();
        Ok(JobResult {
            format: FORMAT.to_string(),
            key,
            rules: job.rules,
            test: job.test.clone(),
            seed: protocol.seed,
            seeds,
            checksum: JobResult::checksum(key, &rewards),
            rewards,
            seconds: started.elapsed().as_secs_f64(),
        })
    }

    /// The checksum of a result's key and rewards (their exact bits).
    pub fn checksum(key: u64, rewards: &[Vec<f64>]) -> u64 {
        let bits: Vec<u64> = rewards.iter().flatten().map(|x| x.to_bits()).collect();
        srm_runtime::hash(&postcard::to_allocvec(&(key, bits)).expect("numbers serialize"))
    }

    /// The result as a small JSON document (one line).
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string(self).expect("a job result serializes");
        s.push('\n');
        s
    }

    /// Reads the result of `job`, which must carry `key` and have one row of
    /// `seeds` rewards for each of `scenarios` scenarios.
    pub fn from_json(
        text: &[u8],
        job: &Job,
        key: u64,
        scenarios: usize,
        seeds: usize,
    ) -> Result<JobResult, JobError> {
        let r: JobResult = serde_json::from_slice(text).map_err(|e| JobError::Undecodable {
            message: e.to_string(),
            line: e.line(),
            column: e.column(),
        })?;
        if r.format != FORMAT {
            return Err(JobError::malformed(
                "format",
                format!("format `{}`, expected `{FORMAT}`", r.format),
            ));
        }
        if r.key != key || r.rules != job.rules || r.test != job.test {
            return Err(JobError::Foreign);
        }
        if r.rewards.len() != scenarios {
            return Err(JobError::malformed(
                "rewards",
                format!("{} scenarios, expected {scenarios}", r.rewards.len()),
            ));
        }
        if let Some(row) = r.rewards.iter().find(|row| row.len() != seeds) {
            return Err(JobError::malformed(
                "rewards",
                format!("{} seeds, expected {seeds}", row.len()),
            ));
        }
        if r.rewards.iter().flatten().any(|x| !x.is_finite()) {
            return Err(JobError::malformed("rewards", "a reward is not a number"));
        }
        if r.checksum != JobResult::checksum(r.key, &r.rewards) {
            return Err(JobError::malformed(
                "checksum",
                "checksum mismatch: the file was damaged or edited",
            ));
        }
        Ok(r)
    }
}

/// Shard `index` of `count` (1-based, as in `--shard 2/4`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// Parses `i/n` with `1 <= i <= n`.
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("`{s}` is not a shard: write i/n with 1 <= i <= n, such as 2/4");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// The positions (into `costs`) of the jobs of this shard. Jobs go,
    /// dearest first, to the least-loaded shard (ties to the lower shard):
    /// every shard computes the same split, and loads stay close.
    pub fn select(&self, costs: &[u64]) -> Vec<usize> {
        let mut order: Vec<usize> = (0..costs.len()).collect();
        order.sort_by(|&a, &b| costs[b].cmp(&costs[a]).then(a.cmp(&b)));
        let mut load = vec![0u64; self.count];
        let mut mine = Vec::new();
        for j in order {
            let s = (0..self.count)
                .min_by_key(|&s| (load[s], s))
                .expect("at least one shard");
            load[s] += costs[j];
            if s + 1 == self.index {
                mine.push(j);
            }
        }
        mine.sort_unstable();
        mine
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn known() -> Vec<(String, usize)> {
        crate::sim_eval::setup_catalogue()
    }

    fn parse(src: &str) -> Result<Protocol, Vec<ConfigError>> {
        let k = known();
        let k: Vec<(&str, usize)> = k.iter().map(|(i, n)| (i.as_str(), *n)).collect();
        Protocol::parse(src, &k[..])
    }

    #[test]
    fn the_paper_protocol_tests_every_setup_and_setup_6_twice() {
        let p = parse(PAPER_TOML).unwrap();
        assert_eq!(p, parse("").unwrap(), "paper.toml states the defaults");
        let ids: Vec<String> = p.tests.iter().map(Test::id).collect();
        assert_eq!(ids.len(), TABLE1_SETUPS.len() + 1);
        assert_eq!(&ids[ids.len() - 2..], ["6", "6-noise"]);
        assert_eq!(p.jobs().len(), 2 * ids.len());
        assert_eq!(p.seed, DEFAULT_SEED);
    }

    #[test]
    fn setup_3_expands_to_its_robot_counts() {
        let p = parse("setups = [\"3\"]\nnoisy = []").unwrap();
        let ids: Vec<String> = p.tests.iter().map(Test::id).collect();
        assert_eq!(ids, ["3-15", "3-20", "3-25", "3-30", "3-35"]);
    }

    #[test]
    fn bad_protocols_name_the_key() {
        for (src, key) in [
            ("seeds = 0", "seeds"),
            ("alpha = 1.5", "alpha"),
            ("setups = [\"7\"]", "setups"),
            ("setups = []", "setups"),
            ("setups = [\"1\", \"1\"]", "setups"),
            ("noisy = [\"9\"]", "noisy"),
        ] {
            assert_eq!(parse(src).unwrap_err()[0].key, key, "{src}");
        }
        assert_eq!(parse("sedes = 3").unwrap_err()[0].key, "");
        assert!(parse("seeds = \"ten\"").is_err());
    }

    /// Every error as `key: text of its span: message`.
    fn errors(src: &str) -> Vec<String> {
        parse(src)
            .unwrap_err()
            .iter()
            .map(|e| e.shown(src))
            .collect()
    }

    #[test]
    fn seeds_are_bounded() {
        assert_eq!(
            errors("seeds = 100000000000\nalpha = 0\n"),
            [
                "seeds: 100000000000: must be at most 10000 (got 100000000000)",
                "alpha: 0: must be between 0 and 1 (got 0)",
            ]
        );
        assert_eq!(
            errors("seeds = 0\n"),
            ["seeds: 0: must be at least 1 (got 0)"]
        );
        let p = parse(&format!("seeds = {MAX_SEEDS}\n")).unwrap();
        assert_eq!(p.seed_list().len() as u64, MAX_SEEDS);
    }

    #[test]
    fn setup_errors_label_the_element_at_fault() {
        let ids = crate::config::setup_list(known().iter().map(|(k, _)| k.as_str()));
        assert_eq!(
            ids,
            "1, 2, 3, 3-15, 3-20, 3-25, 3-30, 3-35, 4a, 4b, 4c, 5a, 5b, 5c, 6"
        );
        assert_eq!(
            errors("setups = [\"6\", \"99\", \"6\"]\nnoisy = [\"3-20\", \"3\", \"x\"]\n"),
            [
                format!("setups: \"99\": no setup `99`; the setups are {ids}"),
                "setups: \"6\": setup `6` is listed twice".to_string(),
                "noisy: \"3\": setup `3-20` is listed twice".to_string(),
                format!("noisy: \"x\": no setup `x`; the setups are {ids}"),
            ]
        );
        // The second `6`, not the first.
        let src = "setups = [\"6\", \"1\", \"6\"]";
        let span = parse(src).unwrap_err()[0].span.clone().unwrap();
        assert_eq!(span, 20..23);
    }

    #[test]
    fn job_files_stay_in_the_jobs_folder() {
        let job = |setup: &str| Job {
            rules: Rules::Learned,
            test: Test {
                setup: setup.to_string(),
                noise: true,
            },
        };
        assert_eq!(job("6").file_name(), "learned-6-noise.json");
        assert_eq!(job("home.toml").file_name(), "learned-home.toml-noise.json");
        let nested = job("setups/home.toml").file_name();
        assert!(nested.starts_with("learned-setups_home.toml-noise-") && !nested.contains('/'));
        assert_ne!(nested, job("setups_home.toml").file_name());
        assert_ne!(
            job("../x y.toml").file_name(),
            job("../x_y.toml").file_name()
        );
    }

    #[test]
    fn keys_change_with_what_changes_rewards() {
        let p = parse("").unwrap();
        let job = &p.jobs()[0];
        let k = job.key(&p, 7, 0, None);
        assert_ne!(k, job.key(&p, 8, 0, None));
        assert_ne!(k, job.key(&p, 7, 1, None), "other scenarios");
        assert_ne!(
            k,
            job.key(
                &Protocol {
                    seeds: 3,
                    ..p.clone()
                },
                7,
                0,
                None
            )
        );
        assert_ne!(
            k,
            job.key(
                &Protocol {
                    seed: 1,
                    ..p.clone()
                },
                7,
                0,
                None
            )
        );
        assert_ne!(k, p.jobs()[1].key(&p, 7, 0, None));
        // Job files of experiments from before mixes keep their keys.
        assert_eq!(k, 0xe37a_5d14_c270_5917);
        let program = |source: String| TestedRules::apriori(source).unwrap().program;
        let apriori = program(crate::APRIORI_SOURCE.to_string());
        let mixed = job.key(&p, 7, 0, Some(&TestedMix::new(apriori.clone(), 2)));
        assert_ne!(k, mixed);
        let more = TestedMix::new(apriori, 3);
        assert_ne!(
            mixed,
            job.key(&p, 7, 0, Some(&more)),
            "more robots mixed in"
        );
        let weaker = crate::APRIORI_SOURCE.replacen("strength = 0.95", "strength = 0.94", 1);
        let other = TestedMix::new(program(weaker), 2);
        assert_ne!(
            mixed,
            job.key(&p, 7, 0, Some(&other)),
            "other strengths mixed in"
        );
        assert_eq!(
            k,
            job.key(
                &Protocol {
                    alpha: 0.01,
                    ..p.clone()
                },
                7,
                0,
                None
            )
        );
    }

    /// The result of `job` of `p` (seeds 1 and 2, key of rulebase hash 1),
    /// checksummed.
    fn job_result(p: &Protocol, job: &Job, rewards: Vec<Vec<f64>>, seconds: f64) -> JobResult {
        let key = job.key(p, 1, 0, None);
        JobResult {
            format: FORMAT.to_string(),
            key,
            rules: job.rules,
            test: job.test.clone(),
            seed: p.seed,
            seeds: vec![1, 2],
            checksum: JobResult::checksum(key, &rewards),
            rewards,
            seconds,
        }
    }

    #[test]
    fn job_results_round_trip_exactly_and_refuse_others() {
        let p = parse("").unwrap();
        let job = p.jobs()[0].clone();
        let rewards = vec![vec![0.1 + 0.2, 1.0 / 3.0], vec![0.35, 2f64.sqrt() / 3.0]];
        let r = job_result(&p, &job, rewards, 0.5);
        let text = r.to_json();
        assert_eq!(
            JobResult::from_json(text.as_bytes(), &job, r.key, 2, 2),
            Ok(r.clone())
        );
        let other = p.jobs()[1].clone();
        assert_eq!(
            JobResult::from_json(text.as_bytes(), &other, r.key, 2, 2),
            Err(JobError::Foreign)
        );
        assert_eq!(
            JobResult::from_json(text.as_bytes(), &job, 9, 2, 2),
            Err(JobError::Foreign)
        );
        assert!(matches!(
            JobResult::from_json(text.as_bytes(), &job, r.key, 3, 2),
            Err(JobError::Malformed {
                field: "rewards",
                ..
            })
        ));
        for n in 0..text.len() - 1 {
            assert!(JobResult::from_json(&text.as_bytes()[..n], &job, r.key, 2, 2).is_err());
        }
    }

    #[test]
    fn a_refused_job_file_is_labelled_where_it_is_wrong() {
        let p = parse("").unwrap();
        let job = p.jobs()[0].clone();
        let r = job_result(&p, &job, vec![vec![0.5, 0.25]; 2], 0.5);
        let text = r.to_json();
        let refused = |text: &str, key| {
            let e = JobResult::from_json(text.as_bytes(), &job, key, 2, 2).unwrap_err();
            text[e.span(text)].to_string()
        };
        assert_eq!(refused(&text, 9), "\"key\"");
        let edited = text.replacen("0.25", "0.26", 1);
        assert_eq!(refused(&edited, r.key), "\"checksum\"");
        let short = text.replacen("[0.5,0.25]", "[0.5]", 1);
        assert_eq!(refused(&short, r.key), "\"rewards\"");
        // Decoding stops at the first character that cannot be JSON here.
        let broken = text.replacen(":", "=", 1);
        assert_eq!(refused(&broken, r.key), "=");
        let two_lines = text
            .replacen(",", ",\n", 1)
            .replacen("\"seed\":", "\"seed\":x", 1);
        assert_eq!(refused(&two_lines, r.key), "x");
    }

    proptest::proptest! {
        #[test]
        fn any_protocol_text_parses_or_is_an_error(src in "[a-z_=\\[\\]\"0-9., \n-]{0,80}") {
            let _ = parse(&src);
        }

        #[test]
        fn any_damaged_job_file_is_an_error_or_the_same_result(
            at in 0usize..200,
            byte in proptest::prelude::any::<u8>(),
        ) {
            let p = parse("seeds = 2").unwrap();
            let job = p.jobs()[0].clone();
            let r = job_result(&p, &job, vec![vec![0.25, 0.5]; 6], 1.5);
            let mut bytes = r.to_json().into_bytes();
            let at = at % bytes.len();
            bytes[at] = byte;
            match JobResult::from_json(&bytes, &job, r.key, 6, 2) {
                // Only a change that keeps every checked field (such as a
                // digit of the wall time) can pass.
                Ok(read) => {
                    proptest::prop_assert_eq!(&read.rewards, &r.rewards);
                    proptest::prop_assert_eq!(read.key, r.key);
                }
                Err(e) => {
                    let text = String::from_utf8_lossy(&bytes);
                    let span = e.span(&text);
                    proptest::prop_assert!(span.end <= text.len());
                    proptest::prop_assert!(text.get(span).is_some());
                }
            }
        }
    }

    #[test]
    fn shards_partition_the_jobs_and_balance_them() {
        let costs = [50, 10, 10, 40, 30, 30, 5, 5];
        for n in 1..=5 {
            let mut all: Vec<usize> = Vec::new();
            let mut loads = Vec::new();
            for i in 1..=n {
                let mine = Shard { index: i, count: n }.select(&costs);
                loads.push(mine.iter().map(|&j| costs[j]).sum::<u64>());
                all.extend(mine);
            }
            all.sort_unstable();
            assert_eq!(all, (0..costs.len()).collect::<Vec<_>>(), "{n} shards");
            let (max, min) = (loads.iter().max().unwrap(), loads.iter().min().unwrap());
            assert!(max - min <= 50, "{n} shards: {loads:?}");
        }
        assert_eq!("2/4".parse(), Ok(Shard { index: 2, count: 4 }));
        for bad in ["0/4", "5/4", "4", "a/b", "1/0", ""] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn setup_labels_follow_the_paper() {
        assert_eq!(SetupInfo::of("1").unwrap().label(), "[8, 10]");
        assert_eq!(SetupInfo::of("4b").unwrap().label(), "[8, 10] narrow doors");
        assert_eq!(SetupInfo::of("5c").unwrap().label(), "[30, 35]");
        assert_eq!(SetupInfo::of("3-25").unwrap().robots, 25);
    }

    #[test]
    fn the_a_priori_rules_compile_for_testing() {
        let a = TestedRules::apriori(crate::APRIORI_SOURCE.to_string()).unwrap();
        assert_eq!(a.strengths.len(), a.program.n_rules());
        let spaced = crate::APRIORI_SOURCE.replace("\nRULE", "\n\nRULE");
        let b = TestedRules::compile(Rules::Apriori, spaced).unwrap();
        assert_eq!(a.hash, b.hash, "layout does not change what runs");
        let weaker = crate::APRIORI_SOURCE.replacen("strength = 0.95", "strength = 0.94", 1);
        assert_ne!(
            a.hash,
            TestedRules::compile(Rules::Apriori, weaker).unwrap().hash
        );
        assert!(TestedRules::compile(Rules::Apriori, "RULE".to_string()).is_err());
    }
}
