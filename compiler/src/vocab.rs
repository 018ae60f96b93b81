//! A vocabulary: what a robot platform can sense and do, with types, units
//! and ranges. Built from `PLATFORM`/`SENSOR`/`TRACK`/`ACTION` declarations
//! (see [`crate::check::vocabulary`]); the standard one is
//! `stdlib/pioneer3at.srm`.
//!
//! At run time every value is an `f64`: a bool is 0 or 1, an enum value is
//! its index in declaration order, an int or real is itself.

use serde::{Deserialize, Serialize};

use srm_runtime::Percept;

use crate::cond::{Conj, Interval, ValueSet};

/// The text of the standard vocabulary, `stdlib/pioneer3at.srm`.
pub const STANDARD_SOURCE: &str = include_str!("../../stdlib/pioneer3at.srm");
/// The file name the standard vocabulary is reported under.
pub const STANDARD_PATH: &str = "stdlib/pioneer3at.srm";
/// The `PLATFORM` name of the standard vocabulary, which `USE` can name.
pub const STANDARD_NAME: &str = "Pioneer3AT";

/// A platform's sensors, track attributes and actions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vocabulary {
    /// The `PLATFORM` name.
    pub platform: String,
    /// The robot's own sensors, in declaration order (their index is their id).
    pub sensors: Vec<Feature>,
    /// The attributes every track has, in declaration order.
    pub tracks: Vec<Feature>,
    /// The actions, in declaration order.
    pub actions: Vec<ActionDef>,
}

/// A sensor, a track attribute or an action parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Feature {
    pub name: String,
    pub ty: FeatureType,
    /// The unit as declared (`m`, `deg/s`), if any.
    pub unit: Option<String>,
}

/// The own sensor that, in a vocabulary declaring it (an int), counts the
/// robot's tracks: the simulator sets it so, `srmc bench` draws percepts
/// so, and the prover of expectations takes it so.
pub const TRACK_COUNT: &str = "No_of_tracks";

/// The type of a feature, with its declared range.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum FeatureType {
    Bool,
    Int {
        lo: f64,
        hi: f64,
    },
    Real {
        lo: f64,
        hi: f64,
    },
    /// The variant names, in declaration order (at most 64).
    Enum(Vec<String>),
}

impl FeatureType {
    /// The number of distinct values of a bool or enum, `None` for numbers.
    pub fn cardinality(&self) -> Option<usize> {
        match self {
            FeatureType::Bool => Some(2),
            FeatureType::Enum(v) => Some(v.len()),
            FeatureType::Int { .. } | FeatureType::Real { .. } => None,
        }
    }

    /// The declared range of a number, `None` for bools and enums.
    pub fn range(&self) -> Option<(f64, f64)> {
        match *self {
            FeatureType::Int { lo, hi } | FeatureType::Real { lo, hi } => Some((lo, hi)),
            FeatureType::Bool | FeatureType::Enum(_) => None,
        }
    }

    /// The value rules judge for a reading `v`: a number outside the
    /// declared range (an infinity included) counts as the nearest bound,
    /// so a 4.2 m reading of `Range : real [0, 4] m` is judged as 4 m; NaN
    /// and every bool or enum value stay as they are.
    pub fn as_declared(&self, v: f64) -> f64 {
        match self.range() {
            Some((lo, hi)) if !v.is_nan() => v.clamp(lo, hi),
            _ => v,
        }
    }

    /// A number test's `set` (normalized) widened so that the table judges
    /// readings outside the declared range as [`FeatureType::as_declared`]
    /// does: an end closed at a declared bound extends, closed, to the
    /// infinity beyond it. An empty set stays empty.
    pub fn widen_to_readings(&self, set: Interval) -> Interval {
        let Some((lo, hi)) = self.range() else {
            return set;
        };
        if set.is_empty() {
            return set;
        }
        let mut wide = set;
        if set.lo_closed && set.lo == lo {
            wide.lo = f64::NEG_INFINITY;
        }
        if set.hi_closed && set.hi == hi {
            wide.hi = f64::INFINITY;
        }
        wide
    }

    /// The names of the values of a bool (`false`, `true`) or an enum.
    pub fn value_names(&self) -> Vec<&str> {
        match self {
            FeatureType::Bool => vec!["false", "true"],
            FeatureType::Enum(v) => v.iter().map(String::as_str).collect(),
            FeatureType::Int { .. } | FeatureType::Real { .. } => Vec::new(),
        }
    }

    /// The run-time value of a named bool or enum value.
    pub fn value_index(&self, name: &str) -> Option<usize> {
        self.value_names().iter().position(|v| *v == name)
    }

    /// Every value the type admits: `[lo, hi]`, or the set of all bool or
    /// enum values.
    pub fn domain(&self) -> ValueSet {
        match self {
            FeatureType::Int { lo, hi } | FeatureType::Real { lo, hi } => {
                ValueSet::Range(Interval::closed(*lo, *hi))
            }
            FeatureType::Bool | FeatureType::Enum(_) => {
                let n = self.cardinality().unwrap_or(0);
                ValueSet::Members(if n >= 64 { u64::MAX } else { (1u64 << n) - 1 })
            }
        }
    }

    /// `set` kept inside the declared domain and, for an int, given closed
    /// integer bounds (`> 0` on `int [0, 32]` is `[1, 32]`), so that subset
    /// tests between normalized sets are exact. `set` must be of the type's
    /// kind (a range for numbers, members for bools and enums).
    pub fn normalize(&self, set: ValueSet) -> ValueSet {
        match (self, set.intersect(&self.domain())) {
            (FeatureType::Int { .. }, ValueSet::Range(i)) => ValueSet::Range(i.integers()),
            (_, clamped) => clamped,
        }
    }

    /// Whether `set` admits every declared value, so that a test with it
    /// always holds.
    pub fn admits_all(&self, set: &ValueSet) -> bool {
        self.domain().is_subset(set)
    }
}

/// An action the rule engine can choose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActionDef {
    pub name: String,
    /// Typed parameters; a rule gives each exactly once.
    pub params: Vec<Feature>,
    /// `NEEDS EXIST (...)`: the track attributes a rule's witness group must
    /// imply, if the action steers to a track.
    pub needs: Option<Conj>,
}

impl Vocabulary {
    /// A vocabulary called `platform` with nothing in it yet.
    pub fn empty(platform: impl Into<String>) -> Self {
        Vocabulary {
            platform: platform.into(),
            sensors: Vec::new(),
            tracks: Vec::new(),
            actions: Vec::new(),
        }
    }

    /// `percept` as the rules judge it: each number beyond its declared
    /// range at its nearest bound ([`FeatureType::as_declared`]).
    pub fn as_declared(&self, percept: &Percept) -> Percept {
        let mut p = percept.clone();
        for (v, f) in p.sensors.iter_mut().zip(&self.sensors) {
            *v = f.ty.as_declared(*v);
        }
        p.clear_tracks();
        for t in 0..percept.n_tracks() {
            let row: Vec<f64> = (percept.track(t).iter().zip(&self.tracks))
                .map(|(&v, f)| f.ty.as_declared(v))
                .collect();
            p.push_track(&row);
        }
        p
    }

    /// The id of the sensor called `name`.
    pub fn sensor(&self, name: &str) -> Option<usize> {
        self.sensors.iter().position(|f| f.name == name)
    }

    /// The id of the track attribute called `name`.
    pub fn track(&self, name: &str) -> Option<usize> {
        self.tracks.iter().position(|f| f.name == name)
    }

    /// The id of the action called `name`.
    pub fn action(&self, name: &str) -> Option<usize> {
        self.actions.iter().position(|a| a.name == name)
    }

    /// A hash of everything a compiled program depends on: names, types,
    /// ranges and action parameters in order. Bytecode records it, and the
    /// loader refuses a program compiled against another vocabulary.
    /// Source positions are left out: reformatting a vocabulary file does
    /// not invalidate the programs compiled against it.
    pub fn hash(&self) -> u64 {
        let mut canonical = self.clone();
        for test in canonical
            .actions
            .iter_mut()
            .filter_map(|a| a.needs.as_mut())
            .flat_map(|c| c.tests.iter_mut())
        {
            test.span = 0..0;
        }
        let bytes = serde_json::to_vec(&canonical).expect("a vocabulary always serializes");
        srm_runtime::hash(&bytes)
    }
}

#[cfg(test)]
mod tests {
    use crate::check::vocabulary;

    #[test]
    fn the_hash_ignores_layout_but_not_meaning() {
        let a = "PLATFORM P\nTRACK K : enum { X, Y }\nACTION Go NEEDS EXIST (K = X)\n";
        let b = "PLATFORM P\n\n  TRACK K : enum { X, Y }\n\nACTION Go   NEEDS EXIST ( K = X )\n";
        let c = "PLATFORM P\nTRACK K : enum { X, Y }\nACTION Go NEEDS EXIST (K = Y)\n";
        let hash = |src: &str| vocabulary(&crate::parse(src).0).0.hash();
        assert_eq!(hash(a), hash(b));
        assert_ne!(hash(a), hash(c));
    }
}
