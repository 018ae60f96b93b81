//! The catalogue of diagnostic codes: each has a stable name, a severity, a
//! one-line summary and an explanation with the fix, which
//! `srmc check --explain CODE` prints. Codes are never reused or renumbered.
//!
//! Ranges: `E0xx` syntax, `E1xx` vocabulary declarations, `E2xx` names,
//! `E3xx` types and values, `W4xx` rule-level warnings, `E5xx` bytecode.

use serde::{Serialize, Serializer};

use crate::diag::Severity;

macro_rules! codes {
    ($( $(#[$doc:meta])* $variant:ident = $code:literal, $sev:ident, $summary:literal, $explain:literal; )*) => {
        /// A diagnostic code.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Code {
            $( $(#[$doc])* $variant, )*
        }

        impl Code {
            /// Every code, in catalogue order.
            pub const ALL: &'static [Code] = &[$(Code::$variant),*];

            /// The stable name, such as `E001`.
            pub fn as_str(self) -> &'static str {
                match self { $(Code::$variant => $code,)* }
            }

            /// Whether diagnostics with this code are errors or warnings.
            pub fn severity(self) -> Severity {
                match self { $(Code::$variant => Severity::$sev,)* }
            }

            /// A one-line summary.
            pub fn summary(self) -> &'static str {
                match self { $(Code::$variant => $summary,)* }
            }

            /// What the code means and how to fix it.
            pub fn explanation(self) -> &'static str {
                match self { $(Code::$variant => $explain,)* }
            }
        }
    };
}

codes! {
    /// pest could not parse an item.
    Syntax = "E001", Error, "syntax error",
        "The text does not follow the .srm grammar (grammar/srm.pest). The label shows where \
         the parser stopped and what it expected there.\n\nA rule reads:\n\n    RULE Name (strength = 0.5)\n    IF    Stall = false AND\n    EXIST ( Range < 2.5 AND Identity = Robot )\n    THEN  Action = TurnLeft (Speed = 0, Turn_rate = 30)\n\nKeywords are upper case (RULE, IF, AND, EXIST, NOT, THEN); `strength` and `Action` \
         are written as shown.";
    /// Parentheses, brackets or braces nest deeper than the parser allows.
    TooDeep = "E002", Error, "nesting too deep",
        "Parentheses, brackets and braces may nest at most 32 deep. A conjunction needs no \
         nesting at all: `((A AND B) AND C)` means `A AND B AND C`. Remove the extra parentheses.";
    /// A number literal that is not a finite f64.
    BadNumber = "E003", Error, "number out of range",
        "A number literal must be a finite 64-bit floating point value (at most about 1.8e308 \
         in magnitude). Write a smaller number.";
    /// The file is not UTF-8.
    NotUtf8 = "E004", Error, "file is not UTF-8",
        "A .srm file must be UTF-8 text. Re-save it as UTF-8.";
    /// The formatter refused: its output would not mean the same or would lose a comment.
    FormatUnsafe = "E005", Error, "formatting would change the file",
        "`srmc fmt` checks its own output before writing it: the formatted text must parse to \
         the same rules and declarations and carry the same comments, in the same order. This \
         time it would not, so the file was left untouched. This is a bug in the formatter; \
         please report it with the file. Until it is fixed, move the comment the label points \
         at to a line of its own.";
}

impl Serialize for Code {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl std::str::FromStr for Code {
    type Err = ();

    /// Parses a code name, case-insensitively (`e001` and `E001` both work).
    fn from_str(s: &str) -> Result<Self, ()> {
        Code::ALL
            .iter()
            .copied()
            .find(|c| c.as_str().eq_ignore_ascii_case(s.trim()))
            .ok_or(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_well_formed() {
        let mut seen = std::collections::HashSet::new();
        for c in Code::ALL {
            assert!(seen.insert(c.as_str()), "duplicate code {}", c.as_str());
            let prefix = match c.severity() {
                Severity::Error => 'E',
                Severity::Warning => 'W',
            };
            assert!(c.as_str().starts_with(prefix), "{} has the wrong prefix", c.as_str());
            assert!(!c.explanation().is_empty());
        }
    }

    #[test]
    fn codes_parse_back() {
        for c in Code::ALL {
            assert_eq!(c.as_str().to_lowercase().parse::<Code>(), Ok(*c));
        }
    }
}
