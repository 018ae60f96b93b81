//! Checkpoints: the whole learning state after a generation, so that an
//! interrupted run resumes to exactly the result of an uninterrupted one.
//!
//! Layout: magic `SRMCKPT2`, then little-endian u64 fields — configuration
//! fingerprint, payload length, payload checksum — then the postcard
//! payload. A file that is truncated, corrupted (checksum), of another
//! format version, or written under another configuration is refused.
//! Writing it atomically is the caller's job (`srmc` writes a temporary file
//! and renames it).

use serde::{Deserialize, Serialize};

use crate::choose::Choice;
use crate::config::Config;
use crate::report::GenerationRecord;
use crate::rulebase::Rulebase;

const MAGIC: &[u8; 8] = b"SRMCKPT2";
const HEADER: usize = 8 + 3 * 8;

/// The learning state between two generations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// [`crate::config::Config::fingerprint`] of the run.
    pub config_fingerprint: u64,
    /// Generations completed.
    pub generation: usize,
    /// The population entering the next generation.
    pub population: Vec<Rulebase>,
    /// How many rulebases at the front of `population` are elites, carried
    /// over unchanged and only re-scored in the next generation.
    pub elites: usize,
    /// The best rulebase seen so far and the generation it was scored in.
    pub best: Option<(Rulebase, usize)>,
    /// The best rulebase of each generation so far, each distinct one once,
    /// with its generation: what the final choice chooses from (at most
    /// [`crate::learn_rules::MAX_CANDIDATES`], the fittest).
    pub candidates: Vec<(Rulebase, usize)>,
    /// The final choice, once made.
    pub choice: Option<Choice>,
    /// One record per completed generation.
    pub log: Vec<GenerationRecord>,
    /// Whether the stopping condition held.
    pub done: bool,
}

/// Why a checkpoint was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum CheckpointError {
    NotACheckpoint,
    Truncated { expected: usize, got: usize },
    Corrupted,
    Foreign { expected: u64, found: u64 },
    Undecodable(String),
}

impl std::fmt::Display for CheckpointError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            CheckpointError::NotACheckpoint => {
                write!(f, "not an srm checkpoint of this version (bad magic)")
            }
            CheckpointError::Truncated { expected, got } => {
                write!(f, "checkpoint is truncated: {got} of {expected} bytes")
            }
            CheckpointError::Corrupted => write!(f, "checkpoint is corrupted (checksum mismatch)"),
            CheckpointError::Foreign { expected, found } => write!(
                f,
                "checkpoint belongs to another configuration (fingerprint {found:016x}, \
                 this configuration is {expected:016x}): resume it with its own configuration, \
                 or start over with --fresh"
            ),
            CheckpointError::Undecodable(e) => write!(f, "checkpoint cannot be decoded: {e}"),
        }
    }
}

impl std::error::Error for CheckpointError {}

impl CheckpointError {
    /// The bytes of a file of `file_len` bytes that the error is about: the
    /// magic (bytes 0..8), the fingerprint (8..16), the length (16..24), the
    /// checksum (24..32) or the payload.
    pub fn bytes(&self, file_len: usize) -> std::ops::Range<usize> {
        let field = |r: std::ops::Range<usize>| r.start.min(file_len)..r.end.min(file_len);
        match self {
            CheckpointError::NotACheckpoint => field(0..MAGIC.len()),
            CheckpointError::Truncated { .. } if file_len < HEADER => file_len..file_len,
            CheckpointError::Truncated { .. } => field(16..24),
            CheckpointError::Foreign { .. } => field(8..16),
            CheckpointError::Corrupted => field(24..HEADER),
            CheckpointError::Undecodable(_) => field(HEADER..file_len),
        }
    }
}

impl Checkpoint {
    /// Whether the run under `config` is over: its generations are done,
    /// and so is the final choice if it makes one.
    pub fn finished(&self, config: &Config) -> bool {
        self.done
            && (self.choice.is_some()
                || config.ga.final_episodes == 0
                || self.candidates.is_empty())
    }

    /// The rulebase the run returns, and the generation it is from: the
    /// final choice once made, else the best fitness ever scored.
    pub fn result(&self) -> Option<(&Rulebase, usize)> {
        match &self.choice {
            Some(c) => Some((&c.rulebase, c.generation)),
            None => self.best.as_ref().map(|(b, g)| (b, *g)),
        }
    }

    /// The checkpoint as bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let payload = postcard::to_allocvec(self).expect("a checkpoint serializes");
        let mut out = Vec::with_capacity(HEADER + payload.len());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&self.config_fingerprint.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&srm_runtime::hash(&payload).to_le_bytes());
        out.extend_from_slice(&payload);
        out
    }

    /// Reads a checkpoint whatever configuration wrote it (the fingerprint
    /// its header names), checked as [`Checkpoint::from_bytes`] checks it
    /// otherwise: to read a finished run's log, not to resume it.
    pub fn from_bytes_of_any(bytes: &[u8]) -> Result<Checkpoint, CheckpointError> {
        let named = (bytes.get(MAGIC.len()..MAGIC.len() + 8)).map_or(0, |b| {
            u64::from_le_bytes(b.try_into().expect("eight bytes"))
        });
        Checkpoint::from_bytes(bytes, named)
    }

    /// Reads a checkpoint written under the configuration with fingerprint
    /// `expected`.
    pub fn from_bytes(bytes: &[u8], expected: u64) -> Result<Checkpoint, CheckpointError> {
        if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
            return Err(CheckpointError::NotACheckpoint);
        }
        if bytes.len() < HEADER {
            return Err(CheckpointError::Truncated {
                expected: HEADER,
                got: bytes.len(),
            });
        }
        let field = |i: usize| {
            let at = MAGIC.len() + 8 * i;
            u64::from_le_bytes(bytes[at..at + 8].try_into().expect("eight bytes"))
        };
        let (found, len, sum) = (field(0), field(1), field(2));
        if found != expected {
            return Err(CheckpointError::Foreign { expected, found });
        }
        let expected_len = usize::try_from(len)
            .ok()
            .and_then(|l| l.checked_add(HEADER))
            .unwrap_or(usize::MAX);
        if bytes.len() != expected_len {
            return Err(CheckpointError::Truncated {
                expected: expected_len,
                got: bytes.len(),
            });
        }
        let payload = &bytes[HEADER..];
        if srm_runtime::hash(payload) != sum {
            return Err(CheckpointError::Corrupted);
        }
        let cp: Checkpoint = postcard::from_bytes(payload)
            .map_err(|e| CheckpointError::Undecodable(e.to_string()))?;
        if cp.config_fingerprint != expected {
            return Err(CheckpointError::Foreign {
                expected,
                found: cp.config_fingerprint,
            });
        }
        Ok(cp)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Checkpoint {
        Checkpoint {
            config_fingerprint: 42,
            generation: 3,
            population: vec![
                Rulebase::default(),
                Rulebase {
                    rules: Vec::new(),
                    fitness: Some(0.25),
                },
            ],
            elites: 1,
            best: None,
            candidates: Vec::new(),
            choice: None,
            log: Vec::new(),
            done: false,
        }
    }

    #[test]
    fn a_run_is_finished_once_its_final_choice_is_made() {
        let mut config = Config::default();
        let mut cp = sample();
        assert!(!cp.finished(&config));
        cp.done = true;
        // No candidate: nothing to choose from.
        assert!(cp.finished(&config));
        cp.candidates.push((Rulebase::default(), 3));
        assert!(!cp.finished(&config), "the choice is still to make");
        config.ga.final_episodes = 0;
        assert!(cp.finished(&config), "no choice to make");
    }

    #[test]
    fn a_checkpoint_reads_back_exactly() {
        let cp = sample();
        assert_eq!(Checkpoint::from_bytes(&cp.to_bytes(), 42), Ok(cp));
    }

    #[test]
    fn any_configuration_s_checkpoint_reads_but_not_a_damaged_one() {
        let bytes = sample().to_bytes();
        assert_eq!(Checkpoint::from_bytes_of_any(&bytes), Ok(sample()));
        for n in 0..bytes.len() {
            assert!(
                Checkpoint::from_bytes_of_any(&bytes[..n]).is_err(),
                "{n} bytes"
            );
        }
        for i in 0..bytes.len() {
            let mut bad = bytes.clone();
            bad[i] ^= 0x10;
            assert!(Checkpoint::from_bytes_of_any(&bad).is_err(), "byte {i}");
        }
    }

    #[test]
    fn foreign_truncated_and_corrupted_checkpoints_are_refused() {
        let bytes = sample().to_bytes();
        assert!(matches!(
            Checkpoint::from_bytes(&bytes, 43),
            Err(CheckpointError::Foreign { .. })
        ));
        assert!(matches!(
            Checkpoint::from_bytes(&bytes[..bytes.len() - 1], 42),
            Err(CheckpointError::Truncated { .. })
        ));
        assert_eq!(
            Checkpoint::from_bytes(b"hello", 42),
            Err(CheckpointError::NotACheckpoint)
        );
        for i in HEADER..bytes.len() {
            let mut bad = bytes.clone();
            bad[i] ^= 0x10;
            assert_eq!(
                Checkpoint::from_bytes(&bad, 42),
                Err(CheckpointError::Corrupted),
                "byte {i}"
            );
        }
    }

    #[test]
    fn any_prefix_or_garbage_is_an_error_not_a_panic() {
        let bytes = sample().to_bytes();
        for n in 0..bytes.len() {
            let e = Checkpoint::from_bytes(&bytes[..n], 42).unwrap_err();
            // The bytes at fault: the magic, the end inside the header, or
            // the length field.
            let at = e.bytes(n);
            let expected = match n {
                0..8 => 0..n,
                8..32 => n..n,
                _ => 16..24,
            };
            assert_eq!(at, expected, "{n} bytes: {e}");
        }
        assert_eq!(
            Checkpoint::from_bytes(&bytes, 43)
                .unwrap_err()
                .bytes(bytes.len()),
            8..16
        );
        let mut flipped = bytes.clone();
        *flipped.last_mut().unwrap() ^= 1;
        let e = Checkpoint::from_bytes(&flipped, 42).unwrap_err();
        assert_eq!(e.bytes(flipped.len()), 24..32);
        let mut huge = bytes.clone();
        huge[16..24].copy_from_slice(&u64::MAX.to_le_bytes());
        assert!(Checkpoint::from_bytes(&huge, 42).is_err());
    }
}
