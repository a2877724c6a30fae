//! parse → validate → expand, on `proc_macro2` tokens (no rustc needed to test).

use model_dsl::Derivation;
use model_dsl::rustgen::{generate, stubs};
use proc_macro2::{Span, TokenStream};
use quote::quote;
use std::path::{Path, PathBuf};

/// Expand `model!("file.model")`, the path taken relative to the first of `bases` where
/// it exists (errors name it under the first base when it exists nowhere).
pub fn expand(input: TokenStream, bases: &[PathBuf]) -> syn::Result<TokenStream> {
    let lit: syn::LitStr = syn::parse2(input).map_err(|e| {
        syn::Error::new(
            e.span(),
            format!("{e}: `model!` takes one string literal, the model file's path, e.g. `model!(\"biped2.model\")`"),
        )
    })?;
    let rel = lit.value();
    let candidates: Vec<PathBuf> = bases.iter().map(|b| b.join(&rel)).collect();
    let path = candidates
        .iter()
        .find(|p| p.is_file())
        .or(candidates.first())
        .cloned()
        .unwrap_or_else(|| PathBuf::from(&rel));
    let stem = Path::new(&rel)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "model".into());
    let shown = path.display().to_string();
    let src = match std::fs::read_to_string(&path) {
        Ok(s) => s,
        Err(e) => {
            let looked = if bases.len() > 1 {
                "relative to CARGO_MANIFEST_DIR and to this source file's directory"
            } else {
                "relative to CARGO_MANIFEST_DIR"
            };
            return Ok(error_with_stubs(
                lit.span(),
                &format!("`{rel}`: cannot read model file ({looked}): {e}"),
                &stem,
            ));
        }
    };
    Ok(expand_source(&shown, &src, &stem, lit.span()))
}

/// Expand model source text; `file` names it in errors and is embedded with
/// `include_bytes!` when it is an existing path.
pub fn expand_source(file: &str, src: &str, stem: &str, span: Span) -> TokenStream {
    let mut d = match Derivation::from_source(file, src) {
        Ok(d) => d,
        Err(diag) => {
            let name = declared_name(src).unwrap_or(stem);
            return error_with_stubs(span, &diag.to_string(), name);
        }
    };
    let include = Path::new(file).is_absolute().then_some(file);
    let code = generate(&mut d, include);
    match code.parse::<TokenStream>() {
        Ok(ts) => ts,
        Err(e) => error_with_stubs(
            span,
            &format!("{file}: internal error, generated code does not lex: {e}"),
            stem,
        ),
    }
}

/// The name on the file's `model NAME` line, read textually so that a file with errors
/// elsewhere still gets stubs under the name its users write (`NAME::Name`).
fn declared_name(src: &str) -> Option<&str> {
    src.lines().find_map(|l| {
        let l = l.split('#').next()?.trim();
        let name = l.strip_prefix("model")?.trim();
        let ok = !name.is_empty()
            && l.len() > "model".len() + name.len()
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_');
        ok.then_some(name)
    })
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
        // Stubs take the declared name, not the file's.
        let ts = expand_source("x.model", src, "x", Span::call_site());
        assert!(ts.to_string().contains("pub mod bad"), "{ts}");
        assert_eq!(declared_name("# c\nmodel  my_bot # note\n"), Some("my_bot"));
        assert_eq!(declared_name("modelx\nmodel 9a\n"), None);
    }

    #[test]
    fn relative_path_is_read_from_base() {
        let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
        let elsewhere = Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf();
        // Found under the second base.
        let ts = expand(quote!("compass.model"), &[elsewhere.clone(), base.clone()]).unwrap();
        let text = ts.to_string();
        assert!(text.contains("include_bytes"), "{text}");
        assert!(text.contains("Compass"));
        let missing = expand(quote!("nope.model"), &[elsewhere, base.clone()])
            .unwrap()
            .to_string();
        assert!(missing.contains("cannot read model file"));
        // Named as written, with where it was looked for.
        assert!(missing.contains("`nope.model`"), "{missing}");
        assert!(missing.contains("CARGO_MANIFEST_DIR"), "{missing}");
        let not_literal = expand(quote!(compass), &[base]).unwrap_err().to_string();
        assert!(not_literal.contains("one string literal"), "{not_literal}");
    }
}
