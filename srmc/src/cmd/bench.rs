//! `srmc bench RULES [RECORDING.jsonl...]`: how long the rule engine takes
//! to decide with these rules on this machine, on the percepts of
//! recordings (what a robot met) or, without one, on percepts drawn at
//! random from the vocabulary's declared ranges. Percepts are grouped by
//! their number of tracks, which the time grows with; each group is decided
//! over and over, cycling through its percepts, for its share of
//! `--seconds`, and timed on the wall clock (so run it on an idle
//! machine). The last row weighs the groups by their percepts: the mean
//! time per decision over the percepts given.

use std::hint::black_box;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use srm_compiler::vocab::{FeatureType, TRACK_COUNT, Vocabulary};
use srm_runtime::{Percept, Program, Scratch, decide};

use crate::cmd::check::Color;
use crate::program_file;
use crate::recording;
use crate::words::count;

/// The groups of percepts, by their least number of tracks.
const GROUPS: [usize; 5] = [0, 1, 5, 10, 20];
/// How many percepts are drawn without a recording.
const DRAWN: usize = 1024;
/// The most tracks a drawn percept has.
const DRAWN_TRACKS: usize = 20;
/// Decisions between looks at the clock.
const BATCH: usize = 256;

/// Time the rule engine deciding with a rulebase, on recorded or drawn percepts.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    rules: program_file::PerceptRules,
    /// Recordings whose percepts to decide on (as `srmc replay` reads them);
    /// without one, 1024 percepts drawn from the declared ranges, with 0 to
    /// 20 tracks.
    #[arg(value_name = "RECORDING")]
    recordings: Vec<PathBuf>,
    /// How long to decide in all, in seconds (from 0.01 to 600).
    #[arg(long, default_value_t = 2.0, value_parser = crate::number_arg::between(0.01, 600.0))]
    seconds: f64,
    /// The seed of the drawn percepts and of the draws among tied rules.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Colour in diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

pub fn run(args: Args) -> ExitCode {
    let (program, vocab) = match args.rules.load(args.color) {
        Ok(rules) => rules,
        Err(code) => return code,
    };
    let (percepts, from) = if args.recordings.is_empty() {
        let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
        let drawn = (0..DRAWN).map(|_| drawn(&vocab, &mut rng)).collect();
        (
            drawn,
            format!("{DRAWN} percepts drawn from the declared ranges"),
        )
    } else {
        let mut percepts = Vec::new();
        let mut failed = None;
        for path in &args.recordings {
            let read = recording::file::read(path, &vocab, args.color, |line| {
                percepts.push(line.percept);
            });
            if let Err(code) = read {
                failed = failed.max(Some(code));
            }
        }
        if let Some(code) = failed {
            return ExitCode::from(code);
        }
        let files = count(args.recordings.len(), "recording");
        let from = format!(
            "the {} of {files}",
            count(percepts.len(), "recorded percept")
        );
        (percepts, from)
    };
    let rules = args.rules.name();
    let mut out = format!(
        "rules `{rules}` ({}) on {from}, {} s:\n{:>8}  {:>9}  {:>15}\n",
        count(program.n_rules(), "rule"),
        args.seconds,
        "tracks",
        "percepts",
        "ns per decision"
    );
    let groups = grouped(&percepts);
    let budget = Duration::from_secs_f64(
        args.seconds / groups.iter().filter(|g| !g.1.is_empty()).count().max(1) as f64,
    );
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let mut weighted = 0.0;
    for (k, (least, group)) in groups.iter().enumerate() {
        let tracks = match GROUPS.get(k + 1) {
            Some(next) if next - least == 1 => least.to_string(),
            Some(next) => format!("{least}-{}", next - 1),
            None => format!("{least}+"),
        };
        if group.is_empty() {
            out.push_str(&format!("{tracks:>8}  {:>9}  {:>15}\n", 0, "-"));
            continue;
        }
        let ns = time(&program, group, budget, &mut rng);
        weighted += ns * group.len() as f64;
        out.push_str(&format!("{tracks:>8}  {:>9}  {:>15.0}\n", group.len(), ns));
    }
    let mean = weighted / percepts.len().max(1) as f64;
    out.push_str(&format!(
        "{:>8}  {:>9}  {mean:>15.0}   ({:.1} M decisions a second on one thread)\n",
        "all",
        percepts.len(),
        1e3 / mean.max(f64::MIN_POSITIVE)
    ));
    print!("{out}");
    ExitCode::SUCCESS
}

/// The percepts in [`GROUPS`] by their number of tracks.
fn grouped(percepts: &[Percept]) -> Vec<(usize, Vec<&Percept>)> {
    let mut groups: Vec<(usize, Vec<&Percept>)> = GROUPS.iter().map(|&g| (g, Vec::new())).collect();
    for p in percepts {
        let k = GROUPS.iter().rposition(|&g| p.n_tracks() >= g).unwrap_or(0);
        groups[k].1.push(p);
    }
    groups
}

/// Nanoseconds per decision on `percepts`, deciding in turn for about
/// `budget`.
fn time(program: &Program, percepts: &[&Percept], budget: Duration, rng: &mut ChaCha8Rng) -> f64 {
    let mut scratch = Scratch::new(program);
    let (mut decisions, mut i) = (0u64, 0);
    let start = Instant::now();
    loop {
        for _ in 0..BATCH {
            i = (i + 1) % percepts.len();
            black_box(decide(program, black_box(percepts[i]), rng, &mut scratch));
        }
        decisions += BATCH as u64;
        let elapsed = start.elapsed();
        if elapsed >= budget {
            return elapsed.as_nanos() as f64 / decisions as f64;
        }
    }
}

/// A percept drawn from `vocab`'s declared ranges: each own sensor and
/// track attribute uniform in its range (a bool or enum value uniform among
/// its values), 0 to [`DRAWN_TRACKS`] tracks, nearest first where there is
/// a `Range`, counted by `No_of_tracks` where there is one.
fn drawn(vocab: &Vocabulary, rng: &mut ChaCha8Rng) -> Percept {
    let value = |ty: &FeatureType, rng: &mut ChaCha8Rng| match ty {
        FeatureType::Bool => f64::from(rng.random_bool(0.5)),
        FeatureType::Enum(names) => rng.random_range(0..names.len()) as f64,
        FeatureType::Int { lo, hi } => rng.random_range(*lo as i64..=*hi as i64) as f64,
        FeatureType::Real { lo, hi } => rng.random_range(*lo..=*hi),
    };
    let n = rng.random_range(0..=DRAWN_TRACKS);
    let mut p = Percept::new(vocab.sensors.len(), vocab.tracks.len(), n);
    for (s, f) in p.sensors.iter_mut().zip(&vocab.sensors) {
        *s = value(&f.ty, rng);
    }
    for _ in 0..n {
        let row: Vec<f64> = vocab.tracks.iter().map(|f| value(&f.ty, rng)).collect();
        p.push_track(&row);
    }
    if let Some(range) = vocab.track("Range") {
        p.sort_tracks_by(range);
    }
    // As the simulator fills it: how many tracks there are.
    if let Some(count) = vocab.sensor(TRACK_COUNT) {
        p.sensors[count] = vocab.sensors[count].ty.as_declared(n as f64);
    }
    p
}
