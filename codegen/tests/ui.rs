//! Compile-fail tests of `model!` (trybuild): each bad model or bad invocation gives one
//! compile error at the macro's input naming `file:line:col`, and no error cascade.
//!
//! The `.stderr` files are the expected compiler output; after an intended change of a
//! message, regenerate them with `TRYBUILD=overwrite cargo test --release -p codegen --test ui`
//! and review the diff.
//!
//! Ignored by default: trybuild builds `model-dsl` and its dependencies a second time (dev
//! profile, under `target/tests/trybuild`), 105 s on a cold target on this 2-core machine
//! (4.5 s warm). Run it with
//! `cargo test --release -p codegen --test ui -- --ignored`.

#[test]
#[ignore = "cold build ~105 s: cargo test --release -p codegen --test ui -- --ignored"]
fn model_macro_ui() {
    let t = trybuild::TestCases::new();
    t.pass("tests/ui/pass.rs");
    t.compile_fail("tests/ui/syntax_error.rs");
    t.compile_fail("tests/ui/unknown_name.rs");
    t.compile_fail("tests/ui/no_coordinates.rs");
    t.compile_fail("tests/ui/bad_value.rs");
    t.compile_fail("tests/ui/missing_file.rs");
    t.compile_fail("tests/ui/not_a_literal.rs");
}
