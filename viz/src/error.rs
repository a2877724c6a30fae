//! The crate's error type.

/// Everything that can go wrong while rendering a figure or an animation.
#[derive(Debug, thiserror::Error)]
pub enum VizError {
    /// The input (sizes, data, options) is not usable; the message says why.
    #[error("invalid input: {0}")]
    Invalid(String),
    /// An encoder (PNG or GIF) reported an error.
    #[error("encoding failed: {0}")]
    Encode(String),
}

/// Shorthand for an invalid-input error.
pub(crate) fn invalid(msg: impl Into<String>) -> VizError {
    VizError::Invalid(msg.into())
}
