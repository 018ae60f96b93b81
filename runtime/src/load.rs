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
use alloc::{format, string::String, string::ToString, vec};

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

impl LoadError {
    /// The bytes of a file of `file_len` bytes that the error is about: a
    /// header field (see [`crate::program`]), the payload, or what follows it.
    pub fn bytes(&self, file_len: usize) -> core::ops::Range<usize> {
        let field = |r: core::ops::Range<usize>| r.start.min(file_len)..r.end.min(file_len);
        match self {
            LoadError::TooShort { .. } => 0..file_len,
            LoadError::BadMagic => field(0..MAGIC.len()),
            LoadError::Version { .. } => field(4..8),
            LoadError::Vocabulary { .. } => field(8..16),
            LoadError::Truncated { .. } => field(16..24),
            LoadError::Checksum { .. } => field(24..HEADER_LEN),
            LoadError::TrailingBytes { extra } => file_len.saturating_sub(*extra)..file_len,
            LoadError::Decode(_) | LoadError::Invalid(_) => field(HEADER_LEN..file_len),
        }
    }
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
        for (columns, width) in [
            (&table.own, rule_words),
            (&table.track, table.group_layout().words),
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
    let mut groups = vec![0; p.groups.words];
    for (r, rule) in p.table.rules.iter().enumerate() {
        for k in 0..rule.groups.len() {
            bitset::insert(&mut groups, p.groups.bit(r, k));
        }
    }
    for (columns, mask) in [(own, &p.valid), (track, &groups)] {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::{GroupSpec, RuleSpec, Set, TestSpec};
    use crate::program::{ActionInfo, Signature};

    fn program() -> Program {
        let sig = Signature {
            sensors: vec![FeatureInfo {
                name: "Speed".into(),
                values: vec![],
            }],
            track_attrs: vec![FeatureInfo {
                name: "Kind".into(),
                values: vec!["A".into(), "B".into()],
            }],
            actions: vec![ActionInfo {
                name: "Go".into(),
                params: vec!["Speed".into()],
            }],
        };
        let rule = RuleSpec {
            name: "R".into(),
            strength: 0.5,
            action: 0,
            params: vec![1.0],
            own: vec![TestSpec {
                feature: 0,
                set: Set::Range {
                    lo: 0.0,
                    lo_closed: true,
                    hi: 2.0,
                    hi_closed: false,
                },
            }],
            groups: vec![GroupSpec {
                negated: false,
                tests: vec![TestSpec {
                    feature: 0,
                    set: Set::Members(0b10),
                }],
            }],
            witness: Some(0),
        };
        Program::build(7, sig, &[rule]).unwrap()
    }

    /// The error for `program()`'s table changed by `edit`, going through bytes.
    fn refused(edit: impl FnOnce(&mut Table)) -> String {
        let mut table = program().table;
        edit(&mut table);
        let unchecked = Program { table, ..program() };
        Program::from_bytes(&unchecked.to_bytes(), None)
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn a_valid_program_loads_back_equal() {
        let p = program();
        assert_eq!(Program::from_bytes(&p.to_bytes(), Some(7)), Ok(p));
    }

    #[test]
    fn every_index_and_number_is_checked() {
        type Edit = Box<dyn FnOnce(&mut Table)>;
        let cases: Vec<(Edit, &str)> = vec![
            (
                Box::new(|t| t.own[0].feature = 3),
                "sensor 3, which does not exist",
            ),
            (
                Box::new(|t| t.track[0].feature = 1),
                "track attribute 1, which does not exist",
            ),
            (
                Box::new(|t| t.own.push(t.own[0].clone())),
                "not in increasing order",
            ),
            (
                Box::new(|t| t.own[0].kind = Kind::Points(vec![2.0, 0.0])),
                "not increasing",
            ),
            (
                Box::new(|t| t.own[0].kind = Kind::Points(vec![0.0, f64::NAN])),
                "NaN end point",
            ),
            (
                Box::new(|t| t.own[0].kind = Kind::Values(2)),
                "does not fit its type",
            ),
            (
                Box::new(|t| t.track[0].kind = Kind::Values(3)),
                "has 3 values, the type has 2",
            ),
            (
                Box::new(|t| t.own[0].cells.pop().map(|_| ()).unwrap()),
                "holds 5 words, not 6 cells of 1",
            ),
            (
                Box::new(|t| t.own[0].cells[0] = 0b10),
                "bits of rules that do not exist",
            ),
            (
                Box::new(|t| t.track[0].cells[1] = 0b11),
                "bits of rules that do not exist",
            ),
            (
                Box::new(|t| t.rules[0].action = 1),
                "action 1 does not exist",
            ),
            (
                Box::new(|t| t.rules[0].params.clear()),
                "0 parameters for `Go`, which takes 1",
            ),
            (
                Box::new(|t| t.rules[0].params[0] = f64::NAN),
                "parameter value NaN",
            ),
            (Box::new(|t| t.strengths[0] = f64::NAN), "strength NaN"),
            (
                Box::new(|t| t.strengths.push(1.0)),
                "2 strengths for 1 rules",
            ),
            (
                Box::new(|t| t.rules[0].witness = Some(1)),
                "witness group 1 does not exist",
            ),
            (
                Box::new(|t| t.rules[0].groups[0] = true),
                "witness group 0 is a NOT EXIST",
            ),
        ];
        for (edit, expected) in cases {
            let message = refused(edit);
            assert!(
                message.contains(expected),
                "{message:?} should say {expected:?}"
            );
            assert!(message.starts_with("the program is invalid: "), "{message}");
        }
    }

    #[test]
    fn header_and_payload_must_name_the_same_vocabulary() {
        // The header is written from the table; patch it back to 7.
        let p = program();
        let mut table = p.table.clone();
        table.vocab_hash = 8;
        let mut bytes = Program { table, ..p }.to_bytes();
        bytes[8..16].copy_from_slice(&7u64.to_le_bytes());
        let message = Program::from_bytes(&bytes, None).unwrap_err().to_string();
        assert!(
            message.contains("the header names vocabulary 0000000000000007"),
            "{message}"
        );
    }
}
