//! Integration tests of the models crate, one test binary: each file of this folder is a
//! module (one binary links once; a binary per file cost a link and a copy of
//! the monomorphised code each). Add a test file here and name it below.

mod figure;
mod new_designs;
mod spring_compass;
