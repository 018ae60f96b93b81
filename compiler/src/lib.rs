//! The `.srm` front end: parse, check against a vocabulary, report, print,
//! and lower to the decision-table bytecode of `srm-runtime`.
//!
//! Nothing here does I/O: callers hand in text and get back trees,
//! diagnostics and strings.

#[cfg(feature = "arbitrary")]
pub mod arbitrary;
pub mod ast;
pub mod c_header;
pub mod check;
pub mod codes;
pub mod comments;
pub mod decompile;
pub mod diag;
pub mod fmt;
pub mod lex;
pub mod lower;
pub mod parse;
pub mod print;
pub mod reference;

pub use diag::{Diagnostic, Severity};
pub use fmt::{FormatError, format_source};
pub use parse::parse;
pub mod cond;
pub mod diff;
pub mod render;
pub mod unparse;
pub mod verify;
pub mod vocab;
