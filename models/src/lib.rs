//! The model files in this folder, compiled by the `codegen` proc-macro.
