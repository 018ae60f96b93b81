//! `srmc vocab [FILE]`: what rules may test and do, as a vocabulary
//! declares it: its sensors, track attributes and actions, with types,
//! ranges, units, the `NEEDS` of actions that steer to a track, and the
//! comment beside each declaration. Of the standard vocabulary, or of the
//! one a file declares or uses; `--format json` for tools (a controller
//! binding its sensors by name, a notebook checking readings' ranges).

use std::io::Write as _;
use std::process::ExitCode;

use serde_json::{Value, json};
use srm_compiler::check::describe;
use srm_compiler::vocab::{Feature, FeatureType, STANDARD_SOURCE, Vocabulary};

use crate::cmd::build::checked_rules;
use crate::cmd::check::{Color, Format};
use crate::words;

/// List a vocabulary: sensors, track attributes and actions, with their types and units.
#[derive(clap::Args)]
pub struct Args {
    /// A vocabulary file, or a rule file whose vocabulary to list (the one
    /// it declares or uses); by default the standard one.
    file: Option<String>,
    /// The list as text, or as one JSON object.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Colour in diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

pub fn run(args: Args) -> ExitCode {
    let (vocab, sources) = match &args.file {
        None => (srm_compiler::check::standard_vocabulary(), Vec::new()),
        Some(file) => match checked_rules(file, args.color) {
            Err(code) => return code,
            Ok((source, checked)) => {
                // The texts that may declare it: the file, and the file it uses.
                let (parsed, _) = srm_compiler::parse(&source.text);
                let used = parsed.used_path().and_then(|p| source.resolve(p).ok());
                (
                    checked.vocab,
                    [Some(source.text), used].into_iter().flatten().collect(),
                )
            }
        },
    };
    let mut texts: Vec<&str> = sources.iter().map(String::as_str).collect();
    texts.push(STANDARD_SOURCE);
    let out = match args.format {
        Format::Text => text(&vocab, &texts),
        Format::Json => json(&vocab, &texts).to_string() + "\n",
    };
    let _ = std::io::stdout().lock().write_all(out.as_bytes());
    ExitCode::SUCCESS
}

/// The vocabulary as text: a line per declaration, aligned, its comment last.
fn text(vocab: &Vocabulary, sources: &[&str]) -> String {
    let rows = |kind: &str, features: &[Feature]| -> Vec<[String; 3]> {
        (features.iter())
            .map(|f| {
                [
                    f.name.clone(),
                    describe::ty(f),
                    comment(sources, kind, &f.name),
                ]
            })
            .collect()
    };
    let actions: Vec<[String; 3]> = (vocab.actions.iter())
        .map(|a| {
            let params: Vec<String> = (a.params.iter())
                .map(|p| format!("{} : {}", p.name, describe::ty(p)))
                .collect();
            let mut call = if params.is_empty() {
                String::new()
            } else {
                format!("({})", params.join(", "))
            };
            if let Some(needs) = &a.needs {
                let needs = format!("NEEDS EXIST ({})", describe::conj(needs, &vocab.tracks));
                call = [call, needs].join(" ").trim().to_string();
            }
            [a.name.clone(), call, comment(sources, "ACTION", &a.name)]
        })
        .collect();
    let sections = [
        (
            "sensors, tested outside EXIST:",
            rows("SENSOR", &vocab.sensors),
        ),
        (
            "track attributes, tested inside EXIST ( ... ), one per detected object:",
            rows("TRACK", &vocab.tracks),
        ),
        ("actions, with the parameters a rule gives:", actions),
    ];
    let width = |rows: &[[String; 3]], i: usize| {
        rows.iter().map(|r| r[i].chars().count()).max().unwrap_or(0)
    };
    let mut out = format!(
        "vocabulary {}: {}, {}, {}\n",
        vocab.platform,
        words::count(vocab.sensors.len(), "sensor"),
        words::count(vocab.tracks.len(), "track attribute"),
        words::count(vocab.actions.len(), "action")
    );
    for (title, rows) in &sections {
        out.push_str(&format!("\n{title}\n"));
        if rows.is_empty() {
            out.push_str("  (none)\n");
        }
        let (name, ty) = (width(rows, 0), width(rows, 1));
        for [n, t, c] in rows {
            // No column of types when none has one (actions without parameters).
            let t = if ty == 0 {
                String::new()
            } else {
                format!("  {t:ty$}")
            };
            let line = format!("  {n:name$}{t}  {c}");
            out.push_str(line.trim_end());
            out.push('\n');
        }
    }
    out
}

/// The comment of a declaration, or nothing.
fn comment(sources: &[&str], kind: &str, name: &str) -> String {
    crate::doc_comment::of(sources, kind, name).unwrap_or_default()
}

/// The vocabulary as one JSON object: `platform`, `hash` (what programs
/// compiled against it carry), and per sensor, track attribute and action
/// parameter its `name`, `type` (`bool`, `int`, `real`, `enum`), `range`
/// (numbers) or `values` (bools and enums, in the order of the numbers a
/// percept holds for them), `unit` and `comment`; per action its `params`,
/// `needs` and `comment`.
fn json(vocab: &Vocabulary, sources: &[&str]) -> Value {
    let typed = |f: &Feature| {
        let (ty, range) = match &f.ty {
            FeatureType::Bool => ("bool", None),
            FeatureType::Int { lo, hi } => ("int", Some([*lo, *hi])),
            FeatureType::Real { lo, hi } => ("real", Some([*lo, *hi])),
            FeatureType::Enum(_) => ("enum", None),
        };
        let values = range.is_none().then(|| f.ty.value_names());
        json!({"name": f.name, "type": ty, "range": range, "values": values, "unit": f.unit})
    };
    let declared = |kind: &str, f: &Feature| {
        let mut v = typed(f);
        v["comment"] = json!(crate::doc_comment::of(sources, kind, &f.name));
        v
    };
    json!({
        "platform": vocab.platform,
        "hash": format!("{:016x}", vocab.hash()),
        "sensors": vocab.sensors.iter().map(|f| declared("SENSOR", f)).collect::<Vec<_>>(),
        "track_attributes": vocab.tracks.iter().map(|f| declared("TRACK", f)).collect::<Vec<_>>(),
        "actions": vocab.actions.iter().map(|a| json!({
            "name": a.name,
            "params": a.params.iter().map(typed).collect::<Vec<_>>(),
            "needs": a.needs.as_ref().map(|n| describe::conj(n, &vocab.tracks)),
            "comment": crate::doc_comment::of(sources, "ACTION", &a.name),
        })).collect::<Vec<_>>(),
    })
}
