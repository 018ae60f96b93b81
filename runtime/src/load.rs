//! Reading a program file, and the validation every program passes.
//!
//! Loading checks, in order: the magic, the format version, the vocabulary
//! hash, the payload length, the payload checksum; then it decodes the
//! payload and checks every id, length and number in it. After that the
//! engine cannot index out of bounds or loop without end, whatever the file
//! held: every error is a [`LoadError`], never a panic.

use crate::bitset;
use crate::column::{Column, Kind};
use crate::program::{FORMAT_VERSION, FeatureInfo, HEADER_LEN, MAGIC, Program, Table};

/// Why a program could not be loaded (or built).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum LoadError {
    #[error(
        "not an srm program: the file is {len} bytes long, shorter than the {HEADER_LEN}-byte header"
    )]
    TooShort { len: usize },
    #[error("not an srm program: the file does not start with `SRMB`")]
    BadMagic,
    #[error(
        "program format version {found} is not supported (this srm reads version {supported}); rebuild it with `srmc build`"
    )]
    Version { found: u32, supported: u32 },
    #[error(
        "the program was compiled against another vocabulary (hash {found:016x}, expected {expected:016x}); rebuild it with `srmc build`"
    )]
    Vocabulary { found: u64, expected: u64 },
    #[error(
        "the program is truncated: the header announces {expected} payload bytes, the file holds {found}"
    )]
    Truncated { expected: u64, found: usize },
    #[error("the program is corrupted: {extra} unexpected bytes after the payload")]
    TrailingBytes { extra: usize },
    #[error(
        "the program is corrupted: the payload checksum is {found:016x}, the header says {expected:016x}"
    )]
    Checksum { expected: u64, found: u64 },
    #[error("the program is corrupted: its payload does not decode ({0})")]
    Decode(String),
    #[error("the program is invalid: {0}")]
    Invalid(String),
}

impl Program {
    /// Reads and validates a program file. With `expected_vocab`, a program
    /// compiled against another vocabulary is refused.
    pub fn from_bytes(bytes: &[u8], expected_vocab: Option<u64>) -> Result<Program, LoadError> {
        if bytes.len() >= MAGIC.len() && bytes[..MAGIC.len()] != MAGIC {
            return Err(LoadError::BadMagic);
        }
        if bytes.len() < HEADER_LEN {
            return Err(LoadError::TooShort { len: bytes.len() });
        }
        let word = |at: usize| u64::from_le_bytes(bytes[at..at + 8].try_into().expect("8 bytes"));
        let version = u32::from_le_bytes(bytes[4..8].try_into().expect("4 bytes"));
        if version != FORMAT_VERSION {
            return Err(LoadError::Version {
                found: version,
                supported: FORMAT_VERSION,
            });
        }
        let vocab = word(8);
        if let Some(expected) = expected_vocab.filter(|&e| e != vocab) {
            return Err(LoadError::Vocabulary {
                found: vocab,
                expected,
            });
        }
        let payload = &bytes[HEADER_LEN..];
        let announced = word(16);
        if (payload.len() as u64) < announced {
            return Err(LoadError::Truncated {
                expected: announced,
                found: payload.len(),
            });
        }
        if payload.len() as u64 > announced {
            return Err(LoadError::TrailingBytes {
                extra: payload.len() - announced as usize,
            });
        }
        let (expected, found) = (word(24), crate::hash(payload));
        if expected != found {
            return Err(LoadError::Checksum { expected, found });
        }
        let (table, rest) = postcard::take_from_bytes::<Table>(payload)
            .map_err(|e| LoadError::Decode(e.to_string()))?;
        if !rest.is_empty() {
            return Err(LoadError::TrailingBytes { extra: rest.len() });
        }
        if table.vocab_hash != vocab {
            return Err(invalid(format!(
                "the header names vocabulary {vocab:016x}, the payload {:016x}",
                table.vocab_hash
            )));
        }
        Program::try_from(table)
    }
}

fn invalid(message: String) -> LoadError {
    LoadError::Invalid(message)
}

impl TryFrom<Table> for Program {
    type Error = LoadError;

    /// Validates a table and derives the engine's indexes from it.
    fn try_from(table: Table) -> Result<Program, LoadError> {
        check_rules(&table)?;
        check_columns(&table.own, &table.signature.sensors, "sensor")?;
        check_columns(
            &table.track,
            &table.signature.track_attrs,
            "track attribute",
        )?;
        let rule_words = bitset::words_for(table.rules.len());
        let layers = table
            .rules
            .iter()
            .map(|r| r.groups.len())
            .max()
            .unwrap_or(0);
        for (columns, width) in [
            (&table.own, rule_words),
            (&table.track, layers * rule_words),
        ] {
            for c in columns {
                let n = c.kind.n_cells().checked_mul(width);
                if n != Some(c.cells.len()) {
                    return Err(invalid(format!(
                        "the column of feature {} holds {} words, not {} cells of {width}",
                        c.feature,
                        c.cells.len(),
                        c.kind.n_cells()
                    )));
                }
            }
        }
        let program = Program::index(table);
        check_padding(&program)?;
        Ok(program)
    }
}

/// Actions, parameters, strengths and witnesses of every rule.
fn check_rules(t: &Table) -> Result<(), LoadError> {
    if t.strengths.len() != t.rules.len() {
        return Err(invalid(format!(
            "{} strengths for {} rules",
            t.strengths.len(),
            t.rules.len()
        )));
    }
    for (rule, &strength) in t.rules.iter().zip(&t.strengths) {
        let bad = |what: String| invalid(format!("rule `{}`: {what}", rule.name));
        let Some(action) = t.signature.actions.get(rule.action as usize) else {
            return Err(bad(format!(
                "action {} does not exist ({} declared)",
                rule.action,
                t.signature.actions.len()
            )));
        };
        if rule.params.len() != action.params.len() {
            return Err(bad(format!(
                "{} parameters for `{}`, which takes {}",
                rule.params.len(),
                action.name,
                action.params.len()
            )));
        }
        if let Some(p) = rule.params.iter().find(|p| !p.is_finite()) {
            return Err(bad(format!("parameter value {p} is not a finite number")));
        }
        if !strength.is_finite() {
            return Err(bad(format!("strength {strength} is not a finite number")));
        }
        if let Some(w) = rule.witness {
            match rule.groups.get(w as usize) {
                None => return Err(bad(format!("witness group {w} does not exist"))),
                Some(true) => return Err(bad(format!("witness group {w} is a NOT EXIST"))),
                Some(false) => {}
            }
        }
    }
    Ok(())
}

/// Feature ids (in range, increasing), kinds and end points of columns.
fn check_columns(
    columns: &[Column],
    features: &[FeatureInfo],
    what: &str,
) -> Result<(), LoadError> {
    let mut previous = None;
    for c in columns {
        let Some(f) = features.get(c.feature as usize) else {
            return Err(invalid(format!(
                "a column tests {what} {}, which does not exist ({} declared)",
                c.feature,
                features.len()
            )));
        };
        if previous.is_some_and(|p| p >= c.feature) {
            return Err(invalid(format!(
                "the {what} columns are not in increasing order"
            )));
        }
        previous = Some(c.feature);
        match &c.kind {
            Kind::Points(points) if f.values.is_empty() => {
                if points.len() >= (u32::MAX / 4) as usize {
                    return Err(invalid(format!(
                        "the column of `{}` has too many end points",
                        f.name
                    )));
                }
                if points.iter().any(|p| p.is_nan()) {
                    return Err(invalid(format!(
                        "the column of `{}` has a NaN end point",
                        f.name
                    )));
                }
                if points.windows(2).any(|w| w[0] >= w[1]) {
                    return Err(invalid(format!(
                        "the end points of `{}` are not increasing",
                        f.name
                    )));
                }
            }
            Kind::Values(n) if !f.values.is_empty() => {
                if *n as usize != f.values.len() {
                    return Err(invalid(format!(
                        "the column of `{}` has {n} values, the type has {}",
                        f.name,
                        f.values.len()
                    )));
                }
            }
            _ => {
                return Err(invalid(format!(
                    "the column of `{}` does not fit its type",
                    f.name
                )));
            }
        }
    }
    Ok(())
}

/// No cell sets a bit of a rule or group that does not exist.
fn check_padding(p: &Program) -> Result<(), LoadError> {
    let (own, track) = (&p.table.own, &p.table.track);
    for (columns, mask) in [(own, &p.valid), (track, &p.has_group)] {
        for c in columns {
            let stray = c
                .cells
                .chunks_exact(mask.len().max(1))
                .any(|cell| cell.iter().zip(mask.iter()).any(|(bits, m)| bits & !m != 0));
            if stray {
                return Err(invalid(format!(
                    "the column of feature {} sets bits of rules that do not exist",
                    c.feature
                )));
            }
        }
    }
    Ok(())
}
