//! The paper's claims, measured on the runs of `drumline figures`.

use super::batch::Done;
use std::collections::HashMap;

/// One measured claim.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    pub figure: &'static str,
    pub what: String,
    pub value: f64,
}

pub fn evaluate(_runs: &HashMap<String, Done>) -> Vec<Claim> {
    Vec::new()
}

pub fn report(claims: &[Claim]) -> String {
    claims
        .iter()
        .map(|c| format!("{} {}: {}\n", c.figure, c.what, c.value))
        .collect()
}
