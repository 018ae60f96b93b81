//! `srmc replay --decisions FILE.csv`: every replayed line, for scripts
//! that look for where the rules differ. Columns:
//! `recording,line,robot,step,recorded_rule,recorded_action,recorded_params,recorded_track,
//! replayed_rule,replayed_action,replayed_params,replayed_track,alike`; parameters as
//! `Speed=0.3 Turn_rate=30`, as `srmc sim --decisions` writes them; rule and action empty where
//! no rule fired, the recorded ones and `alike` empty where the line does not say what the robot
//! did, a track empty where there is none.

use std::fmt::Write as _;
use std::io::Write as _;

use srm_runtime::{Decision, Program};

use super::alike::Judge;
use crate::fsutil::AtomicFile;
use crate::recording::{Line, Logged};

/// The header line.
pub const HEADER: &str = "recording,line,robot,step,recorded_rule,recorded_action,recorded_params,\
                          recorded_track,replayed_rule,replayed_action,replayed_params,\
                          replayed_track,alike";

/// The file being written, the row being made, and the first error
/// writing it (the replay goes on; the file is then not kept).
pub struct Decisions {
    file: AtomicFile,
    row: String,
    error: Option<std::io::Error>,
}

impl Decisions {
    /// Starts `file` with the header.
    pub fn new(file: AtomicFile) -> Decisions {
        let mut d = Decisions {
            file,
            row: String::new(),
            error: None,
        };
        d.put(&format!("{HEADER}\n"));
        d
    }

    /// The row of `line` of recording `name`, replayed to `decision`
    /// (`alike`: whether as recorded).
    pub fn row(
        &mut self,
        name: &str,
        line: &Line,
        judge: &Judge,
        decision: Option<&Decision>,
        alike: Option<bool>,
    ) {
        let program = judge.program;
        let mut row = std::mem::take(&mut self.row);
        row.clear();
        let opt = |v: Option<u64>| v.map_or(String::new(), |v| v.to_string());
        let _ = write!(
            row,
            "{},{},{},{},",
            quoted(name),
            line.number,
            opt(line.robot),
            opt(line.step)
        );
        match &line.decision {
            Some(Logged::Fired(f)) => {
                let track = opt(f.track.map(|t| t as u64));
                let params = params(program, f.action, &f.params);
                let action = &program.signature().actions[f.action].name;
                let _ = write!(row, "{},{action},{params},{track},", f.rule);
            }
            _ => row.push_str(",,,,"),
        }
        match decision {
            Some(d) => {
                let track = opt(d.witness.map(|t| t as u64));
                let params = params(program, d.action, program.params(d.rule));
                let action = &program.signature().actions[d.action].name;
                let rule = program.rule_name(d.rule);
                let _ = write!(row, "{rule},{action},{params},{track},");
            }
            None => row.push_str(",,,,"),
        }
        let _ = writeln!(row, "{}", alike.map_or(String::new(), |a| a.to_string()));
        self.put(&row);
        self.row = row;
    }

    fn put(&mut self, text: &str) {
        if self.error.is_none() {
            self.error = self.file.write_all(text.as_bytes()).err();
        }
    }

    /// Puts the file in place: the first error writing it, if any.
    pub fn finish(self) -> std::io::Result<()> {
        match self.error {
            Some(e) => Err(e),
            None => self.file.commit(),
        }
    }
}

/// `Speed=0.3 Turn_rate=30`.
fn params(program: &Program, action: usize, values: &[f64]) -> String {
    let names = &program.signature().actions[action].params;
    let given: Vec<String> = names
        .iter()
        .zip(values)
        .map(|(n, v)| format!("{n}={v}"))
        .collect();
    given.join(" ")
}

/// `text` as a CSV field: quoted, its quotes doubled, if it holds a comma,
/// a quote or a line break.
fn quoted(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}
