//! `codegen::model!("biped2.model")`: compile a flatwalk model file into Rust.
//!
//! The path is relative to the calling crate's `CARGO_MANIFEST_DIR`, or, when no such file
//! is there, to the directory of the source file holding the call (as `include_str!`
//! resolves). The macro parses,
//! validates and derives the model with `model_dsl` and emits a module `biped2` holding a
//! struct `Biped2` (fields = free parameters, `Default` = the file's defaults) that
//! implements `model_dsl::runtime::Model`, every method generic over `D: Scalar` with
//! bodies from common-subexpression-eliminated tapes. It re-exports the struct
//! (`pub use biped2::Biped2`). The file is embedded with `include_bytes!`, so editing it
//! makes cargo rebuild. A model error becomes one `compile_error!` naming
//! `file:line:col`, plus stubs with the right signatures so no error cascade follows.
//!
//! The work is in `expand` (parse → validate → expand), testable without rustc.

mod expand;

use proc_macro::TokenStream;

/// Compile a model file (path relative to `CARGO_MANIFEST_DIR`, else to the calling source
/// file's directory) into a module and struct implementing `model_dsl::runtime::Model`.
#[proc_macro]
pub fn model(input: TokenStream) -> TokenStream {
    let manifest = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into());
    let mut bases = vec![std::path::PathBuf::from(manifest)];
    let caller = proc_macro::Span::call_site().local_file();
    if let Some(dir) = caller.as_deref().and_then(std::path::Path::parent) {
        // rustc names the file relative to its working directory: the workspace root.
        bases.push(std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf()));
    }
    expand::expand(input.into(), &bases)
        .unwrap_or_else(|e| e.to_compile_error())
        .into()
}
