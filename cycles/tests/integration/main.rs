//! Integration tests of the cycles crate, one test binary: each file of this folder is a
//! module (one binary links once; a binary per file cost a link and a copy of
//! the monomorphised code each). Add a test file here and name it below.

mod biped2_gait;
mod joint_tracking;
mod planned_report;
mod simplest_walker;
mod stride_map;
mod virtual_constraints;
