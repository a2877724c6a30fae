//! Integration tests of the solver, one test binary: each file of this folder is a
//! module (one binary links once; a binary per file cost a link and a copy of
//! the monomorphised code each). Add a test file here and name it below.

#[macro_use]
mod common;

mod coloured;
mod hs_bounds;
mod hs_equality;
mod hs_hard;
mod hs_inequality;
mod hs_more_a;
mod hs_more_b;
mod hs_more_c;
mod large;
mod options;
mod pathological;
mod second_order;
