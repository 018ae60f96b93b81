//! `srmc assess RUNS/...`: folders of `srmc evolve --runs N` in place of
//! rule files, to compare learning configurations rather than rulebases.
//! Every run's result (`seed-S/best.srm`, for each seed `runs.csv` lists)
//! is scored on the same episodes; the unit is a learning run, so each
//! folder is summarised over its runs, and each is compared with the first
//! by a paired t test on the run means of the seeds both ran (a Welch test
//! on all their runs when they share fewer than two).

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::render;
use srm_learn::assess::Summary;
use srm_learn::checkpoint::Checkpoint;
use srm_learn::experiment::stats::{Alternative, TTest, paired, welch};
use srm_learn::report::GenerationRecord;
use srm_runtime::Program;

use crate::cmd::check::Color;
use crate::fsutil::TextError;
use crate::learning::{Failure, checkpoint_failure, io};
use crate::program_file::rulebase;

/// The table `srmc evolve --runs` writes once every run and the pick are done.
const RUNS_CSV: &str = "runs.csv";

/// A folder of runs: each finished run's seed and result.
pub struct Folder {
    pub name: String,
    pub runs: Vec<(u64, Program)>,
}

impl Folder {
    /// The seeds of its runs, in its order.
    pub fn seeds(&self) -> Vec<u64> {
        self.runs.iter().map(|(seed, _)| *seed).collect()
    }

    /// The file of the result of its run of `seed`.
    pub fn result_file(&self, seed: u64) -> PathBuf {
        self.run_dir(seed).join("best.srm")
    }

    /// The folder of its run of `seed`.
    fn run_dir(&self, seed: u64) -> PathBuf {
        Path::new(&self.name).join(format!("seed-{seed}"))
    }
}

/// Reads `folder`'s finished runs; a damaged `runs.csv` or a result that
/// does not load is reported here, and the error is the exit code.
pub fn read(folder: &str, color: Color) -> Result<Folder, ExitCode> {
    let path = Path::new(folder).join(RUNS_CSV);
    let text = match crate::fsutil::read_text(&path) {
        Ok(text) => text,
        Err(TextError::Io(e)) => {
            eprintln!(
                "error: {folder} is not a finished `srmc evolve --runs` folder: cannot read {}: \
                 {e} (it is written once every run is done: `--resume` the runs to finish them)",
                path.display()
            );
            return Err(ExitCode::from(2));
        }
        Err(TextError::NotUtf8 { text, at, message }) => {
            return Err(report(&path, &text, &Damage { at, message }, color));
        }
    };
    let seeds = seeds(&text).map_err(|d| report(&path, &text, &d, color))?;
    let mut read = Folder {
        name: folder.to_string(),
        runs: Vec::with_capacity(seeds.len()),
    };
    for seed in seeds {
        let file = read.result_file(seed).display().to_string();
        let (program, _) = rulebase(&file, color)?;
        read.runs.push((seed, program));
    }
    Ok(read)
}

/// Each run's log of its generations, from its checkpoint
/// (`seed-S/checkpoint.srmck`, whatever configuration wrote it); a
/// checkpoint that cannot be read is reported (`E707`), and the error is
/// the exit code.
pub fn logs(folder: &Folder) -> Result<Vec<Vec<GenerationRecord>>, ExitCode> {
    let read = |seed: u64| -> Result<Vec<GenerationRecord>, Failure> {
        let path = folder.run_dir(seed).join("checkpoint.srmck");
        let bytes = crate::fsutil::read(&path).map_err(|e| io("read", &path, e))?;
        Checkpoint::from_bytes_of_any(&bytes)
            .map(|state| state.log)
            .map_err(|e| checkpoint_failure(&path, &bytes, &e, "read the log"))
    };
    (folder.runs.iter())
        .map(|&(seed, _)| read(seed).map_err(Failure::exit))
        .collect()
}

/// What is wrong in a runs table, and where.
#[derive(Debug, PartialEq)]
struct Damage {
    at: Range<usize>,
    message: String,
}

/// The seeds of a runs table's rows, in its order: its header starts
/// `run,seed,`, and every row has a seed, each once.
fn seeds(text: &str) -> Result<Vec<u64>, Damage> {
    let mut lines = text.split_inclusive('\n');
    let header = lines.next().unwrap_or("");
    let first = |line: &str| 0..line.trim_end().len();
    if !header.starts_with("run,seed,") {
        return Err(Damage {
            at: first(header),
            message: "not the table `srmc evolve --runs` writes (its header starts `run,seed,`)"
                .to_string(),
        });
    }
    let mut at = header.len();
    let mut seeds = Vec::new();
    for line in lines {
        let row = line.trim_end();
        let start = at;
        at += line.len();
        if row.is_empty() {
            continue;
        }
        let field = row.split(',').nth(1).unwrap_or("");
        let offset = row.find(',').map_or(row.len(), |c| c + 1);
        let span = start + offset..start + offset + field.len();
        let seed: u64 = field.parse().map_err(|_| Damage {
            at: if field.is_empty() {
                start..start + row.len()
            } else {
                span.clone()
            },
            message: format!("a row's second field is its seed, and `{field}` is none"),
        })?;
        if seeds.contains(&seed) {
            return Err(Damage {
                at: span,
                message: format!("seed {seed} is listed twice"),
            });
        }
        seeds.push(seed);
    }
    if seeds.is_empty() {
        return Err(Damage {
            at: first(header),
            message: "the table lists no run".to_string(),
        });
    }
    Ok(seeds)
}

/// Reports a damaged runs table (`E714`), labelled in its text.
fn report(path: &Path, text: &str, damage: &Damage, color: Color) -> ExitCode {
    let d = Diagnostic::new(
        Code::RunsTable,
        format!("{} cannot be read: {}", path.display(), damage.message),
    )
    .primary(damage.at.clone(), "here");
    eprint!(
        "{}",
        render::to_text(&[d], &path.display().to_string(), text, color.enabled())
    );
    ExitCode::from(1)
}

/// One folder's runs against the first folder's.
pub struct Against {
    /// The seeds both ran, in the first folder's order.
    pub common: Vec<u64>,
    /// The test: paired on the common seeds' run means if they are at
    /// least two, else Welch's on every run of each; `None` with too few runs.
    pub test: Option<TTest>,
}

impl Against {
    /// One folder's runs (their seeds, and their mean rewards in the same
    /// order) against the first folder's.
    pub fn of(first: (&[u64], &[f64]), other: (&[u64], &[f64])) -> Against {
        let mean_of = |(seeds, means): (&[u64], &[f64]), seed: u64| {
            let k = seeds.iter().position(|s| *s == seed)?;
            Some(means[k])
        };
        let common: Vec<u64> = (first.0.iter().copied())
            .filter(|&s| mean_of(other, s).is_some())
            .collect();
        let test = if common.len() >= 2 {
            let pick =
                |side| -> Vec<f64> { (common.iter()).filter_map(|&s| mean_of(side, s)).collect() };
            paired(&pick(other), &pick(first), Alternative::TwoSided)
        } else {
            welch(other.1, first.1, Alternative::TwoSided)
        };
        Against { common, test }
    }

    /// Whether the test pairs runs by seed (else it is Welch's).
    pub fn is_paired(&self) -> bool {
        self.common.len() >= 2
    }

    /// `paired by seed over 8 runs: t(7) = -2.81, p = 0.026, 95% CI ±0.135`.
    pub fn describe(&self) -> String {
        let Some(t) = &self.test else {
            return "too few runs for a test".to_string();
        };
        let how = if self.is_paired() {
            format!("paired by seed over {} runs", self.common.len())
        } else {
            "Welch's test: fewer than two seeds in common".to_string()
        };
        format!("{how}: {}, 95% CI ±{:.3}", t.describe(), t.ci95)
    }
}

/// The text report: a row per seed (a run's mean reward, `-` where a folder
/// has no run of it), the folders' summaries over their runs, and each
/// against the first.
pub fn table(folders: &[Folder], means: &[Vec<f64>]) -> String {
    let mut seeds: Vec<u64> = folders
        .iter()
        .flat_map(|f| f.runs.iter().map(|r| r.0))
        .collect();
    seeds.sort_unstable();
    seeds.dedup();
    let summaries: Vec<String> = (means.iter())
        .map(|m| {
            let s = Summary::of(m);
            let runs = crate::words::count(s.n, "run");
            format!("{:.3} ± {:.3} over {runs}", s.mean, s.std)
        })
        .collect();
    let width = |k: usize| folders[k].name.chars().count().max(5);
    let mut out = format!("{:<6}", "seed");
    for (k, f) in folders.iter().enumerate() {
        out.push_str(&format!("  {:>w$}", f.name, w = width(k)));
    }
    out.push('\n');
    for seed in seeds {
        out.push_str(&format!("{seed:<6}"));
        for (k, f) in folders.iter().enumerate() {
            let cell = (f.runs.iter().position(|r| r.0 == seed))
                .map_or("-".to_string(), |i| format!("{:.3}", means[k][i]));
            out.push_str(&format!("  {cell:>w$}", w = width(k)));
        }
        out.push('\n');
    }
    for (f, s) in folders.iter().zip(&summaries) {
        out.push_str(&format!("{}: {s}\n", f.name));
    }
    let seeds_of: Vec<Vec<u64>> = folders.iter().map(Folder::seeds).collect();
    for (k, f) in folders.iter().enumerate().skip(1) {
        let against = Against::of((&seeds_of[0], &means[0]), (&seeds_of[k], &means[k]));
        let diff = Summary::of(&means[k]).mean - Summary::of(&means[0]).mean;
        out.push_str(&format!(
            "{} - {}: {diff:+.3} ({})\n",
            f.name,
            folders[0].name,
            against.describe()
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const TABLE: &str = "run,seed,generations,generation,fitness,chosen_mean,pick_mean\n\
                         1,4,15,15,0.7,0.6,0.6\n2,5,15,9,0.6,0.5,0.5\n";

    #[test]
    fn a_runs_table_gives_its_seeds_in_order() {
        assert_eq!(seeds(TABLE), Ok(vec![4, 5]));
        assert_eq!(seeds(&format!("{TABLE}\n")), Ok(vec![4, 5]), "a blank line");
    }

    #[test]
    fn a_damaged_runs_table_is_labelled_where_it_is_wrong() {
        let at = |text: &str| {
            let d = seeds(text).unwrap_err();
            (text[d.at.clone()].to_string(), d.message)
        };
        let (here, says) = at("seed,run\n1,2\n");
        assert_eq!(here, "seed,run");
        assert!(says.contains("header starts `run,seed,`"), "{says}");
        let (here, says) = at(&TABLE.replace("2,5,15", "2,five,15"));
        assert_eq!(here, "five");
        assert!(says.contains("`five` is none"), "{says}");
        let (here, _) = at(&format!("{TABLE}3\n"));
        assert_eq!(here, "3", "a row without a seed is labelled whole");
        let (here, says) = at(&TABLE.replace("2,5,15", "2,4,15"));
        assert_eq!(
            (here.as_str(), says.as_str()),
            ("4", "seed 4 is listed twice")
        );
        let (_, says) = at("run,seed,generations\n");
        assert_eq!(says, "the table lists no run");
    }

    #[test]
    fn runs_pair_up_by_seed_and_otherwise_are_compared_as_samples() {
        let first: (&[u64], &[f64]) = (&[1, 2, 3], &[0.5, 0.6, 0.7]);
        // Seeds 3 and 2 in common, in another order: paired on them.
        let a = Against::of(first, (&[3, 2, 9], &[0.9, 0.7, 0.0]));
        assert_eq!(a.common, [2, 3]);
        let t = a.test.unwrap();
        assert_eq!((t.df, t.estimate), (1.0, 0.15000000000000002));
        assert!(
            a.describe()
                .starts_with("paired by seed over 2 runs: t(1) = ")
        );
        // No seed in common: Welch's test on every run of each.
        let w = Against::of(first, (&[7, 8], &[0.2, 0.4]));
        assert!(w.common.is_empty());
        assert!((w.test.unwrap().estimate - (0.3 - 0.6)).abs() < 1e-12);
        assert!(
            w.describe()
                .starts_with("Welch's test: fewer than two seeds in common: ")
        );
        let one = Against::of(first, (&[5], &[0.2]));
        assert_eq!(
            (one.test, one.describe().as_str()),
            (None, "too few runs for a test")
        );
    }

    proptest! {
        /// Any text reads as seeds or is an error inside the text.
        #[test]
        fn any_text_is_seeds_or_a_labelled_error(
            cut in 0usize..120,
            noise in "[0-9a-z,\n\r ]{0,40}",
        ) {
            let mut text = TABLE[..cut.min(TABLE.len())].to_string();
            text.push_str(&noise);
            if let Err(d) = seeds(&text) {
                prop_assert!(d.at.start <= d.at.end && d.at.end <= text.len());
                prop_assert!(text.is_char_boundary(d.at.start) && text.is_char_boundary(d.at.end));
            }
        }
    }
}
