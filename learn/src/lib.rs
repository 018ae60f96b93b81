//! Learning rulebases: the paper's Algorithm LearnRules (section 4.3). A
//! genetic algorithm decides which rules exist, changing the syntax tree;
//! reinforcement learning (equation (1)) tunes each rule's strength.
//!
//! Nothing here prints or touches files: progress goes to an observer, and
//! checkpoints, logs and plots are returned as bytes and text for `srmc` to
//! write.

pub mod assess;
pub mod checkpoint;
pub mod choose;
pub mod compare;
pub mod config;
pub mod create;
pub mod delete;
pub mod evaluate;
pub mod expectations;
pub mod experiment;
pub mod learn_rules;
pub mod prune;
pub mod report;
pub mod rl;
pub mod rulebase;
pub mod runs;
pub mod select;
pub mod sim_eval;
pub mod strip_plot;

use srm_compiler::ast;

/// The a priori rules of `stdlib/apriori.srm`, which every initial rulebase
/// starts from (section 5 of the paper) unless the learning configuration
/// names another file in `apriori`.
pub const APRIORI_SOURCE: &str = include_str!("../../stdlib/apriori.srm");

/// The rules of [`APRIORI_SOURCE`], checked; an error names the first problem.
pub fn apriori_rules() -> Result<Vec<ast::Rule>, String> {
    let (file, checked) = srm_compiler::check::check_source(APRIORI_SOURCE, &|p| {
        Err(format!("stdlib/apriori.srm cannot USE {p}"))
    });
    if let Some(d) = checked.diagnostics.iter().find(|d| d.is_error()) {
        return Err(format!(
            "stdlib/apriori.srm: {}: {}",
            d.code.as_str(),
            d.message
        ));
    }
    Ok(file
        .items
        .into_iter()
        .filter_map(|i| match i {
            ast::Item::Rule(r) => Some(r),
            _ => None,
        })
        .collect())
}
