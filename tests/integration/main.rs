//! Integration tests of the CLI and cross-crate checks, one test binary: each file of this folder is a
//! module (one binary links once; a binary per file cost a link and a copy of
//! the monomorphised code each). Add a test file here and name it below.

mod common;

mod bad_input;
mod cli_config;
mod cli_cycles;
mod cli_derive;
mod cli_no_contact;
mod cli_robust;
mod cli_sweep;
mod fuzz;
mod layout;
mod many_links;
mod model_invariants;
mod plan_any_model;
mod reliability;
mod seed_equations;
mod snapshots;
