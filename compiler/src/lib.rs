//! The `.srm` front end: parse, check against a vocabulary, report, print,
//! and lower to the decision-table bytecode of `srm-runtime`.
//!
//! Nothing here does I/O: callers hand in text and get back trees,
//! diagnostics and strings.

pub mod ast;
pub mod codes;
pub mod diag;
pub mod lex;
pub mod parse;

pub use diag::{Diagnostic, Severity};
pub use parse::parse;
pub mod cond;
pub mod vocab;
pub mod render;
