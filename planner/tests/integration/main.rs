//! Integration tests of the planner, one test binary: each file of this folder is a
//! module (one binary links once; a binary per file cost a link and a copy of
//! the monomorphised code each). Add a test file here and name it below.

mod bspline_basis;
mod collocation;
mod hessian_fd;
mod limits;
mod mid_rows;
mod plan_stages;
mod readme_config;
mod reference_physics;
mod reference_vs_derived;
mod structured;
