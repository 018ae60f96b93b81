//! The catalogue of diagnostic codes: each has a stable name, a severity, a
//! one-line summary and an explanation with the fix, which
//! `srmc check --explain CODE` prints. Codes are never reused or renumbered.
//!
//! Ranges: `E0xx` syntax, `E1xx` vocabulary declarations, `E2xx` names,
//! `E3xx` types and values, `W4xx` rule-level warnings, `E5xx`
//! expectations (`EXPECT`, proved over every state), `E6xx` state files
//! (`srmc explain --state`), `E7xx` binary files (compiled programs `.srmb`,
//! checkpoints `.srmck`), `E8xx`
//! configuration and layout files (`srmc evolve`, `srmc experiment`, `srmc
//! sim --layout`).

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
        "A .srm file must be UTF-8 text. Re-save it as UTF-8. A file that starts with `SRMB` \
         is a compiled program (`srmc build`'s output), not rules: `srmc disasm` prints it, \
         and `srmc sim` and `srmc assess` run it.";
    /// The formatter refused: its output would not mean the same or would lose a comment.
    FormatUnsafe = "E005", Error, "formatting would change the file",
        "`srmc fmt` checks its own output before writing it: the formatted text must parse to \
         the same rules and declarations and carry the same comments, in the same order. This \
         time it would not, so the file was left untouched. This is a bug in the formatter; \
         please report it with the file. Until it is fixed, move the comment the label points \
         at to a line of its own.";
    /// A file named on the command line could not be read at all.
    Unreadable = "E006", Error, "file cannot be read",
        "A file named on the command line of `srmc check` or `srmc fmt` could not be read: it \
         does not exist, is a folder, is not readable by you, or is larger than 64 MiB (the \
         message says which). \
         Nothing in it was checked, and the command exits with code 2 once the other files are \
         done. `srmc check --format json` reports it as a line with this code and no labels, \
         since there is no text to point into.";

    /// A name declared twice in one namespace.
    DuplicateDecl = "E101", Error, "name declared twice",
        "Sensors, track attributes and actions each have their own namespace, and so do the \
         variants of one enum and the parameters of one action: in each, a name may be declared \
         only once. The secondary label shows the first declaration (or the message names the \
         used vocabulary that already declares it).\n\nRename or delete one of the two \
         declarations.";
    /// A declared range `[lo, hi]` with `lo > hi`.
    EmptyDeclRange = "E102", Error, "declared range is empty",
        "A declared range `int [lo, hi]` or `real [lo, hi]` must have lo <= hi, for example \
         `real [-90, 90] deg`. Swap the two bounds.";
    /// An `int [lo, hi]` whose bound is not an integer.
    IntBound = "E103", Error, "int bound is not an integer",
        "The bounds of an `int [lo, hi]` type must be integers, such as `int [0, 32]`. Round \
         the bound, or declare the feature `real` if it takes fractional values.";
    /// An enum with more than 64 variants.
    EnumSize = "E104", Error, "too many enum variants",
        "An enum has between 1 and 64 variants: the rule engine keeps a set of enum values as \
         one 64-bit mask. Merge variants, or split the feature into two enums.";
    /// `NEEDS EXIST (...)` testing something other than track attributes.
    NeedsNotTrack = "E105", Error, "NEEDS may only test track attributes",
        "`ACTION Name NEEDS EXIST (c)` says what kind of track the action steers to, so `c` \
         is a conjunction of tests of track attributes (declared with TRACK), such as \
         `NEEDS EXIST (Identity = Target)`. It may not test the robot's own sensors, and may not \
         hold another EXIST. Move sensor tests into the rules that use the action.";
    /// More than one `USE` or more than one `PLATFORM` in a file.
    DuplicateHeader = "E106", Error, "more than one USE or PLATFORM",
        "A file uses at most one vocabulary (`USE Pioneer3AT` or `USE \"path.srm\"`) and \
         declares at most one platform name (`PLATFORM Name`). Delete the extra one; to add \
         sensors, tracks or actions to a used vocabulary, declare them in this file after the \
         USE.";
    /// The file named by `USE "path"` could not be read.
    UseUnreadable = "E107", Error, "cannot read the used vocabulary",
        "`USE \"path.srm\"` names a vocabulary file relative to the file that uses it. That \
         file could not be read: the message says why (it does not exist, it is not readable, \
         it is not UTF-8). Fix the path, or write `USE Pioneer3AT` for the standard vocabulary.";
    /// The file named by `USE "path"` has errors of its own.
    UseHasErrors = "E108", Error, "the used vocabulary has errors",
        "The vocabulary file named by this USE does not check: its first error is quoted in \
         the message. The rules of this file are not checked until it does. Run `srmc check` \
         on the vocabulary file to see all its errors, and fix them there.";
    /// A used vocabulary file that itself has a `USE`.
    UseChained = "E109", Error, "a used vocabulary may not USE another",
        "A vocabulary named by `USE \"path.srm\"` must be self-contained: it may not itself \
         USE another vocabulary. Copy the declarations it needs into it, or USE the other \
         vocabulary directly and declare the extra sensors, tracks and actions in this file.";
    /// An action parameter that is not a number.
    ParamType = "E110", Error, "an action parameter must be int or real",
        "Action parameters are given as numbers in a rule (`TurnLeft (Speed = 0, Turn_rate = \
         30)`), so each is declared `int [lo, hi]` or `real [lo, hi]`, with a unit if it has \
         one. A choice between named options is better written as separate actions.";

    /// A sensor or track attribute name that is not declared.
    UnknownFeature = "E201", Error, "unknown sensor or track attribute",
        "The name tested by a predicate must be declared in the vocabulary: a SENSOR when the \
         test is at the top level of the condition, a TRACK attribute inside `EXIST ( ... )`. \
         Check the spelling (names are case-sensitive); the help suggests the closest declared \
         name. `srmc check stdlib/pioneer3at.srm` shows the standard vocabulary.";
    /// An action name that is not declared.
    UnknownAction = "E202", Error, "unknown action",
        "`THEN Action = Name (...)` must name an ACTION of the vocabulary. Check the spelling \
         (names are case-sensitive); the help suggests the closest declared action.";
    /// An argument naming no parameter of the action.
    UnknownParam = "E203", Error, "unknown action parameter",
        "Each argument of `Action = Name (P = v, ...)` must name a parameter declared for that \
         action, such as `Speed` or `Turn_rate` of `TurnLeft`. Check the spelling, or delete \
         the argument.";
    /// An enum or bool value that is not one of the type's values.
    UnknownValue = "E204", Error, "unknown enum or bool value",
        "A bool is compared with `true` or `false`; an enum with one of its declared variants \
         (`Identity = Robot`) or a set of them (`Identity = {Robot, Target}`). Check the \
         spelling: values are case-sensitive.";
    /// `USE Name` naming no known vocabulary.
    UnknownVocabulary = "E205", Error, "unknown vocabulary",
        "`USE Name` names a vocabulary shipped with srm by its PLATFORM name; the standard one \
         is `Pioneer3AT`. For a vocabulary file of your own, write its path in quotes: \
         `USE \"robots/my_robot.srm\"`.";
    /// A sensor tested inside `EXIST`, or a track attribute outside it.
    WrongPlace = "E206", Error, "sensor or track attribute in the wrong place",
        "A rule's condition tests the robot's own sensors at its top level, and the attributes \
         of tracked objects inside `EXIST ( ... )` (\"some track has ...\") or \
         `NOT EXIST ( ... )` (\"no track has ...\"):\n\n    IF Stall = false AND EXIST ( Range < 2.5 AND Identity = Robot )\n\nMove a track attribute test into an EXIST group, and a sensor test out of it.";
    /// Two rules with the same name.
    DuplicateRule = "E207", Error, "duplicate rule name",
        "Rule names identify rules in reports, traces and evolved rulebases, so each name is \
         used once per file; so are the names of expectations, which name their failures and \
         counterexample files. Rename one of the two.";
    /// A declared parameter that the rule does not give.
    MissingParam = "E208", Error, "missing action parameter",
        "A rule gives every declared parameter of its action exactly once: \
         `TurnLeft (Speed = 0, Turn_rate = 30)`. Add the missing one; the help shows its \
         range.";
    /// A parameter given twice.
    RepeatedParam = "E209", Error, "action parameter given twice",
        "A rule gives every declared parameter of its action exactly once. Delete one of the \
         two values.";

    /// An operator that does not apply to the feature's type.
    BadOperator = "E301", Error, "operator does not fit the type",
        "Which comparisons a predicate may use depends on the feature's type:\n\n  bool        `= true`, `= false`\n  enum        `= Value`, `= {A, B}`\n  int, real   `<`, `<=`, `>`, `>=`, `= x`, `= [lo, hi]`\n\nAn interval or a set is only ever compared with `=`. Rewrite the predicate with an \
         operator its type takes.";
    /// A value of the wrong kind for the feature's type.
    BadValue = "E302", Error, "value does not fit the type",
        "A bool is compared with `true` or `false`, an enum with its variant names, and an \
         int or real with numbers: `Stall = false`, `Identity = Robot`, `Range < 2.5`. Write a \
         value of the feature's type (the label shows the type).";
    /// A literal outside the declared range.
    OutOfRange = "E303", Error, "value outside the declared range",
        "Every number in a predicate or an action argument must lie inside the range declared \
         for the feature or parameter, such as `real [0, 4] m` for Range: a value outside it \
         can never be sensed or executed. Use a value inside the range; a test meant to hold \
         always can simply be deleted.";
    /// An int compared with, or set to, a non-integer.
    NotInteger = "E304", Error, "int compared with a non-integer",
        "An `int` feature or parameter only takes whole numbers, so it is compared with \
         integers: `No_of_tracks > 0`, not `No_of_tracks > 0.5`. Round the number.";
    /// An interval `[lo, hi]` with `lo > hi`.
    EmptyInterval = "E305", Error, "empty interval",
        "In `Name = [lo, hi]` the lower bound comes first: `Bearing = [-15, 15]`. An interval \
         with lo > hi admits no value. Swap the bounds.";
    /// A strength outside [0, 1].
    BadStrength = "E306", Error, "strength outside [0, 1]",
        "A rule's strength is its priority (the highest strength fires), a number between 0 \
         and 1 that reinforcement learning tunes. Write a strength in [0, 1].";
    /// An action whose `NEEDS` the rule's condition does not meet.
    NeedsUnmet = "E307", Error, "the action needs a matching EXIST group",
        "Some actions steer to a track: `ACTION ApproachTarget ... NEEDS EXIST (Identity = \
         Target)`. A rule firing such an action must have an `EXIST ( ... )` group whose \
         condition implies the one needed, so that there is a track to steer to; that group's \
         track is the action's witness. Add the group, for example `EXIST (Identity = Target \
         AND Range < 2)`, or narrow an existing one.";
    /// `EXIST` inside `EXIST`.
    NestedExist = "E308", Error, "EXIST inside EXIST",
        "`EXIST ( ... )` asks whether some track satisfies its condition; its body tests one \
         track's attributes, so it cannot hold another EXIST. Write the groups side by side: \
         `EXIST (Identity = Robot) AND EXIST (Identity = Target)`.";

    /// A test that admits every declared value.
    AlwaysHolds = "W401", Warning, "test always holds",
        "This test admits every value the feature can take (for example `Range <= 4` with \
         Range declared `real [0, 4] m`), or this `NOT EXIST ( ... )` asks for a track that \
         cannot exist, so it always holds and tests nothing. It is dropped from the rule's \
         normal form. Delete it, or tighten it to what was meant.";
    /// A condition that can never hold.
    NeverHolds = "W402", Warning, "condition can never hold",
        "No state satisfies this condition, so the rule never fires: two tests of one feature \
         admit no common value (`Range < 1 AND Range > 2`), a test admits no declared value, \
         or an `EXIST (g)` stands with a `NOT EXIST (h)` where every track meeting g also meets \
         h. Fix the bounds, or delete the rule.";
    /// Two rules with the same condition and action.
    DuplicateRuleBody = "W403", Warning, "duplicate rule",
        "This rule has the same condition (in normal form: the same set of states) and the \
         same action with the same parameters as an earlier rule, whatever their names and \
         strengths. Delete one of them.";
    /// A rule that a stronger rule always overrides.
    Shadowed = "W404", Warning, "rule can never fire",
        "A stronger rule's condition provably holds whenever this one's does, and the rule \
         engine fires the strongest matching rule, so this rule never fires. Raise its \
         strength above the other's, narrow the other rule, or delete this one.";

    /// An expectation that fails in some state.
    ExpectFails = "E501", Error, "expectation fails",
        "An `EXPECT Name IF condition THEN Action = A` asks that wherever the condition holds, \
         the rule that fires does A (`= {A, B}`: one of them; `THEN NOT Action = A`: not A), \
         whatever the tie draws; no rule firing counts as no action. Tests of parameters \
         (`AND Speed <= 0.2`, or alone) ask that a firing rule whose action has the parameter \
         give it a value they admit. srmc proves it over every \
         state of declared values, and this one fails: the help shows a state where one of \
         the strongest matching rules does otherwise (or none matches). Check that state with \
         `srmc explain RULES.srm --state STATE.toml` (`srmc check --counterexamples DIR` \
         writes it), then strengthen a rule that does what is expected there, narrow or \
         weaken the one that does not, or add a rule for the state.";
    /// An expectation the prover could not decide.
    ExpectUndecided = "W502", Warning, "expectation not proved",
        "The search for a state where this expectation fails took more steps than its budget \
         allows, so it is neither proved nor refuted. It grows with the number of rules and \
         of `EXIST` groups that the expectation's condition leaves possible: narrow the \
         condition, or split the expectation into several narrower ones.";

    /// Expectations given for rules of another vocabulary.
    ExpectVocabulary = "E503", Error, "expectations of another vocabulary",
        "`srmc check --expect SPEC.srm RULES.srm` proves the expectations of SPEC.srm on the \
         rules of RULES.srm, and both must be checked against the same vocabulary (the same \
         sensors, track attributes and actions, with the same types): a test of one means \
         nothing to the other. Give the two files the same `USE`.";

    /// A state file that is not valid TOML or JSON.
    StateSyntax = "E601", Error, "state file is not valid TOML or JSON",
        "`srmc explain --state FILE` reads a perceived state as TOML (`.toml`) or JSON \
         (`.json`). The label shows where the file stops being valid. A state reads:\n\n    \
         Stall = false\n    Target_in_gripper = false\n    No_of_tracks = 1\n    tracks = [{ \
         Range = 1.2, Bearing = 10, Orientation = 0, Identity = \"Robot\" }]";
    /// A state entry that names no sensor or track attribute.
    StateUnknown = "E602", Error, "no such sensor or track attribute",
        "The top level of a state gives each own sensor of the vocabulary by name, and \
         `tracks`; each track gives each track attribute by name. This entry names neither: \
         check the spelling (names are case-sensitive; the help suggests the closest name), or \
         delete the entry.";
    /// A sensor or track attribute that a state leaves out.
    StateMissing = "E603", Error, "sensor or track attribute missing",
        "A state gives every own sensor of the vocabulary, and every track gives every track \
         attribute: the rule engine judges each rule on all of them. Add the entry the label \
         names, with a value of its type.";
    /// A state entry whose value is not a value of its feature.
    StateValue = "E604", Error, "not a value of the feature",
        "A bool is `true` or `false`, an enum value its name in quotes (`Identity = \
         \"Robot\"`), an int an integer and a real a number; `tracks` is a list of tables. A \
         number beyond the declared range is allowed (a real sensor may report it) and judged \
         as the nearest bound; NaN is not.";
    /// A state entry given twice in one table (JSON allows it).
    StateDuplicate = "E605", Error, "entry given twice",
        "Each sensor, and each attribute of a track, is given once; so is each key of a \
         recording's line and of its decision. Delete one of the two entries the labels show.";
    /// A line of a recording that is not a recorded decision.
    RecordingLine = "E606", Error, "not a line of a recording",
        "A recording (`srmc sim --record`, `srm_record` of the C interface, `Robot.record` in \
         Python; read by `srmc replay`) holds one JSON object per line: `state`, a state as a \
         JSON state file gives it, and optionally `robot` and `step` (integers from 0) and \
         `decision`, what the robot did (`null`: no rule matched). No other key is read, so a \
         misspelt one is refused rather than ignored. Blank lines are skipped.";
    /// A recorded decision that the rules' vocabulary cannot have made.
    RecordingDecision = "E607", Error, "recorded decision not of the vocabulary",
        "A recorded `decision` is `{\"rule\": NAME, \"action\": NAME, \"params\": {...}, \
         \"track\": INDEX}`: an action of the rules' vocabulary with each of its parameters by \
         name and a number, and `track`, if given, the index of one of the line's `tracks`. \
         `rule` may name a rule the replayed rules lack (the robot may have run others). A \
         recording made with another vocabulary cannot be replayed against this one.";

    /// A file that is not a compiled program at all.
    NotProgram = "E701", Error, "not an srm program file",
        "A compiled program (`.srmb`, written by `srmc build RULES.srm -o RULES.srmb`) starts \
         with the four bytes `SRMB` and a 32-byte header. This file does not: it may be a rule \
         file (pass the `.srm` to `srmc build` first), another kind of file, or cut short \
         before the end of the header.";
    /// A program written in a format version this srm does not read.
    ProgramVersion = "E702", Error, "program format version not supported",
        "The header's format version (bytes 4..8) is not the one this srm reads: the file was \
         written by an older or newer srm. Programs are not converted between versions; \
         compile the rules again with this srm's `srmc build`.";
    /// A program compiled against another vocabulary than the one expected.
    ProgramVocabulary = "E703", Error, "program compiled against another vocabulary",
        "A program refers to sensors, track attributes and actions by number, so it only \
         makes sense with the vocabulary it was compiled against; the header (bytes 8..16) \
         holds that vocabulary's hash. The vocabulary has changed since (or the program is \
         for another robot): compile the rules again with `srmc build`, or name the \
         program's vocabulary with `--vocab FILE`.";
    /// A program file cut short, or with bytes after its end.
    ProgramLength = "E704", Error, "program file truncated or too long",
        "The header's length field (bytes 16..24) says how many payload bytes follow the \
         header. The file holds fewer (it was cut short, e.g. by an interrupted copy) or more \
         (something was appended). Copy or build the file again.";
    /// A program file whose payload checksum does not match.
    ProgramChecksum = "E705", Error, "program file corrupted (checksum)",
        "The header's checksum (bytes 24..32, XXH3 of the payload) does not match the payload: \
         some bytes changed after `srmc build` wrote the file (a faulty disk or transfer). Copy \
         or build the file again.";
    /// A program payload that does not decode or is inconsistent.
    ProgramPayload = "E706", Error, "program payload invalid",
        "The payload has the right length and checksum but does not decode as a program, or \
         decodes into one that refers to rules, features or cells that do not exist. Such a \
         file was not written by `srmc build` of this version; build it again.";
    /// A learning checkpoint that cannot be read.
    CheckpointDamaged = "E707", Error, "checkpoint not readable",
        "`srmc evolve --resume` and `srmc experiment` continue a learning run from its \
         checkpoint (`checkpoint.srmck`, written atomically after every generation and after \
         the final choice). This one \
         is not a checkpoint of this version of srm, is cut short, or its bytes changed (its \
         checksum, bytes 24..32, does not match). The run cannot continue from it: start over \
         with `--fresh`.";
    /// A checkpoint written under another learning configuration.
    CheckpointForeign = "E708", Error, "checkpoint of another configuration",
        "A checkpoint holds the fingerprint of the configuration it was written under (bytes \
         8..16): its values, with any `srmc evolve --seed`, the a priori rules it starts from \
         (as printed, so reformatting their file does not matter) and the scenarios it learns \
         on (an edited setup file is another run). A run only continues under that same \
         fingerprint, so that a resumed run ends exactly like an uninterrupted one. One of them \
         (or srm's defaults, in another version of srm) changed since: resume with the \
         configuration, `--seed`, a priori rules and setups the run started with, or start over \
         with `--fresh`.";
    /// An experiment's job result that cannot be read.
    JobDamaged = "E709", Error, "job result not readable",
        "`srmc experiment` writes each test job's rewards to `jobs/<job>.json` as soon as the \
         job is done, with a checksum, and reads them back instead of running the job again \
         (on `--resume`, on another shard, on `--merge`). This file is not JSON of that format, \
         lacks rows of rewards, or its rewards no longer match its checksum: it was cut short \
         or edited. Remove it, and the job runs again; or start the experiment over with \
         `--fresh`.";
    /// A job result computed for another job or under another protocol.
    JobForeign = "E710", Error, "job result of another configuration",
        "A job result carries the key of what it was computed from (the rulebase, the setup and \
         its scenarios, the noise, the seeds). The experiment's configuration, its learned rules \
         or a setup file it tests changed since the file was written (or it was written by \
         another version of srm), so the result does not belong to this run: remove it (the \
         job runs again), or start the experiment over with `--fresh`.";
    /// A pruning journal that cannot be read.
    JournalDamaged = "E711", Error, "prune journal not readable",
        "`srmc prune -o PRUNED.srm` records every removal it tries, with its score, in \
         `PRUNED.prune.csv` beside the output (rewritten whole after each), so that `--resume` \
         continues an interrupted pruning without scoring those removals again and ends exactly \
         as an uninterrupted one. This file does not have that format (its first line names the \
         journal's format and key, its second the CSV columns), a line of it does not read, or \
         its removals are not the ones this pruning tries, or it lacks an agreement this pruning \
         measured (it was edited, or written by another version of srm). Start the pruning over \
         with `--fresh`.";
    /// A pruning journal of other rules, setup, seeds or options.
    JournalForeign = "E712", Error, "prune journal of other inputs",
        "A pruning journal carries the key of what it was computed from: the rule file's text, \
         the setup's scenarios, the noise, the seeds, the tolerance, the agreement bound and the \
         passes. One of them changed since it was written (or an earlier srm wrote it, in a \
         format without the agreement column), so its scores do not belong to this pruning: run \
         with the inputs it was written for, give another `-o`, or start over with `--fresh`.";
    /// A program whose table cannot be read back as rules.
    ProgramRules = "E713", Error, "program not readable as rules",
        "Commands that read rules (`srmc check`, `explain`, `diff`, `prune`, ...) take a \
         compiled `.srmb` by reading its rules back from the decision table (`srmc disasm \
         --rules` prints them). This program loads and runs, but some test of its table is no \
         range or set of values a rule can say (a range with a hole in it), or a strength lies \
         outside [0, 1]: it was not written by `srmc build`. Build it again from its rules.";

    /// A runs table (`runs.csv` of `srmc evolve --runs`) that cannot be read.
    RunsTable = "E714", Error, "runs table not readable",
        "`srmc assess` takes folders of `srmc evolve --runs N` in place of rule files, to \
         compare learning configurations: it scores the result of every run that the folder's \
         `runs.csv` lists (`seed-S/best.srm` for each row's seed). That table is written once \
         every run is done; this one does not read as it (its header starts `run,seed,`, each \
         row's second field is a seed, each seed once): it was edited or damaged. Run `srmc \
         evolve --runs N --out FOLDER` again with the same configuration: finished runs are \
         reused, and the table is written anew.";

    /// A configuration that is not TOML, or has an unknown key or a value of the wrong type.
    ConfigSyntax = "E801", Error, "configuration not readable",
        "A learning configuration (`srmc evolve CONFIG`) or an experiment protocol (`srmc \
         experiment CONFIG`) is TOML with the keys documented in `examples/evolve/setup1.toml` \
         and `examples/experiments/paper.toml`, every key optional. The label shows where the \
         file is not TOML, a key that is none of them (check its spelling and its table: \
         `population` belongs under `[ga]`), or a value of the wrong type (a number in quotes, \
         a list where a number goes).";
    /// A configuration value of the right type that is not allowed.
    ConfigValue = "E802", Error, "configuration value not allowed",
        "The value has the right type but not an allowed value: a count below its least (a \
         population of at least 2, at least one generation) or above its most (so that no run \
         exhausts memory: a population of at most 10000, and at most a million rules in all), \
         a fraction outside 0 to 1, an operator rate outside 0 to 1e6, a setup or scenario that \
         does not exist, a setup listed twice, `setup` and `setups` both given, an `apriori` \
         rule file that is empty or cannot be read. The message says what the key allows; \
         every such value of the file is reported at once.";
    /// A layout file that is not TOML of a layout's shape.
    LayoutSyntax = "E803", Error, "layout file not readable",
        "A layout (`srmc sim --layout FILE`; the built-in ones are in `examples/layouts/`) is \
         TOML with three keys: `name`, a string; `cell`, the metres per plan character; and \
         `plan`, a multi-line string, one character per cell. The label shows where the file \
         is not TOML, a key that is none of these, or a value of the wrong type.";
    /// A layout whose values or floor plan are not valid.
    LayoutInvalid = "E804", Error, "layout not valid",
        "The plan uses `#` for a wall, `.` floor, `D` a doorway (each straight run of `D` \
         between two walls is one), `S` a start cell (floor where robots are placed) and a \
         space for outside; the floor must be enclosed by walls and there must be a start \
         zone. `cell` is the side of a plan character in metres, from 0.05 to 5, and the plan \
         may measure at most 1000 m a side. A layout is also refused when a scenario cannot \
         be generated on it: a start zone too small for the robots, no floor outside the \
         start zone and doorways, or no room for the targets 1 m apart (the robot and target \
         counts come from the setup or from `srmc sim --robots`/`--targets`). The label shows \
         the character, value or part of the plan at fault.";
    /// A setup file that is not TOML of a setup's shape.
    SetupSyntax = "E806", Error, "setup file not readable",
        "A setup file (`srmc setup` writes one; the built-in ones are in `examples/setups/`) is \
         TOML with the keys `id`, `purpose` (optional), `layout` (the layout file, relative to \
         the setup file), `max_steps`, `seed` (optional) and one `[[scenario]]` table per \
         scenario, with `robots`, a list of `[x, y, heading]` (metres, metres, degrees), and \
         `targets`, a list of `[x, y]`. The label shows where the file is not TOML, a key that \
         is none of these, or a value of the wrong type.";
    /// A setup whose values or scenarios are not valid.
    SetupInvalid = "E807", Error, "setup not valid",
        "Every scenario needs at least one robot and one target; every robot must start on the \
         floor, clear of walls (a Pioneer 3-AT is a disc of radius 0.25 m) and of the other \
         robots, and every target must lie on the floor; `max_steps` is from 1 to 10000000; \
         the layout file must be readable and valid (its own faults are E803 and E804, \
         labelled in it). `srmc setup LAYOUT -o FILE` writes a valid setup for any valid \
         layout. The label shows the value at fault.";
    /// Rules whose vocabulary the simulator does not fill.
    NotSimulated = "E805", Error, "rules not for the simulated robots",
        "`srmc sim`, `srmc assess` and learning run rules on the simulated Pioneer 3-AT of the \
         paper, which fills the sensors and track attributes of the standard vocabulary \
         (`stdlib/pioneer3at.srm`, `USE Pioneer3AT`) and carries out its actions. These rules \
         are checked against another vocabulary (declared in the file, or named by its `USE`): \
         its sensors, track attributes, identities or actions differ. Such rules can be \
         checked, built and explained, but not simulated: write them against the standard \
         vocabulary.";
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
            assert!(
                c.as_str().starts_with(prefix),
                "{} has the wrong prefix",
                c.as_str()
            );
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
