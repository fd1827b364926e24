//! Library errors. Verdicts are values, not errors: `Err` is for bad input and failures.

use std::fmt;

/// One problem with one field of an input, with its value.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldProblem {
    /// Path of the field, e.g. `obstacle[2].polygon[3]`.
    pub field: String,
    /// The offending value as written (or a summary of it).
    pub value: String,
    pub message: String,
}

impl FieldProblem {
    pub fn new(
        field: impl Into<String>,
        value: impl fmt::Display,
        message: impl Into<String>,
    ) -> Self {
        FieldProblem {
            field: field.into(),
            value: value.to_string(),
            message: message.into(),
        }
    }
}

impl fmt::Display for FieldProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "field `{}` = {}: {}",
            self.field, self.value, self.message
        )
    }
}

fn join_problems(p: &[FieldProblem]) -> String {
    p.iter()
        .map(|x| format!("\n  - {x}"))
        .collect::<Vec<_>>()
        .join("")
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{file}: cannot read: {err}")]
    Io { file: String, err: std::io::Error },
    #[error("{file}: {message}")]
    Parse { file: String, message: String },
    #[error("{file}: {} problem(s):{}", problems.len(), join_problems(problems))]
    Invalid {
        file: String,
        problems: Vec<FieldProblem>,
    },
    #[error("unknown scene family `{name}` (known: {known})")]
    UnknownFamily { name: String, known: String },
    #[error("scene `{spec}`: parameter `{key}` = `{value}`: {reason}")]
    BadParameter {
        spec: String,
        key: String,
        value: String,
        reason: String,
    },
    #[error("method `{method}`: parameter `{key}` = `{value}`: {reason}")]
    BadMethodParameter {
        method: String,
        key: String,
        value: String,
        reason: String,
    },
    #[error("unknown method `{name}` (known: {known})")]
    UnknownMethod { name: String, known: String },
    #[error("method `{method}` refused scene `{scene}`: {reason}")]
    Refused {
        method: String,
        scene: String,
        reason: String,
    },
    /// An input refused before any work by a resource limit ([`crate::limits`]).
    #[error("{0}")]
    Limit(String),
    #[error("{0}")]
    Other(String),
}

pub type Result<T> = std::result::Result<T, Error>;
