//! Integration tests of the fkin library, one binary with a module per topic.

mod common;
mod conformance;
mod seed_puma;
mod urdf;
mod urdf_fuzz;
