//! What the engine makes of one state, as data for either report: the
//! active set A(s) strongest first with each rule's witness, the rule that
//! fires and why (its strength, and the draw among ties), and why each
//! other rule does not match; and which of the file's expectations cover
//! the state, met or broken there.

use std::fmt::Write as _;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::check::Checked;
use srm_compiler::cond::CheckedRule;
use srm_compiler::render::line_col;
use srm_compiler::verify;
use srm_compiler::vocab::Vocabulary;
use srm_runtime::{Percept, Program, Scratch, decide};

use super::why::{Reason, shown, why_not};

/// The engine's decision in one state, explained.
pub struct Explanation {
    /// The matching rules, strongest first, each with its witness track.
    pub active: Vec<(usize, Option<usize>)>,
    pub fired: Option<Fired>,
    /// The rules that do not match, in file order, each with why (`None`
    /// if no test fails, which would be the engine's fault).
    pub failing: Vec<(usize, Option<Reason>)>,
}

/// The rule that fires.
pub struct Fired {
    pub rule: usize,
    /// The active rules of its strength, itself included: more than one
    /// when the draw chose among them.
    pub tied: Vec<usize>,
    pub action: usize,
    pub witness: Option<usize>,
}

/// What is explained: `rules` (written in `src`, of `vocab`) compiled to
/// `program`, in `percept`, ties drawn with `seed`.
pub struct Case<'a> {
    pub program: &'a Program,
    pub rules: &'a [CheckedRule],
    pub vocab: &'a Vocabulary,
    pub percept: &'a Percept,
    pub src: &'a str,
    pub seed: u64,
}

/// What the case's program decides, and why.
pub fn explanation(case: &Case) -> Explanation {
    let Case {
        program,
        rules,
        vocab,
        percept,
        src,
        seed,
    } = *case;
    let mut scratch = Scratch::new(program);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let decision = decide(program, percept, &mut rng, &mut scratch);
    let strengths = program.strengths();
    let mut active: Vec<usize> = scratch.active_rules().collect();
    active.sort_by(|&a, &b| strengths[b].total_cmp(&strengths[a]));
    let fired = decision.map(|d| Fired {
        rule: d.rule,
        tied: (active.iter().copied())
            .filter(|&r| strengths[r] == strengths[d.rule])
            .collect(),
        action: d.action,
        witness: d.witness,
    });
    Explanation {
        active: (active.iter())
            .map(|&r| (r, srm_runtime::witness(program, r, percept)))
            .collect(),
        fired,
        failing: (0..rules.len())
            .filter(|&r| !scratch.is_active(r))
            .map(|r| (r, why_not(&rules[r], vocab, percept, src)))
            .collect(),
    }
}

/// What [`Explanation::failing`] says of a rule whose every test holds.
pub const NO_REASON: &str = "every test holds, yet the engine found no match (please report this)";

/// The line of rule `r`'s name in `src`.
pub fn line(rules: &[CheckedRule], r: usize, src: &str) -> usize {
    line_col(src, rules[r].name_span.start).line
}

/// `ApproachTarget (Speed = 0.5)`: rule `r`'s action as a call.
pub fn call(program: &Program, vocab: &Vocabulary, r: usize) -> String {
    let action = &vocab.actions[program.action(r)];
    let args: Vec<String> = (action.params.iter())
        .zip(program.params(r))
        .map(|(p, v)| format!("{} = {v}", p.name))
        .collect();
    if args.is_empty() {
        action.name.clone()
    } else {
        format!("{} ({})", action.name, args.join(", "))
    }
}

/// `Range = 1.8, Bearing = 20, ...`: track `t` of `percept`.
pub fn track_text(vocab: &Vocabulary, percept: &Percept, t: usize) -> String {
    let attrs: Vec<String> = (vocab.tracks.iter())
        .zip(percept.track(t))
        .map(|(f, &v)| format!("{} = {}", f.name, shown(f, v)))
        .collect();
    attrs.join(", ")
}

impl Explanation {
    /// The explanation of `case` as text.
    pub fn text(&self, case: &Case) -> String {
        let Case {
            program,
            rules,
            vocab,
            percept,
            src,
            seed,
        } = *case;
        let mut out = String::new();
        let width = rules.iter().map(|r| r.name.len()).max().unwrap_or(0);
        let _ = writeln!(
            out,
            "matching rules (the active set A(s)): {} of {}",
            self.active.len(),
            rules.len()
        );
        for &(r, witness) in &self.active {
            let witness = witness.map_or(String::new(), |t| format!("  witness: track {t}"));
            let _ = writeln!(
                out,
                "  {:width$}  strength {}{witness}",
                rules[r].name, rules[r].strength
            );
        }
        out.push('\n');
        match &self.fired {
            None => out.push_str("fires: nothing, no rule matches\n"),
            Some(f) => {
                let s = program.strengths()[f.rule];
                let why = if f.tied.len() == 1 {
                    format!("the highest strength, {s}")
                } else {
                    let names: Vec<&str> = f.tied.iter().map(|&r| rules[r].name.as_str()).collect();
                    format!(
                        "drawn (seed {seed}) among the {} rules of highest strength {s}: {}",
                        f.tied.len(),
                        names.join(", ")
                    )
                };
                let _ = writeln!(
                    out,
                    "fires: {} (line {}), {why}",
                    rules[f.rule].name,
                    line(rules, f.rule, src)
                );
                let _ = writeln!(out, "  Action = {}", call(program, vocab, f.rule));
                if let Some(t) = f.witness {
                    let _ = writeln!(
                        out,
                        "  witness: track {t} ({}), the first track meeting its EXIST",
                        track_text(vocab, percept, t)
                    );
                }
            }
        }
        if !self.failing.is_empty() {
            out.push_str("\nrules that do not match:\n");
            for (r, reason) in &self.failing {
                let why = match reason {
                    None => NO_REASON.to_string(),
                    Some(reason) => {
                        let mut text = reason.text.clone();
                        for (t, why) in &reason.tracks {
                            let _ = write!(text, "\n      track {t}: {why}");
                        }
                        text
                    }
                };
                let _ = writeln!(
                    out,
                    "  {} (line {}): {why}",
                    rules[*r].name,
                    line(rules, *r, src)
                );
            }
        }
        out
    }
}

/// An expectation that covers a state, and what the rules do of it there.
pub struct Covering<'c> {
    pub name: &'c str,
    pub met: bool,
    /// "met", "broken: GoFast may fire here", ...
    pub verdict: String,
}

/// Which of the file's expectations cover `percept` (judged, as the rules
/// are, with readings beyond a range at its bound), and whether the rules
/// meet each there whatever the tie draws.
pub fn expectations_here<'c>(checked: &'c Checked, percept: &Percept) -> Vec<Covering<'c>> {
    let vocab = &checked.vocab;
    let p = vocab.as_declared(percept);
    let rules = &checked.rules;
    let strongest = verify::strongest(rules, &p);
    (checked.expects.iter())
        .filter(|e| e.condition.holds_in(&p, vocab))
        .map(|e| {
            let breaking: Vec<&str> = (strongest.iter())
                .filter(|&&r| !e.allows_rule(&rules[r]))
                .map(|&r| rules[r].name.as_str())
                .collect();
            let (met, verdict) = match (strongest.is_empty(), breaking.as_slice()) {
                (true, _) if e.allows(None) => {
                    (true, "met: no rule fires, as it allows".to_string())
                }
                (true, _) => (false, "broken: no rule fires here".to_string()),
                (false, []) => (true, "met".to_string()),
                (false, names) => (
                    false,
                    format!("broken: {} may fire here", names.join(" or ")),
                ),
            };
            Covering {
                name: &e.name,
                met,
                verdict,
            }
        })
        .collect()
}

/// [`expectations_here`] as text: nothing without expectations.
pub fn expectations_text(checked: &Checked, percept: &Percept) -> String {
    if checked.expects.is_empty() {
        return String::new();
    }
    let covering = expectations_here(checked, percept);
    let mut out = format!(
        "\nexpectations covering this state: {} of {}\n",
        covering.len(),
        checked.expects.len()
    );
    for c in covering {
        let _ = writeln!(out, "  {}: {}", c.name, c.verdict);
    }
    out
}
