//! parse → validate → expand, on `proc_macro2` tokens (no rustc needed to test).

use model_dsl::Derivation;
use model_dsl::rustgen::{generate, stubs};
use proc_macro2::{Span, TokenStream};
use quote::quote;
use std::path::Path;

/// Expand `model!("file.model")`, the path taken relative to `base`.
pub fn expand(input: TokenStream, base: &Path) -> syn::Result<TokenStream> {
    let lit: syn::LitStr = syn::parse2(input)?;
    let rel = lit.value();
    let path = base.join(&rel);
    let stem = Path::new(&rel)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "model".into());
    let shown = path.display().to_string();
    let src = match std::fs::read_to_string(&path) {
        Ok(s) => s,
        Err(e) => {
            return Ok(error_with_stubs(
                lit.span(),
                &format!("{shown}: cannot read model file: {e}"),
                &stem,
            ));
        }
    };
    Ok(expand_source(&shown, &src, &stem, lit.span()))
}

/// Expand model source text; `file` names it in errors and is embedded with
/// `include_bytes!` when it is an existing path.
pub fn expand_source(file: &str, src: &str, stem: &str, span: Span) -> TokenStream {
    let d = match Derivation::from_source(file, src) {
        Ok(d) => d,
        Err(diag) => return error_with_stubs(span, &diag.to_string(), stem),
    };
    let include = Path::new(file).is_absolute().then_some(file);
    let code = generate(&d, include);
    match code.parse::<TokenStream>() {
        Ok(ts) => ts,
        Err(e) => error_with_stubs(
            span,
            &format!("{file}: internal error, generated code does not lex: {e}"),
            stem,
        ),
    }
}

fn error_with_stubs(span: Span, message: &str, stem: &str) -> TokenStream {
    let err = syn::Error::new(span, message).to_compile_error();
    let stub: TokenStream = stubs(stem).parse().unwrap_or_default();
    quote! { #err #stub }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn biped2_expands_to_a_valid_file() {
        let ts = expand_source(
            "biped2.model",
            model_dsl::BIPED2_SOURCE,
            "biped2",
            Span::call_site(),
        );
        let file: syn::File = syn::parse2(ts).expect("generated code parses");
        let text = quote!(#file).to_string();
        assert!(text.contains("pub struct Biped2"));
        assert!(text.contains("impl Model for Biped2"));
        assert!(!text.contains("compile_error"));
    }

    #[test]
    fn model_error_is_one_compile_error_with_location_and_stubs() {
        let src = "model bad\ncoordinates q1\nparam k = \n";
        let ts = expand_source("bad.model", src, "bad", Span::call_site());
        let text = ts.to_string();
        assert_eq!(text.matches("compile_error").count(), 1, "{text}");
        assert!(text.contains("bad.model:3:"), "{text}");
        let file: syn::File = syn::parse2(ts).expect("stubs parse");
        assert!(quote!(#file).to_string().contains("pub struct Bad"));
    }

    #[test]
    fn relative_path_is_read_from_base() {
        let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
        let ts = expand(quote!("compass.model"), &base).unwrap();
        let text = ts.to_string();
        assert!(text.contains("include_bytes"), "{text}");
        assert!(text.contains("Compass"));
        let missing = expand(quote!("nope.model"), &base).unwrap().to_string();
        assert!(missing.contains("cannot read model file"));
    }
}
