//! A request field out of range: the one error type of the planner's and the flight's
//! requests, kept below both so that the flight does not depend on the planner.

use std::fmt;

/// A request parameter out of range, naming the parameter and the value.
#[derive(Clone, Debug, PartialEq)]
pub struct RequestError {
    /// The parameter, as named in requests.
    pub field: &'static str,
    /// What is wrong, in words.
    pub message: String,
}

impl fmt::Display for RequestError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.field, self.message)
    }
}

impl std::error::Error for RequestError {}
