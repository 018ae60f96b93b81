//! What a name under the cursor means: a sensor, track attribute, value,
//! action or parameter as the vocabulary declares it (type, range, unit, and
//! the comment beside or above its declaration), a rule's strength and
//! action, or what an expectation asks.

use srm_compiler::ast::{self, Span};
use srm_compiler::check::describe;
use srm_compiler::vocab::{ActionDef, Feature, FeatureType, Vocabulary};

use super::cursor::{self, Target};

/// The span of the name at byte `offset` of `file` and its description in
/// Markdown; `sources` are the texts to find declarations' comments in (the
/// file's own, then its vocabulary's).
pub fn at(
    file: &ast::File,
    vocab: &Vocabulary,
    sources: &[&str],
    offset: usize,
) -> Option<(Span, String)> {
    let (span, target) = cursor::at(file, offset)?;
    let words = Words { vocab, sources };
    let action = |name: &str| vocab.action(name).map(|a| &vocab.actions[a]);
    // The action `a` and its parameter `param`; for an expectation's test,
    // which may name no action or one without it, the first that has it.
    let param_of = |a: &str, param: &str| {
        let has = |d: &&ActionDef| d.params.iter().any(|p| p.name == param);
        let def = action(a)
            .filter(has)
            .or_else(|| vocab.actions.iter().find(has))?;
        Some((def, def.params.iter().find(|p| p.name == param)?))
    };
    let text = match target {
        Target::Rule {
            name,
            strength,
            action,
        } => format!(
            "rule `{name}`, strength {}: `Action = {action}` when its condition holds and no \
             stronger rule's does",
            describe::num(strength),
        ),
        Target::Expect { name, asks } => format!(
            "expectation `{name}`: wherever its condition holds, the rule that fires meets \
             `{asks}`, whatever the tie draws; `srmc check` proves it in every state"
        ),
        Target::Sensor(name) => {
            words.feature("SENSOR", vocab.sensors.iter().find(|f| f.name == name)?)
        }
        Target::Track(name) => {
            words.feature("TRACK", vocab.tracks.iter().find(|f| f.name == name)?)
        }
        Target::Value {
            feature,
            in_exist,
            value,
        } => {
            let features = if in_exist {
                &vocab.tracks
            } else {
                &vocab.sensors
            };
            let f = features.iter().find(|f| f.name == feature)?;
            match &f.ty {
                FeatureType::Enum(values) => format!(
                    "value {} of `{}`, one of {}",
                    values.iter().position(|v| *v == value)?,
                    f.name,
                    values
                        .iter()
                        .map(|v| format!("`{v}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                FeatureType::Bool => format!("`{}` is a bool", f.name),
                _ => return None,
            }
        }
        Target::Action(name) => words.action(action(&name)?),
        Target::Param { action: a, param } => {
            let (def, p) = param_of(&a, &param)?;
            format!(
                "{}\n\nparameter of `{}`",
                code(&format!("{} : {}", p.name, describe::ty(p))),
                def.name
            )
        }
        Target::Number { value, of } => {
            let (f, whose) = match *of {
                Target::Sensor(name) => (vocab.sensors.iter().find(|f| f.name == name)?, "sensor"),
                Target::Track(name) => (
                    vocab.tracks.iter().find(|f| f.name == name)?,
                    "track attribute",
                ),
                Target::Param { action: a, param } => (param_of(&a, &param)?.1, "parameter"),
                _ => return None,
            };
            let unit = f.unit.as_deref().map_or(String::new(), |u| format!(" {u}"));
            let (lo, hi) = f.ty.range()?;
            let fits = if (lo..=hi).contains(&value) {
                "within"
            } else {
                "outside"
            };
            format!(
                "{}\n\n`{}`{unit}, {fits} the {whose}'s declared range",
                code(&format!("{} : {}", f.name, describe::ty(f))),
                describe::num(value),
            )
        }
        Target::Use => format!(
            "vocabulary `{}`: {} sensors, {} track attributes, {} actions",
            vocab.platform,
            vocab.sensors.len(),
            vocab.tracks.len(),
            vocab.actions.len()
        ),
    };
    Some((span, text))
}

struct Words<'a> {
    vocab: &'a Vocabulary,
    sources: &'a [&'a str],
}

impl Words<'_> {
    fn feature(&self, kind: &str, f: &Feature) -> String {
        let role = match kind {
            "SENSOR" => "the robot's own sensor, tested outside `EXIST`",
            _ => "an attribute of every track, tested inside `EXIST ( ... )`",
        };
        format!(
            "{}\n\n{role}; vocabulary `{}`{}",
            code(&format!("{kind} {} : {}", f.name, describe::ty(f))),
            self.vocab.platform,
            self.comment(kind, &f.name)
        )
    }

    fn action(&self, a: &ActionDef) -> String {
        let params: Vec<String> = a
            .params
            .iter()
            .map(|p| format!("{} : {}", p.name, describe::ty(p)))
            .collect();
        let mut decl = format!("ACTION {}", a.name);
        if !params.is_empty() {
            decl.push_str(&format!(" ({})", params.join(", ")));
        }
        if let Some(needs) = &a.needs {
            decl.push_str(&format!(
                " NEEDS EXIST ({})",
                describe::conj(needs, &self.vocab.tracks)
            ));
        }
        let steers = if a.needs.is_some() {
            "; steers to the nearest track of the rule's `EXIST` group that implies its `NEEDS`"
        } else {
            ""
        };
        format!(
            "{}\n\nan action of vocabulary `{}`{steers}{}",
            code(&decl),
            self.vocab.platform,
            self.comment("ACTION", &a.name)
        )
    }

    /// The comment of a declaration ([`crate::doc_comment::of`]), as a
    /// paragraph after the description.
    fn comment(&self, kind: &str, name: &str) -> String {
        crate::doc_comment::of(self.sources, kind, name)
            .map_or(String::new(), |c| format!("\n\n{c}"))
    }
}

fn code(text: &str) -> String {
    format!("```srm\n{text}\n```")
}

#[cfg(test)]
mod tests {
    use super::*;
    use srm_compiler::check::check_source;
    use srm_compiler::vocab::STANDARD_SOURCE;

    const RULES: &str = "RULE Go (strength = 0.8)\n\
        IF    Stall = false AND\n\
        EXIST ( Identity = {Target, Robot} AND Range < 2 )\n\
        THEN  Action = ApproachTarget (Speed = 0.5)\n\n\
        EXPECT Careful IF Stall = true THEN NOT Action = {ApproachTarget, MoveStraight}\n\
        EXPECT Slow IF Stall = true THEN Action = ConsumeTarget AND Turn_rate <= 20\n";

    fn hover(word: &str, nth: usize) -> String {
        let (file, checked) = check_source(RULES, &|p| Err(format!("no file {p}")));
        let offset = RULES.match_indices(word).nth(nth).unwrap().0 + 1;
        let (span, text) = at(&file, &checked.vocab, &[RULES, STANDARD_SOURCE], offset).unwrap();
        assert_eq!(&RULES[span], word);
        text
    }

    #[test]
    fn names_are_described_as_declared() {
        assert_eq!(
            hover("Stall", 0),
            "```srm\nSENSOR Stall : bool\n```\n\nthe robot's own sensor, tested outside `EXIST`; \
             vocabulary `Pioneer3AT`\n\nthe last motion was blocked by a collision"
        );
        assert!(hover("Range", 0).starts_with("```srm\nTRACK Range : real [0, 4] m\n```"));
        assert_eq!(
            hover("Robot", 0),
            "value 0 of `Identity`, one of `Robot`, `Target`, `Obstacle`, `Opening`"
        );
        let action = hover("ApproachTarget", 0);
        assert!(
            action.starts_with(
                "```srm\nACTION ApproachTarget (Speed : real [0, 0.7] m/s) NEEDS EXIST (Identity = Target)\n```"
            ),
            "{action}"
        );
        assert!(hover("Speed", 0).contains("Speed : real [0, 0.7] m/s"));
        assert!(hover("Go", 0).starts_with("rule `Go`, strength 0.8"));
        assert!(
            hover("Careful", 0).starts_with(
                "expectation `Careful`: wherever its condition holds, the rule that fires meets \
                 `NOT Action = {ApproachTarget, MoveStraight}`"
            ),
            "{}",
            hover("Careful", 0)
        );
        // A tested parameter, of an action that has it though the one
        // named has not.
        assert_eq!(
            hover("Turn_rate", 0),
            "```srm\nTurn_rate : real [0, 30] deg/s\n```\n\nparameter of `AvoidObstacle`"
        );
        assert!(hover("20", 0).contains("`20` deg/s, within the parameter's declared range"));
        assert_eq!(
            hover("2", 0).split("\n\n").nth(1),
            Some("`2` m, within the track attribute's declared range")
        );
        assert_eq!(
            hover("0.5", 0),
            "```srm\nSpeed : real [0, 0.7] m/s\n```\n\n`0.5` m/s, within the parameter's declared range"
        );
    }

    #[test]
    fn nothing_between_names() {
        let (file, checked) = check_source(RULES, &|p| Err(format!("no file {p}")));
        let offset = RULES.find("0.8").unwrap();
        assert_eq!(at(&file, &checked.vocab, &[RULES], offset), None);
    }
}
