//! One error type for the whole core. Nothing in the core panics on bad input:
//! every public constructor validates and returns `Result<_, PhError>`.

use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum PhError {
    /// The input violates a precondition; the message names the value.
    #[error("{0}")]
    InvalidInput(String),
}

pub type PhResult<T> = Result<T, PhError>;

pub(crate) fn invalid<T>(msg: impl Into<String>) -> PhResult<T> {
    Err(PhError::InvalidInput(msg.into()))
}

/// Rejects NaN and infinities, naming the offending value. The name is
/// built only on failure (this sits on the hot path of every constructor).
#[inline]
pub(crate) fn check_finite(name: impl FnOnce() -> String, v: f64) -> PhResult<()> {
    if v.is_finite() {
        Ok(())
    } else {
        invalid(format!("{} must be finite, got {v}", name()))
    }
}
