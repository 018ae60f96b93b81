//! A compiled rulebase: the decision table, the rules' names, actions,
//! parameters and initial strengths, and the names of the vocabulary it was
//! compiled against (so that disassembly and traces need nothing else).
//!
//! # File format
//!
//! A program file is a 32-byte header followed by a payload, integers little
//! endian:
//!
//! | bytes  | field                                               |
//! | ------ | --------------------------------------------------- |
//! | 0..4   | magic `SRMB`                                        |
//! | 4..8   | format version, [`FORMAT_VERSION`]                  |
//! | 8..16  | hash of the vocabulary compiled against             |
//! | 16..24 | payload length in bytes                             |
//! | 24..32 | checksum of the payload ([`crate::hash`])           |
//!
//! The payload is the table serialized with postcard. Loading
//! ([`Program::from_bytes`]) checks the header, then every index and length
//! in the payload, so a loaded program can never read out of bounds.

use alloc::{string::String, vec, vec::Vec};
use serde::{Deserialize, Serialize};

use crate::bitset;
use crate::column::Column;

/// The first four bytes of every program file.
pub const MAGIC: [u8; 4] = *b"SRMB";
/// The version of the file format this crate reads and writes.
pub const FORMAT_VERSION: u32 = 2;
/// The length of the header in bytes.
pub const HEADER_LEN: usize = 32;

/// The names of the vocabulary a program was compiled against: what
/// disassembly and traces print. Ids are positions in these lists.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Signature {
    pub sensors: Vec<FeatureInfo>,
    pub track_attrs: Vec<FeatureInfo>,
    pub actions: Vec<ActionInfo>,
}

/// A sensor or track attribute.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeatureInfo {
    pub name: String,
    /// The value names of a bool (`false`, `true`) or an enum, in index
    /// order; empty for a number.
    pub values: Vec<String>,
}

impl Signature {
    /// The id of the sensor called `name`: where its value goes in
    /// [`crate::Percept::sensors`].
    pub fn sensor(&self, name: &str) -> Option<usize> {
        self.sensors.iter().position(|f| f.name == name)
    }

    /// The id of the track attribute called `name`: its place in a track.
    pub fn track_attr(&self, name: &str) -> Option<usize> {
        self.track_attrs.iter().position(|f| f.name == name)
    }

    /// The id of the action called `name`, as [`crate::Decision::action`]
    /// gives it.
    pub fn action(&self, name: &str) -> Option<usize> {
        self.actions.iter().position(|a| a.name == name)
    }
}

impl FeatureInfo {
    /// The number a percept holds for the bool or enum value called `name`
    /// (its index); `None` for a number or an unknown name.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.values.iter().position(|v| v == name).map(|i| i as f64)
    }
}

/// An action and its parameters' names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActionInfo {
    pub name: String,
    pub params: Vec<String>,
}

/// What the table knows of one rule besides its tests.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct RuleEntry {
    pub name: String,
    pub action: u32,
    pub params: Vec<f64>,
    /// One entry per track group of the rule, in source order: whether it is
    /// a `NOT EXIST`. Group `k` of rule `r` is bit [`GroupLayout::bit`] of
    /// the track columns' bit sets.
    pub groups: Vec<bool>,
    /// The group whose first satisfying track is the witness.
    pub witness: Option<u32>,
}

/// The serialized part of a program.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Table {
    pub vocab_hash: u64,
    pub signature: Signature,
    pub rules: Vec<RuleEntry>,
    /// The initial strengths, one per rule.
    pub strengths: Vec<f64>,
    /// Own-sensor columns, by increasing sensor id; bit `r` is rule `r`.
    pub own: Vec<Column>,
    /// Track-attribute columns, by increasing attribute id; bits are groups.
    pub track: Vec<Column>,
}

impl Table {
    /// Where the track groups' bits are: the number of layers is the most
    /// track groups any rule has.
    pub(crate) fn group_layout(&self) -> GroupLayout {
        let layers = self.rules.iter().map(|r| r.groups.len()).max().unwrap_or(0);
        GroupLayout::new(self.rules.len(), layers)
    }
}

/// Where the track groups' bits are in the track columns' bit sets: group
/// `k` of rule `r` is bit `k * stride + r` ("layer" `k`). Up to 64 rules the
/// layers are packed end to end (`stride` is the rule count), so 8 rules of
/// up to three groups share one word and 64 rules of two groups take two;
/// beyond 64 rules each layer starts a word (`stride` is 64 × the rule
/// words). The engine scans tracks with sets of `words` words held in
/// registers, so the fewer the faster.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct GroupLayout {
    pub stride: usize,
    /// The most track groups any rule has.
    pub layers: usize,
    /// Words per set of groups.
    pub words: usize,
}

impl GroupLayout {
    /// The layout for `rules` rules of at most `layers` groups.
    pub fn new(rules: usize, layers: usize) -> GroupLayout {
        let stride = if rules <= 64 {
            rules
        } else {
            64 * bitset::words_for(rules)
        };
        GroupLayout {
            stride,
            layers,
            words: bitset::words_for(layers * stride),
        }
    }

    /// The bit of group `k` of rule `rule`.
    pub fn bit(&self, rule: usize, k: usize) -> usize {
        k * self.stride + rule
    }
}

/// A validated, compiled rulebase, ready for [`crate::decide`].
///
/// Made by [`Program::build`] or [`Program::from_bytes`] (or serde), which
/// validate, so every `Program` is safe to run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Table", into = "Table")]
pub struct Program {
    pub(crate) table: Table,
    /// Words per set of rules.
    pub(crate) rule_words: usize,
    /// Where the track groups' bits are.
    pub(crate) groups: GroupLayout,
    /// The bits of the rules that exist.
    pub(crate) valid: Vec<u64>,
    /// Per layer (`rule_words` words each): the rules that have a group there.
    pub(crate) has_group: Vec<u64>,
    /// Per layer: the rules whose group there is a `NOT EXIST`.
    pub(crate) negated: Vec<u64>,
    /// The bool and enum track columns, which the engine probes first (a
    /// cheap look-up, often selective), and the number ones.
    pub(crate) value_columns: Vec<usize>,
    pub(crate) number_columns: Vec<usize>,
    /// Per rule, the track columns its witness group tests (bools and enums
    /// first): `witness_columns[witness_at[r]..witness_at[r + 1]]`.
    pub(crate) witness_columns: Vec<u32>,
    pub(crate) witness_at: Vec<u32>,
}

impl From<Program> for Table {
    fn from(p: Program) -> Table {
        p.table
    }
}

impl Program {
    /// The number of rules.
    pub fn n_rules(&self) -> usize {
        self.table.rules.len()
    }

    /// The name of rule `rule`.
    pub fn rule_name(&self, rule: usize) -> &str {
        &self.table.rules[rule].name
    }

    /// The vocabulary id of rule `rule`'s action.
    pub fn action(&self, rule: usize) -> usize {
        self.table.rules[rule].action as usize
    }

    /// Rule `rule`'s action parameters, one per declared parameter.
    pub fn params(&self, rule: usize) -> &[f64] {
        &self.table.rules[rule].params
    }

    /// The index among rule `rule`'s track groups of its witness group.
    pub fn witness_group(&self, rule: usize) -> Option<usize> {
        self.table.rules[rule].witness.map(|w| w as usize)
    }

    /// The strengths as compiled, one per rule. Learning keeps its own copy
    /// and passes it to [`crate::decide`].
    pub fn strengths(&self) -> &[f64] {
        &self.table.strengths
    }

    /// The hash of the vocabulary the program was compiled against.
    pub fn vocab_hash(&self) -> u64 {
        self.table.vocab_hash
    }

    /// The number of own sensors a percept must have.
    pub fn n_sensors(&self) -> usize {
        self.table.signature.sensors.len()
    }

    /// The number of attributes per track a percept must have.
    pub fn n_track_attrs(&self) -> usize {
        self.table.signature.track_attrs.len()
    }

    /// The names of the vocabulary compiled against.
    pub fn signature(&self) -> &Signature {
        &self.table.signature
    }

    /// The rule index called `name`, if any.
    pub fn rule_index(&self, name: &str) -> Option<usize> {
        self.table.rules.iter().position(|r| r.name == name)
    }

    /// The program as a file: header, then payload.
    pub fn to_bytes(&self) -> Vec<u8> {
        let payload = postcard::to_allocvec(&self.table).expect("a table always serializes");
        let mut out = Vec::with_capacity(HEADER_LEN + payload.len());
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&self.table.vocab_hash.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&crate::hash(&payload).to_le_bytes());
        out.extend_from_slice(&payload);
        out
    }

    /// Fills the derived fields of a table already checked by
    /// [`crate::load`]'s validation.
    pub(crate) fn index(mut table: Table) -> Program {
        let rule_words = bitset::words_for(table.rules.len());
        let groups = table.group_layout();
        let words = groups.words;
        // Per layer, by rule: `rule_words` words each.
        let mut has_group = vec![0; groups.layers * rule_words];
        let mut negated = vec![0; groups.layers * rule_words];
        for (r, rule) in table.rules.iter().enumerate() {
            for (k, &neg) in rule.groups.iter().enumerate() {
                bitset::insert(&mut has_group, k * 64 * rule_words + r);
                if neg {
                    bitset::insert(&mut negated, k * 64 * rule_words + r);
                }
            }
        }
        for c in &mut table.own {
            c.index(rule_words);
        }
        for c in &mut table.track {
            c.index(words);
        }
        let (value_columns, number_columns): (Vec<usize>, Vec<usize>) = (0..table.track.len())
            .partition(|&i| matches!(table.track[i].kind, crate::column::Kind::Values(_)));
        let tests: Vec<Vec<u64>> = table.track.iter().map(|c| c.tested(words)).collect();
        let mut witness_columns = Vec::new();
        let mut witness_at = vec![0];
        for (r, rule) in table.rules.iter().enumerate() {
            if let Some(k) = rule.witness {
                let bit = groups.bit(r, k as usize);
                witness_columns.extend(
                    value_columns
                        .iter()
                        .chain(&number_columns)
                        .filter(|&&c| bitset::contains(&tests[c], bit))
                        .map(|&c| c as u32),
                );
            }
            witness_at.push(witness_columns.len() as u32);
        }
        Program {
            valid: bitset::full(table.rules.len()),
            table,
            rule_words,
            groups,
            has_group,
            negated,
            value_columns,
            number_columns,
            witness_columns,
            witness_at,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{ActionInfo, FeatureInfo, GroupLayout, Signature};

    #[test]
    fn names_find_ids_and_value_numbers() {
        let feature = |name: &str, values: &[&str]| FeatureInfo {
            name: name.into(),
            values: values.iter().map(|v| v.to_string()).collect(),
        };
        let sig = Signature {
            sensors: vec![feature("Stall", &["false", "true"]), feature("N", &[])],
            track_attrs: vec![feature("Range", &[]), feature("Kind", &["A", "B", "C"])],
            actions: vec![ActionInfo {
                name: "Go".into(),
                params: vec![],
            }],
        };
        assert_eq!((sig.sensor("N"), sig.sensor("Range")), (Some(1), None));
        assert_eq!(
            (sig.track_attr("Kind"), sig.track_attr("N")),
            (Some(1), None)
        );
        assert_eq!((sig.action("Go"), sig.action("Stop")), (Some(0), None));
        assert_eq!(sig.sensors[0].value("true"), Some(1.0));
        assert_eq!(sig.track_attrs[1].value("C"), Some(2.0));
        assert_eq!(sig.track_attrs[1].value("D"), None);
        assert_eq!(sig.track_attrs[0].value("A"), None);
    }

    #[test]
    fn small_rulebases_pack_their_group_layers_end_to_end() {
        // 8 rules of up to 3 groups: 24 bits, one word; bit of group 2 of
        // rule 5 is 2 * 8 + 5.
        let l = GroupLayout::new(8, 3);
        assert_eq!((l.stride, l.words, l.bit(5, 2)), (8, 1, 21));
        // 64 rules of 2 groups: two words; 40 rules of 2: layer 1 straddles.
        assert_eq!(GroupLayout::new(64, 2).words, 2);
        assert_eq!(GroupLayout::new(40, 2).bit(30, 1), 70);
        // Beyond 64 rules each layer starts a word.
        let l = GroupLayout::new(65, 2);
        assert_eq!((l.stride, l.words, l.bit(0, 1)), (128, 4, 128));
        assert_eq!(GroupLayout::new(10, 0).words, 0);
    }
}
