//! The `model!` proc-macro (to be written; see issue 2).
