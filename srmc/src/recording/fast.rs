//! The quick way through a recording's line: one pass of serde_json
//! straight into the percept and the decision, with no tree of spans.
//! It takes only a line the careful reader (`super::read_line`) would
//! read, to the same line, and gives up on anything else (an unknown or
//! repeated key, a value of the wrong kind, a missing entry, escapes in a
//! key), which the careful reader then reads again to say what is wrong.
//! The two are checked against each other on random and damaged lines.

use std::fmt;

use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use srm_compiler::vocab::{Feature, FeatureType, Vocabulary};
use srm_runtime::Percept;

use super::{Fired, Line, Logged};
use crate::state::beyond;

/// `DeserializeSeed` for a seed that is its own visitor, handed to the
/// deserializer with `$how` (`deserialize_map`, ...).
macro_rules! seed_by {
    ($seed:ty, $how:ident) => {
        impl<'de> DeserializeSeed<'de> for $seed {
            type Value = <Self as Visitor<'de>>::Value;
            fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
                d.$how(self)
            }
        }
    };
}

/// Line `number`, `text`, read in one pass; `None` if the careful reader
/// is needed.
pub fn line(text: &str, number: usize, vocab: &Vocabulary) -> Option<Line> {
    let mut de = serde_json::Deserializer::from_str(text);
    let read = LineSeed { vocab }.deserialize(&mut de).ok()?;
    de.end().ok()?;
    let Read {
        robot,
        step,
        decision,
        percept,
        notes,
    } = read;
    let fits = |d: &Option<Logged>| match d {
        Some(Logged::Fired(f)) => f.track.is_none_or(|t| t < percept.n_tracks()),
        _ => true,
    };
    fits(&decision).then_some(Line {
        number,
        robot,
        step,
        decision,
        percept,
        notes,
    })
}

/// Gives up: the careful reader will say why.
fn off<E: de::Error>() -> E {
    E::custom("not for the quick reader")
}

struct Read {
    robot: Option<u64>,
    step: Option<u64>,
    decision: Option<Logged>,
    percept: Percept,
    notes: Vec<String>,
}

struct LineSeed<'v> {
    vocab: &'v Vocabulary,
}

seed_by!(LineSeed<'_>, deserialize_map);

impl<'de> Visitor<'de> for LineSeed<'_> {
    type Value = Read;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a line of a recording")
    }

    fn visit_map<M: MapAccess<'de>>(self, mut m: M) -> Result<Read, M::Error> {
        let (mut robot, mut step, mut decision, mut state) = (None, None, None, None);
        while let Some(key) = m.next_key::<&str>()? {
            match key {
                "robot" if robot.is_none() => robot = Some(m.next_value::<u64>()?),
                "step" if step.is_none() => step = Some(m.next_value::<u64>()?),
                "decision" if decision.is_none() => {
                    decision = Some(m.next_value_seed(DecisionSeed { vocab: self.vocab })?);
                }
                "state" if state.is_none() => {
                    state = Some(m.next_value_seed(StateSeed { vocab: self.vocab })?);
                }
                _ => return Err(off()),
            }
        }
        let (percept, notes) = state.ok_or_else(off)?;
        Ok(Read {
            robot,
            step,
            decision,
            percept,
            notes,
        })
    }
}

/// The run-time value of `f` that a JSON value visited is, if it is one.
struct ValueSeed<'f> {
    f: &'f Feature,
}

seed_by!(ValueSeed<'_>, deserialize_any);

impl<'de> Visitor<'de> for ValueSeed<'_> {
    type Value = f64;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a value of a feature")
    }

    fn visit_bool<E: de::Error>(self, b: bool) -> Result<f64, E> {
        match self.f.ty {
            FeatureType::Bool => Ok(f64::from(b)),
            _ => Err(off()),
        }
    }

    fn visit_u64<E: de::Error>(self, n: u64) -> Result<f64, E> {
        self.visit_f64(n as f64)
    }

    fn visit_i64<E: de::Error>(self, n: i64) -> Result<f64, E> {
        self.visit_f64(n as f64)
    }

    fn visit_f64<E: de::Error>(self, x: f64) -> Result<f64, E> {
        match self.f.ty {
            FeatureType::Int { .. } if x.is_infinite() || x.fract() == 0.0 => Ok(x),
            FeatureType::Real { .. } if !x.is_nan() => Ok(x),
            _ => Err(off()),
        }
    }

    fn visit_str<E: de::Error>(self, name: &str) -> Result<f64, E> {
        match &self.f.ty {
            FeatureType::Enum(names) => names
                .iter()
                .position(|n| n == name)
                .map(|i| i as f64)
                .ok_or_else(off),
            _ => Err(off()),
        }
    }
}

/// Fills `values` (one per feature of `features`) from a table of them;
/// every feature given once, nothing else but what `other` takes.
fn table<'de, M: MapAccess<'de>>(
    m: &mut M,
    features: &[Feature],
    values: &mut [f64],
    mut other: impl FnMut(&str, &mut M) -> Result<bool, M::Error>,
) -> Result<(), M::Error> {
    let mut given = 0u64;
    let mut count = 0;
    while let Some(key) = m.next_key::<&str>()? {
        if other(key, m)? {
            continue;
        }
        let i = features
            .iter()
            .position(|f| f.name == key)
            .ok_or_else(off)?;
        if i >= 64 || given & (1 << i) != 0 {
            return Err(off());
        }
        given |= 1 << i;
        count += 1;
        values[i] = m.next_value_seed(ValueSeed { f: &features[i] })?;
    }
    if count == features.len() {
        Ok(())
    } else {
        Err(off())
    }
}

struct StateSeed<'v> {
    vocab: &'v Vocabulary,
}

seed_by!(StateSeed<'_>, deserialize_map);

impl<'de> Visitor<'de> for StateSeed<'_> {
    type Value = (Percept, Vec<String>);

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a state")
    }

    fn visit_map<M: MapAccess<'de>>(self, mut m: M) -> Result<Self::Value, M::Error> {
        let vocab = self.vocab;
        let mut sensors = vec![0.0; vocab.sensors.len()];
        let mut tracks: Option<Vec<Vec<f64>>> = None;
        table(&mut m, &vocab.sensors, &mut sensors, |key, m| {
            if key != "tracks" {
                return Ok(false);
            }
            if tracks.is_some() {
                return Err(off());
            }
            tracks = Some(m.next_value_seed(TracksSeed { vocab })?);
            Ok(true)
        })?;
        let tracks = tracks.unwrap_or_default();
        let mut notes: Vec<String> = vocab
            .sensors
            .iter()
            .zip(&sensors)
            .filter_map(|(f, &x)| beyond(f, "the robot", x))
            .collect();
        let mut p = Percept::new(vocab.sensors.len(), vocab.tracks.len(), tracks.len());
        p.sensors = sensors;
        for (i, row) in tracks.iter().enumerate() {
            let place = format!("track {i}");
            notes.extend(
                vocab
                    .tracks
                    .iter()
                    .zip(row)
                    .filter_map(|(f, &x)| beyond(f, &place, x)),
            );
            p.push_track(row);
        }
        Ok((p, notes))
    }
}

struct TracksSeed<'v> {
    vocab: &'v Vocabulary,
}

seed_by!(TracksSeed<'_>, deserialize_seq);

impl<'de> Visitor<'de> for TracksSeed<'_> {
    type Value = Vec<Vec<f64>>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a list of tracks")
    }

    fn visit_seq<S: SeqAccess<'de>>(self, mut s: S) -> Result<Self::Value, S::Error> {
        let mut out = Vec::new();
        while let Some(row) = s.next_element_seed(TrackSeed { vocab: self.vocab })? {
            out.push(row);
        }
        Ok(out)
    }
}

struct TrackSeed<'v> {
    vocab: &'v Vocabulary,
}

seed_by!(TrackSeed<'_>, deserialize_map);

impl<'de> Visitor<'de> for TrackSeed<'_> {
    type Value = Vec<f64>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a track")
    }

    fn visit_map<M: MapAccess<'de>>(self, mut m: M) -> Result<Vec<f64>, M::Error> {
        let mut row = vec![0.0; self.vocab.tracks.len()];
        table(&mut m, &self.vocab.tracks, &mut row, |_, _| Ok(false))?;
        Ok(row)
    }
}

struct DecisionSeed<'v> {
    vocab: &'v Vocabulary,
}

seed_by!(DecisionSeed<'_>, deserialize_any);

impl<'de> Visitor<'de> for DecisionSeed<'_> {
    type Value = Logged;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a decision")
    }

    fn visit_unit<E: de::Error>(self) -> Result<Logged, E> {
        Ok(Logged::Nothing)
    }

    fn visit_map<M: MapAccess<'de>>(self, mut m: M) -> Result<Logged, M::Error> {
        let (mut rule, mut action, mut params, mut track) = (None, None, None, None);
        while let Some(key) = m.next_key::<&str>()? {
            match key {
                "rule" if rule.is_none() => rule = Some(m.next_value::<String>()?),
                "action" if action.is_none() => {
                    let name = m.next_value::<&str>()?;
                    let a = self.vocab.actions.iter().position(|a| a.name == name);
                    action = Some(a.ok_or_else(off)?);
                }
                // The action may come after its parameters: kept by name.
                "params" if params.is_none() => params = Some(m.next_value_seed(ParamsSeed)?),
                "track" if track.is_none() => track = Some(m.next_value::<u64>()?),
                _ => return Err(off()),
            }
        }
        let (rule, action) = (rule.ok_or_else(off)?, action.ok_or_else(off)?);
        let declared = &self.vocab.actions[action].params;
        let given = params.unwrap_or_default();
        if given.len() != declared.len() {
            return Err(off());
        }
        let mut values = Vec::with_capacity(declared.len());
        for p in declared {
            let mut found = given.iter().filter(|(name, _)| *name == p.name);
            match (found.next(), found.next()) {
                (Some(&(_, v)), None) => values.push(v),
                _ => return Err(off()),
            }
        }
        Ok(Logged::Fired(Fired {
            rule,
            action,
            params: values,
            track: track
                .map(|t| usize::try_from(t).map_err(|_| off::<M::Error>()))
                .transpose()?,
        }))
    }
}

/// A decision's parameters by name, in the order given.
struct ParamsSeed;

seed_by!(ParamsSeed, deserialize_map);

impl<'de> Visitor<'de> for ParamsSeed {
    type Value = Vec<(&'de str, f64)>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("parameters by name")
    }

    fn visit_map<M: MapAccess<'de>>(self, mut m: M) -> Result<Self::Value, M::Error> {
        let mut out = Vec::new();
        while let Some(key) = m.next_key::<&str>()? {
            out.push((key, m.next_value::<f64>()?));
        }
        Ok(out)
    }
}
